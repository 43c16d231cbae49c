//! Task errors of the bimanual impedance law (docs/methods.md §E.6, seed 004 eq. 31), in the frames of
//! the §E.2 velocities so that each error's rate at zero error is exactly `−(v − v_n)`.
//!
//! * absolute orientation: `e_{a,o} = 2 log(q_{a,n} * q̄_a)` (base frame; its rate is `−ω_a` for a
//!   fixed nominal);
//! * relative orientation: `2 log(q_{r,n} * q̄_r)` lives in arm-1 coordinates and its rate is
//!   `−R_h ω_r` (`R_h = R(exp(½ log q_r)) = R₁ᵀR_a`), so `e_{r,o} = R_hᵀ · 2 log(q_{r,n} * q̄_r)` (§E.6);
//! * positions: `p_n − p` (p_r is expressed in the absolute frame, its rate is ṗ_r of §E.2).
//!
//! `2 log` takes the shortest rotation (w < 0 flip), so nominal and actual quaternions may differ in sign.

use super::jacobians::{PairGeometry, Vec12};
use crate::dmp::bimanual::AbsRel;
use crate::math::quaternion::{rotation_vector_between, Quat};
use nalgebra::{Matrix3, Vector3};

/// §E.6 absolute orientation error `2 log(q_{a,n} * q̄_a)`.
pub fn absolute_orientation_error(q_an: &Quat, q_a: &Quat) -> Vector3<f64> {
    rotation_vector_between(q_an, q_a)
}

/// §E.6 frame-consistent relative orientation error `R_hᵀ · 2 log(q_{r,n} * q̄_r)`.
pub fn relative_orientation_error(q_rn: &Quat, q_r: &Quat, r_h: &Matrix3<f64>) -> Vector3<f64> {
    r_h.transpose() * rotation_vector_between(q_rn, q_r)
}

/// The full task error `e_e = [p_{a,n} − p_a; e_{a,o}; p_{r,n} − p_r; e_{r,o}]` (unweighted; the law
/// applies W_a to the absolute rows).
pub fn task_error(nominal: &AbsRel, g: &PairGeometry) -> Vec12 {
    let c = &g.coords;
    let parts = [
        nominal.p_a - c.p_a,
        absolute_orientation_error(&nominal.q_a, &c.q_a),
        nominal.p_r - c.p_r,
        relative_orientation_error(&nominal.q_r, &c.q_r, &g.r_h),
    ];
    let mut e = Vec12::zeros();
    for (k, v) in parts.iter().enumerate() {
        e.fixed_rows_mut::<3>(3 * k).copy_from(v);
    }
    e
}
