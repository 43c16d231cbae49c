//! A learned skill: the versioned model file (JSON, serde) that `skillfmu learn` writes and the
//! CartesianDmp FMU reads, the learner that builds it from demonstrations, and the run-time skill
//! that steps position, orientation and stiffness on one canonical system (equations.md §A–§C, §G).
//!
//! **Reverse execution (equations.md §D.1).** The learner also learns every part (position,
//! orientation, stiffness, joints) on the time-reversed demonstration(s) ([`ReverseModel`], with the
//! same forcing kind and options). At run time the skill's phase is a
//! [`SpeedScaledPhase`](super::speed_scaled::SpeedScaledPhase) (with the nominal speed profile
//! ν(x) = 1, so ν = the input ν): ν > 0 runs the forward DMPs, ν = 0 stands still, ν < 0 runs the
//! reversed DMPs at speed |ν|. Where the sign of ν changes the phase is mirrored, `x_rev = x_T/x`,
//! and the other DMPs start at the current y, q (and stiffness) with the velocity state reversed
//! (z → −z, η → −η; for the RM-DMP η is moved to the other DMP's tangent space at its z₀), exactly
//! as [`PosePair`](super::speed_scaled::PosePair) does — see the speed_scaled module for why the
//! streamed velocity and acceleration are then continuous. The reversed DMPs' start is the forward
//! goal and their goal the forward start (kept mirrored also when the forward goal changes).
//!
//! **Model versions.** Version 2 files have the optional `reverse` part; version 1 files (no
//! `reverse`) still load. **[choice]** Without reversed DMPs ν < 0 runs the forward dynamics
//! backward in time as version 1 did (unstable for long; [`Skill::reversible`] is false and the
//! CartesianDmp FMU logs a warning when it loads such a model).

use super::align::{align_to_medoid, AlignOptions, Demo};
use super::basis::{RbfBasis, RbfFit, RbfForcing};
use super::canonical::{CanonicalSystem, DmpParams, PhaseStep, Speed, TransformationSystem};
use super::discrete::{forcing_targets, Demonstration, DiscreteDmp, DiscreteSpec, DiscreteState, Scaling};
use super::forcing::{Forcing, ForcingData};
use super::gpr::{GprForcing, GprOptions};
use super::quaternion_dmp::{
    self as qd, OrientationDemonstration, OrientationState, OrientationSystem, QuaternionDmp, QuaternionSpec,
};
use super::rm_dmp::{self as rm, RmDmp, RmScaling, RmSpec};
use super::speed_scaled::{PhaseState, ReversibleSystem, SpeedProfile, SpeedScaledPhase};
use super::stiffness::StiffnessEncoding;
use crate::math::quaternion::Quat;
use serde::{Deserialize, Serialize};

pub const SKILL_FORMAT: &str = "skillfmu-skill";
/// Version 2 added the optional reversed DMPs ([`SkillModel::reverse`], equations.md §D.1).
pub const SKILL_VERSION: u32 = 2;
/// The oldest version this build reads (version 1: no reversed DMPs).
pub const SKILL_VERSION_MIN: u32 = 1;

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

