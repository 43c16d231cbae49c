//! ProMP of one arm in 3-D (docs/methods.md §H.1): `y_t = Φ_tᵀ w`, `w ~ N(μ_w, Σ_w)`, learned from
//! demonstrations by per-demo least squares and unbiased ML, regularised `Σ_w + δI`.

use super::basis::{normalised_times, Basis};
use super::error::{invalid, PrompError};
use super::gaussian::{check_spd, EigenSampler};
use crate::numerics::linalg::{check_symmetric, sym_eigen, symmetrised};
use crate::numerics::Rng;
use faer::{Mat, MatRef};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Options of [`ProMp::learn`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LearnOptions {
    /// Ridge of the per-demo least squares, relative to tr(BᵀB)/M (see [`Basis::pseudo_inverse`]).
    pub ridge: f64,
    /// δ = `delta_fraction` × (smallest eigenvalue of Σ_w above the tolerance) (§H.1). Default 1e-2.
    pub delta_fraction: f64,
    /// Eigenvalues below `eigen_tolerance` × λ_max count as zero (rank deficiency of K < 3M demos).
    pub eigen_tolerance: f64,
    /// δ used when every eigenvalue is below the tolerance (identical demonstrations), in m².
    pub delta_floor: f64,
}

impl Default for LearnOptions {
    fn default() -> Self {
        Self { ridge: 1e-12, delta_fraction: 1e-2, eigen_tolerance: 1e-10, delta_floor: 1e-12 }
    }
}

/// What [`ProMp::learn`] did: KL values depend strongly on δ (§H.1), so it is reported
/// (and stored in the `skillfmu learn promp` file).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LearnReport {
    pub n_demos: usize,
    /// δ added to the diagonal of the unbiased ML covariance.
    pub delta: f64,
    /// Smallest eigenvalue of the ML covariance above the tolerance (0 when there is none).
    pub smallest_eigenvalue: f64,
    pub largest_eigenvalue: f64,
    /// Number of eigenvalues above the tolerance (at most K − 1).
    pub rank: usize,
    /// RMS of the least-squares residual over every demo sample and coordinate (m).
    pub fit_rms: f64,
}

/// The serialised form of a [`ProMp`] (validated on load: dimensions, finite, symmetric, SPD).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ProMpData {
    pub basis: Basis,
    pub mean: Vec<f64>,
    /// Row-major 3M × 3M, regularised (SPD).
    pub cov: Vec<Vec<f64>>,
}

/// A 3-D ProMP: basis plus the Gaussian over its 3M weights (covariance SPD by construction).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ProMpData", into = "ProMpData")]
pub struct ProMp {
    basis: Basis,
    mean: Vec<f64>,
    cov: Mat<f64>,
}

impl TryFrom<ProMpData> for ProMp {
    type Error = PrompError;
    fn try_from(d: ProMpData) -> Result<Self, PrompError> {
        let n = d.basis.dim();
        d.basis.validate()?;
        if d.cov.len() != n || d.cov.iter().any(|r| r.len() != n) {
            return Err(invalid!("ProMP file", "cov must be {n}x{n} for n_basis = {}", d.basis.n_basis));
        }
        let cov = Mat::from_fn(n, n, |i, j| d.cov[i][j]);
        Self::from_parts(d.basis, d.mean, cov.as_ref())
    }
}

impl From<ProMp> for ProMpData {
    fn from(p: ProMp) -> Self {
        let n = p.dim();
        Self { basis: p.basis, cov: (0..n).map(|i| (0..n).map(|j| p.cov[(i, j)]).collect()).collect(), mean: p.mean }
    }
}

