//! The few unit-quaternion helpers of the admittance stack, private to this module (the shared
//! `math::quaternion` was being written concurrently). Conventions of equations.md (top section):
//! (w, x, y, z), Hamilton product, `R(q) v = q * (0, v) * q̄`, half-angle log/exp via atan2,
//! base-frame ω with `q̇ = ½ (0, ω) * q`.

pub type Q = [f64; 4];

pub const IDENTITY: Q = [1.0, 0.0, 0.0, 0.0];

pub fn mul(a: &Q, b: &Q) -> Q {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

pub fn conj(a: &Q) -> Q {
    [a[0], -a[1], -a[2], -a[3]]
}

pub fn norm(a: &Q) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3]).sqrt()
}

/// `q/‖q‖`; the caller guarantees ‖q‖ > 0 (inputs are validated before this is reached).
pub fn normalize(a: &Q) -> Q {
    let n = norm(a);
    [a[0] / n, a[1] / n, a[2] / n, a[3] / n]
}

/// Half-angle log, shortest rotation: `q → −q` when w < 0 (equations.md [choice]), then
/// `atan2(‖u‖, w) u/‖u‖`. So `2 log(q₁ * q̄₂)` is the base-frame rotation vector from q₂ to q₁.
pub fn log(a: &Q) -> [f64; 3] {
    let s = if a[0] < 0.0 { -1.0 } else { 1.0 };
    let (w, u) = (s * a[0], [s * a[1], s * a[2], s * a[3]]);
    let n = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    if n == 0.0 {
        return [0.0; 3];
    }
    let k = n.atan2(w) / n;
    [k * u[0], k * u[1], k * u[2]]
}

/// `exp(r) = (cos‖r‖, sin‖r‖ r/‖r‖)`, with the series below 1e-8 where `sin θ/θ` loses digits.
pub fn exp(r: &[f64; 3]) -> Q {
    let t2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    let t = t2.sqrt();
    let (c, k) = if t < 1e-8 { (1.0 - 0.5 * t2, 1.0 - t2 / 6.0) } else { (t.cos(), t.sin() / t) };
    [c, k * r[0], k * r[1], k * r[2]]
}

/// `R(q) v` (= vector part of `q * (0, v) * q̄`) for unit q.
pub fn rotate(q: &Q, v: &[f64; 3]) -> [f64; 3] {
    let p = mul(&mul(q, &[0.0, v[0], v[1], v[2]]), &conj(q));
    [p[1], p[2], p[3]]
}

/// Unit quaternion of a rotation matrix, w ≥ 0 (`Quat::from_rotation_matrix`).
pub fn from_matrix(m: &nalgebra::Matrix3<f64>) -> Q {
    crate::math::quaternion::Quat::from_rotation_matrix(m).to_array()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Vector3};

    #[test]
    fn matches_nalgebra_rotation_and_log_exp_roundtrip() {
        for (axis, angle) in
            [([1.0, 2.0, -0.5], 0.3), ([0.0, 0.0, 1.0], 3.0), ([1.0, -1.0, 0.2], 1e-9), ([0.3, 0.1, 1.0], 2.9)]
        {
            let ax = Vector3::from(axis).normalize();
            let rot = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(ax), angle);
            let q = from_matrix(rot.matrix());
            let v = [0.3, -0.7, 1.1];
            let rv = rotate(&q, &v);
            let expect = rot * Vector3::from(v);
            for k in 0..3 {
                assert!((rv[k] - expect[k]).abs() < 1e-14);
            }
            // 2 log(q) is the rotation vector axis·angle
            let r = log(&q);
            for k in 0..3 {
                assert!((2.0 * r[k] - ax[k] * angle).abs() < 1e-14 * (1.0 + angle), "{r:?}");
            }
            let back = exp(&r);
            for k in 0..4 {
                assert!((back[k] - q[k]).abs() < 1e-15);
            }
        }
    }
}