/// The parts of a skill learned on the time-reversed demonstration(s) (equations.md §D.1, seed 004
/// footnote 2): the same parts as the forward skill, each started at the forward goal and ending at
/// the forward start. The stiffness uses the forward part's encoding.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ReverseModel {
    pub position: Option<DiscreteModel>,
    pub orientation: Option<OrientationModel>,
    pub stiffness: Option<DiscreteModel>,
    pub joints: Option<DiscreteModel>,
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
    /// The same parts learned on the time-reversed demonstration(s), run for ν < 0 (equations.md
    /// §D.1). Absent in version 1 files.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reverse: Option<ReverseModel>,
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
        if !(SKILL_VERSION_MIN as u64..=SKILL_VERSION as u64).contains(&version) {
            return Err(format!(
                "{origin}: skill model version {version} is not supported (this build reads versions {SKILL_VERSION_MIN} to {SKILL_VERSION})"
            ));
        }
        let m: SkillModel =
            serde_json::from_value(head).map_err(|e| format!("{origin}: malformed skill model: {e}"))?;
        m.check().map_err(|e| format!("{origin}: {e}"))?;
        Ok(m)
    }

    pub fn check(&self) -> Result<(), String> {
        self.params.check()?;
        let tau_ok = |p: &DmpParams, what: &str| {
            if (p.tau - self.params.tau).abs() > 1e-12 * self.params.tau
                || (p.alpha_x - self.params.alpha_x).abs() > 1e-12
            {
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
        let orientation_ok = |o: &Option<OrientationModel>, what: &str| match o {
            Some(OrientationModel::Quaternion { spec, forcing }) => {
                tau_ok(&spec.params, what)?;
                if forcing.dims() != 3 {
                    return Err(format!("{what}: the forcing term must have 3 dimensions"));
                }
                Ok(())
            }
            Some(OrientationModel::Riemannian { spec, forcing }) => {
                tau_ok(&spec.params, what)?;
                if forcing.dims() != 3 {
                    return Err(format!("{what}: the forcing term must have 3 dimensions"));
                }
                Ok(())
            }
            None => Ok(()),
        };
        orientation_ok(&self.orientation, "orientation")?;
        if self.position.is_none() && self.orientation.is_none() && self.joints.is_none() {
            return Err("the model has no position, orientation or joint part".into());
        }
        if let Some(r) = &self.reverse {
            let kind =
                |o: &Option<OrientationModel>| o.as_ref().map(|o| matches!(o, OrientationModel::Quaternion { .. }));
            if (r.position.is_some(), kind(&r.orientation), r.stiffness.is_some(), r.joints.is_some())
                != (self.position.is_some(), kind(&self.orientation), self.stiffness.is_some(), self.joints.is_some())
            {
                return Err("reverse: its parts (position, orientation kind, stiffness, joints) differ from the forward skill's".into());
            }
            let n = |m: &Option<DiscreteModel>| m.as_ref().map(|m| m.spec.dims());
            if let Some(p) = &r.position {
                dims_ok(p, Some(3), "reverse position")?;
            }
            if let Some(s) = &r.stiffness {
                dims_ok(s, Some(6), "reverse stiffness")?;
            }
            if let Some(j) = &r.joints {
                dims_ok(j, n(&self.joints), "reverse joints")?;
            }
            orientation_ok(&r.orientation, "reverse orientation")?;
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
    /// Also learn the reversed DMPs for ν < 0 (equations.md §D.1; default true).
    pub reverse: bool,
}

impl Default for LearnOptions {
    fn default() -> Self {
        LearnOptions {
            params: DmpParams::default(),
            forcing: ForcingKind::Lwr { basis: 50 },
            scaling: Scaling::Amplitude,
            orientation: OrientationKind::Quaternion,
            stiffness_floor: 0.5,
            reverse: true,
        }
    }
}

fn fit(data: &ForcingData, kind: &ForcingKind, alpha_x: f64) -> Result<ForcingModel, String> {
    match kind {
        ForcingKind::Lwr { basis } => {
            Ok(ForcingModel::Rbf(RbfForcing::fit(RbfBasis::new(*basis, alpha_x, 1.0)?, data, RbfFit::Lwr)?))
        }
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
            let rv: Vec<[f64; 3]> =
                q.iter().map(|q| crate::math::quaternion::rotation_vector_between(q, &q0).into()).collect();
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
    let input: Vec<Demo> =
        demos.iter().map(|d| Demo { t: d.t.iter().map(|t| t - d.t[0]).collect(), y: channels(d) }).collect();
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

/// The demonstration read backwards on the same time axis: `t'_k = t_{n−1} − t_{n−1−k}` (starts at
/// 0 and has exactly the forward duration), every channel reversed (equations.md §D.1).
fn time_reversed(d: &SkillDemo) -> SkillDemo {
    let n = d.t.len();
    let rev = |v: &[[f64; 3]]| v.iter().rev().copied().collect::<Vec<_>>();
    SkillDemo {
        t: (0..n).map(|k| d.t[n - 1] - d.t[n - 1 - k]).collect(),
        position: d.position.as_deref().map(rev),
        orientation: d.orientation.as_ref().map(|q| q.iter().rev().copied().collect()),
        stiffness: d.stiffness.as_ref().map(|k| k.iter().rev().copied().collect()),
        joints: d.joints.as_ref().map(|j| j.iter().map(|c| c.iter().rev().copied().collect()).collect()),
    }
}

/// The parts learned from (aligned) demonstrations.
struct Parts {
    params: DmpParams,
    position: Option<DiscreteModel>,
    orientation: Option<OrientationModel>,
    stiffness: Option<(StiffnessEncoding, DiscreteModel)>,
    joints: Option<DiscreteModel>,
    notes: Vec<String>,
}

/// Learns every part present in `demos` (aligned, same time axis). `encoding`: the stiffness
/// encoding to use (the reversed parts reuse the forward one), else it is chosen from the profiles.
fn learn_parts(
    demos: &[SkillDemo],
    medoid: usize,
    opts: &LearnOptions,
    encoding: Option<&StiffnessEncoding>,
) -> Result<Parts, String> {
    let ax = opts.params.alpha_x;
    let mut out = Parts {
        params: opts.params,
        position: None,
        orientation: None,
        stiffness: None,
        joints: None,
        notes: Vec::new(),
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
        out.params = m.spec.params;
        out.position = Some(m);
    }
    if demos[0].joints.is_some() {
        let ys = demos.iter().map(|d| d.joints.clone().unwrap()).collect();
        let m = discrete(ys, opts.scaling, "joints")?;
        out.params = m.spec.params;
        out.joints = Some(m);
    }
    if demos[0].stiffness.is_some() {
        let encoding = match encoding {
            Some(e) => *e,
            None => {
                let profiles: Vec<Vec<f64>> =
                    demos.iter().flat_map(|d| columns(d.stiffness.as_ref().unwrap())).collect();
                let refs: Vec<&[f64]> = profiles.iter().map(Vec::as_slice).collect();
                StiffnessEncoding::for_profiles(&refs, opts.stiffness_floor)?
            }
        };
        let ys = demos
            .iter()
            .map(|d| {
                columns(d.stiffness.as_ref().unwrap())
                    .iter()
                    .map(|c| encoding.encode_profile(c))
                    .collect::<Result<Vec<_>, _>>()
            })
            .collect::<Result<Vec<_>, _>>()?;
        // Stiffness profiles often return to their start: no amplitude scaling (§A.2).
        let m = discrete(ys, Scaling::None, "stiffness")?;
        out.params = m.spec.params;
        out.stiffness = Some((encoding, m));
    }
    if demos[0].orientation.is_some() {
        let mut data = Vec::new();
        match opts.orientation {
            OrientationKind::Quaternion => {
                let mut specs = Vec::new();
                for (k, d) in demos.iter().enumerate() {
                    let demo = OrientationDemonstration { t: &d.t, q: d.orientation.as_ref().unwrap() };
                    let (spec, f) = qd::forcing_targets(&demo, opts.params)
                        .map_err(|e| format!("orientation, demonstration {}: {e}", k + 1))?;
                    specs.push(spec);
                    data.push(f);
                }
                let spec = specs.swap_remove(medoid);
                out.params = spec.params;
                out.orientation =
                    Some(OrientationModel::Quaternion { spec, forcing: fit(&stack(data), &opts.forcing, ax)? });
            }
            OrientationKind::Riemannian => {
                let mut specs = Vec::new();
                for (k, d) in demos.iter().enumerate() {
                    let demo = OrientationDemonstration { t: &d.t, q: d.orientation.as_ref().unwrap() };
                    let l = rm::forcing_targets(&demo, opts.params, RmScaling::Elementwise)
                        .map_err(|e| format!("orientation, demonstration {}: {e}", k + 1))?;
                    out.notes.extend(l.notes.iter().map(|n| format!("orientation, demonstration {}: {n}", k + 1)));
                    specs.push(l.spec);
                    data.push(l.data);
                }
                let spec = specs.swap_remove(medoid);
                out.params = spec.params;
                out.orientation =
                    Some(OrientationModel::Riemannian { spec, forcing: fit(&stack(data), &opts.forcing, ax)? });
            }
        }
    }
    Ok(out)
}

/// Learns a skill from one or several demonstrations (each with the same parts): the forward parts
/// and, when `opts.reverse` (the default), the same parts on the time-reversed aligned
/// demonstrations (equations.md §D.1) with the same forcing kind and options.
pub fn learn(demos: &[SkillDemo], opts: &LearnOptions, provenance: Vec<String>) -> Result<SkillModel, String> {
    if demos.is_empty() {
        return Err("no demonstrations".into());
    }
    let parts =
        |d: &SkillDemo| (d.position.is_some(), d.orientation.is_some(), d.stiffness.is_some(), d.joints.is_some());
    if demos.iter().any(|d| parts(d) != parts(&demos[0])) {
        return Err("every demonstration must have the same parts (position, orientation, stiffness, joints)".into());
    }
    let (demos, medoid) = aligned(demos)?;
    let fwd = learn_parts(&demos, medoid, opts, None)?;
    let mut model = SkillModel {
        format: SKILL_FORMAT.into(),
        version: SKILL_VERSION,
        params: fwd.params,
        position: fwd.position,
        orientation: fwd.orientation,
        stiffness: None,
        joints: fwd.joints,
        reverse: None,
        provenance,
    };
    model.provenance.extend(fwd.notes);
    let encoding = fwd.stiffness.as_ref().map(|(e, _)| *e);
    model.stiffness = fwd.stiffness.map(|(encoding, dmp)| StiffnessModel { encoding, dmp });
    if opts.reverse {
        let reversed: Vec<SkillDemo> = demos.iter().map(time_reversed).collect();
        let rev = learn_parts(&reversed, medoid, opts, encoding.as_ref())
            .map_err(|e| format!("time-reversed demonstration: {e}"))?;
        model.provenance.extend(rev.notes.into_iter().map(|n| format!("time-reversed: {n}")));
        model.reverse = Some(ReverseModel {
            position: rev.position,
            orientation: rev.orientation,
            stiffness: rev.stiffness.map(|(_, m)| m),
            joints: rev.joints,
        });
    }
    model.check()?;
    Ok(model)
}

// ------------------------------------------------------------------------------------------------
// Run time

/// The run-time state of a [`Skill`] (serde; FMU-state round trips). `x`, `t`, `tau` are the
/// canonical system's (x is the phase of the running DMPs: the reversed phase while `reversed`);
/// the part states are the forward DMPs', `reverse` the reversed DMPs' (when the model has them).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SkillState {
    pub x: f64,
    pub t: f64,
    pub tau: f64,
    pub position: Option<DiscreteState>,
    pub orientation: Option<OrientationState>,
    pub stiffness: Option<DiscreteState>,
    pub joints: Option<DiscreteState>,
    /// Running the reversed DMPs (ν < 0, equations.md §D.1).
    #[serde(default)]
    pub reversed: bool,
    /// Total ν, ν̇ of the last output refresh (outputs only).
    #[serde(default = "one")]
    pub nu: f64,
    #[serde(default)]
    pub nu_dot: f64,
    #[serde(default)]
    pub reverse: Option<ReverseState>,
}

fn one() -> f64 {
    1.0
}

/// The reversed DMPs' states (see [`SkillState`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReverseState {
    pub position: Option<DiscreteState>,
    pub orientation: Option<OrientationState>,
    pub stiffness: Option<DiscreteState>,
    pub joints: Option<DiscreteState>,
}

/// A reversed discrete DMP plus a state buffer of its dimensions, so that a direction switch
/// (which sets a state) allocates nothing.
struct RevDiscrete {
    dmp: DiscreteDmp,
    scratch: DiscreteState,
}

impl RevDiscrete {
    fn new(dmp: DiscreteDmp) -> Self {
        let scratch = dmp.state().clone();
        Self { dmp, scratch }
    }
}

/// The reversed systems of a [`Skill`] (the forward ones are its public fields).
struct ReverseParts {
    position: Option<RevDiscrete>,
    orientation: Option<Box<dyn OrientationSystem + Send>>,
    stiffness: Option<RevDiscrete>,
    joints: Option<RevDiscrete>,
}

/// Reverse start = forward goal, reverse goal = forward start (discrete DMP; no allocation).
/// Only touches the reversed DMP when they differ (a state change drops its forcing cache).
fn mirror_discrete(fwd: &DiscreteDmp, rev: &mut RevDiscrete) {
    if rev.dmp.start() == fwd.goal() && rev.dmp.goal() == fwd.start() {
        return;
    }
    rev.scratch.clone_from(rev.dmp.state());
    rev.scratch.start.copy_from_slice(fwd.goal());
    rev.scratch.goal.copy_from_slice(fwd.start());
    rev.dmp.set_state(&rev.scratch).expect("the reversed DMP has the forward DMP's dimensions");
}

fn mirror_orientation(fwd: &dyn OrientationSystem, rev: &mut dyn OrientationSystem) {
    let (f, r) = (fwd.orientation_state(), rev.orientation_state_mut());
    if r.start == f.goal && r.goal == f.start {
        return;
    }
    r.start = f.goal;
    r.goal = f.start;
    rev.changed();
}

/// One discrete part (position, stiffness, joints) running forward or reversed (equations.md §D.1).
struct DiscreteSwitch<'a> {
    fwd: &'a mut DiscreteDmp,
    rev: &'a mut RevDiscrete,
    reversed: bool,
}

impl TransformationSystem for DiscreteSwitch<'_> {
    fn advance(&mut self, step: &PhaseStep) {
        if self.reversed {
            self.rev.dmp.advance(step)
        } else {
            self.fwd.advance(step)
        }
    }
}

impl ReversibleSystem for DiscreteSwitch<'_> {
    /// The other DMP starts at the current y with the velocity state reversed (z → −z; as
    /// `PosePair`), its start/goal the mirrored forward ones. No allocation.
    fn set_reversed(&mut self, reversed: bool) {
        if reversed == self.reversed {
            return;
        }
        let RevDiscrete { dmp, scratch } = &mut *self.rev;
        let fwd = &mut *self.fwd;
        if reversed {
            scratch.clone_from(fwd.state());
            scratch.start.copy_from_slice(fwd.goal());
            scratch.goal.copy_from_slice(fwd.start());
        } else {
            scratch.clone_from(dmp.state());
            scratch.start.copy_from_slice(fwd.start());
            scratch.goal.copy_from_slice(fwd.goal());
        }
        scratch.z.iter_mut().for_each(|z| *z = -*z);
        scratch.started = true;
        let dst = if reversed { dmp } else { fwd };
        dst.set_state(scratch).expect("the reversed DMP has the forward DMP's dimensions");
        self.reversed = reversed;
    }
}

