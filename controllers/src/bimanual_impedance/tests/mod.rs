//! Tests of the bimanual impedance library (docs/methods.md §E.2–§E.6) on the rig_lwr2 model.

mod adaptation;
mod estimation;
mod kinematics;
mod law;
mod null_space;
mod profile;
mod simulation;
mod switching;

use crate::robot::Rig;

pub(super) fn rig() -> Rig {
    let robot = |name: &str| match name {
        "lwr4" => Ok(include_str!("../../../../robots/lwr4.json").to_string()),
        _ => Err(format!("no robot {name}")),
    };
    Rig::from_json(include_str!("../../../../robots/rig_lwr2.json"), "rig_lwr2", robot).unwrap()
}

pub(super) use crate::numerics::Rng;

/// `N` values uniform in [−scale, scale).
pub(super) fn uniform_vec<const N: usize>(rng: &mut Rng, scale: f64) -> [f64; N] {
    std::array::from_fn(|_| scale * rng.symmetric())
}

/// A working pose of rig_lwr2 (both hands in front of the torso, elbows bent), mirrored arms.
pub(super) const Q_WORK: [f64; 14] = [0.3, 0.9, 0.2, -1.3, 0.2, 0.7, 0.1, -0.3, 0.9, -0.2, -1.3, -0.2, 0.7, -0.1];

/// A random configuration within the middle 60 % of every joint range.
pub(super) fn random_q(rig: &Rig, rng: &mut Rng) -> [f64; 14] {
    std::array::from_fn(|i| {
        let l = &rig.arms[i / 7].links[i % 7];
        0.5 * (l.lower + l.upper) + 0.3 * (l.upper - l.lower) * rng.symmetric()
    })
}

use crate::bimanual_impedance::jacobians::{arm_pose, PairKinematics, Vec12};
use crate::bimanual_impedance::Nominal;
use crate::dmp::bimanual::{AbsRelRates, Twist};
use crate::math::quaternion::Quat;
use nalgebra::Vector3;

/// Arm 2's tool offset that puts the relative rotation at Q_WORK at 0.4 rad (the mirrored arms hold
/// their tools at θ ≈ π there, the §E.1 hazard).
pub(super) fn work_offset(rig: &Rig) -> Quat {
    let f = rig.tool_poses(&Q_WORK);
    let (q1, q2) = (arm_pose(&f[0]).q, arm_pose(&f[1]).q);
    (q2.conj() * q1) * Quat::from_axis_angle(&Vector3::new(0.3, -0.5, 0.8), 0.4)
}

pub(super) fn rates(v: &Vec12) -> AbsRelRates {
    let t = |k: usize| Twist {
        linear: Vector3::new(v[k], v[k + 1], v[k + 2]),
        angular: Vector3::new(v[k + 3], v[k + 4], v[k + 5]),
    };
    AbsRelRates { abs: t(0), rel: t(6) }
}

/// The nominal abs/rel motion of a joint trajectory sample (q, q̇, q̈): pose, J q̇, J q̈ + J̇ q̇.
pub(super) fn nominal_of(rig: &Rig, offset: &Quat, q: &[f64; 14], qd: &[f64; 14], qdd: &[f64; 14]) -> Nominal {
    let k = PairKinematics::new(rig, q, qd, offset);
    let acc = k.jacobian * nalgebra::SVector::<f64, 14>::from(*qdd) + k.bias;
    Nominal { pose: k.geometry.coords, velocity: rates(&k.velocity), acceleration: rates(&acc) }
}

/// A step with no contact wrench, no desired wrench, estimation and adaptation off, W_a = `w_a` on all
/// six absolute rows (the free-pair and switching tests).
pub(super) fn free_input(
    q: [f64; 14],
    qd: [f64; 14],
    nominal: Nominal,
    w_a: f64,
    dt: f64,
) -> crate::bimanual_impedance::StepInput {
    crate::bimanual_impedance::StepInput {
        q,
        qd,
        wrench: [[0.0; 6]; 2],
        nominal,
        desired_wrench: [0.0; 12],
        w_a: [w_a; 6],
        phase: 1.0,
        adapt: false,
        estimate: false,
        dt,
    }
}
