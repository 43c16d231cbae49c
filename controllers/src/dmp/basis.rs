//! Gaussian basis functions in the phase (docs/methods.md §A.3) and the RBF forcing term
//! `f(x) = x Σψᵢwᵢ / Σψᵢ` learned by locally weighted regression (§A.4) or, optionally, by ridge
//! least squares on the normalised basis (§A.4 allows both).

use super::forcing::{Forcing, ForcingData};
use crate::dmp::error::invalid;
use crate::dmp::error::DmpError;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Basis functions whose exponent exceeds the smallest one by more than this are skipped: their
/// weight relative to the nearest one is below e^−60 ≈ 1e-26 (and skipping avoids 0/0 far outside).
const SKIP_EXPONENT: f64 = 60.0;

/// N Gaussians `ψᵢ(x) = exp(−hᵢ (x − cᵢ)²)` with `cᵢ = exp(−α_x (i−1)/(N−1))` (evenly spaced in
/// time), `hᵢ = overlap / (cᵢ₊₁ − cᵢ)²` and `h_N = h_{N−1}` (docs/methods.md §A.3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RbfBasis {
    pub centres: Vec<f64>,
    pub widths: Vec<f64>,
}

impl RbfBasis {
    /// `overlap` scales the widths hᵢ (default 1; larger = narrower). Needs n ≥ 2.
    pub fn new(n: usize, alpha_x: f64, overlap: f64) -> Result<Self, DmpError> {
        if n < 2 {
            return Err(invalid!("RBF basis", "{n} basis functions, at least 2 are needed"));
        }
        if !(alpha_x > 0.0) || !(overlap > 0.0) || !alpha_x.is_finite() || !overlap.is_finite() {
            return Err(invalid!("RBF basis", "alpha_x = {alpha_x} and overlap = {overlap} must be finite and > 0"));
        }
        let centres: Vec<f64> = (0..n).map(|i| (-alpha_x * i as f64 / (n - 1) as f64).exp()).collect();
        let mut widths: Vec<f64> = centres.windows(2).map(|c| overlap / (c[1] - c[0]).powi(2)).collect();
        widths.push(widths[n - 2]);
        Ok(Self { centres, widths })
    }
    pub fn len(&self) -> usize {
        self.centres.len()
    }
    pub fn is_empty(&self) -> bool {
        self.centres.is_empty()
    }
    pub fn check(&self) -> Result<(), DmpError> {
        if self.centres.len() < 2 || self.widths.len() != self.centres.len() {
            return Err(invalid!(
                "RBF basis",
                "{} centres and {} widths (need equal, ≥ 2)",
                self.centres.len(),
                self.widths.len()
            ));
        }
        if self.centres.iter().chain(&self.widths).any(|v| !v.is_finite()) || self.widths.iter().any(|h| !(*h > 0.0)) {
            return Err(invalid!("RBF basis", "centres must be finite and widths finite and > 0"));
        }
        Ok(())
    }
    /// Raw ψᵢ(x) (may underflow to 0 far from cᵢ).
    pub fn psi(&self, i: usize, x: f64) -> f64 {
        (-self.widths[i] * (x - self.centres[i]).powi(2)).exp()
    }
    fn min_exponent(&self, x: f64) -> f64 {
        self.centres.iter().zip(&self.widths).map(|(c, h)| h * (x - c) * (x - c)).fold(f64::INFINITY, f64::min)
    }
    /// Calls `visit(i, ψᵢ(x)/ψ_max)` for every basis function that matters and returns Σ of those
    /// values (≥ 1). Normalising by the largest ψ makes `Σψw/Σψ` immune to underflow.
    #[inline]
    pub fn for_each_scaled(&self, x: f64, mut visit: impl FnMut(usize, f64)) -> f64 {
        let e_min = self.min_exponent(x);
        let mut sum = 0.0;
        for (i, (c, h)) in self.centres.iter().zip(&self.widths).enumerate() {
            let a = h * (x - c) * (x - c) - e_min;
            if a < SKIP_EXPONENT {
                let p = (-a).exp();
                sum += p;
                visit(i, p);
            }
        }
        sum
    }
    /// `Σ ψᵢ(x) wᵢ / Σ ψᵢ(x)` (the normalised form without the factor x, e.g. ν(x) of §D.1).
    pub fn weighted_mean(&self, x: f64, w: &[f64]) -> f64 {
        let mut acc = 0.0;
        let sum = self.for_each_scaled(x, |i, p| acc += p * w[i]);
        acc / sum
    }
    /// Normalised activations `ψᵢ/Σψ` into `out` (`out.len() == len()`).
    pub fn normalized(&self, x: f64, out: &mut [f64]) {
        out.iter_mut().for_each(|o| *o = 0.0);
        let sum = self.for_each_scaled(x, |i, p| out[i] = p);
        out.iter_mut().for_each(|o| *o /= sum);
    }
}

