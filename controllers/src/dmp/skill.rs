//! A learned skill: the versioned model file (JSON, serde) that `skillfmu learn` writes and the
//! CartesianDmp FMU reads, the learner that builds it from demonstrations, and the run-time skill
//! that steps position, orientation and stiffness on one canonical system (equations.md §A–§C, §G).

use super::align::{align_to_medoid, AlignOptions, Demo};
use super::basis::{RbfBasis, RbfFit, RbfForcing};
use super::canonical::{CanonicalSystem, DmpParams, Speed, TransformationSystem};
use super::discrete::{forcing_targets, Demonstration, DiscreteDmp, DiscreteSpec, DiscreteState, Scaling};
use super::forcing::{Forcing, ForcingData};
use super::gpr::{GprForcing, GprOptions};
use super::quaternion_dmp::{self as qd, OrientationDemonstration, OrientationState, OrientationSystem, QuaternionDmp, QuaternionSpec};
use super::rm_dmp::{self as rm, RmDmp, RmScaling, RmSpec};
use super::stiffness::StiffnessEncoding;
use crate::math::quaternion::Quat;
use serde::{Deserialize, Serialize};

pub const SKILL_FORMAT: &str = "skillfmu-skill";
pub const SKILL_VERSION: u32 = 1;

/// A learned forcing term as stored in a model file.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ForcingModel {
    Rbf(RbfForcing),
    Gpr(GprForcing),
}

impl ForcingModel {
    fn dims(&self) -> usize {
        match self {
            ForcingModel::Rbf(f) => f.dims(),
            ForcingModel::Gpr(f) => f.dims(),
        }
    }
    /// The forcing term as the DMP uses it. `alpha_x` is the canonical system's: the GPR is gated
    /// beyond the demonstration's end phase x_T = e^(−α_x) (see [`GatedGpr`]).
    fn boxed(self, alpha_x: f64) -> Box<dyn Forcing> {
        match self {
            ForcingModel::Rbf(f) => Box::new(f),
            ForcingModel::Gpr(f) => Box::new(GatedGpr { gpr: f, x_end: (-alpha_x).exp() }),
        }
    }
}

/// The GPR posterior mean μ*(x) (equations.md §B.2) multiplied by `min(1, x/x_T)`.
///
/// **[choice]** μ* models f_target itself, not f/x as the RBF form does (§A.3), so nothing makes it
/// vanish as the phase decays: with a length scale of 0.01–0.02 in phase, μ*(x → 0) stays near its
/// value at the demonstration's end x_T, and the DMP settled at g + f(0)/(α_z β_z) — 2 to 181 mm
/// off the goal on the LASA shapes (§A.6 requires convergence to g). The gate is exactly 1 for
/// x ≥ x_T, i.e. over the whole demonstration, and then decays like the RBF form's factor x.
#[derive(Debug)]
struct GatedGpr {
    gpr: GprForcing,
    x_end: f64,
}

impl Forcing for GatedGpr {
    fn dims(&self) -> usize {
        self.gpr.dims()
    }
    fn eval(&self, x: f64, out: &mut [f64]) {
        self.gpr.eval(x, out);
        if x < self.x_end {
            let gate = (x / self.x_end).max(0.0);
            out.iter_mut().for_each(|f| *f *= gate);
        }
    }
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct DiscreteModel {
    pub spec: DiscreteSpec,
    pub forcing: ForcingModel,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum OrientationModel {
    /// Cartesian quaternion DMP (§C.1).
    Quaternion { spec: QuaternionSpec, forcing: ForcingModel },
    /// Riemannian-metric DMP (§C.2).
    Riemannian { spec: RmSpec, forcing: ForcingModel },
}

/// Stiffness profile: a DMP of the encoded stiffness y = enc(K), so that K stays ≥ K_min (§G).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StiffnessModel {
    pub encoding: StiffnessEncoding,
    pub dmp: DiscreteModel,
}

/// The model file.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SkillModel {
    pub format: String,
    pub version: u32,
    /// Canonical system shared by every part (α_x, τ).
    pub params: DmpParams,
    pub position: Option<DiscreteModel>,
    pub orientation: Option<OrientationModel>,
    /// Six axes (x, y, z, rx, ry, rz) when present.
    pub stiffness: Option<StiffnessModel>,
    /// Joint-space skill (j1..jn) instead of a Cartesian one.
    pub joints: Option<DiscreteModel>,
    /// How the model was made (demonstration files, options), for people.
    #[serde(default)]
    pub provenance: Vec<String>,
}

