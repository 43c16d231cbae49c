//! Learning a skill from one or several demonstrations (docs/methods.md §A.4, §B, §C, §G): alignment
//! to the medoid (§B.1), per-part forcing targets, the forcing fit (LWR or GPR), and the same parts
//! on the time-reversed demonstrations (§D.1).

use super::model::{
    DiscreteModel, ForcingModel, OrientationModel, ReverseModel, SkillModel, StiffnessModel, SKILL_FORMAT,
    SKILL_VERSION,
};
use crate::dmp::align::{align_to_medoid, AlignOptions, Demo};
use crate::dmp::basis::{RbfBasis, RbfFit, RbfForcing};
use crate::dmp::canonical::DmpParams;
use crate::dmp::canonical::DEFAULT_MAX_STEP;
use crate::dmp::discrete::{forcing_targets_with, singular_amplitude_dims, Demonstration, Scaling};
use crate::dmp::error::invalid;
use crate::dmp::error::DmpError;
use crate::dmp::forcing::ForcingData;
use crate::dmp::gpr::{GprForcing, GprOptions};
use crate::dmp::orientation::OrientationDemonstration;
use crate::dmp::quaternion_dmp as qd;
use crate::dmp::rm_dmp::{self as rm, RmScaling};
use crate::dmp::rollout_fit::{self, RolloutDemo};
use crate::dmp::stiffness::StiffnessEncoding;
use crate::math::quaternion::Quat;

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
    /// RBF weights by ridge least squares on the normalised basis (§A.4), relative regularisation
    /// `ridge` (λ = ridge · tr(ΦᵀΦ)/N).
    LeastSquares { basis: usize, ridge: f64 },
    /// RBF weights by rollout least squares (§A.4; the default): for position, joints and
    /// stiffness (linear transformation systems) the weights whose rollout from rest is closest to
    /// the demonstrations ([`rollout_fit`]), for the orientation (nonlinear) [`RbfFit::PinnedLeastSquares`];
    /// both fit the value at x = 1 exactly. Relative regularisation `ridge` as above.
    Rollout { basis: usize, ridge: f64 },
    /// GPR (§B).
    Gpr(GprOptions),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OrientationKind {
    Quaternion,
    Riemannian,
}

/// The relative ridge of the least-squares fits by default (§A.4): the smallest regularisation.
pub const DEFAULT_RIDGE: f64 = 1e-12;

#[derive(Clone, Debug)]
pub struct LearnOptions {
    pub params: DmpParams,
    pub forcing: ForcingKind,
    pub scaling: Scaling,
    pub orientation: OrientationKind,
    /// K_min of the stiffness encoding as a fraction of the smallest demonstrated K.
    pub stiffness_floor: f64,
    /// Also learn the reversed DMPs for ν < 0 (docs/methods.md §D.1; default true).
    pub reverse: bool,
}

impl Default for LearnOptions {
    fn default() -> Self {
        LearnOptions {
            params: DmpParams::default(),
            forcing: ForcingKind::Rollout { basis: 50, ridge: DEFAULT_RIDGE },
            scaling: Scaling::Amplitude,
            orientation: OrientationKind::Quaternion,
            stiffness_floor: 0.5,
            reverse: true,
        }
    }
}

