//! Relative Entropy Policy Search (docs/methods.md §H.5, thesis §5.1 Algorithm 4).
//!
//! Dual `g(η) = η ε + η ln((1/K) Σ_k exp((R_k − R_max)/η))` (the thesis omits η ε; the constant
//! R_max is left out, it would cost precision at |R| ~ 1e12), minimised over ln η by Brent's method.
//! Returns are scaled by their spread s = R_max − R_min first: with r_k = (R_k − R_max)/s ∈ [−1, 0]
//! and η = s η', `g(η)/s = η' ε + η' ln mean exp(r_k/η')`, so the search interval of η' is the same
//! for returns of any magnitude; Σ exp(r_k/η') ∈ [1, K] never overflows or underflows to 0.
//! `g'(η) = ε − KL_sample(η)`, so the minimiser is where the sample KL equals ε (if attainable).
//! Weights `d_k = exp(r_k/η')` (max 1); the sample KL is `Σ p_k ln(K p_k)`, p = d/Σd.

use super::error::{invalid, PrompError};
use crate::numerics::brent::minimise_bounded;
use faer::Mat;

/// Search interval of η' = η / (R_max − R_min). At η' = 1e8 the sample KL is ≤ 1e-16, at 1e-8 the
/// weight of any return more than 1e-6 × spread below the best is below e^-100: every reachable ε
/// lies inside.
pub const ETA_RELATIVE_BOUNDS: (f64, f64) = (1e-8, 1e8);

/// Result of the REPS weighting of one batch.
#[derive(Clone, Debug, PartialEq)]
pub struct RepsWeights {
    /// d_k = exp((R_k − R_max)/η), the best sample has weight 1.
    pub weights: Vec<f64>,
    /// η*; +∞ when all returns are equal (uniform weights).
    pub eta: f64,
    /// KL(p ‖ uniform) of the normalised weights (should be ≈ ε).
    pub sample_kl: f64,
    /// False when ε is not attainable (KL at the smallest η is still below ε, e.g. a single best
    /// sample and ε ≥ ln K); η is then the lower bound.
    pub solved: bool,
}

fn check_returns(returns: &[f64]) -> Result<(), PrompError> {
    if returns.len() < 2 {
        return Err(invalid!("REPS", "{} returns, at least 2 are needed", returns.len()));
    }
    if let Some((k, r)) = returns.iter().enumerate().find(|(_, r)| !r.is_finite()) {
        return Err(invalid!("REPS", "return {k} = {r} is not finite (NaN and ±inf returns are refused)"));
    }
    Ok(())
}

/// `(sample KL, weights)` for normalised returns r and η'.
fn kl_and_weights(r: &[f64], eta: f64) -> (f64, Vec<f64>) {
    let d: Vec<f64> = r.iter().map(|&x| (x / eta).exp()).collect();
    let sum: f64 = d.iter().sum();
    let k = r.len() as f64;
    let kl = d.iter().filter(|&&v| v > 0.0).map(|&v| (v / sum) * (k * v / sum).ln()).sum::<f64>();
    (kl.max(0.0), d)
}

/// Solves the dual for the bound ε > 0 and returns the sample weights (§H.5).
pub fn reps_weights(returns: &[f64], epsilon: f64) -> Result<RepsWeights, PrompError> {
    check_returns(returns)?;
    if !(epsilon > 0.0) || !epsilon.is_finite() {
        return Err(invalid!("REPS", "epsilon = {epsilon} must be positive and finite"));
    }
    let max = returns.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = returns.iter().copied().fold(f64::INFINITY, f64::min);
    // Halves, exact in binary, so the spread of any two finite doubles (1e308 − (−1e308)) stays finite.
    let half_spread = 0.5 * max - 0.5 * min;
    if half_spread == 0.0 {
        return Ok(RepsWeights { weights: vec![1.0; returns.len()], eta: f64::INFINITY, sample_kl: 0.0, solved: true });
    }
    let r: Vec<f64> = returns.iter().map(|&x| (0.5 * x - 0.5 * max) / half_spread).collect();
    let k = r.len() as f64;
    let dual = |log_eta: f64| {
        let eta = log_eta.exp();
        let mean = r.iter().map(|&x| (x / eta).exp()).sum::<f64>() / k;
        eta * epsilon + eta * mean.ln()
    };
    let (lo, hi) = (ETA_RELATIVE_BOUNDS.0.ln(), ETA_RELATIVE_BOUNDS.1.ln());
    let (kl_lo, _) = kl_and_weights(&r, ETA_RELATIVE_BOUNDS.0);
    let (log_eta, solved) =
        if kl_lo <= epsilon { (lo, false) } else { (minimise_bounded(dual, lo, hi, 1e-12, 500).0, true) };
    let eta = log_eta.exp();
    let (sample_kl, weights) = kl_and_weights(&r, eta);
    Ok(RepsWeights { weights, eta: 2.0 * eta * half_spread, sample_kl, solved })
}

/// Normalised weighted ML update (§H.5 [correction]): `μ = Σ d_k w_k / Σ d_k`,
/// `Σ = Σ d_k (w_k − μ)(w_k − μ)ᵀ / Σ d_k + diag(reg)` (reg = λ·0.99ⁱ per coordinate, over the
/// whole parameter vector).
pub fn weighted_update(samples: &[Vec<f64>], weights: &[f64], reg: &[f64]) -> Result<(Vec<f64>, Mat<f64>), PrompError> {
    let n = reg.len();
    if samples.len() != weights.len() || samples.is_empty() {
        return Err(invalid!("REPS update", "{} samples and {} weights", samples.len(), weights.len()));
    }
    if let Some((k, s)) = samples.iter().enumerate().find(|(_, s)| s.len() != n || s.iter().any(|v| !v.is_finite())) {
        return Err(invalid!("REPS update", "sample {k} has {} entries ({n} expected) or a non-finite entry", s.len()));
    }
    if weights.iter().any(|&d| !(d >= 0.0) || !d.is_finite()) || reg.iter().any(|&l| !(l >= 0.0) || !l.is_finite()) {
        return Err(invalid!("REPS update", "weights and regulariser must be finite and >= 0"));
    }
    let total: f64 = weights.iter().sum();
    if !(total > 0.0) {
        return Err(invalid!("REPS update", "weights sum to {total}"));
    }
    let mean: Vec<f64> =
        (0..n).map(|i| samples.iter().zip(weights).map(|(s, d)| d * s[i]).sum::<f64>() / total).collect();
    let dev = Mat::from_fn(n, samples.len(), |i, k| (weights[k] / total).sqrt() * (samples[k][i] - mean[i]));
    let mut cov = crate::numerics::linalg::symmetrised((&dev * dev.transpose()).as_ref());
    for (i, l) in reg.iter().enumerate() {
        cov[(i, i)] += l;
    }
    Ok((mean, cov))
}