/// How [`RbfForcing::fit`] computes the weights (docs/methods.md §A.4).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum RbfFit {
    /// Locally weighted regression `wᵢ = Σ ψᵢ x f / Σ ψᵢ x²` (seed 002; the default).
    Lwr,
    /// Least squares on the normalised basis, `min ‖Φw − f‖² + λ‖w‖²` with
    /// λ = `ridge` · trace(ΦᵀΦ)/N (Cholesky; a tiny ridge keeps empty basis functions at 0).
    LeastSquares { ridge: f64 },
    /// [`RbfFit::LeastSquares`] with the value at x = 1 fitted exactly, `f(1) = f_target(1)` (the
    /// mean target of the samples at phase 1): a demonstration that starts at rest is reproduced
    /// without a start-up acceleration step (docs/methods.md §A.4).
    PinnedLeastSquares { ridge: f64 },
}

/// The ridge solution `w = (AᵀA + λI)⁻¹ b` for every right-hand side `rhs[d]`, λ = max(ridge, 1e-12) ·
/// tr(AᵀA)/N, and with `pin = Some((c, v))` the one subject to `cᵀw = v[d]` (Lagrange multiplier:
/// `w = w_u + M⁻¹c (v − cᵀw_u)/(cᵀM⁻¹c)`, M = AᵀA + λI; docs/methods.md §A.4).
pub(crate) fn ridge_solve(
    ata: &DMatrix<f64>,
    rhs: &[DVector<f64>],
    ridge: f64,
    pin: Option<(&[f64], &[f64])>,
) -> Result<Vec<Vec<f64>>, DmpError> {
    if !(ridge >= 0.0 && ridge.is_finite()) {
        return Err(invalid!("RBF least squares", "ridge = {ridge} must be finite and ≥ 0"));
    }
    let n = ata.nrows();
    let mut m = ata.clone();
    let lambda = ridge.max(1e-12) * ata.trace() / n as f64;
    for i in 0..n {
        m[(i, i)] += lambda;
    }
    let chol = m.cholesky().ok_or(invalid!("RBF least squares", "the normal equations are not positive definite"))?;
    let pinned = pin.map(|(c, v)| {
        let c = DVector::from_column_slice(c);
        let mc = chol.solve(&c);
        let cmc = c.dot(&mc);
        (c, mc, cmc, v)
    });
    Ok(rhs
        .iter()
        .enumerate()
        .map(|(d, b)| {
            let mut w = chol.solve(b);
            if let Some((c, mc, cmc, v)) = &pinned {
                w += mc * ((v[d] - c.dot(&w)) / cmc);
            }
            w.iter().copied().collect()
        })
        .collect())
}

/// The RBF forcing term `f_d(x) = x Σψᵢ w_{d,i} / Σψᵢ` of every dimension d (docs/methods.md §A.3).
/// `weights[d][i]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RbfForcing {
    pub basis: RbfBasis,
    pub weights: Vec<Vec<f64>>,
}

impl RbfForcing {
    /// f = 0 in `dims` dimensions.
    pub fn zeros(basis: RbfBasis, dims: usize) -> Self {
        let n = basis.len();
        Self { basis, weights: vec![vec![0.0; n]; dims] }
    }

    /// Shapes and finiteness (use after deserialising a model file).
    pub fn check(&self) -> Result<(), DmpError> {
        self.basis.check()?;
        for (d, w) in self.weights.iter().enumerate() {
            if w.len() != self.basis.len() {
                return Err(invalid!(
                    "RBF forcing",
                    "dimension {d} has {} weights for {} basis functions",
                    w.len(),
                    self.basis.len()
                ));
            }
            if let Some(i) = w.iter().position(|v| !v.is_finite()) {
                return Err(invalid!("RBF forcing", "weight[{d}][{i}] = {} is not finite", w[i]));
            }
        }
        Ok(())
    }

    /// Fits the weights to `data` (docs/methods.md §A.4).
    pub fn fit(basis: RbfBasis, data: &ForcingData, method: RbfFit) -> Result<Self, DmpError> {
        basis.check()?;
        data.check()?;
        let n = basis.len();
        let weights = match method {
            RbfFit::Lwr => data
                .target
                .iter()
                .map(|f| {
                    (0..n)
                        .map(|i| {
                            let (mut num, mut den) = (0.0, 0.0);
                            for (x, f) in data.phase.iter().zip(f) {
                                let p = basis.psi(i, *x);
                                num += p * x * f;
                                den += p * x * x;
                            }
                            // No sample near this centre (a demonstration shorter than τ): no force.
                            if den > 1e-300 {
                                num / den
                            } else {
                                0.0
                            }
                        })
                        .collect()
                })
                .collect(),
            RbfFit::LeastSquares { ridge } | RbfFit::PinnedLeastSquares { ridge } => {
                let m = data.phase.len();
                let mut a = DMatrix::zeros(m, n);
                let mut row = vec![0.0; n];
                for (k, x) in data.phase.iter().enumerate() {
                    basis.normalized(*x, &mut row);
                    for i in 0..n {
                        a[(k, i)] = x * row[i];
                    }
                }
                let rhs: Vec<DVector<f64>> =
                    data.target.iter().map(|f| a.transpose() * DVector::from_column_slice(f)).collect();
                let pin = match method {
                    RbfFit::PinnedLeastSquares { .. } => Some(pin_at_one(&basis, data)?),
                    _ => None,
                };
                ridge_solve(&(a.transpose() * &a), &rhs, ridge, pin.as_ref().map(|(c, v)| (&c[..], &v[..])))?
            }
        };
        let out = Self { basis, weights };
        out.check()?;
        Ok(out)
    }
}

