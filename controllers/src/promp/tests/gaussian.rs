use super::super::error::PrompError;
use super::super::gaussian::{check_spd, kl_divergence, EigenSampler};
use crate::numerics::linalg::LinalgError;
use crate::numerics::Rng;
use faer::Mat;

/// KL between diagonal Gaussians has the closed form Σᵢ ½(σ₀ᵢ²/σ₁ᵢ² + Δᵢ²/σ₁ᵢ² − 1 + ln(σ₁ᵢ²/σ₀ᵢ²)).
#[test]
fn kl_matches_closed_form_for_diagonal_and_rotated_gaussians() {
    let mut rng = Rng::new(1);
    let n = 6;
    let v0: Vec<f64> = (0..n).map(|_| 0.1 + rng.uniform()).collect();
    let v1: Vec<f64> = (0..n).map(|_| 0.1 + rng.uniform()).collect();
    let mu0: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
    let mu1: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
    let expected: f64 =
        (0..n).map(|i| 0.5 * (v0[i] / v1[i] + (mu1[i] - mu0[i]).powi(2) / v1[i] - 1.0 + (v1[i] / v0[i]).ln())).sum();
    let c0 = Mat::from_fn(n, n, |i, j| if i == j { v0[i] } else { 0.0 });
    let c1 = Mat::from_fn(n, n, |i, j| if i == j { v1[i] } else { 0.0 });
    let kl = kl_divergence(&mu0, c0.as_ref(), &mu1, c1.as_ref()).unwrap();
    assert!((kl - expected).abs() < 1e-12 * expected, "{kl} vs {expected}");
    // KL is invariant under a common orthogonal change of coordinates (Givens rotation of 0 and 3).
    let (c, s) = (0.6f64, 0.8f64);
    let q = Mat::from_fn(n, n, |i, j| match (i, j) {
        (0, 0) | (3, 3) => c,
        (0, 3) => -s,
        (3, 0) => s,
        _ if i == j => 1.0,
        _ => 0.0,
    });
    let rot = |v: &[f64]| -> Vec<f64> { (0..n).map(|i| (0..n).map(|j| q[(i, j)] * v[j]).sum()).collect() };
    let r0 = &q * &c0 * q.transpose();
    let r1 = &q * &c1 * q.transpose();
    let r0 = Mat::from_fn(n, n, |i, j| 0.5 * (r0[(i, j)] + r0[(j, i)]));
    let r1 = Mat::from_fn(n, n, |i, j| 0.5 * (r1[(i, j)] + r1[(j, i)]));
    let klr = kl_divergence(&rot(&mu0), r0.as_ref(), &rot(&mu1), r1.as_ref()).unwrap();
    assert!((klr - expected).abs() < 1e-11 * expected, "{klr} vs {expected}");
    assert!(kl_divergence(&mu0, c0.as_ref(), &mu0, c0.as_ref()).unwrap() < 1e-14);
}

#[test]
fn spd_check_rejects_bad_matrices_with_named_errors() {
    let ok = Mat::from_fn(2, 2, |i, j| if i == j { 2.0 } else { 1.0 });
    assert!(check_spd(ok.as_ref(), "A").is_ok());
    let indefinite = Mat::from_fn(2, 2, |i, j| if i == j { 1.0 } else { 2.0 });
    let e = check_spd(indefinite.as_ref(), "B").unwrap_err();
    assert!(matches!(&e, PrompError::Linalg(LinalgError::NotPositiveDefinite { what, .. }) if what == "B"), "{e}");
    assert!(e.to_string().starts_with("B: not positive definite"), "{e}");
    let asym = Mat::from_fn(2, 2, |i, j| {
        if i == j {
            2.0
        } else if i < j {
            1.0
        } else {
            0.5
        }
    });
    let e = check_spd(asym.as_ref(), "C").unwrap_err();
    assert!(matches!(&e, PrompError::Linalg(LinalgError::NotSymmetric { what, .. }) if what == "C"), "{e}");
    let nan = Mat::from_fn(2, 2, |i, j| if i == j { f64::NAN } else { 0.0 });
    let e = check_spd(nan.as_ref(), "D").unwrap_err();
    assert!(matches!(&e, PrompError::Linalg(LinalgError::NotFinite { what, .. }) if what == "D"), "{e}");
    assert!(kl_divergence(&[0.0; 2], ok.as_ref(), &[0.0; 2], indefinite.as_ref()).is_err());
}

/// Sampling a singular (rank-1) covariance: Cholesky would fail; the eigen sampler reproduces it.
#[test]
fn eigen_sampler_handles_singular_covariance() {
    let v = [1.0, -2.0, 0.5];
    let cov = Mat::from_fn(3, 3, |i, j| v[i] * v[j]);
    assert!(check_spd(cov.as_ref(), "rank 1").is_err());
    let s = EigenSampler::new(&[1.0, 2.0, 3.0], cov.as_ref()).unwrap();
    let mut rng = Rng::new(7);
    let n = 100_000;
    let mut var_t = 0.0;
    for _ in 0..n {
        let x = s.sample(&mut rng);
        let d = [x[0] - 1.0, x[1] - 2.0, x[2] - 3.0];
        // Every sample lies on the line μ + t v, t ~ N(0, 1).
        let t = d[0] / v[0];
        assert!((d[1] - t * v[1]).abs() < 1e-12 && (d[2] - t * v[2]).abs() < 1e-12);
        var_t += t * t / n as f64;
    }
    // Monte-Carlo standard error of a unit variance estimate: √(2/n) = 0.45 %; 3.3 σ bound.
    assert!((var_t - 1.0).abs() < 0.015, "var(t) = {var_t}");
}
