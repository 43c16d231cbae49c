//! A serial arm of N revolute joints in standard DH (docs/methods.md conventions:
//! `ⁱ⁻¹Tᵢ = Rz(θᵢ) Tz(dᵢ) Tx(aᵢ) Rx(αᵢ)`, docs/methods.md §I.1/§I.3), with link inertials in DH frame i.
//! Fixed sizes, no allocation after construction.

use super::description::ArmDescription;
use super::error::RobotError;
use nalgebra::{Matrix3, Rotation3, Vector3};

/// A rigid transform as a rotation matrix and a translation (cheaper to compose than quaternions).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub r: Matrix3<f64>,
    pub p: Vector3<f64>,
}

impl Frame {
    pub fn identity() -> Self {
        Frame { r: Matrix3::identity(), p: Vector3::zeros() }
    }
    /// `R = Rz(yaw) Ry(pitch) Rx(roll)` (URDF convention).
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        let r = Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).into_inner();
        Frame { r, p: Vector3::from(xyz) }
    }
    pub fn compose(&self, other: &Frame) -> Frame {
        Frame { r: self.r * other.r, p: self.p + self.r * other.p }
    }
    pub fn apply(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.p + self.r * x
    }
    /// Standard DH: `Rz(θ) Tz(d) Tx(a) Rx(α)`.
    pub fn dh(theta: f64, d: f64, a: f64, alpha: f64) -> Frame {
        let (st, ct) = theta.sin_cos();
        let (sa, ca) = alpha.sin_cos();
        Frame {
            r: Matrix3::new(ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca),
            p: Vector3::new(a * ct, a * st, d),
        }
    }
}

#[derive(Clone, Debug)]
pub struct Link {
    pub a: f64,
    pub alpha: f64,
    pub d: f64,
    pub theta_offset: f64,
    pub mass: f64,
    /// Centre of mass in DH frame i.
    pub com: Vector3<f64>,
    /// Inertia about the COM, in DH-frame-i axes.
    pub inertia: Matrix3<f64>,
    /// Reflected rotor inertia, added to M's diagonal (MuJoCo's `armature`).
    pub armature: f64,
    pub lower: f64,
    pub upper: f64,
    pub velocity_limit: Option<f64>,
    pub torque_limit: f64,
}

#[derive(Clone, Debug)]
pub struct Arm<const N: usize> {
    pub name: String,
    pub links: [Link; N],
    /// World pose of DH frame 0.
    pub base: Frame,
    /// Tool (flange) pose in DH frame N.
    pub tool: Frame,
    /// Gravity in the world frame [m/s²].
    pub gravity: Vector3<f64>,
}

/// Standard gravity, world z up.
pub const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

impl<const N: usize> Arm<N> {
    pub fn from_description(d: &ArmDescription) -> Result<Self, RobotError> {
        d.check()?;
        if d.joints.len() != N {
            return Err(RobotError::JointCount { robot: d.name.clone(), found: d.joints.len(), needed: N });
        }
        let links = std::array::from_fn(|i| {
            let j = &d.joints[i];
            let [ixx, iyy, izz, ixy, ixz, iyz] = j.link.inertia;
            Link {
                a: j.a,
                alpha: j.alpha,
                d: j.d,
                theta_offset: j.theta_offset,
                mass: j.link.mass,
                com: Vector3::from(j.link.com),
                inertia: Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz),
                armature: j.armature,
                lower: j.lower,
                upper: j.upper,
                velocity_limit: j.velocity_limit,
                torque_limit: j.torque_limit,
            }
        });
        Ok(Arm {
            name: d.name.clone(),
            links,
            base: Frame::from_xyz_rpy(d.base.xyz, d.base.rpy),
            tool: Frame::from_xyz_rpy(d.flange.xyz, d.flange.rpy),
            gravity: Vector3::from(GRAVITY),
        })
    }

    pub fn from_json(text: &str, origin: &str) -> Result<Self, RobotError> {
        Self::from_description(&ArmDescription::from_json(text, origin)?)
    }
}
