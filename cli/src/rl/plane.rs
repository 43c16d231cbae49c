//! Robust Symmetric Learning's plane parameters ρ, anchored at the workspace (docs/methods.md §H.6,
//! the RSL fix of issue 17). The raw form ρ = (n, d) of [`Surface::params`] has two defects for
//! REPS: the norm of n is a direction the return cannot see (every sample is normalised), and d is
//! the offset at the world origin, 0.5 m from where the arms work, so a rotation about the workspace
//! shows up as a correlated (n, d) pair (the §H.4 spread has 1° on n_x and 8 mm on d, correlated).
//! Its units (1 on n ≈ 57°) are not the weights' (m) either, so one λ_ρ cannot match both.
//!
//! Anchored form (**[choice]**, 3 degrees of freedom like §H.4's refinement): about the initial plane
//! (n₀, d₀) and the workspace centre c,
//! `n = normalise(n₀ + (a t₁ + b t₂)/L)`, `d = o − n·c`, ρ = (a, b, o) in metres: a, b the tilts
//! about the two in-plane axes (t₁ horizontal, t₂ = n₀ × t₁) times the lever L = 0.5 m (the
//! workspace's size: a tilt moves a mirrored point by ≈ 2a), o the plane's signed distance from c.

use super::task;
use controllers::promp::Surface;
use nalgebra::{Matrix3x4, Vector3};

/// Lever arm of the tilts [m].
pub const LEVER_M: f64 = 0.5;
pub const N_PARAMS: usize = 3;

/// The anchored parametrisation about one reference plane.
pub struct Anchored {
    n0: Vector3<f64>,
    t: [Vector3<f64>; 2],
    c: Vector3<f64>,
}

impl Anchored {
    pub fn new(reference: &Surface) -> Result<Self, String> {
        let Surface::Plane { n, .. } = *reference else {
            return Err(format!("RSL: reference surface {reference:?} is not a plane"));
        };
        let n0 = Vector3::from(n);
        let t1 = Vector3::z().cross(&n0);
        if t1.norm() <= 1e-6 {
            return Err(format!("RSL: reference plane normal {n:?} is vertical"));
        }
        let t1 = t1.normalize();
        Ok(Self { n0, t: [t1, n0.cross(&t1)], c: task::workspace_centre() })
    }

    /// ρ of a plane (n, d) near the reference: its linearisation at the reference (exact for o).
    pub fn rho_of(&self, p: &Surface) -> Result<[f64; 3], String> {
        let Surface::Plane { n, d } = *p else {
            return Err(format!("RSL: {p:?} is not a plane"));
        };
        let n = Vector3::from(n);
        Ok([LEVER_M * self.t[0].dot(&n), LEVER_M * self.t[1].dot(&n), n.dot(&self.c) + d])
    }

    /// ∂ρ/∂(n, d) at the reference (maps the §H.4 covariance of (n, d) to ρ).
    pub fn jacobian(&self) -> Matrix3x4<f64> {
        let mut j = Matrix3x4::zeros();
        for k in 0..3 {
            j[(0, k)] = LEVER_M * self.t[0][k];
            j[(1, k)] = LEVER_M * self.t[1][k];
            j[(2, k)] = self.c[k];
        }
        j[(2, 3)] = 1.0;
        j
    }

    /// The plane of ρ.
    pub fn plane(&self, rho: &[f64]) -> Result<Surface, String> {
        if rho.len() != N_PARAMS || rho.iter().any(|v| !v.is_finite()) {
            return Err(format!("RSL: plane parameters {rho:?}: 3 finite values (a, b, o) expected"));
        }
        let n = (self.n0 + (rho[0] * self.t[0] + rho[1] * self.t[1]) / LEVER_M).normalize();
        Ok(Surface::plane(n, rho[2] - n.dot(&self.c))?)
    }
}