impl ProMp {
    /// Builds a model from a basis, weight mean and SPD weight covariance (symmetrised after the check,
    /// so a JSON round trip that perturbs the last digit keeps it exactly symmetric).
    pub fn from_parts(basis: Basis, mean: Vec<f64>, cov: MatRef<'_, f64>) -> Result<Self, PrompError> {
        basis.validate()?;
        let n = basis.dim();
        if mean.len() != n {
            return Err(invalid!("ProMP", "mean has {} entries, 3 * n_basis = {n} expected", mean.len()));
        }
        if let Some((i, v)) = mean.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(invalid!("ProMP", "mean entry {i} = {v} is not finite"));
        }
        if cov.nrows() != n || cov.ncols() != n {
            return Err(invalid!("ProMP", "covariance is {}x{}, {n}x{n} expected", cov.nrows(), cov.ncols()));
        }
        check_symmetric(cov, "ProMP covariance")?;
        let cov = symmetrised(cov);
        check_spd(cov.as_ref(), "ProMP covariance")?;
        Ok(Self { basis, mean, cov })
    }

    /// §H.1: for every demo (samples at normalised times i/(T_k − 1)) `w_k = B⁺ y_k` per coordinate;
    /// `μ_w = mean(w_k)`, `Σ_w = Σ (w_k − μ)(w_k − μ)ᵀ / (K − 1)` (outer product, §H.1 [correction of
    /// eq. 2.6]), then `Σ_w + δI`.
    pub fn learn(
        basis: Basis,
        demos: &[Vec<[f64; 3]>],
        opts: &LearnOptions,
    ) -> Result<(Self, LearnReport), PrompError> {
        basis.validate()?;
        let k = demos.len();
        if k < 2 {
            return Err(invalid!("ProMP learning", "{k} demonstrations, at least 2 are needed for a covariance"));
        }
        let (m, n) = (basis.n_basis, basis.dim());
        let mut weights = Vec::with_capacity(k);
        let (mut sq, mut count) = (0.0, 0usize);
        for (kd, demo) in demos.iter().enumerate() {
            if demo.len() < m {
                return Err(invalid!(
                    "ProMP learning",
                    "demo {kd} has {} samples, at least n_basis = {m} needed",
                    demo.len()
                ));
            }
            if let Some((t, p)) = demo.iter().enumerate().find(|(_, p)| p.iter().any(|v| !v.is_finite())) {
                return Err(invalid!("ProMP learning", "demo {kd} sample {t} = {p:?} is not finite"));
            }
            let times = normalised_times(demo.len());
            let pinv = basis.pseudo_inverse(&times, opts.ridge)?;
            let mut w = vec![0.0; n];
            for d in 0..3 {
                for i in 0..m {
                    w[d * m + i] = (0..demo.len()).map(|t| pinv[(i, t)] * demo[t][d]).sum();
                }
            }
            let bm = basis.matrix(&times)?;
            for (t, p) in demo.iter().enumerate() {
                for d in 0..3 {
                    let fit: f64 = (0..m).map(|i| bm[(t, i)] * w[d * m + i]).sum();
                    sq += (fit - p[d]).powi(2);
                    count += 1;
                }
            }
            weights.push(w);
        }
        let mean: Vec<f64> = (0..n).map(|i| weights.iter().map(|w| w[i]).sum::<f64>() / k as f64).collect();
        let dev = Mat::from_fn(n, k, |i, j| weights[j][i] - mean[i]);
        let ml = symmetrised((&dev * dev.transpose() * faer::Scale(1.0 / (k - 1) as f64)).as_ref());
        let (values, _) = sym_eigen(ml.as_ref(), "ProMP learning: ML covariance")?;
        let largest = values.last().copied().unwrap_or(0.0).max(0.0);
        let tol = opts.eigen_tolerance * largest;
        let above: Vec<f64> = values.iter().copied().filter(|&v| v > tol && v > 0.0).collect();
        let smallest = above.first().copied().unwrap_or(0.0);
        let delta = if above.is_empty() { opts.delta_floor } else { opts.delta_fraction * smallest };
        if !(delta > 0.0) || !delta.is_finite() {
            return Err(invalid!(
                "ProMP learning",
                "regulariser delta = {delta} must be positive (check delta_fraction, delta_floor)"
            ));
        }
        let mut cov = ml;
        for i in 0..n {
            cov[(i, i)] += delta;
        }
        let report = LearnReport {
            n_demos: k,
            delta,
            smallest_eigenvalue: smallest,
            largest_eigenvalue: largest,
            rank: above.len(),
            fit_rms: (sq / count as f64).sqrt(),
        };
        Ok((Self::from_parts(basis, mean, cov.as_ref())?, report))
    }

    pub fn basis(&self) -> Basis {
        self.basis
    }
    pub fn dim(&self) -> usize {
        self.mean.len()
    }
    pub fn mean_weights(&self) -> &[f64] {
        &self.mean
    }
    pub fn cov_weights(&self) -> MatRef<'_, f64> {
        self.cov.as_ref()
    }

    /// `Φ_tᵀ w` for a weight vector (§H.1).
    pub fn position_of(&self, w: &[f64], s: f64) -> Result<Vector3<f64>, PrompError> {
        if w.len() != self.dim() {
            return Err(invalid!("ProMP", "weight vector has {} entries, {} expected", w.len(), self.dim()));
        }
        let b = self.basis.values(s)?;
        let m = self.basis.n_basis;
        Ok(Vector3::from_fn(|d, _| (0..m).map(|i| b[i] * w[d * m + i]).sum()))
    }

    /// Mean position `Φ_tᵀ μ_w` at normalised time s.
    pub fn mean_at(&self, s: f64) -> Result<Vector3<f64>, PrompError> {
        self.position_of(&self.mean, s)
    }

    /// Position covariance `Φ_tᵀ Σ_w Φ_t` at s: block (d, d') is `bᵀ Σ_{dd'} b`.
    pub fn cov_at(&self, s: f64) -> Result<Matrix3<f64>, PrompError> {
        let b = self.basis.values(s)?;
        let m = self.basis.n_basis;
        Ok(Matrix3::from_fn(|d, e| {
            (0..m).map(|i| b[i] * (0..m).map(|j| self.cov[(d * m + i, e * m + j)] * b[j]).sum::<f64>()).sum()
        }))
    }

    /// Mean trajectory at `n` evenly spaced normalised times.
    pub fn mean_trajectory(&self, n: usize) -> Result<Vec<[f64; 3]>, PrompError> {
        normalised_times(n).iter().map(|&s| self.mean_at(s).map(|p| [p.x, p.y, p.z])).collect()
    }

    /// `count` weight vectors sampled through the eigen-decomposition of Σ_w (§H.1, §H.5).
    pub fn sample_weights(&self, rng: &mut Rng, count: usize) -> Result<Vec<Vec<f64>>, PrompError> {
        let sampler = EigenSampler::new(&self.mean, self.cov.as_ref())?;
        Ok((0..count).map(|_| sampler.sample(rng)).collect())
    }
}