/// The basis row at x = 1 (`x ψᵢ/Σψ`) and, per dimension, the mean target of the samples at phase 1.
fn pin_at_one(basis: &RbfBasis, data: &ForcingData) -> Result<(Vec<f64>, Vec<f64>), DmpError> {
    let at_one: Vec<usize> = (0..data.phase.len()).filter(|&k| data.phase[k] == 1.0).collect();
    if at_one.is_empty() {
        return Err(invalid!("RBF least squares", "no sample at phase 1 to pin the forcing term's start to"));
    }
    let mut c = vec![0.0; basis.len()];
    basis.normalized(1.0, &mut c);
    let v = data.target.iter().map(|f| at_one.iter().map(|&k| f[k]).sum::<f64>() / at_one.len() as f64).collect();
    Ok((c, v))
}

impl Forcing for RbfForcing {
    fn dims(&self) -> usize {
        self.weights.len()
    }
    fn eval(&self, x: f64, out: &mut [f64]) {
        debug_assert_eq!(out.len(), self.weights.len());
        out.iter_mut().for_each(|o| *o = 0.0);
        let w = &self.weights;
        let sum = self.basis.for_each_scaled(x, |i, p| {
            for (o, wd) in out.iter_mut().zip(w) {
                *o += p * wd[i];
            }
        });
        let k = x / sum;
        out.iter_mut().for_each(|o| *o *= k);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dmp::canonical::default_alpha_x;

    #[test]
    fn basis_follows_a3() {
        let b = RbfBasis::new(5, default_alpha_x(), 1.0).unwrap();
        assert!((b.centres[0] - 1.0).abs() < 1e-15 && (b.centres[4] - 0.01).abs() < 1e-15);
        assert!((b.widths[0] - 1.0 / (b.centres[1] - 1.0).powi(2)).abs() < 1e-9);
        assert_eq!(b.widths[4], b.widths[3]);
        assert!(RbfBasis::new(1, 1.0, 1.0).is_err());
        // Many narrow basis functions: the normalised form stays finite where raw ψ underflow.
        let b = RbfBasis::new(400, default_alpha_x(), 1.0).unwrap();
        assert_eq!(b.psi(399, 0.0), 0.0);
        let f = RbfForcing { weights: vec![(0..400).map(|i| i as f64).collect()], basis: b };
        let mut out = [0.0];
        for x in [0.0, 1e-300, 0.005, 0.5, 1.0, 1.5] {
            f.eval(x, &mut out);
            assert!(out[0].is_finite(), "x {x}: {}", out[0]);
        }
    }

    #[test]
    fn fits_a_smooth_target_and_round_trips_through_json() {
        let ax = default_alpha_x();
        let phase: Vec<f64> = (0..=1000).map(|k| (-ax * k as f64 / 1000.0).exp()).collect();
        // Smooth in time s = −ln(x)/α_x ∈ [0, 1] (where the basis is evenly spaced). Measured RMS/amplitude
        // with 30 Gaussians: LWR 2.4e-2 (its smoothing bias), least squares 1.2e-3.
        let target = vec![
            phase.iter().map(|x| 50.0 * (2.0 * std::f64::consts::PI * x.ln() / -ax).sin()).collect::<Vec<_>>(),
            phase.iter().map(|x| -20.0 * x * x).collect(),
        ];
        let data = ForcingData { phase: phase.clone(), target };
        for (method, tol) in [(RbfFit::Lwr, 0.06), (RbfFit::LeastSquares { ridge: 1e-12 }, 4e-3)] {
            let f = RbfForcing::fit(RbfBasis::new(30, ax, 1.0).unwrap(), &data, method).unwrap();
            let mut out = [0.0; 2];
            let mut sq = 0.0;
            for (k, x) in phase.iter().enumerate() {
                f.eval(*x, &mut out);
                sq += ((out[0] - data.target[0][k]) / 50.0).powi(2) + ((out[1] - data.target[1][k]) / 20.0).powi(2);
            }
            let rms = (sq / (2.0 * phase.len() as f64)).sqrt();
            eprintln!("{method:?}: RMS error / amplitude {rms:.2e}");
            assert!(rms < tol, "{method:?}: RMS relative error {rms}");
            let json = serde_json::to_string(&f).unwrap();
            let back: RbfForcing = serde_json::from_str(&json).unwrap();
            back.check().unwrap();
            assert_eq!(back, f);
        }
    }
}
