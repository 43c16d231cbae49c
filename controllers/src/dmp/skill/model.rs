//! The skill model file (versioned JSON, serde) that `skillfmu learn` writes and the CartesianDmp
//! FMU reads (docs/methods.md §A–§C, §D.1, §G).
//!
//! **Model versions.** Version 2 files have the optional `reverse` part (the parts learned on the
//! time-reversed demonstration, §D.1); version 1 files (no `reverse`) still load. **[choice]**
//! Without reversed DMPs ν < 0 runs the forward dynamics backward in time as version 1 did
//! (unstable for long; [`super::Skill::reversible`] is false and the CartesianDmp FMU logs a warning
//! when it loads such a model).

use crate::dmp::basis::RbfForcing;
use crate::dmp::canonical::DmpParams;
use crate::dmp::discrete::DiscreteSpec;
use crate::dmp::error::invalid;
use crate::dmp::error::DmpError;
use crate::dmp::forcing::Forcing;
use crate::dmp::gpr::GprForcing;
use crate::dmp::model_file::{self, FileKind};
use crate::dmp::quaternion_dmp::QuaternionSpec;
use crate::dmp::rm_dmp::RmSpec;
use crate::dmp::stiffness::StiffnessEncoding;
use serde::{Deserialize, Serialize};

pub const SKILL_FORMAT: &str = "skillfmu-skill";
/// Version 2 added the optional reversed DMPs ([`SkillModel::reverse`], docs/methods.md §D.1).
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
    pub(super) fn dims(&self) -> usize {
        match self {
            ForcingModel::Rbf(f) => f.dims(),
            ForcingModel::Gpr(f) => f.dims(),
        }
    }
    /// The forcing term as the DMP uses it. `alpha_x` is the canonical system's: the GPR is gated
    /// beyond the demonstration's end phase x_T = e^(−α_x) (see [`GatedGpr`]).
    pub(super) fn boxed(self, alpha_x: f64) -> Box<dyn Forcing> {
        match self {
            ForcingModel::Rbf(f) => Box::new(f),
            ForcingModel::Gpr(f) => Box::new(GatedGpr { gpr: f, x_end: (-alpha_x).exp() }),
        }
    }
}

/// The GPR posterior mean μ*(x) (docs/methods.md §B.2) multiplied by `min(1, x/x_T)`.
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

/// The parts of a skill learned on the time-reversed demonstration(s) (docs/methods.md §D.1, seed 004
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
    /// The same parts learned on the time-reversed demonstration(s), run for ν < 0 (docs/methods.md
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
    pub fn from_json(text: &str, origin: &str) -> Result<SkillModel, DmpError> {
        let kind = FileKind { kind: "skill", format: SKILL_FORMAT, versions: (SKILL_VERSION_MIN, SKILL_VERSION) };
        let m: SkillModel = model_file::parse(text, origin, &kind)?;
        m.check().map_err(|e| e.context(origin))?;
        Ok(m)
    }

    pub fn check(&self) -> Result<(), DmpError> {
        self.params.check()?;
        let tau_ok = |p: &DmpParams, what: &str| {
            if (p.tau - self.params.tau).abs() > 1e-12 * self.params.tau
                || (p.alpha_x - self.params.alpha_x).abs() > 1e-12
            {
                Err(invalid!(what, "τ/α_x differ from the skill's canonical system"))
            } else {
                Ok(())
            }
        };
        let dims_ok = |m: &DiscreteModel, n: Option<usize>, what: &str| {
            m.spec.check()?;
            tau_ok(&m.spec.params, what)?;
            if m.forcing.dims() != m.spec.dims() || n.is_some_and(|n| n != m.spec.dims()) {
                return Err(invalid!(what, "{} dimensions but a forcing term of {}", m.spec.dims(), m.forcing.dims()));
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
                    return Err(invalid!(what, "the forcing term must have 3 dimensions"));
                }
                Ok(())
            }
            Some(OrientationModel::Riemannian { spec, forcing }) => {
                tau_ok(&spec.params, what)?;
                if forcing.dims() != 3 {
                    return Err(invalid!(what, "the forcing term must have 3 dimensions"));
                }
                Ok(())
            }
            None => Ok(()),
        };
        orientation_ok(&self.orientation, "orientation")?;
        if self.position.is_none() && self.orientation.is_none() && self.joints.is_none() {
            return Err(invalid!("input", "the model has no position, orientation or joint part"));
        }
        if let Some(r) = &self.reverse {
            let kind =
                |o: &Option<OrientationModel>| o.as_ref().map(|o| matches!(o, OrientationModel::Quaternion { .. }));
            if (r.position.is_some(), kind(&r.orientation), r.stiffness.is_some(), r.joints.is_some())
                != (self.position.is_some(), kind(&self.orientation), self.stiffness.is_some(), self.joints.is_some())
            {
                return Err(invalid!(
                    "reverse",
                    "its parts (position, orientation kind, stiffness, joints) differ from the forward skill's"
                ));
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