/// The orientation part running forward or reversed.
struct OrientationSwitch<'a> {
    fwd: &'a mut (dyn OrientationSystem + Send),
    rev: &'a mut (dyn OrientationSystem + Send),
    riemannian: bool,
    reversed: bool,
}

impl TransformationSystem for OrientationSwitch<'_> {
    fn advance(&mut self, step: &PhaseStep) {
        if self.reversed {
            self.rev.advance(step)
        } else {
            self.fwd.advance(step)
        }
    }
}

impl ReversibleSystem for OrientationSwitch<'_> {
    /// The other DMP starts at the current q with η reversed so that ω is continuous: §C.1
    /// (ω = ν η/τ) `η → −η`; §C.2 (ω = 2ν R(m₀) η/τ, m₀ = exp(½ Log_{z₀}(q)), η in the tangent
    /// space at the DMP's own z₀) `η' = −R(m₀')ᵀ R(m₀) η`.
    fn set_reversed(&mut self, reversed: bool) {
        if reversed == self.reversed {
            return;
        }
        if reversed {
            mirror_orientation(&*self.fwd, &mut *self.rev);
        }
        let (src, dst): (&dyn OrientationSystem, &mut (dyn OrientationSystem + Send)) =
            if reversed { (&*self.fwd, &mut *self.rev) } else { (&*self.rev, &mut *self.fwd) };
        let s = *src.orientation_state();
        let eta = nalgebra::Vector3::from(s.eta);
        let d = dst.orientation_state_mut();
        let eta = if self.riemannian {
            let m = |z0: &Quat| Quat::exp(&(rm::log_at(z0, &s.q) * 0.5));
            -m(&d.start).conj().rotate(&m(&s.start).rotate(&eta))
        } else {
            -eta
        };
        d.q = s.q;
        d.eta = eta.into();
        d.omega = s.omega;
        d.omega_dot = s.omega_dot;
        d.started = true;
        dst.changed();
        self.reversed = reversed;
    }
}

