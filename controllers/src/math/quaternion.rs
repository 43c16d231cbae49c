//! Unit quaternions with the conventions of docs/methods.md (top section): (w, x, y, z), Hamilton
//! product, `R(q)` with `q * (0, v) * q̄ = R(q) v`, the HALF-ANGLE log/exp
//! (`log(q) = atan2(‖u‖, w) u/‖u‖`, `exp(r) = (cos‖r‖, sin‖r‖ r/‖r‖)`), base-frame angular velocity
//! (`q̇ = ½ (0, ω) * q`), the w < 0 flip before the log of a relative rotation, and sign continuity
//! of demonstrated sequences.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use std::ops::{Mul, Neg};

/// Below this ‖r‖ (or rotation angle) the closed forms are replaced by their Taylor series.
const SERIES_BELOW: f64 = 1e-4;

/// A quaternion (w, x, y, z). Orientation code keeps it at unit norm.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quat {
    pub w: f64,
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl Default for Quat {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Quat {
    /// Unit quaternion of a rotation matrix (Shepperd's method: the largest of w², x², y², z² is
    /// computed from the trace, so no branch divides by a small number), sign chosen with w ≥ 0.
    pub fn from_rotation_matrix(m: &Matrix3<f64>) -> Self {
        let tr = m[(0, 0)] + m[(1, 1)] + m[(2, 2)];
        let q = if tr >= m[(0, 0)].max(m[(1, 1)]).max(m[(2, 2)]) {
            let s = 2.0 * (1.0 + tr).sqrt();
            Quat::new(0.25 * s, (m[(2, 1)] - m[(1, 2)]) / s, (m[(0, 2)] - m[(2, 0)]) / s, (m[(1, 0)] - m[(0, 1)]) / s)
        } else if m[(0, 0)] >= m[(1, 1)] && m[(0, 0)] >= m[(2, 2)] {
            let s = 2.0 * (1.0 + m[(0, 0)] - m[(1, 1)] - m[(2, 2)]).sqrt();
            Quat::new((m[(2, 1)] - m[(1, 2)]) / s, 0.25 * s, (m[(0, 1)] + m[(1, 0)]) / s, (m[(0, 2)] + m[(2, 0)]) / s)
        } else if m[(1, 1)] >= m[(2, 2)] {
            let s = 2.0 * (1.0 - m[(0, 0)] + m[(1, 1)] - m[(2, 2)]).sqrt();
            Quat::new((m[(0, 2)] - m[(2, 0)]) / s, (m[(0, 1)] + m[(1, 0)]) / s, 0.25 * s, (m[(1, 2)] + m[(2, 1)]) / s)
        } else {
            let s = 2.0 * (1.0 - m[(0, 0)] - m[(1, 1)] + m[(2, 2)]).sqrt();
            Quat::new((m[(1, 0)] - m[(0, 1)]) / s, (m[(0, 2)] + m[(2, 0)]) / s, (m[(1, 2)] + m[(2, 1)]) / s, 0.25 * s)
        }
        .normalized();
        if q.w < 0.0 {
            -q
        } else {
            q
        }
    }
    pub const IDENTITY: Quat = Quat { w: 1.0, x: 0.0, y: 0.0, z: 0.0 };

    pub const fn new(w: f64, x: f64, y: f64, z: f64) -> Self {
        Self { w, x, y, z }
    }
    pub fn from_parts(w: f64, v: Vector3<f64>) -> Self {
        Self { w, x: v.x, y: v.y, z: v.z }
    }
    /// `[w, x, y, z]`.
    pub fn to_array(self) -> [f64; 4] {
        [self.w, self.x, self.y, self.z]
    }
    pub fn from_array(a: [f64; 4]) -> Self {
        Self::new(a[0], a[1], a[2], a[3])
    }
    /// The vector part u.
    pub fn vec(&self) -> Vector3<f64> {
        Vector3::new(self.x, self.y, self.z)
    }
    pub fn conj(self) -> Self {
        Self::new(self.w, -self.x, -self.y, -self.z)
    }
    pub fn dot(&self, o: &Quat) -> f64 {
        self.w * o.w + self.x * o.x + self.y * o.y + self.z * o.z
    }
    pub fn norm(&self) -> f64 {
        self.dot(self).sqrt()
    }
    pub fn normalized(self) -> Self {
        let n = self.norm();
        Self::new(self.w / n, self.x / n, self.y / n, self.z / n)
    }
    pub fn is_finite(&self) -> bool {
        self.w.is_finite() && self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
    /// `q` or `−q`, whichever has w ≥ 0 (the shortest rotation; docs/methods.md conventions **[choice]**).
    pub fn shortest(self) -> Self {
        if self.w < 0.0 {
            -self
        } else {
            self
        }
    }

    /// Half-angle log (docs/methods.md conventions): `atan2(‖u‖, w) · u/‖u‖`, 0 when u = 0.
    /// Exact to rounding for every rotation angle, unlike `arccos(w)` which loses all digits below
    /// ~1e-8 rad. Assumes unit norm (the scalar part `ln‖q‖` is dropped).
    pub fn log(&self) -> Vector3<f64> {
        let u = self.vec();
        let n = u.norm();
        if n == 0.0 {
            return Vector3::zeros();
        }
        u * (n.atan2(self.w) / n)
    }

    /// Half-angle exp: `(cos‖r‖, sin‖r‖ · r/‖r‖)`, with the Taylor series of sin‖r‖/‖r‖ for tiny ‖r‖.
    pub fn exp(r: &Vector3<f64>) -> Self {
        Self::exp_series_below(r, SERIES_BELOW)
    }

    /// [`Quat::exp`] with the Taylor series used only below `series_below`. Any threshold in
    /// [1e-8, 1e-4] is accurate to rounding; they differ in the last bit between the thresholds, so
    /// each caller keeps the one its FMU outputs were recorded with (the admittance of §F.1: 1e-8).
    pub fn exp_series_below(r: &Vector3<f64>, series_below: f64) -> Self {
        let n2 = r.norm_squared();
        let n = n2.sqrt();
        let s = if n < series_below { 1.0 - n2 / 6.0 + n2 * n2 / 120.0 } else { n.sin() / n };
        Self::from_parts(n.cos(), r * s)
    }

    /// The rotation by the rotation vector φ (axis · angle): `exp(φ/2)`.
    pub fn from_rotation_vector(phi: &Vector3<f64>) -> Self {
        Self::exp(&(phi * 0.5))
    }
    pub fn from_axis_angle(axis: &Vector3<f64>, angle: f64) -> Self {
        Self::from_rotation_vector(&(axis.normalize() * angle))
    }
    /// The rotation vector (axis · angle, angle ∈ [0, π]) of this rotation: `2 log(q)` after the w < 0 flip.
    pub fn rotation_vector(&self) -> Vector3<f64> {
        self.shortest().log() * 2.0
    }

    /// `R(q)`, with `q * (0, v) * q̄ = R(q) v` and `q̄ * (0, v) * q = R(q)ᵀ v`.
    pub fn rotation_matrix(&self) -> Matrix3<f64> {
        let Quat { w, x, y, z } = *self;
        Matrix3::new(
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        )
    }
    /// `R(q) v` without forming the matrix.
    pub fn rotate(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let u = self.vec();
        let t = u.cross(v) * 2.0;
        v + t * self.w + u.cross(&t)
    }
}

impl Mul for Quat {
    type Output = Quat;
    /// Hamilton product.
    fn mul(self, b: Quat) -> Quat {
        let a = self;
        Quat::new(
            a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
            a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
        )
    }
}

impl Neg for Quat {
    type Output = Quat;
    fn neg(self) -> Quat {
        Quat::new(-self.w, -self.x, -self.y, -self.z)
    }
}

/// `2 log(q₁ * q̄₂)` with the w < 0 flip: the shortest rotation vector, **in the base frame**, that
/// takes q₂ to q₁ (`q₁ = exp(½ φ) * q₂` up to sign). Invariant under q₁ → −q₁ and q₂ → −q₂.
pub fn rotation_vector_between(q1: &Quat, q2: &Quat) -> Vector3<f64> {
    (*q1 * q2.conj()).rotation_vector()
}

/// Makes a demonstrated sequence sign-continuous (docs/methods.md conventions **[choice]**): a sample is
/// flipped when its dot product with the previous one is negative. Returns the number of flips.
pub fn make_sign_continuous(q: &mut [Quat]) -> usize {
    let mut flips = 0;
    for k in 1..q.len() {
        if q[k].dot(&q[k - 1]) < 0.0 {
            q[k] = -q[k];
            flips += 1;
        }
    }
    flips
}

/// Base-frame angular velocities of sampled orientations (docs/methods.md conventions):
/// `ω_k = 2 log(q_{k+1} * q̄_{k−1}) / (t_{k+1} − t_{k−1})` inside (second order on an even grid, never
/// the body-frame `2 log(q̄_k * q_{k+1})/Δt`); at the ends the one-sided second-order formula on the
/// rotation vectors relative to the end sample (whose derivative there is exactly ω).
/// The samples should be sign-continuous (the w < 0 flip makes it irrelevant for small steps).
pub fn angular_velocities(t: &[f64], q: &[Quat]) -> Result<Vec<Vector3<f64>>, super::MathError> {
    crate::math::check_times(t, 3)?;
    if q.len() != t.len() {
        return Err(super::MathError::QuaternionCount { quaternions: q.len(), times: t.len() });
    }
    let n = t.len();
    let mut w = vec![Vector3::zeros(); n];
    for k in 1..n - 1 {
        w[k] = rotation_vector_between(&q[k + 1], &q[k - 1]) / (t[k + 1] - t[k - 1]);
    }
    let (a, b) = (rotation_vector_between(&q[1], &q[0]), rotation_vector_between(&q[2], &q[0]));
    let (h1, h2) = (t[1] - t[0], t[2] - t[1]);
    w[0] = Vector3::from_fn(|i, _| crate::math::edge_start(h1, h2, 0.0, a[i], b[i]));
    let (a, b) = (rotation_vector_between(&q[n - 3], &q[n - 1]), rotation_vector_between(&q[n - 2], &q[n - 1]));
    let (h1, h2) = (t[n - 2] - t[n - 3], t[n - 1] - t[n - 2]);
    w[n - 1] = Vector3::from_fn(|i, _| crate::math::edge_end(h1, h2, a[i], b[i], 0.0));
    Ok(w)
}

/// The (left, base-frame) differential of the rotation-vector exponential on SO(3): if
/// `R(t) = Exp(φ(t))` then the base-frame angular velocity of R is `ω = dexp(φ, φ̇)`:
/// `v + (1 − cos θ)/θ² φ×v + (θ − sin θ)/θ³ φ×(φ×v)`, θ = ‖φ‖ (series for tiny θ).
pub fn dexp(phi: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let t2 = phi.norm_squared();
    let t = t2.sqrt();
    let (a, b) = if t < SERIES_BELOW {
        (0.5 - t2 / 24.0 + t2 * t2 / 720.0, 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0)
    } else {
        ((1.0 - t.cos()) / t2, (t - t.sin()) / (t2 * t))
    };
    let c = phi.cross(v);
    v + c * a + phi.cross(&c) * b
}

/// The inverse of [`dexp`]: `φ̇ = ω − ½ φ×ω + (1 − (θ/2) cot(θ/2))/θ² φ×(φ×ω)` (series for tiny θ).
/// Used by the Runge–Kutta–Munthe-Kaas steps of the orientation DMPs (docs/methods.md §C).
pub fn dexp_inv(phi: &Vector3<f64>, w: &Vector3<f64>) -> Vector3<f64> {
    let t2 = phi.norm_squared();
    let t = t2.sqrt();
    let b = if t < SERIES_BELOW {
        1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
    } else {
        let h = 0.5 * t;
        (1.0 - h * h.cos() / h.sin()) / t2
    };
    let c = phi.cross(w);
    w - c * 0.5 + phi.cross(&c) * b
}

/// Parallel transport on S³ in R³ coordinates (docs/methods.md §C.2): a tangent vector Ω at Σ, in the
/// coordinates of `Log_Σ(Λ) = log(Λ * Σ̄)`, carried along the geodesic to Λ:
/// `Γ³_{Σ→Λ}(Ω) = R(exp(½ log(Λ * Σ̄))) Ω` (with the w < 0 flip of the relative rotation).
pub fn transport(from: &Quat, to: &Quat, v: &Vector3<f64>) -> Vector3<f64> {
    let r = (*to * from.conj()).shortest().log();
    Quat::exp(&(r * 0.5)).rotate(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::numerics::Rng;

    fn unit(rng: &mut Rng) -> Vector3<f64> {
        Vector3::new(rng.symmetric(), rng.symmetric(), rng.symmetric() + 1e-3).normalize()
    }

    #[test]
    fn log_exp_are_inverse_from_1e_10_rad_to_pi() {
        let mut s = Rng::new(0x1234_5678_9abc_def1);
        let mut worst = 0.0f64;
        let mut worst_q = 0.0f64;
        for k in 0..2000 {
            // Rotation angles 1e-10 … π − 1e-6, log-spaced, random axes.
            let angle = if k == 1999 {
                std::f64::consts::PI - 1e-6
            } else {
                1e-10 * (std::f64::consts::PI * 1e10).powf(k as f64 / 1999.0)
            };
            let r = unit(&mut s) * (0.5 * angle);
            let q = Quat::exp(&r);
            assert!((q.norm() - 1.0).abs() < 1e-15, "norm {}", q.norm());
            let back = q.log();
            worst = worst.max((back - r).norm() / r.norm());
            // exp(log(q)) = q, also for w < 0 (log/exp are inverse on all of S³ but −1).
            for qq in [q, -q] {
                let e = Quat::exp(&qq.log());
                worst_q = worst_q
                    .max((e.to_array().iter().zip(qq.to_array()).map(|(a, b)| (a - b).abs())).fold(0.0, f64::max));
            }
        }
        assert!(worst < 1e-12, "relative log(exp(r)) error {worst:e}");
        assert!(worst_q < 1e-12, "exp(log(q)) error {worst_q:e}");
        assert_eq!(Quat::IDENTITY.log(), Vector3::zeros());
        assert_eq!(Quat::exp(&Vector3::zeros()), Quat::IDENTITY);
        // The arccos form the seeds print would have lost everything at 1e-10 rad:
        let q = Quat::exp(&Vector3::new(0.5e-10, 0.0, 0.0));
        assert!((q.w.min(1.0).acos() - 0.5e-10).abs() > 1e-11);
        assert!((q.log().x - 0.5e-10).abs() < 1e-25);
    }

    #[test]
    fn product_conjugate_and_rotation_matrix_agree() {
        let mut s = Rng::new(77);
        for _ in 0..200 {
            let q = Quat::from_rotation_vector(&(unit(&mut s) * 3.0 * s.symmetric()));
            let p = Quat::from_rotation_vector(&(unit(&mut s) * 3.0 * s.symmetric()));
            let v = Vector3::new(s.symmetric(), s.symmetric(), s.symmetric());
            let qv = q * Quat::from_parts(0.0, v) * q.conj();
            assert!((qv.vec() - q.rotation_matrix() * v).norm() < 1e-14);
            assert!((q.rotate(&v) - q.rotation_matrix() * v).norm() < 1e-14);
            let vq = q.conj() * Quat::from_parts(0.0, v) * q;
            assert!((vq.vec() - q.rotation_matrix().transpose() * v).norm() < 1e-14);
            assert!(((p * q).rotation_matrix() - p.rotation_matrix() * q.rotation_matrix()).norm() < 1e-14);
            let r = q.rotation_matrix();
            assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-14 && (r.determinant() - 1.0).abs() < 1e-14);
            // Rotation vector between: q = exp(½φ) p, sign invariant, base frame.
            let phi = rotation_vector_between(&q, &p);
            let back = Quat::from_rotation_vector(&phi) * p;
            assert!((back.dot(&q).abs() - 1.0).abs() < 1e-14);
            assert!((rotation_vector_between(&-q, &p) - phi).norm() < 1e-12);
            assert!(phi.norm() <= std::f64::consts::PI + 1e-15);
        }
        // Axis-angle: 90° about z maps x to y.
        let q = Quat::from_axis_angle(&Vector3::z(), std::f64::consts::FRAC_PI_2);
        assert!((q.rotate(&Vector3::x()) - Vector3::y()).norm() < 1e-15);
    }

    #[test]
    fn sign_continuity_and_base_frame_angular_velocity() {
        // q(t) = A(t) B with A = exp(ω₁ t/2), followed by a body rotation B(t) = exp(ω₂ t/2):
        // q = A(t) B(t); base-frame ω = ω₁ + R(A) ω₂.
        let (w1, w2) = (Vector3::new(0.3, -0.2, 0.9), Vector3::new(-0.5, 0.7, 0.1));
        let dt = 1e-3;
        let t: Vec<f64> = (0..=2000).map(|k| k as f64 * dt).collect();
        let a = |t: f64| Quat::from_rotation_vector(&(w1 * t));
        let b = |t: f64| Quat::from_rotation_vector(&(w2 * t));
        let mut q: Vec<Quat> = t.iter().map(|&t| a(t) * b(t)).collect();
        for k in (0..q.len()).filter(|k| k % 3 == 1) {
            q[k] = -q[k];
        }
        let flips = make_sign_continuous(&mut q);
        assert!(flips > 600);
        assert!(q.windows(2).all(|w| w[0].dot(&w[1]) > 0.0));
        let w = angular_velocities(&t, &q).unwrap();
        let mut worst = 0.0f64;
        for (k, &tk) in t.iter().enumerate() {
            let exact = w1 + a(tk).rotate(&w2);
            worst = worst.max((w[k] - exact).norm());
        }
        assert!(worst < 1e-6, "ω error {worst:e}");
        // The body-frame formula is a different vector (radians/s off here).
        let body = rotation_vector_between(&(q[500].conj() * q[501]), &Quat::IDENTITY) / dt;
        assert!((body - w[500]).norm() > 0.1);
    }

    #[test]
    fn dexp_matches_finite_differences_and_inverts() {
        let mut s = Rng::new(99);
        for _ in 0..100 {
            let phi = unit(&mut s) * (3.0 * s.symmetric().abs() + 1e-6);
            let v = Vector3::new(s.symmetric(), s.symmetric(), s.symmetric());
            let h = 1e-6;
            let qp = Quat::from_rotation_vector(&(phi + v * h));
            let qm = Quat::from_rotation_vector(&(phi - v * h));
            let w_fd = rotation_vector_between(&qp, &qm) / (2.0 * h);
            assert!((dexp(&phi, &v) - w_fd).norm() < 1e-8, "{} vs {}", dexp(&phi, &v), w_fd);
            assert!((dexp_inv(&phi, &dexp(&phi, &v)) - v).norm() < 1e-12);
            let tiny = phi * 1e-6;
            assert!((dexp_inv(&tiny, &dexp(&tiny, &v)) - v).norm() < 1e-15);
        }
    }

    #[test]
    fn transport_equals_the_r4_embedding_formula() {
        // docs/methods.md §C.2: Γ(v) = v + ⟨û, v⟩((cos m − 1)û − sin m Σ), v₄ = (0, Ω) * Σ, back Ω = vec(v₄ * Λ̄).
        let mut s = Rng::new(5);
        for _ in 0..200 {
            let sig = Quat::from_rotation_vector(&(unit(&mut s) * 3.0 * s.symmetric()));
            let lam = Quat::from_rotation_vector(&(unit(&mut s) * 2.0 * s.symmetric())) * sig;
            let om = Vector3::new(s.symmetric(), s.symmetric(), s.symmetric());
            let r = (lam * sig.conj()).shortest().log();
            let lam_s = Quat::exp(&r) * sig; // = ±Λ on the shortest geodesic
            let u4 = Quat::from_parts(0.0, r) * sig;
            let m = u4.norm();
            let uh = u4.to_array().map(|c| c / m);
            let v4 = (Quat::from_parts(0.0, om) * sig).to_array();
            let ip: f64 = uh.iter().zip(v4).map(|(a, b)| a * b).sum();
            let sg = sig.to_array();
            let g4: [f64; 4] = std::array::from_fn(|i| v4[i] + ip * ((m.cos() - 1.0) * uh[i] - m.sin() * sg[i]));
            let back = (Quat::from_array(g4) * lam_s.conj()).vec();
            assert!((transport(&sig, &lam, &om) - back).norm() < 1e-12);
        }
    }
}
