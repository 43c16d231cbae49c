//! Multivariate Gaussians in weight space: SPD check, KL divergence (docs/methods.md §H.3, thesis
//! eq. 3.15) and sampling through an eigen-decomposition (§H.5: Cholesky fails on singular covariances).

use super::error::{invalid, PrompError};
use crate::numerics::linalg::{cholesky, solve_lower, sym_eigen};
use crate::numerics::Rng;
use faer::{Mat, MatRef};

/// Checks that `cov` is symmetric positive definite (square, finite, symmetric, Cholesky succeeds).
pub fn check_spd(cov: MatRef<'_, f64>, what: &str) -> Result<(), PrompError> {
    cholesky(cov, what).map(|_| ()).map_err(PrompError::from)
}

/// `KL(N₀ ‖ N₁) = ½ (tr(Σ₁⁻¹Σ₀) + (μ₁−μ₀)ᵀΣ₁⁻¹(μ₁−μ₀) − D + ln det Σ₁ − ln det Σ₀)` (§H.3, eq. 3.15).
/// With Σ₁ = L₁L₁ᵀ, Σ₀ = L₀L₀ᵀ: `tr(Σ₁⁻¹Σ₀) = ‖L₁⁻¹L₀‖²_F`, the Mahalanobis term is `‖L₁⁻¹Δ‖²` and
/// `ln det Σ = 2 Σ ln Lᵢᵢ` — triangular solves only, never an inverse.
pub fn kl_divergence(
    mu0: &[f64],
    cov0: MatRef<'_, f64>,
    mu1: &[f64],
    cov1: MatRef<'_, f64>,
) -> Result<f64, PrompError> {
    let d = mu0.len();
    if mu1.len() != d || cov0.nrows() != d || cov1.nrows() != d {
        return Err(invalid!(
            "KL divergence",
            "dimensions differ (mu0 {d}, mu1 {}, cov0 {}x{}, cov1 {}x{})",
            mu1.len(),
            cov0.nrows(),
            cov0.ncols(),
            cov1.nrows(),
            cov1.ncols()
        ));
    }
    if let Some((i, v)) = mu0.iter().chain(mu1).enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(invalid!("KL divergence", "mean entry {i} = {v} is not finite"));
    }
    let l0 = cholesky(cov0, "KL divergence: cov0")?;
    let l1 = cholesky(cov1, "KL divergence: cov1")?;
    let mut x = l0.clone();
    solve_lower(l1.as_ref(), &mut x);
    let trace: f64 = (0..d).map(|j| (j..d).map(|i| x[(i, j)] * x[(i, j)]).sum::<f64>()).sum();
    let mut delta = Mat::from_fn(d, 1, |i, _| mu1[i] - mu0[i]);
    solve_lower(l1.as_ref(), &mut delta);
    let maha: f64 = (0..d).map(|i| delta[(i, 0)] * delta[(i, 0)]).sum();
    let log_det = |l: &Mat<f64>| (0..d).map(|i| 2.0 * l[(i, i)].ln()).sum::<f64>();
    let kl = 0.5 * (trace + maha - d as f64 + log_det(&l1) - log_det(&l0));
    // KL ≥ 0 exactly; round-off can give −1e-15 for identical Gaussians.
    Ok(kl.max(0.0))
}

/// Draws `μ + U Λ^{1/2} z`, z ~ N(0, I), from the eigen-decomposition `Σ = U Λ Uᵀ` (§H.1, §H.5).
/// Works for singular (positive semi-definite) covariances, where Cholesky fails.
#[derive(Clone, Debug)]
pub struct EigenSampler {
    mean: Vec<f64>,
    /// `U Λ^{1/2}` (eigenvalues clipped at 0).
    factor: Mat<f64>,
}

/// Negative eigenvalues down to `−NEGATIVE_EIGEN_TOLERANCE · λ_max` are round-off and clipped to 0;
/// more negative ones mean the matrix is not a covariance.
pub const NEGATIVE_EIGEN_TOLERANCE: f64 = 1e-9;

impl EigenSampler {
    pub fn new(mean: &[f64], cov: MatRef<'_, f64>) -> Result<Self, PrompError> {
        let n = mean.len();
        if cov.nrows() != n {
            return Err(invalid!(
                "Gaussian sampler",
                "mean has {n} entries, covariance is {}x{}",
                cov.nrows(),
                cov.ncols()
            ));
        }
        if let Some((i, v)) = mean.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(invalid!("Gaussian sampler", "mean entry {i} = {v} is not finite"));
        }
        let (values, u) = sym_eigen(cov, "Gaussian sampler: covariance")?;
        let max = values.iter().fold(0.0f64, |a, &v| a.max(v));
        if let Some(&v) = values.iter().find(|&&v| v < -NEGATIVE_EIGEN_TOLERANCE * max) {
            return Err(invalid!("Gaussian sampler", "covariance has eigenvalue {v:e} < 0 (largest {max:e})"));
        }
        let factor = Mat::from_fn(n, n, |i, j| u[(i, j)] * values[j].max(0.0).sqrt());
        Ok(Self { mean: mean.to_vec(), factor })
    }

    pub fn dim(&self) -> usize {
        self.mean.len()
    }

    pub fn sample(&self, rng: &mut Rng) -> Vec<f64> {
        let n = self.mean.len();
        let z: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
        (0..n).map(|i| self.mean[i] + (0..n).map(|j| self.factor[(i, j)] * z[j]).sum::<f64>()).collect()
    }
}