/// A skill ready to run: every part driven by one canonical system. `step` does not allocate.
///
/// The public part fields are the **forward** DMPs (set goals and starts there, before or during
/// the motion: the reversed DMPs follow). While running backwards ([`Skill::reversed`]) the
/// streamed outputs are the reversed DMPs': read outputs through [`Skill::active_position`],
/// [`Skill::active_orientation`], [`Skill::active_joints`] and [`Skill::stiffness`].
pub struct Skill {
    phase: SpeedScaledPhase,
    tau_learned: f64,
    riemannian: bool,
    pub position: Option<DiscreteDmp>,
    pub orientation: Option<Box<dyn OrientationSystem + Send>>,
    pub stiffness: Option<(DiscreteDmp, StiffnessEncoding)>,
    pub joints: Option<DiscreteDmp>,
    rev: Option<ReverseParts>,
}

impl std::fmt::Debug for Skill {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Skill")
            .field("phase", &self.phase)
            .field("reversible", &self.rev.is_some())
            .finish_non_exhaustive()
    }
}

fn orientation_system(m: OrientationModel, ax: f64) -> Result<Box<dyn OrientationSystem + Send>, String> {
    Ok(match m {
        OrientationModel::Quaternion { spec, forcing } => Box::new(QuaternionDmp::new(spec, forcing.boxed(ax))?),
        OrientationModel::Riemannian { spec, forcing } => Box::new(RmDmp::new(spec, forcing.boxed(ax))?),
    })
}