impl SkillModel {
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a skill model serialises")
    }

    /// Parses and checks a model file (format, version, dimensions, one shared τ).
    pub fn from_json(text: &str, origin: &str) -> Result<SkillModel, String> {
        let head: serde_json::Value =
            serde_json::from_str(text).map_err(|e| format!("{origin}:{}:{}: not JSON: {e}", e.line(), e.column()))?;
        let format = head.get("format").and_then(|v| v.as_str()).unwrap_or("");
        if format != SKILL_FORMAT {
            return Err(format!("{origin}: not a skill model (format \"{format}\", expected \"{SKILL_FORMAT}\")"));
        }
        let version = head.get("version").and_then(|v| v.as_u64()).unwrap_or(0);
        if version != SKILL_VERSION as u64 {
            return Err(format!("{origin}: skill model version {version} is not supported (this build reads version {SKILL_VERSION})"));
        }
        let m: SkillModel = serde_json::from_value(head).map_err(|e| format!("{origin}: malformed skill model: {e}"))?;
        m.check().map_err(|e| format!("{origin}: {e}"))?;
        Ok(m)
    }

    pub fn check(&self) -> Result<(), String> {
        self.params.check()?;
        let tau_ok = |p: &DmpParams, what: &str| {
            if (p.tau - self.params.tau).abs() > 1e-12 * self.params.tau || (p.alpha_x - self.params.alpha_x).abs() > 1e-12 {
                Err(format!("{what}: τ/α_x differ from the skill's canonical system"))
            } else {
                Ok(())
            }
        };
        let dims_ok = |m: &DiscreteModel, n: Option<usize>, what: &str| {
            m.spec.check()?;
            tau_ok(&m.spec.params, what)?;
            if m.forcing.dims() != m.spec.dims() || n.is_some_and(|n| n != m.spec.dims()) {
                return Err(format!("{what}: {} dimensions but a forcing term of {}", m.spec.dims(), m.forcing.dims()));
            }
            Ok(())
        };
        if let Some(p) = &self.position {
            dims_ok(p, Some(3), "position")?;
        }
        if let Some(s) = &self.stiffness {
            dims_ok(&s.dmp, Some(6), "stiffness")?;
        }
        if let Some(j) = &self.joints {
            dims_ok(j, None, "joints")?;
        }
        match &self.orientation {
            Some(OrientationModel::Quaternion { spec, forcing }) => {
                tau_ok(&spec.params, "orientation")?;
                if forcing.dims() != 3 {
                    return Err("orientation: the forcing term must have 3 dimensions".into());
                }
            }
            Some(OrientationModel::Riemannian { spec, forcing }) => {
                tau_ok(&spec.params, "orientation")?;
                if forcing.dims() != 3 {
                    return Err("orientation: the forcing term must have 3 dimensions".into());
                }
            }
            None => {}
        }
        if self.position.is_none() && self.orientation.is_none() && self.joints.is_none() {
            return Err("the model has no position, orientation or joint part".into());
        }
        Ok(())
    }
}

// ------------------------------------------------------------------------------------------------
// Learning

/// One demonstration of a skill (any parts present; all sampled at `t`).
#[derive(Clone, Debug, Default)]
pub struct SkillDemo {
    pub t: Vec<f64>,
    pub position: Option<Vec<[f64; 3]>>,
    pub orientation: Option<Vec<Quat>>,
    /// K per sample (x, y, z, rx, ry, rz), > 0.
    pub stiffness: Option<Vec<[f64; 6]>>,
    pub joints: Option<Vec<Vec<f64>>>,
}

