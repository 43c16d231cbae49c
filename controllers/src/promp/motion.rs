//! The symmetric *motion* of a point: position, velocity and acceleration of `x_s(x(t))` for the
//! symmetry maps of docs/methods.md §H.2 — what the SymmetricProMp FMU streams for arm 2.
//!
//! Plane: `x_s = H x + L`, so `ẋ_s = H ẋ`, `ẍ_s = H ẍ`.
//! Sphere: `x_s = C + (2R − r) u = C + k v` with `v = x − C`, `r = ‖v‖`, `k = 2R/r − 1` (the same map
//! as §H.2 written without u). Differentiating along x(t):
//! `ẋ_s = k̇ v + k v̇`, `ẍ_s = k̈ v + 2 k̇ v̇ + k v̈`, with `ṙ = uᵀv̇`,
//! `r̈ = (‖v̇‖² − ṙ² + vᵀv̈)/r`, `k̇ = −2R ṙ/r²`, `k̈ = −2R r̈/r² + 4R ṙ²/r³`.
//! (`ẋ_s = J ẋ` with §H.2's Jacobian `J = kI − (2R/r) uuᵀ`.)
//! Vertical cylinder: the same in the horizontal components; z passes through unchanged.
//! Allocation-free: stack-sized nalgebra types only.

use super::error::{invalid, PrompError};
use super::symmetry::Surface;
use nalgebra::Vector3;

/// Position, velocity and acceleration of a point (any consistent time unit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    pub p: Vector3<f64>,
    pub v: Vector3<f64>,
    pub a: Vector3<f64>,
}

impl Surface {
    /// The symmetric motion of `m` (§H.2, differentiated as in this module's header). Fails where
    /// [`Surface::reflect_point`] fails (r ∉ (0, 2R), invalid surface, non-finite input).
    pub fn reflect_motion(&self, m: &Motion) -> Result<Motion, PrompError> {
        let p = self.reflect_point(&m.p)?; // validates the surface and the radial range
        if m.v.iter().chain(m.a.iter()).any(|x| !x.is_finite()) {
            return Err(invalid!("symmetry map", "velocity {:?} / acceleration {:?} not finite", m.v, m.a));
        }
        let (centre, big_r, flat) = match *self {
            Surface::Plane { .. } => {
                let j = self.jacobian(&m.p)?; // H, constant
                return Ok(Motion { p, v: j * m.v, a: j * m.a });
            }
            Surface::Sphere { c, r } => (Vector3::from(c), r, false),
            Surface::Cylinder { c_xy, r } => (Vector3::new(c_xy[0], c_xy[1], m.p.z), r, true),
        };
        let horizontal = |x: Vector3<f64>| if flat { Vector3::new(x.x, x.y, 0.0) } else { x };
        let (v, vd, vdd) = (horizontal(m.p - centre), horizontal(m.v), horizontal(m.a));
        let r = v.norm();
        let rd = v.dot(&vd) / r;
        let rdd = (vd.norm_squared() - rd * rd + v.dot(&vdd)) / r;
        let k = 2.0 * big_r / r - 1.0;
        let kd = -2.0 * big_r * rd / (r * r);
        let kdd = -2.0 * big_r * rdd / (r * r) + 4.0 * big_r * rd * rd / (r * r * r);
        let mut vel = kd * v + k * vd;
        let mut acc = kdd * v + 2.0 * kd * vd + k * vdd;
        if flat {
            vel.z = m.v.z;
            acc.z = m.a.z;
        }
        Ok(Motion { p, v: vel, a: acc })
    }
}

/// Arm 1's motion `Φ(s)ᵀw` with `s = t/T` (§H.1): `ṗ = Φ'(s)ᵀw / T`, `p̈ = Φ''(s)ᵀw / T²`.
/// Buffers are sized once in [`WeightMotion::new`]; [`WeightMotion::at`] does not allocate.
#[derive(Clone, Debug)]
pub struct WeightMotion {
    basis: super::basis::Basis,
    weights: Vec<f64>,
    b: Vec<f64>,
    db: Vec<f64>,
    ddb: Vec<f64>,
}

impl WeightMotion {
    pub fn new(basis: super::basis::Basis, weights: Vec<f64>) -> Result<Self, PrompError> {
        basis.validate()?;
        if weights.len() != basis.dim() {
            return Err(invalid!("ProMP motion", "{} weights, 3 * n_basis = {} expected", weights.len(), basis.dim()));
        }
        if let Some((i, w)) = weights.iter().enumerate().find(|(_, w)| !w.is_finite()) {
            return Err(invalid!("ProMP motion", "weight {i} = {w} is not finite"));
        }
        let m = basis.n_basis;
        Ok(Self { basis, weights, b: vec![0.0; m], db: vec![0.0; m], ddb: vec![0.0; m] })
    }

    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The motion at normalised time `s` of a movement lasting `duration` (s > 0).
    pub fn at(&mut self, s: f64, duration: f64) -> Motion {
        self.basis.derivatives_into(s, &mut self.b, &mut self.db, &mut self.ddb);
        let m = self.basis.n_basis;
        let w = &self.weights;
        let dot = |f: &[f64], d: usize| (0..m).map(|i| f[i] * w[d * m + i]).sum::<f64>();
        let (b, db, ddb) = (&self.b, &self.db, &self.ddb);
        Motion {
            p: Vector3::new(dot(b, 0), dot(b, 1), dot(b, 2)),
            v: Vector3::new(dot(db, 0), dot(db, 1), dot(db, 2)) / duration,
            a: Vector3::new(dot(ddb, 0), dot(ddb, 1), dot(ddb, 2)) / (duration * duration),
        }
    }
}
