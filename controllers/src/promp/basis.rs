//! Normalised Gaussian basis in normalised time for a 3-D ProMP (docs/methods.md §H.1):
//! `bᵢ(s) = gᵢ(s) / Σⱼ gⱼ(s)`, `gᵢ(s) = exp(−(s − cᵢ)² / (2h²))`, centres `cᵢ = i/(M−1)` on s ∈ [0, 1].
//! Normalised (Σ bᵢ = 1) **[choice §H.1]** so a constant offset — what a reflection adds — is exactly
//! representable. The block basis is `Φ_tᵀ = I₃ ⊗ b(s_t)ᵀ`, weights ordered `w = [w_x; w_y; w_z]`,
//! so `w[d·M + i]` multiplies `bᵢ` in coordinate d.

use super::error::{invalid, PrompError};
use faer::Mat;
use serde::{Deserialize, Serialize};

use crate::numerics::linalg::cholesky;

/// M normalised Gaussians of width h (standard deviation, in normalised time).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Basis {
    pub n_basis: usize,
    pub width: f64,
}

impl Basis {
    pub fn new(n_basis: usize, width: f64) -> Result<Self, PrompError> {
        let b = Self { n_basis, width };
        b.validate()?;
        Ok(b)
    }

    /// Width equal to the centre spacing 1/(M−1): neighbouring Gaussians overlap enough for a smooth
    /// partition of unity while the Gram matrix stays well conditioned (cond ≈ 1e3 for M = 10).
    pub fn with_default_width(n_basis: usize) -> Result<Self, PrompError> {
        if n_basis < 2 {
            return Err(invalid!("ProMP basis", "n_basis = {n_basis}, at least 2 are needed"));
        }
        Self::new(n_basis, 1.0 / (n_basis - 1) as f64)
    }

    pub fn validate(&self) -> Result<(), PrompError> {
        if self.n_basis < 2 {
            return Err(invalid!("ProMP basis", "n_basis = {}, at least 2 are needed", self.n_basis));
        }
        if !(self.width > 0.0) || !self.width.is_finite() {
            return Err(invalid!("ProMP basis", "width = {} must be positive and finite", self.width));
        }
        Ok(())
    }

    /// Dimension of the weight vector, 3M.
    pub fn dim(&self) -> usize {
        3 * self.n_basis
    }

    /// `b(s)` into `out` (length M). Exponents are shifted by their maximum before `exp`, so the
    /// normalisation never divides 0 by 0, even far outside [0, 1].
    pub fn values_into(&self, s: f64, out: &mut [f64]) {
        let m = self.n_basis;
        let inv = 1.0 / (2.0 * self.width * self.width);
        let c = |i: usize| i as f64 / (m - 1) as f64;
        let max = (0..m).map(|i| -(s - c(i)).powi(2) * inv).fold(f64::NEG_INFINITY, f64::max);
        let mut sum = 0.0;
        for (i, o) in out.iter_mut().enumerate().take(m) {
            *o = (-(s - c(i)).powi(2) * inv - max).exp();
            sum += *o;
        }
        for o in out.iter_mut().take(m) {
            *o /= sum;
        }
    }