#[derive(Clone, Debug)]
pub enum ForcingKind {
    /// RBF weights by locally weighted regression (§A.4) with this many basis functions.
    Lwr { basis: usize },
    /// GPR (§B).
    Gpr(GprOptions),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OrientationKind {
    Quaternion,
    Riemannian,
}

#[derive(Clone, Debug)]
pub struct LearnOptions {
    pub params: DmpParams,
    pub forcing: ForcingKind,
    pub scaling: Scaling,
    pub orientation: OrientationKind,
    /// K_min of the stiffness encoding as a fraction of the smallest demonstrated K.
    pub stiffness_floor: f64,
}

impl Default for LearnOptions {
    fn default() -> Self {
        LearnOptions {
            params: DmpParams::default(),
            forcing: ForcingKind::Lwr { basis: 50 },
            scaling: Scaling::Amplitude,
            orientation: OrientationKind::Quaternion,
            stiffness_floor: 0.5,
        }
    }
}

fn fit(data: &ForcingData, kind: &ForcingKind, alpha_x: f64) -> Result<ForcingModel, String> {
    match kind {
        ForcingKind::Lwr { basis } => Ok(ForcingModel::Rbf(RbfForcing::fit(RbfBasis::new(*basis, alpha_x, 1.0)?, data, RbfFit::Lwr)?)),
        ForcingKind::Gpr(opts) => Ok(ForcingModel::Gpr(GprForcing::fit(data, opts)?)),
    }
}

fn stack(all: Vec<ForcingData>) -> ForcingData {
    let mut out = ForcingData { phase: Vec::new(), target: vec![Vec::new(); all[0].dims()] };
    for d in all {
        out.phase.extend(d.phase);
        for (o, t) in out.target.iter_mut().zip(d.target) {
            o.extend(t);
        }
    }
    out
}

fn columns<const D: usize>(v: &[[f64; D]]) -> Vec<Vec<f64>> {
    (0..D).map(|d| v.iter().map(|s| s[d]).collect()).collect()
}

/// The demonstrations on one time axis: DTW to the medoid (§B.1) when there are several, on the
/// position, stiffness and joint channels and the orientation as a rotation vector from its start;
/// every channel is then resampled at the warped times (orientation by slerp).
fn aligned(demos: &[SkillDemo]) -> Result<(Vec<SkillDemo>, usize), String> {
    if demos.len() == 1 {
        return Ok((demos.to_vec(), 0));
    }
    let channels = |d: &SkillDemo| -> Vec<Vec<f64>> {
        let mut c = Vec::new();
        if let Some(p) = &d.position {
            c.extend(columns(p));
        }
        if let Some(q) = &d.orientation {
            let q0 = q[0];
            let rv: Vec<[f64; 3]> = q.iter().map(|q| crate::math::quaternion::rotation_vector_between(q, &q0).into()).collect();
            c.extend(columns(&rv));
        }
        if let Some(k) = &d.stiffness {
            c.extend(columns(&k.iter().map(|k| k.map(f64::ln)).collect::<Vec<_>>()));
        }
        if let Some(j) = &d.joints {
            c.extend(j.iter().cloned());
        }
        c
    };
    let input: Vec<Demo> = demos.iter().map(|d| Demo { t: d.t.iter().map(|t| t - d.t[0]).collect(), y: channels(d) }).collect();
    let a = align_to_medoid(&input, &AlignOptions::default())?;
    let mut out = Vec::with_capacity(demos.len());
    for (i, d) in demos.iter().enumerate() {
        let own: Vec<f64> = d.t.iter().map(|t| t - d.t[0]).collect();
        let at = |tq: f64| -> (usize, f64) {
            let k = own.partition_point(|&t| t <= tq).clamp(1, own.len() - 1);
            (k - 1, ((tq - own[k - 1]) / (own[k] - own[k - 1])).clamp(0.0, 1.0))
        };
        let lerp = |v: &[f64], tq: f64| {
            let (k, s) = at(tq);
            v[k] + s * (v[k + 1] - v[k])
        };
        let warp = &a.warp[i];
        out.push(SkillDemo {
            t: a.t.clone(),
            position: d.position.as_ref().map(|p| {
                let c = columns(p);
                warp.iter().map(|&tq| [lerp(&c[0], tq), lerp(&c[1], tq), lerp(&c[2], tq)]).collect()
            }),
            orientation: d.orientation.as_ref().map(|q| {
                warp.iter()
                    .map(|&tq| {
                        let (k, s) = at(tq);
                        let (a, mut b) = (q[k], q[k + 1]);
                        if a.dot(&b) < 0.0 {
                            b = -b;
                        }
                        (Quat::exp(&((b * a.conj()).shortest().log() * s)) * a).normalized()
                    })
                    .collect()
            }),
            stiffness: d.stiffness.as_ref().map(|k| {
                let c = columns(k);
                warp.iter().map(|&tq| std::array::from_fn(|j| lerp(&c[j], tq))).collect()
            }),
            joints: d.joints.as_ref().map(|j| j.iter().map(|c| warp.iter().map(|&tq| lerp(c, tq)).collect()).collect()),
        });
    }
    Ok((out, a.medoid))
}

/// Learns a skill from one or several demonstrations (each with the same parts).
pub fn learn(demos: &[SkillDemo], opts: &LearnOptions, provenance: Vec<String>) -> Result<SkillModel, String> {
    if demos.is_empty() {
        return Err("no demonstrations".into());
    }
    let parts = |d: &SkillDemo| (d.position.is_some(), d.orientation.is_some(), d.stiffness.is_some(), d.joints.is_some());
    if demos.iter().any(|d| parts(d) != parts(&demos[0])) {
        return Err("every demonstration must have the same parts (position, orientation, stiffness, joints)".into());
    }
    let (demos, medoid) = aligned(demos)?;
    let ax = opts.params.alpha_x;
    let mut model = SkillModel {
        format: SKILL_FORMAT.into(),
        version: SKILL_VERSION,
        params: opts.params,
        position: None,
        orientation: None,
        stiffness: None,
        joints: None,
        provenance,
    };
    // Each part: per-demonstration targets (own start and goal), stacked; the medoid's spec.
    let discrete = |ys: Vec<Vec<Vec<f64>>>, scaling: Scaling, what: &str| -> Result<DiscreteModel, String> {
        let mut specs = Vec::new();
        let mut data = Vec::new();
        for (k, y) in ys.iter().enumerate() {
            let (spec, d) = forcing_targets(&Demonstration::new(&demos[k].t, y), opts.params, scaling)
                .map_err(|e| format!("{what}, demonstration {}: {e}", k + 1))?;
            specs.push(spec);
            data.push(d);
        }
        Ok(DiscreteModel { spec: specs.swap_remove(medoid), forcing: fit(&stack(data), &opts.forcing, ax)? })
    };
    if demos[0].position.is_some() {
        let ys = demos.iter().map(|d| columns(d.position.as_ref().unwrap())).collect();
        let m = discrete(ys, opts.scaling, "position")?;
        model.params = m.spec.params;
        model.position = Some(m);
    }
    if demos[0].joints.is_some() {
        let ys = demos.iter().map(|d| d.joints.clone().unwrap()).collect();
        let m = discrete(ys, opts.scaling, "joints")?;
        model.params = m.spec.params;
        model.joints = Some(m);
    }
    if demos[0].stiffness.is_some() {
        let profiles: Vec<Vec<f64>> = demos.iter().flat_map(|d| columns(d.stiffness.as_ref().unwrap())).collect();
        let refs: Vec<&[f64]> = profiles.iter().map(Vec::as_slice).collect();
        let encoding = StiffnessEncoding::for_profiles(&refs, opts.stiffness_floor)?;
        let ys = demos
            .iter()
            .map(|d| columns(d.stiffness.as_ref().unwrap()).iter().map(|c| encoding.encode_profile(c)).collect::<Result<Vec<_>, _>>())
            .collect::<Result<Vec<_>, _>>()?;
        // Stiffness profiles often return to their start: no amplitude scaling (§A.2).
        let m = discrete(ys, Scaling::None, "stiffness")?;
        model.params = m.spec.params;
        model.stiffness = Some(StiffnessModel { encoding, dmp: m });
    }
    if demos[0].orientation.is_some() {
        let mut data = Vec::new();
        match opts.orientation {
            OrientationKind::Quaternion => {
                let mut specs = Vec::new();
                for (k, d) in demos.iter().enumerate() {
                    let demo = OrientationDemonstration { t: &d.t, q: d.orientation.as_ref().unwrap() };
                    let (spec, f) = qd::forcing_targets(&demo, opts.params).map_err(|e| format!("orientation, demonstration {}: {e}", k + 1))?;
                    specs.push(spec);
                    data.push(f);
                }
                let spec = specs.swap_remove(medoid);
                model.params = spec.params;
                model.orientation = Some(OrientationModel::Quaternion { spec, forcing: fit(&stack(data), &opts.forcing, ax)? });
            }
            OrientationKind::Riemannian => {
                let mut specs = Vec::new();
                for (k, d) in demos.iter().enumerate() {
                    let demo = OrientationDemonstration { t: &d.t, q: d.orientation.as_ref().unwrap() };
                    let l = rm::forcing_targets(&demo, opts.params, RmScaling::Elementwise)
                        .map_err(|e| format!("orientation, demonstration {}: {e}", k + 1))?;
                    model.provenance.extend(l.notes.iter().map(|n| format!("orientation, demonstration {}: {n}", k + 1)));
                    specs.push(l.spec);
                    data.push(l.data);
                }
                let spec = specs.swap_remove(medoid);
                model.params = spec.params;
                model.orientation = Some(OrientationModel::Riemannian { spec, forcing: fit(&stack(data), &opts.forcing, ax)? });
            }
        }
    }
    model.check()?;
    Ok(model)
}

// ------------------------------------------------------------------------------------------------
// Run time

/// The run-time state of a [`Skill`] (serde; FMU-state round trips).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SkillState {
    pub x: f64,
    pub t: f64,
    pub tau: f64,
    pub position: Option<DiscreteState>,
    pub orientation: Option<OrientationState>,
    pub stiffness: Option<DiscreteState>,
    pub joints: Option<DiscreteState>,
}

