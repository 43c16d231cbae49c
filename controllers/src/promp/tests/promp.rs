use super::super::basis::{normalised_times, Basis};
use super::super::error::PrompError;
use super::super::model::{LearnOptions, ProMp, ProMpData};
use super::demos_arm1;
use crate::numerics::linalg::LinalgError;
use crate::numerics::Rng;
use nalgebra::{Matrix3, Vector3};

fn base(s: f64) -> Vector3<f64> {
    Vector3::new(0.4 + 0.2 * s, 0.1 * (std::f64::consts::TAU * s).sin(), 0.3 + 0.15 * s * s)
}

#[test]
fn basis_is_a_partition_of_unity() {
    let b = Basis::with_default_width(10).unwrap();
    for s in [-3.0, 0.0, 0.37, 1.0, 50.0] {
        let v = b.values(s).unwrap();
        assert!((v.iter().sum::<f64>() - 1.0).abs() < 1e-15 && v.iter().all(|x| x.is_finite() && *x >= 0.0), "{s}");
    }
    assert!(Basis::new(1, 0.1).is_err() && Basis::new(5, 0.0).is_err() && b.values(f64::NAN).is_err());
}

/// Demos exactly in the span of the basis are reproduced to round-off, μ_w is their mean and Σ_w
/// (before δ) the unbiased outer-product covariance (§H.1), checked by an independent computation.
#[test]
fn learning_recovers_weights_mean_and_outer_product_covariance() {
    let basis = Basis::with_default_width(8).unwrap();
    let mut rng = Rng::new(21);
    let n = basis.dim();
    let ws: Vec<Vec<f64>> = (0..5).map(|_| (0..n).map(|_| rng.normal()).collect()).collect();
    let t = 150;
    let bm = basis.matrix(&normalised_times(t)).unwrap();
    let demos: Vec<Vec<[f64; 3]>> = ws
        .iter()
        .map(|w| (0..t).map(|i| [0, 1, 2].map(|d| (0..8).map(|j| bm[(i, j)] * w[d * 8 + j]).sum::<f64>())).collect())
        .collect();
    let (p, rep) = ProMp::learn(basis, &demos, &LearnOptions::default()).unwrap();
    let mean: Vec<f64> = (0..n).map(|i| ws.iter().map(|w| w[i]).sum::<f64>() / 5.0).collect();
    let mean_err = (0..n).map(|i| (p.mean_weights()[i] - mean[i]).abs()).fold(0.0, f64::max);
    let mut cov_err = 0.0f64;
    for i in 0..n {
        for j in 0..n {
            let c: f64 = ws.iter().map(|w| (w[i] - mean[i]) * (w[j] - mean[j])).sum::<f64>() / 4.0;
            let reg = if i == j { rep.delta } else { 0.0 };
            cov_err = cov_err.max((p.cov_weights()[(i, j)] - c - reg).abs());
        }
    }
    println!("exact-span demos: weight mean error {mean_err:.1e}, covariance error {cov_err:.1e}, fit RMS {:.1e} m, δ = {:.3e}", rep.fit_rms, rep.delta);
    assert!(mean_err < 1e-7 && cov_err < 1e-7 && rep.fit_rms < 1e-9);
    assert_eq!(rep.rank, 4); // K − 1 = 4 non-zero eigenvalues
    assert!((rep.delta - 1e-2 * rep.smallest_eigenvalue).abs() < 1e-15 * rep.delta.max(1.0));
}

/// Smooth (not in-span) demos: the ProMP mean reproduces the mean of the demos (M = 20): RMS
/// residual < 0.1 mm, worst sample < 1 mm (at the ends of [0, 1], where normalised Gaussians flatten).
#[test]
fn learned_mean_reproduces_demo_mean() {
    let mut rng = Rng::new(22);
    let demos = demos_arm1(&mut rng, 8, 200, &base, 0.01, 0.0);
    let (p, rep) = ProMp::learn(Basis::with_default_width(20).unwrap(), &demos, &LearnOptions::default()).unwrap();
    let mut worst = 0.0f64;
    for i in 0..200 {
        let s = i as f64 / 199.0;
        let mean: Vector3<f64> = demos.iter().map(|d| Vector3::from(d[i])).sum::<Vector3<f64>>() / 8.0;
        worst = worst.max((p.mean_at(s).unwrap() - mean).norm());
    }
    println!("demo mean reproduced to {:.2e} m (fit RMS {:.2e} m, δ = {:.2e})", worst, rep.fit_rms, rep.delta);
    assert!(worst < 1e-3 && rep.fit_rms < 1e-4, "{worst} {}", rep.fit_rms);
}