    /// `b(s)`, `b'(s)` and `b''(s)` into slices of length M (for velocities and accelerations of
    /// `Φ_tᵀ w`, §H.1, in normalised time). With `gᵢ' = −(s − cᵢ)/h² gᵢ`,
    /// `gᵢ'' = ((s − cᵢ)²/h⁴ − 1/h²) gᵢ`, `G = Σ gⱼ`: `b = g/G`, `b' = (g' − b G')/G`,
    /// `b'' = (g'' − 2 b' G' − b G'')/G`. Every term is a ratio to G, so the same exponent shift as
    /// [`Basis::values_into`] keeps it finite. Allocation-free (the FMU calls it in fmi2DoStep).
    pub fn derivatives_into(&self, s: f64, b: &mut [f64], db: &mut [f64], ddb: &mut [f64]) {
        let m = self.n_basis;
        let h2 = self.width * self.width;
        let inv = 1.0 / (2.0 * h2);
        let c = |i: usize| i as f64 / (m - 1) as f64;
        let max = (0..m).map(|i| -(s - c(i)).powi(2) * inv).fold(f64::NEG_INFINITY, f64::max);
        let (mut g0, mut g1, mut g2) = (0.0, 0.0, 0.0);
        for i in 0..m {
            let e = s - c(i);
            let g = (-e * e * inv - max).exp();
            b[i] = g;
            db[i] = -e / h2 * g;
            ddb[i] = (e * e / (h2 * h2) - 1.0 / h2) * g;
            g0 += g;
            g1 += db[i];
            g2 += ddb[i];
        }
        for i in 0..m {
            b[i] /= g0;
            db[i] = (db[i] - b[i] * g1) / g0;
            ddb[i] = (ddb[i] - 2.0 * db[i] * g1 - b[i] * g2) / g0;
        }
    }

    pub fn values(&self, s: f64) -> Result<Vec<f64>, PrompError> {
        if !s.is_finite() {
            return Err(invalid!("ProMP basis", "normalised time s = {s} is not finite"));
        }
        let mut v = vec![0.0; self.n_basis];
        self.values_into(s, &mut v);
        Ok(v)
    }

    /// The T×M matrix B with `B[t][i] = bᵢ(s_t)`; the stacked basis of §H.3 is `A = B ⊗ I₃` up to the
    /// ordering of rows and columns, which every user of B exploits instead of forming A.
    pub fn matrix(&self, times: &[f64]) -> Result<Mat<f64>, PrompError> {
        let mut b = Mat::zeros(times.len(), self.n_basis);
        let mut row = vec![0.0; self.n_basis];
        for (t, &s) in times.iter().enumerate() {
            if !s.is_finite() {
                return Err(invalid!("ProMP basis", "normalised time s[{t}] = {s} is not finite"));
            }
            self.values_into(s, &mut row);
            for (i, &v) in row.iter().enumerate() {
                b[(t, i)] = v;
            }
        }
        Ok(b)
    }

    /// The regularised pseudo-inverse `B⁺ = (BᵀB + λI)⁻¹Bᵀ` (M×T), `λ = ridge · tr(BᵀB)/M`
    /// (§H.1 "least squares (pseudo-inverse)"; the ridge only guards against T < M or clustered
    /// samples, the default 1e-12 leaves well-posed fits unchanged to ~1e-9 relative). It maps a
    /// sampled coordinate to its weights and — as `A⁺` — the symmetric trajectory to weights (§H.3).
    pub fn pseudo_inverse(&self, times: &[f64], ridge: f64) -> Result<Mat<f64>, PrompError> {
        if !(ridge >= 0.0) || !ridge.is_finite() {
            return Err(invalid!("ProMP basis", "ridge = {ridge} must be finite and >= 0"));
        }
        if times.len() < 2 {
            return Err(invalid!("ProMP basis", "{} time samples, at least 2 are needed", times.len()));
        }
        let b = self.matrix(times)?;
        let mut gram = b.transpose() * &b;
        let m = self.n_basis;
        let lambda = ridge * (0..m).map(|i| gram[(i, i)]).sum::<f64>() / m as f64;
        for i in 0..m {
            gram[(i, i)] += lambda;
        }
        let l = cholesky(gram.as_ref(), "ProMP basis: Gram matrix BᵀB + λI (too few distinct time samples?)")?;
        let mut x = b.transpose().to_owned();
        crate::numerics::linalg::solve_lower(l.as_ref(), &mut x);
        faer::linalg::triangular_solve::solve_upper_triangular_in_place(l.transpose(), x.as_mut(), faer::Par::Seq);
        Ok(x)
    }
}

/// `n` evenly spaced normalised times `i/(n−1)` on [0, 1].
pub fn normalised_times(n: usize) -> Vec<f64> {
    if n == 1 {
        return vec![0.0];
    }
    (0..n).map(|i| i as f64 / (n - 1) as f64).collect()
}