/// A skill ready to run: every part driven by one canonical system. `step` does not allocate.
pub struct Skill {
    canon: CanonicalSystem,
    tau_learned: f64,
    pub position: Option<DiscreteDmp>,
    pub orientation: Option<Box<dyn OrientationSystem + Send>>,
    pub stiffness: Option<(DiscreteDmp, StiffnessEncoding)>,
    pub joints: Option<DiscreteDmp>,
}

impl std::fmt::Debug for Skill {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Skill").field("canon", &self.canon).finish_non_exhaustive()
    }
}

impl Skill {
    pub fn new(model: SkillModel) -> Result<Skill, String> {
        model.check()?;
        let canon = model.params.canonical();
        let ax = model.params.alpha_x;
        let orientation: Option<Box<dyn OrientationSystem + Send>> = match model.orientation {
            Some(OrientationModel::Quaternion { spec, forcing }) => Some(Box::new(QuaternionDmp::new(spec, forcing.boxed(ax))?)),
            Some(OrientationModel::Riemannian { spec, forcing }) => Some(Box::new(RmDmp::new(spec, forcing.boxed(ax))?)),
            None => None,
        };
        let discrete = |m: DiscreteModel| DiscreteDmp::new(m.spec, m.forcing.boxed(ax));
        Ok(Skill {
            tau_learned: canon.tau,
            canon,
            position: model.position.map(discrete).transpose()?,
            orientation,
            stiffness: model.stiffness.map(|s| discrete(s.dmp).map(|d| (d, s.encoding))).transpose()?,
            joints: model.joints.map(discrete).transpose()?,
        })
    }

