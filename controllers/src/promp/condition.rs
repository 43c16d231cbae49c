//! Conditioning a ProMP on a via-point (docs/methods.md §H.1; standard Gaussian conditioning of
//! `w ~ N(μ, Σ)` on the observation `y* = Φ_tᵀ w + v`, `v ~ N(0, Σ_y)`).
//!
//! `S = Σ_y + Φᵀ Σ Φ`, `K = Σ Φ S⁻¹`, `μ' = μ + K (y* − Φᵀ μ)`, and the covariance in **Joseph form**
//! `Σ' = (I − KΦᵀ) Σ (I − KΦᵀ)ᵀ + K Σ_y Kᵀ`: a sum of a congruence of an SPD matrix and a PSD term,
//! so it stays symmetric positive (semi-)definite under round-off, where `Σ − KΦᵀΣ` can lose
//! definiteness when Σ_y ≪ ΦᵀΣΦ. The result is symmetrised and checked SPD (Cholesky).

use super::error::{invalid, PrompError};
use super::model::ProMp;
use faer::Mat;
use nalgebra::{Matrix3, Vector3};

impl ProMp {
    /// The ProMP conditioned on passing through `y` at normalised time `s` with SPD noise `sigma_y`.
    pub fn condition(&self, s: f64, y: Vector3<f64>, sigma_y: Matrix3<f64>) -> Result<ProMp, PrompError> {
        if y.iter().any(|v| !v.is_finite()) {
            return Err(invalid!("ProMP conditioning", "via-point {y:?} is not finite"));
        }
        if sigma_y.iter().any(|v| !v.is_finite())
            || (sigma_y - sigma_y.transpose()).abs().max() > 1e-12 * sigma_y.abs().max()
        {
            return Err(invalid!("ProMP conditioning", "via-point noise {sigma_y:?} must be finite and symmetric"));
        }
        if sigma_y.cholesky().is_none() {
            return Err(invalid!("ProMP conditioning", "via-point noise {sigma_y:?} is not positive definite"));
        }
        let basis = self.basis();
        let (m, n) = (basis.n_basis, self.dim());
        let b = basis.values(s)?;
        let cov = self.cov_weights();
        // Φ (n × 3): column d holds b in rows d·M..(d+1)·M.
        let phi = Mat::from_fn(n, 3, |r, d| if r / m == d { b[r % m] } else { 0.0 });
        let sphi = cov * &phi; // Σ Φ, n × 3
        let s_mat = sigma_y + Matrix3::from_fn(|i, j| (0..n).map(|r| phi[(r, i)] * sphi[(r, j)]).sum());
        let s_chol = s_mat.cholesky().ok_or_else(|| {
            invalid!("ProMP conditioning", "innovation covariance {s_mat:?} is not positive definite")
        })?;
        // K = Σ Φ S⁻¹ row by row: Kᵣ = S⁻¹ (ΣΦ)ᵣᵀ (S symmetric), by the 3×3 Cholesky solve.
        let mut k = Mat::zeros(n, 3);
        for r in 0..n {
            let x = s_chol.solve(&Vector3::new(sphi[(r, 0)], sphi[(r, 1)], sphi[(r, 2)]));
            for d in 0..3 {
                k[(r, d)] = x[d];
            }
        }
        let innovation = y - self.mean_at(s)?;
        let mean: Vec<f64> =
            (0..n).map(|r| self.mean_weights()[r] + (0..3).map(|d| k[(r, d)] * innovation[d]).sum::<f64>()).collect();
        let mut ikp = Mat::from_fn(n, n, |i, j| if i == j { 1.0 } else { 0.0 });
        ikp -= &k * phi.transpose();
        let sy = Mat::from_fn(3, 3, |i, j| sigma_y[(i, j)]);
        let joseph = &ikp * cov * ikp.transpose() + &k * &sy * k.transpose();
        let joseph = crate::numerics::linalg::symmetrised(joseph.as_ref());
        ProMp::from_parts(basis, mean, joseph.as_ref()).map_err(|e| e.context(format!("ProMP conditioning at s = {s}")))
    }
}