/// Sampling: the sample mean and covariance of the trajectory at s match `Φᵀμ`, `ΦᵀΣΦ` (Monte Carlo).
#[test]
fn samples_match_mean_and_variance() {
    let mut rng = Rng::new(23);
    let demos = demos_arm1(&mut rng, 8, 100, &base, 0.02, 1e-4);
    let (p, _) = ProMp::learn(Basis::with_default_width(10).unwrap(), &demos, &LearnOptions::default()).unwrap();
    let n = 40_000;
    let ws = p.sample_weights(&mut Rng::new(5), n).unwrap();
    for s in [0.1, 0.5, 0.9] {
        let ys: Vec<Vector3<f64>> = ws.iter().map(|w| p.position_of(w, s).unwrap()).collect();
        let m = ys.iter().sum::<Vector3<f64>>() / n as f64;
        let c = ys.iter().map(|y| (y - m) * (y - m).transpose()).sum::<Matrix3<f64>>() / (n - 1) as f64;
        let (em, ec) = (p.mean_at(s).unwrap(), p.cov_at(s).unwrap());
        let sd = ec.diagonal().map(f64::sqrt).max();
        assert!((m - em).norm() < 0.05 * sd, "s = {s}: mean {m} vs {em}");
        assert!((c - ec).norm() < 0.05 * ec.norm(), "s = {s}: cov {c} vs {ec}");
    }
}

/// Conditioning on a via-point: the conditioned position distribution at s matches the closed-form
/// 3-D Gaussian update `m + C(C+Σ_y)⁻¹(y − m)`, `C − C(C+Σ_y)⁻¹C`; the mean passes within the noise
/// and the weight covariance stays SPD, even for a 1e-5 m noise.
#[test]
fn conditioning_passes_through_via_point_and_stays_spd() {
    let mut rng = Rng::new(24);
    let demos = demos_arm1(&mut rng, 8, 100, &base, 0.02, 1e-4);
    let (p, _) = ProMp::learn(Basis::with_default_width(10).unwrap(), &demos, &LearnOptions::default()).unwrap();
    let s = 0.4;
    let y = p.mean_at(s).unwrap() + Vector3::new(0.02, -0.01, 0.015);
    for sd in [1e-2, 1e-3, 1e-5] {
        let sy = Matrix3::from_diagonal_element(sd * sd);
        let q = p.condition(s, y, sy).unwrap();
        let (m, c) = (p.mean_at(s).unwrap(), p.cov_at(s).unwrap());
        let gain = c * (c + sy).try_inverse().unwrap();
        let em = m + gain * (y - m);
        let ec = c - gain * c;
        let got = q.mean_at(s).unwrap();
        assert!((got - em).norm() < 1e-9 + 1e-6 * (y - m).norm(), "sd {sd}: {got} vs {em}");
        assert!((q.cov_at(s).unwrap() - ec).norm() < 1e-6 * c.norm(), "sd {sd}");
        assert!((got - y).norm() < 3.0 * sd * 3f64.sqrt(), "sd {sd}: via-point missed by {}", (got - y).norm());
        println!("via-point noise {sd:e} m: passes at {:.2e} m", (got - y).norm());
    }
    assert!(p.condition(s, y, Matrix3::zeros()).is_err());
    assert!(p.condition(f64::NAN, y, Matrix3::identity()).is_err());
}

#[test]
fn serde_round_trip_and_validation_on_load() {
    let mut rng = Rng::new(25);
    let demos = demos_arm1(&mut rng, 6, 80, &base, 0.02, 1e-4);
    let (p, _) = ProMp::learn(Basis::with_default_width(6).unwrap(), &demos, &LearnOptions::default()).unwrap();
    let json = serde_json::to_string(&p).unwrap();
    let q: ProMp = serde_json::from_str(&json).unwrap();
    for i in 0..p.dim() {
        assert!((q.mean_weights()[i] - p.mean_weights()[i]).abs() <= 1e-15 * p.mean_weights()[i].abs());
    }
    let data: ProMpData = p.clone().into();
    let mut bad = data.clone();
    bad.mean.pop();
    assert!(serde_json::from_str::<ProMp>(&serde_json::to_string(&bad).unwrap())
        .unwrap_err()
        .to_string()
        .contains("mean has"));
    let mut bad = data.clone();
    bad.cov[0][1] += 1.0;
    let e = ProMp::try_from(bad).unwrap_err();
    assert!(matches!(e, PrompError::Linalg(LinalgError::NotSymmetric { .. })), "{e}");
    let mut bad = data.clone();
    bad.cov[2][2] = -1.0;
    let e = ProMp::try_from(bad).unwrap_err();
    assert!(matches!(e, PrompError::Linalg(LinalgError::NotPositiveDefinite { .. })), "{e}");
    let mut bad = data;
    bad.basis.width = -1.0;
    let e = ProMp::try_from(bad).unwrap_err();
    assert!(
        matches!(&e, PrompError::Invalid { what, problem } if what == "ProMP basis" && problem.starts_with("width")),
        "{e}"
    );
    assert!(ProMp::learn(Basis::with_default_width(6).unwrap(), &demos[..1], &LearnOptions::default()).is_err());
    let nan = vec![vec![[f64::NAN, 0.0, 0.0]; 80]; 2];
    let e = ProMp::learn(Basis::with_default_width(6).unwrap(), &nan, &LearnOptions::default()).unwrap_err();
    assert!(
        matches!(&e, PrompError::Invalid { what, problem } if what == "ProMP learning" && problem.contains("not finite")),
        "{e}"
    );
}