    pub fn phase(&self) -> f64 {
        self.canon.x()
    }

    pub fn time(&self) -> f64 {
        self.canon.t()
    }

    /// The demonstration's duration τ.
    pub fn learned_tau(&self) -> f64 {
        self.tau_learned
    }

    pub fn canonical(&self) -> &CanonicalSystem {
        &self.canon
    }

    pub fn canonical_mut(&mut self) -> &mut CanonicalSystem {
        &mut self.canon
    }

    fn with_systems(&mut self, f: impl FnOnce(&mut CanonicalSystem, &mut [&mut dyn TransformationSystem])) {
        let mut refs: [Option<&mut dyn TransformationSystem>; 4] = [None, None, None, None];
        let mut n = 0;
        if let Some(p) = self.position.as_mut() {
            refs[n] = Some(p);
            n += 1;
        }
        if let Some(o) = self.orientation.as_mut() {
            refs[n] = Some(o.as_mut());
            n += 1;
        }
        if let Some((s, _)) = self.stiffness.as_mut() {
            refs[n] = Some(s);
            n += 1;
        }
        if let Some(j) = self.joints.as_mut() {
            refs[n] = Some(j);
            n += 1;
        }
        // At most four systems: a fixed array of references, no allocation.
        let [a, b, c, d] = refs;
        match (a, b, c, d) {
            (Some(a), Some(b), Some(c), Some(d)) => f(&mut self.canon, &mut [a, b, c, d]),
            (Some(a), Some(b), Some(c), None) => f(&mut self.canon, &mut [a, b, c]),
            (Some(a), Some(b), None, None) => f(&mut self.canon, &mut [a, b]),
            (Some(a), None, None, None) => f(&mut self.canon, &mut [a]),
            _ => f(&mut self.canon, &mut []),
        }
        let _ = n;
    }

