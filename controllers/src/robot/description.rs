//! Robot description files (`robots/*.json`, schema `skillfmu-robot/1`, see robots/README.md):
//! parsing and the physical-validity checks every description must pass before it is used.

use super::error::{LinkRule, RobotError};
use serde::Deserialize;

#[derive(Clone, Debug, Deserialize)]
pub struct Pose {
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw [rad]: `R = Rz(yaw) Ry(pitch) Rx(roll)`.
    pub rpy: [f64; 3],
}

#[derive(Clone, Debug, Deserialize)]
pub struct LinkInertia {
    pub mass: f64,
    /// Centre of mass in link frame i [m].
    pub com: [f64; 3],
    /// About the COM in link-frame axes: Ixx, Iyy, Izz, Ixy, Ixz, Iyz [kg m²].
    pub inertia: [f64; 6],
}

#[derive(Clone, Debug, Deserialize)]
pub struct JointDescription {
    pub name: String,
    pub a: f64,
    pub alpha: f64,
    pub d: f64,
    pub theta_offset: f64,
    pub lower: f64,
    pub upper: f64,
    pub velocity_limit: Option<f64>,
    pub torque_limit: f64,
    #[serde(default)]
    pub armature: f64,
    pub link: LinkInertia,
}

#[derive(Clone, Debug, Deserialize)]
pub struct FlangeDescription {
    pub frame: usize,
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
}

#[derive(Clone, Debug, Deserialize)]
pub struct ArmDescription {
    pub schema: String,
    pub name: String,
    pub dh_convention: String,
    pub base: Pose,
    pub joints: Vec<JointDescription>,
    pub flange: FlangeDescription,
}

pub const SCHEMA: &str = "skillfmu-robot/1";

impl ArmDescription {
    /// Parses and checks a description; `origin` names the file in messages.
    pub fn from_json(text: &str, origin: &str) -> Result<Self, RobotError> {
        let d: ArmDescription = serde_json::from_str(text).map_err(|e| RobotError::json(origin, &e))?;
        d.check().map_err(|e| RobotError::in_file(origin, e))?;
        Ok(d)
    }

    /// The physical-validity rules: positive mass, inertia positive definite and satisfying the
    /// triangle inequality of its principal moments, ordered limits, positive torque limits.
    pub fn check(&self) -> Result<(), RobotError> {
        if self.schema != SCHEMA {
            return Err(RobotError::Schema { found: self.schema.clone(), expected: SCHEMA });
        }
        if self.dh_convention != "standard" {
            return Err(RobotError::DhConvention { found: self.dh_convention.clone() });
        }
        if self.flange.frame != self.joints.len() {
            return Err(RobotError::FlangeFrame { frame: self.flange.frame, joints: self.joints.len() });
        }
        for j in &self.joints {
            let rule = |rule| Err(RobotError::Link { link: j.name.clone(), rule });
            let finite = [j.a, j.alpha, j.d, j.theta_offset, j.lower, j.upper, j.torque_limit, j.armature, j.link.mass]
                .iter()
                .chain(&j.link.com)
                .chain(&j.link.inertia)
                .all(|x| x.is_finite());
            if !finite {
                return rule(LinkRule::NotFinite);
            }
            if !(j.lower < j.upper) {
                return rule(LinkRule::Limits { lower: j.lower, upper: j.upper });
            }
            if !(j.torque_limit > 0.0) {
                return rule(LinkRule::TorqueLimit { value: j.torque_limit });
            }
            if let Some(v) = j.velocity_limit {
                if !(v > 0.0) {
                    return rule(LinkRule::VelocityLimit { value: v });
                }
            }
            if !(j.armature >= 0.0) {
                return rule(LinkRule::Armature { value: j.armature });
            }
            if !(j.link.mass > 0.0) {
                return rule(LinkRule::Mass { value: j.link.mass });
            }
            let [ixx, iyy, izz, ixy, ixz, iyz] = j.link.inertia;
            let i = nalgebra::Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
            let e = i.symmetric_eigenvalues();
            let (e0, e1, e2) = (e[0], e[1], e[2]);
            if e.min() <= 0.0 {
                return rule(LinkRule::InertiaNotPositive { e0, e1, e2 });
            }
            let tol = 1e-12 * e.max();
            if e0 + e1 < e2 - tol || e1 + e2 < e0 - tol || e0 + e2 < e1 - tol {
                return rule(LinkRule::InertiaTriangle { e0, e1, e2 });
            }
        }
        Ok(())
    }
}