impl Skill {
    pub fn new(model: SkillModel) -> Result<Skill, String> {
        model.check()?;
        let ax = model.params.alpha_x;
        // ν(x) = 1 (all vⱼ = 1 evaluates to exactly 1 with derivative exactly 0): ν is the input.
        let phase = SpeedScaledPhase::new(model.params, SpeedProfile::nominal(RbfBasis::new(2, ax, 1.0)?))?;
        let riemannian = matches!(model.orientation, Some(OrientationModel::Riemannian { .. }));
        let discrete = |m: DiscreteModel| DiscreteDmp::new(m.spec, m.forcing.boxed(ax));
        let rev = match model.reverse {
            Some(r) => Some(ReverseParts {
                position: r.position.map(|m| discrete(m).map(RevDiscrete::new)).transpose()?,
                orientation: r.orientation.map(|o| orientation_system(o, ax)).transpose()?,
                stiffness: r.stiffness.map(|m| discrete(m).map(RevDiscrete::new)).transpose()?,
                joints: r.joints.map(|m| discrete(m).map(RevDiscrete::new)).transpose()?,
            }),
            None => None,
        };
        let mut skill = Skill {
            tau_learned: model.params.tau,
            phase,
            riemannian,
            position: model.position.map(discrete).transpose()?,
            orientation: model.orientation.map(|o| orientation_system(o, ax)).transpose()?,
            stiffness: model.stiffness.map(|s| discrete(s.dmp).map(|d| (d, s.encoding))).transpose()?,
            joints: model.joints.map(discrete).transpose()?,
            rev,
        };
        skill.mirror_ends();
        Ok(skill)
    }