    /// Advances every part by `dt` (internal steps of at most `canonical().max_step`).
    pub fn step(&mut self, dt: f64, speed: Speed) {
        self.with_systems(|canon, systems| canon.step(dt, speed, systems));
    }

    /// Recomputes the outputs after a goal change or start override.
    pub fn refresh(&mut self, speed: Speed) {
        self.with_systems(|canon, systems| canon.refresh(speed, systems));
    }

    /// Stiffness K and its first two time derivatives per axis.
    pub fn stiffness(&self) -> Option<([f64; 6], [f64; 6], [f64; 6])> {
        let (dmp, enc) = self.stiffness.as_ref()?;
        let (mut k, mut kd, mut kdd) = ([0.0; 6], [0.0; 6], [0.0; 6]);
        for i in 0..6 {
            (k[i], kd[i], kdd[i]) = enc.decode_rates(dmp.y()[i], dmp.yd()[i], dmp.ydd()[i]);
        }
        Some((k, kd, kdd))
    }

    /// Everything that evolves at run time (for FMU-state round trips).
    pub fn state(&self) -> SkillState {
        SkillState {
            x: self.canon.x(),
            t: self.canon.t(),
            tau: self.canon.tau,
            position: self.position.as_ref().map(|p| p.state().clone()),
            orientation: self.orientation.as_ref().map(|o| *o.orientation_state()),
            stiffness: self.stiffness.as_ref().map(|(s, _)| s.state().clone()),
            joints: self.joints.as_ref().map(|j| j.state().clone()),
        }
    }

    /// Restores a [`SkillState`] of the same model; checks everything before changing anything.
    pub fn set_state(&mut self, s: &SkillState) -> Result<(), String> {
        let parts = (self.position.is_some(), self.orientation.is_some(), self.stiffness.is_some(), self.joints.is_some());
        if parts != (s.position.is_some(), s.orientation.is_some(), s.stiffness.is_some(), s.joints.is_some()) {
            return Err("skill state: its parts do not match the model's".into());
        }
        if !(s.x.is_finite() && s.x > 0.0 && s.tau.is_finite() && s.tau > 0.0 && s.t.is_finite()) {
            return Err("skill state: phase, time or τ out of range".into());
        }
        // Each part's set_state checks its own sizes; check them all first so a bad state changes nothing.
        let fits = |d: Option<&DiscreteDmp>, st: &Option<DiscreteState>| match (d, st) {
            (Some(d), Some(st)) => [st.y.len(), st.z.len(), st.yd.len(), st.ydd.len(), st.start.len(), st.goal.len()].iter().all(|&n| n == d.dims()),
            _ => true,
        };
        if !fits(self.position.as_ref(), &s.position)
            || !fits(self.joints.as_ref(), &s.joints)
            || !fits(self.stiffness.as_ref().map(|(d, _)| d), &s.stiffness)
        {
            return Err("skill state: dimensions do not match the model's".into());
        }
        if let (Some(p), Some(st)) = (self.position.as_mut(), &s.position) {
            p.set_state(st)?;
        }
        if let (Some((p, _)), Some(st)) = (self.stiffness.as_mut(), &s.stiffness) {
            p.set_state(st)?;
        }
        if let (Some(p), Some(st)) = (self.joints.as_mut(), &s.joints) {
            p.set_state(st)?;
        }
        if let (Some(o), Some(st)) = (self.orientation.as_mut(), &s.orientation) {
            *o.orientation_state_mut() = *st;
            o.changed();
        }
        self.canon.tau = s.tau;
        self.canon.set_state(s.x, s.t);
        Ok(())
    }

    /// Back to the start (phase 1, every part at its start, goals kept).
    pub fn reset(&mut self) {
        self.canon.reset();
        if let Some(p) = self.position.as_mut() {
            p.reset();
        }
        if let Some(o) = self.orientation.as_mut() {
            o.reset();
        }
        if let Some((s, _)) = self.stiffness.as_mut() {
            s.reset();
        }
        if let Some(j) = self.joints.as_mut() {
            j.reset();
        }
    }
}

#[cfg(test)]
mod tests;