fn fit(data: &ForcingData, kind: &ForcingKind, alpha_x: f64) -> Result<ForcingModel, DmpError> {
    match kind {
        ForcingKind::Lwr { basis } => {
            Ok(ForcingModel::Rbf(RbfForcing::fit(RbfBasis::new(*basis, alpha_x, 1.0)?, data, RbfFit::Lwr)?))
        }
        ForcingKind::LeastSquares { basis, ridge } => Ok(ForcingModel::Rbf(RbfForcing::fit(
            RbfBasis::new(*basis, alpha_x, 1.0)?,
            data,
            RbfFit::LeastSquares { ridge: *ridge },
        )?)),
        // Reached for the orientation only: the linear parts are fitted by `rollout_fit`.
        ForcingKind::Rollout { basis, ridge } => Ok(ForcingModel::Rbf(RbfForcing::fit(
            RbfBasis::new(*basis, alpha_x, 1.0)?,
            data,
            RbfFit::PinnedLeastSquares { ridge: *ridge },
        )?)),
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
fn aligned(demos: &[SkillDemo]) -> Result<(Vec<SkillDemo>, usize), DmpError> {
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
/// 0 and has exactly the forward duration), every channel reversed (docs/methods.md §D.1).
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
) -> Result<Parts, DmpError> {
    let ax = opts.params.alpha_x;
    let mut out = Parts {
        params: opts.params,
        position: None,
        orientation: None,
        stiffness: None,
        joints: None,
        notes: Vec::new(),
    };
    // Each part: per-demonstration targets (own start and goal), stacked; the medoid's spec. With
    // amplitude scaling a dimension uses s = 1 when any demonstration's g − y₀ is tiny (§A.2).
    let mut notes = Vec::new();
    let mut discrete = |ys: Vec<Vec<Vec<f64>>>, scaling: Scaling, what: &str| -> Result<DiscreteModel, DmpError> {
        let mut unit = Vec::new();
        if scaling == Scaling::Amplitude {
            for (k, y) in ys.iter().enumerate() {
                unit.extend(singular_amplitude_dims(&Demonstration::new(&demos[k].t, y)));
            }
            unit.sort_unstable();
            unit.dedup();
            if !unit.is_empty() {
                notes.push(format!(
                    "{what}: dimension(s) {unit:?} return near their start (|g − y₀| < {} × span): s = 1 there",
                    crate::dmp::discrete::AMPLITUDE_MIN_RATIO
                ));
            }
        }
        let mut specs = Vec::new();
        let mut data = Vec::new();
        for (k, y) in ys.iter().enumerate() {
            let (spec, d) =
                forcing_targets_with(&Demonstration::new(&demos[k].t, y), opts.params, scaling, unit.clone())
                    .map_err(|e| e.context(format!("{what}, demonstration {}", k + 1)))?;
            specs.push(spec);
            data.push(d);
        }
        let forcing = match &opts.forcing {
            ForcingKind::Rollout { basis, ridge } => {
                let rd: Vec<RolloutDemo> = specs
                    .iter()
                    .zip(&ys)
                    .enumerate()
                    .map(|(k, (spec, y))| RolloutDemo { t: &demos[k].t, y, spec })
                    .collect();
                ForcingModel::Rbf(rollout_fit::fit(RbfBasis::new(*basis, ax, 1.0)?, &rd, *ridge, DEFAULT_MAX_STEP)?)
            }
            kind => fit(&stack(data), kind, ax)?,
        };
        Ok(DiscreteModel { spec: specs.swap_remove(medoid), forcing })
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
    out.notes.append(&mut notes);
    if demos[0].orientation.is_some() {
        let mut data = Vec::new();
        match opts.orientation {
            OrientationKind::Quaternion => {
                let mut specs = Vec::new();
                for (k, d) in demos.iter().enumerate() {
                    let demo = OrientationDemonstration { t: &d.t, q: d.orientation.as_ref().unwrap() };
                    let (spec, f) = qd::forcing_targets(&demo, opts.params)
                        .map_err(|e| e.context(format!("orientation, demonstration {}", k + 1)))?;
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
                        .map_err(|e| e.context(format!("orientation, demonstration {}", k + 1)))?;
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
/// demonstrations (docs/methods.md §D.1) with the same forcing kind and options.
pub fn learn(demos: &[SkillDemo], opts: &LearnOptions, provenance: Vec<String>) -> Result<SkillModel, DmpError> {
    if demos.is_empty() {
        return Err(invalid!("input", "no demonstrations"));
    }
    let parts =
        |d: &SkillDemo| (d.position.is_some(), d.orientation.is_some(), d.stiffness.is_some(), d.joints.is_some());
    if demos.iter().any(|d| parts(d) != parts(&demos[0])) {
        return Err(invalid!(
            "input",
            "every demonstration must have the same parts (position, orientation, stiffness, joints)"
        ));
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
            .map_err(|e| invalid!("time-reversed demonstration", "{e}"))?;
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