    /// The model has reversed DMPs: ν < 0 retraces the path (equations.md §D.1). Without them
    /// (version 1 files) ν < 0 runs the forward dynamics backward in time.
    pub fn reversible(&self) -> bool {
        self.rev.is_some()
    }

    /// Running the reversed DMPs (the last step had ν < 0, or ν = 0 after that).
    pub fn reversed(&self) -> bool {
        self.phase.reversed()
    }

    /// The forward phase x_f (`x_T / x_rev` while reversed; §D.1), at most 1 (a reversed motion
    /// that went past the start keeps reporting 1).
    pub fn phase(&self) -> f64 {
        self.phase.forward_phase().min(1.0)
    }

    /// Wall time since reset.
    pub fn time(&self) -> f64 {
        self.phase.t()
    }

    /// The total ν and ν̇ of the last output refresh (reversible skills; 1 and 0 otherwise).
    pub fn nu(&self) -> (f64, f64) {
        (self.phase.nu(), self.phase.nu_dot())
    }

    /// The demonstration's duration τ.
    pub fn learned_tau(&self) -> f64 {
        self.tau_learned
    }

    /// The canonical system: τ (temporal scaling, §A.6) and `max_step` are set here; its phase is
    /// that of the running DMPs (use [`Self::phase`] for the forward phase).
    pub fn canonical(&self) -> &CanonicalSystem {
        self.phase.canonical()
    }

    pub fn canonical_mut(&mut self) -> &mut CanonicalSystem {
        self.phase.canonical_mut()
    }

    /// The running position DMP (forward or reversed): its y, yd, ydd are the streamed outputs.
    pub fn active_position(&self) -> Option<&DiscreteDmp> {
        match (&self.rev, self.phase.reversed()) {
            (Some(r), true) => r.position.as_ref().map(|r| &r.dmp),
            _ => self.position.as_ref(),
        }
    }

    /// The running orientation DMP.
    pub fn active_orientation(&self) -> Option<&(dyn OrientationSystem + Send)> {
        match (&self.rev, self.phase.reversed()) {
            (Some(r), true) => r.orientation.as_deref(),
            _ => self.orientation.as_deref(),
        }
    }

    /// The running joint DMP.
    pub fn active_joints(&self) -> Option<&DiscreteDmp> {
        match (&self.rev, self.phase.reversed()) {
            (Some(r), true) => r.joints.as_ref().map(|r| &r.dmp),
            _ => self.joints.as_ref(),
        }
    }

    fn active_stiffness(&self) -> Option<(&DiscreteDmp, &StiffnessEncoding)> {
        let (fwd, enc) = self.stiffness.as_ref()?;
        match (&self.rev, self.phase.reversed()) {
            (Some(r), true) => r.stiffness.as_ref().map(|r| (&r.dmp, enc)),
            _ => Some((fwd, enc)),
        }
    }

    /// Keeps the reversed DMPs' start/goal = the forward goal/start (cheap when unchanged).
    fn mirror_ends(&mut self) {
        let Some(r) = self.rev.as_mut() else { return };
        if let (Some(f), Some(r)) = (&self.position, r.position.as_mut()) {
            mirror_discrete(f, r);
        }
        if let (Some((f, _)), Some(r)) = (&self.stiffness, r.stiffness.as_mut()) {
            mirror_discrete(f, r);
        }
        if let (Some(f), Some(r)) = (&self.joints, r.joints.as_mut()) {
            mirror_discrete(f, r);
        }
        if let (Some(f), Some(r)) = (&self.orientation, r.orientation.as_mut()) {
            mirror_orientation(f.as_ref(), r.as_mut());
        }
    }

