//! Shared math of the movement primitives: unit quaternions with the conventions of
//! docs/methods.md (top section) and finite differences of sampled demonstrations (§A.4).

pub mod quaternion;

pub use quaternion::Quat;

/// Why a sampled demonstration was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MathError {
    #[error("demonstration: {len} samples, at least {min_len} are needed")]
    TooFewSamples { len: usize, min_len: usize },
    #[error("demonstration: t[{k}] = {value} is not finite")]
    TimeNotFinite { k: usize, value: f64 },
    #[error("demonstration: time is not strictly increasing at sample {k} (t = {t} after {previous})")]
    TimeNotIncreasing { k: usize, t: f64, previous: f64 },
    #[error("orientation demonstration: {quaternions} quaternions for {times} times")]
    QuaternionCount { quaternions: usize, times: usize },
}

/// The FMU and CLI boundary (and the not yet typed DMP callers) take the message.
impl From<MathError> for String {
    fn from(e: MathError) -> String {
        e.to_string()
    }
}

/// Checks that `t` has at least `min_len` samples, all finite and strictly increasing.
pub fn check_times(t: &[f64], min_len: usize) -> Result<(), MathError> {
    if t.len() < min_len {
        return Err(MathError::TooFewSamples { len: t.len(), min_len });
    }
    if let Some(k) = t.iter().position(|v| !v.is_finite()) {
        return Err(MathError::TimeNotFinite { k, value: t[k] });
    }
    if let Some(k) = t.windows(2).position(|w| !(w[1] > w[0])) {
        return Err(MathError::TimeNotIncreasing { k: k + 1, t: t[k + 1], previous: t[k] });
    }
    Ok(())
}

/// dy/dt by central differences, second order on any grid (the three-point formula for unequal
/// spacing), with second-order one-sided formulas at both ends. Needs `t.len() >= 3`.
pub fn gradient(t: &[f64], y: &[f64]) -> Vec<f64> {
    let n = t.len();
    assert!(n >= 3 && y.len() == n, "gradient: need ≥ 3 samples of equal length");
    let mut d = vec![0.0; n];
    for k in 1..n - 1 {
        let (h1, h2) = (t[k] - t[k - 1], t[k + 1] - t[k]);
        d[k] = (h1 * h1 * y[k + 1] - h2 * h2 * y[k - 1] + (h2 * h2 - h1 * h1) * y[k]) / (h1 * h2 * (h1 + h2));
    }
    d[0] = edge_start(t[1] - t[0], t[2] - t[1], y[0], y[1], y[2]);
    d[n - 1] = edge_end(t[n - 2] - t[n - 3], t[n - 1] - t[n - 2], y[n - 3], y[n - 2], y[n - 1]);
    d
}

/// Derivative at the first of three points (spacings h1, h2) of the quadratic through them.
pub(crate) fn edge_start(h1: f64, h2: f64, y0: f64, y1: f64, y2: f64) -> f64 {
    -(2.0 * h1 + h2) / (h1 * (h1 + h2)) * y0 + (h1 + h2) / (h1 * h2) * y1 - h1 / (h2 * (h1 + h2)) * y2
}

/// Derivative at the last of three points (spacings h1, h2) of the quadratic through them.
pub(crate) fn edge_end(h1: f64, h2: f64, y0: f64, y1: f64, y2: f64) -> f64 {
    h2 / (h1 * (h1 + h2)) * y0 - (h1 + h2) / (h1 * h2) * y1 + (2.0 * h2 + h1) / (h2 * (h1 + h2)) * y2
}

/// d²y/dt² by the three-point central formula (second order on an even grid); the two end values are
/// extrapolated linearly from their interior neighbours (on an even grid this is the second-order
/// four-point formula `(2y₀ − 5y₁ + 4y₂ − y₃)/h²`). Needs `t.len() >= 4`.
pub fn second_derivative(t: &[f64], y: &[f64]) -> Vec<f64> {
    let n = t.len();
    assert!(n >= 4 && y.len() == n, "second_derivative: need ≥ 4 samples of equal length");
    let mut d = vec![0.0; n];
    for k in 1..n - 1 {
        let (h1, h2) = (t[k] - t[k - 1], t[k + 1] - t[k]);
        d[k] = 2.0 * ((y[k + 1] - y[k]) / h2 - (y[k] - y[k - 1]) / h1) / (h1 + h2);
    }
    let e0 = (t[0] - t[1]) / (t[2] - t[1]);
    d[0] = d[1] + e0 * (d[2] - d[1]);
    let e1 = (t[n - 1] - t[n - 2]) / (t[n - 2] - t[n - 3]);
    d[n - 1] = d[n - 2] + e1 * (d[n - 2] - d[n - 3]);
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differences_are_exact_on_quadratics_and_second_order() {
        // Uneven grid: the gradient is exact on quadratics.
        let t: Vec<f64> = (0..20).map(|k| 0.1 * k as f64 + 0.003 * (k as f64).sin()).collect();
        let y: Vec<f64> = t.iter().map(|t| 3.0 * t * t - 2.0 * t + 1.0).collect();
        for (k, d) in gradient(&t, &y).iter().enumerate() {
            assert!((d - (6.0 * t[k] - 2.0)).abs() < 1e-10, "k {k}: {d}");
        }
        // Even grid: the second derivative is exact on cubics (incl. the extrapolated ends).
        let t: Vec<f64> = (0..20).map(|k| 0.1 * k as f64).collect();
        let y: Vec<f64> = t.iter().map(|t| t * t * t - t * t).collect();
        for (k, d) in second_derivative(&t, &y).iter().enumerate() {
            assert!((d - (6.0 * t[k] - 2.0)).abs() < 1e-9, "k {k}: {d}");
        }
        assert!(matches!(check_times(&[0.0, 1.0, 1.0], 2), Err(MathError::TimeNotIncreasing { k: 2, .. })));
    }
}
