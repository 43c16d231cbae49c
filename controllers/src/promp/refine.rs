//! KL refinement of a symmetry surface (docs/methods.md §H.4, thesis eq. 4.9–4.11): minimise
//! `KL(N₂ ‖ N_s1(surface))` — ProMP 2's weight distribution against the symmetric ProMP of arm 1 —
//! over the surface parameters by Nelder–Mead.
//!
//! Plane chart with 3 DOF (§H.4): around the initial plane (n₀, anchor x₀ = projection of the
//! mid-point centroid), `n = normalise(n₀ + a e₁ + b e₂)` (e₁, e₂ ⟂ n₀; a, b ≈ tilt angles in rad)
//! through the point `x₀ + c n₀` (c an offset in m). The chart is regular at q = 0, unlike two
//! spherical angles at a pole. Sphere: (C, R) directly; cylinder: (c_x, c_y, R).

use super::error::{invalid, PrompError};
use super::gaussian::kl_divergence;
use super::model::ProMp;
use super::promp_symmetry::{SymmetriseOptions, Symmetriser};
use super::symmetry::Surface;
use crate::numerics::nelder_mead::{nelder_mead, NmOptions};
use nalgebra::Vector3;

/// Optimiser coordinates → surface.
type Chart = Box<dyn Fn(&[f64]) -> Result<Surface, PrompError>>;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefineOptions {
    pub symmetrise: SymmetriseOptions,
    /// Initial simplex step of the plane tilt (rad). Default 0.02.
    pub angle_step: f64,
    /// Initial simplex step of offsets, centres and radii (m). Default 0.01.
    pub length_step: f64,
    pub nelder_mead: NmOptions,
}

impl Default for RefineOptions {
    fn default() -> Self {
        Self {
            symmetrise: SymmetriseOptions::default(),
            angle_step: 0.02,
            length_step: 0.01,
            nelder_mead: NmOptions::default(),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct RefineReport {
    pub surface: Surface,
    pub kl_initial: f64,
    pub kl_final: f64,
    pub evaluations: usize,
    pub converged: bool,
}

/// `KL(N₂ ‖ N_s1)` in weight space, N_s1 the symmetric ProMP of `p1` about `surface` (§H.3–H.4).
pub fn kl_to_symmetric(p1: &ProMp, p2: &ProMp, surface: &Surface, sym: &Symmetriser) -> Result<f64, PrompError> {
    let (s1, _) = sym.promp(p1, surface)?;
    kl_divergence(p2.mean_weights(), p2.cov_weights(), s1.mean_weights(), s1.cov_weights())
}

/// Refines `initial` by Nelder–Mead on `KL(N₂ ‖ N_s1(surface))`.
pub fn refine_surface(
    p1: &ProMp,
    p2: &ProMp,
    initial: &Surface,
    opts: &RefineOptions,
) -> Result<RefineReport, PrompError> {
    initial.validate()?;
    for (name, v) in [("angle_step", opts.angle_step), ("length_step", opts.length_step)] {
        if !(v > 0.0) || !v.is_finite() {
            return Err(invalid!("surface refinement", "{name} = {v} must be positive and finite"));
        }
    }
    let sym = Symmetriser::new(p1.basis(), opts.symmetrise)?;
    let kl_initial =
        kl_to_symmetric(p1, p2, initial, &sym).map_err(|e| e.context("surface refinement, initial surface"))?;
    let (x0, steps, to_surface): (Vec<f64>, Vec<f64>, Chart) = match *initial {
        Surface::Plane { n, d } => {
            let n0 = Vector3::from(n);
            let (m1, m2) = (p1.mean_trajectory(opts.symmetrise.n_times)?, p2.mean_trajectory(opts.symmetrise.n_times)?);
            let centroid =
                m1.iter().zip(&m2).map(|(a, b)| 0.5 * (Vector3::from(*a) + Vector3::from(*b))).sum::<Vector3<f64>>()
                    / m1.len() as f64;
            let anchor = centroid - (n0.dot(&centroid) + d) * n0;
            let helper = if n0.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
            let e1 = n0.cross(&helper).normalize();
            let e2 = n0.cross(&e1);
            let f = move |q: &[f64]| {
                let n = (n0 + q[0] * e1 + q[1] * e2).normalize();
                Surface::plane(n, -n.dot(&(anchor + q[2] * n0)))
            };
            (vec![0.0; 3], vec![opts.angle_step, opts.angle_step, opts.length_step], Box::new(f))
        }
        Surface::Sphere { .. } | Surface::Cylinder { .. } => {
            let kind = initial.kind();
            let x0 = initial.params();
            let steps = vec![opts.length_step; x0.len()];
            (x0, steps, Box::new(move |q: &[f64]| Surface::from_params(kind, q)))
        }
    };
    // Parameters outside the valid region (r ≥ 2R, R ≤ 0) are rejected as +∞.
    let objective = |q: &[f64]| to_surface(q).and_then(|s| kl_to_symmetric(p1, p2, &s, &sym)).unwrap_or(f64::INFINITY);
    let res = nelder_mead(objective, &x0, &steps, opts.nelder_mead);
    let surface = to_surface(&res.x)?;
    Ok(RefineReport { surface, kl_initial, kl_final: res.f, evaluations: res.evaluations, converged: res.converged })
}