    /// Version-1 path: the forward systems on the plain canonical system.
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
        let _ = n;
        // At most four systems: a fixed array of references, no allocation.
        let canon = self.phase.canonical_mut();
        match refs {
            [Some(a), Some(b), Some(c), Some(d)] => f(canon, &mut [a, b, c, d]),
            [Some(a), Some(b), Some(c), None] => f(canon, &mut [a, b, c]),
            [Some(a), Some(b), None, None] => f(canon, &mut [a, b]),
            [Some(a), None, None, None] => f(canon, &mut [a]),
            _ => f(canon, &mut []),
        }
    }

    /// Reversible path: forward/reversed pairs on the speed-scaled phase.
    fn with_pairs(&mut self, f: impl FnOnce(&mut SpeedScaledPhase, &mut [&mut dyn ReversibleSystem])) {
        let reversed = self.phase.reversed();
        let r = self.rev.as_mut().expect("with_pairs needs the reversed DMPs");
        let mut p =
            self.position.as_mut().zip(r.position.as_mut()).map(|(fwd, rev)| DiscreteSwitch { fwd, rev, reversed });
        let mut o = self.orientation.as_mut().zip(r.orientation.as_mut()).map(|(fwd, rev)| OrientationSwitch {
            fwd: fwd.as_mut(),
            rev: rev.as_mut(),
            riemannian: self.riemannian,
            reversed,
        });
        let mut s = self.stiffness.as_mut().zip(r.stiffness.as_mut()).map(|((fwd, _), rev)| DiscreteSwitch {
            fwd,
            rev,
            reversed,
        });
        let mut j = self.joints.as_mut().zip(r.joints.as_mut()).map(|(fwd, rev)| DiscreteSwitch { fwd, rev, reversed });
        let mut refs: [Option<&mut dyn ReversibleSystem>; 4] = [None, None, None, None];
        for (n, sys) in [
            p.as_mut().map(|x| x as &mut dyn ReversibleSystem),
            o.as_mut().map(|x| x as _),
            s.as_mut().map(|x| x as _),
            j.as_mut().map(|x| x as _),
        ]
        .into_iter()
        .flatten()
        .enumerate()
        {
            refs[n] = Some(sys);
        }
        let phase = &mut self.phase;
        match refs {
            [Some(a), Some(b), Some(c), Some(d)] => f(phase, &mut [a, b, c, d]),
            [Some(a), Some(b), Some(c), None] => f(phase, &mut [a, b, c]),
            [Some(a), Some(b), None, None] => f(phase, &mut [a, b]),
            [Some(a), None, None, None] => f(phase, &mut [a]),
            _ => f(phase, &mut []),
        }
    }

    /// Advances every part by `dt` (internal steps of at most `canonical().max_step`) at the speed
    /// ν (first-order hold over the step). With reversed DMPs: ν < 0 runs them, switching where the
    /// sign of ν changes (equations.md §D.1).
    pub fn step(&mut self, dt: f64, speed: Speed) {
        if self.rev.is_none() {
            self.with_systems(|canon, systems| canon.step(dt, speed, systems));
            return;
        }
        self.phase.max_step = self.phase.canonical().max_step;
        if self.phase.reversed() {
            self.mirror_ends(); // a goal change of the forward DMPs moves the reversed DMPs' start
        }
        self.with_pairs(|phase, systems| phase.step(dt, speed, systems));
    }

    /// Recomputes the outputs after a goal change or start override.
    pub fn refresh(&mut self, speed: Speed) {
        if self.rev.is_none() {
            self.with_systems(|canon, systems| canon.refresh(speed, systems));
            return;
        }
        self.mirror_ends();
        self.with_pairs(|phase, systems| phase.refresh(speed, systems));
    }

    /// Stiffness K and its first two time derivatives per axis (of the running DMP).
    pub fn stiffness(&self) -> Option<([f64; 6], [f64; 6], [f64; 6])> {
        let (dmp, enc) = self.active_stiffness()?;
        let (mut k, mut kd, mut kdd) = ([0.0; 6], [0.0; 6], [0.0; 6]);
        for i in 0..6 {
            (k[i], kd[i], kdd[i]) = enc.decode_rates(dmp.y()[i], dmp.yd()[i], dmp.ydd()[i]);
        }
        Some((k, kd, kdd))
    }

    /// Everything that evolves at run time (for FMU-state round trips).
    pub fn state(&self) -> SkillState {
        let c = self.phase.canonical();
        SkillState {
            x: c.x(),
            t: c.t(),
            tau: c.tau,
            position: self.position.as_ref().map(|p| p.state().clone()),
            orientation: self.orientation.as_ref().map(|o| *o.orientation_state()),
            stiffness: self.stiffness.as_ref().map(|(s, _)| s.state().clone()),
            joints: self.joints.as_ref().map(|j| j.state().clone()),
            reversed: self.phase.reversed(),
            nu: self.phase.nu(),
            nu_dot: self.phase.nu_dot(),
            reverse: self.rev.as_ref().map(|r| ReverseState {
                position: r.position.as_ref().map(|p| p.dmp.state().clone()),
                orientation: r.orientation.as_ref().map(|o| *o.orientation_state()),
                stiffness: r.stiffness.as_ref().map(|p| p.dmp.state().clone()),
                joints: r.joints.as_ref().map(|p| p.dmp.state().clone()),
            }),
        }
    }

    /// Restores a [`SkillState`] of the same model; checks everything before changing anything.
    pub fn set_state(&mut self, s: &SkillState) -> Result<(), String> {
        let parts =
            (self.position.is_some(), self.orientation.is_some(), self.stiffness.is_some(), self.joints.is_some());
        if parts != (s.position.is_some(), s.orientation.is_some(), s.stiffness.is_some(), s.joints.is_some()) {
            return Err("skill state: its parts do not match the model's".into());
        }
        if self.rev.is_some() != s.reverse.is_some() || (s.reversed && self.rev.is_none()) {
            return Err("skill state: reversed DMP states present/absent but the model has/lacks reversed DMPs".into());
        }
        if let Some(r) = &s.reverse {
            if parts != (r.position.is_some(), r.orientation.is_some(), r.stiffness.is_some(), r.joints.is_some()) {
                return Err("skill state: the reversed parts do not match the model's".into());
            }
        }
        if !(s.x.is_finite()
            && s.x > 0.0
            && s.tau.is_finite()
            && s.tau > 0.0
            && s.t.is_finite()
            && s.nu.is_finite()
            && s.nu_dot.is_finite())
        {
            return Err("skill state: phase, time, τ or ν out of range".into());
        }
        // Each part's set_state checks its own sizes; check them all first so a bad state changes nothing.
        let fits = |d: Option<&DiscreteDmp>, st: &Option<DiscreteState>| match (d, st) {
            (Some(d), Some(st)) => [st.y.len(), st.z.len(), st.yd.len(), st.ydd.len(), st.start.len(), st.goal.len()]
                .iter()
                .all(|&n| n == d.dims()),
            _ => true,
        };
        let rs = s.reverse.as_ref();
        if !fits(self.position.as_ref(), &s.position)
            || !fits(self.joints.as_ref(), &s.joints)
            || !fits(self.stiffness.as_ref().map(|(d, _)| d), &s.stiffness)
            || rs.is_some_and(|r| {
                !fits(self.position.as_ref(), &r.position)
                    || !fits(self.joints.as_ref(), &r.joints)
                    || !fits(self.stiffness.as_ref().map(|(d, _)| d), &r.stiffness)
            })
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
        if let (Some(r), Some(rs)) = (self.rev.as_mut(), rs) {
            if let (Some(p), Some(st)) = (r.position.as_mut(), &rs.position) {
                p.dmp.set_state(st)?;
            }
            if let (Some(p), Some(st)) = (r.stiffness.as_mut(), &rs.stiffness) {
                p.dmp.set_state(st)?;
            }
            if let (Some(p), Some(st)) = (r.joints.as_mut(), &rs.joints) {
                p.dmp.set_state(st)?;
            }
            if let (Some(o), Some(st)) = (r.orientation.as_mut(), &rs.orientation) {
                *o.orientation_state_mut() = *st;
                o.changed();
            }
        }
        self.phase.canonical_mut().tau = s.tau;
        self.phase.set_state(&PhaseState { x: s.x, t: s.t, reversed: s.reversed, nu: s.nu, nu_dot: s.nu_dot });
        Ok(())
    }

    /// Back to the start (phase 1, forward, every part at its start, goals kept).
    pub fn reset(&mut self) {
        let tau = self.phase.canonical().tau;
        self.phase.reset();
        self.phase.canonical_mut().tau = tau;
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
        if let Some(r) = self.rev.as_mut() {
            for d in [r.position.as_mut(), r.stiffness.as_mut(), r.joints.as_mut()].into_iter().flatten() {
                d.dmp.reset();
            }
            if let Some(o) = r.orientation.as_mut() {
                o.reset();
            }
        }
        self.mirror_ends();
    }
}

#[cfg(test)]
mod tests;
