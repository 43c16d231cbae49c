use super::super::error::PrompError;
use super::super::learning::{split_robust_sample, Reps};
use super::super::promp_symmetry::{SymmetriseOptions, Symmetriser};
use super::super::reps::{reps_weights, weighted_update};
use super::super::symmetry::{Surface, SurfaceKind};
use super::promp_symmetry::{learn, plane, plane_base};
use super::{demos_arm1, reflect_demos};
use crate::numerics::Rng;
use faer::Mat;

/// Independent sample KL: KL(p ‖ uniform) from the weights.
fn sample_kl(d: &[f64]) -> f64 {
    let s: f64 = d.iter().sum();
    let k = d.len() as f64;
    d.iter().filter(|&&v| v > 0.0).map(|&v| v / s * (k * v / s).ln()).sum()
}

/// The dual on a fine grid of ln η (independent of Brent): its minimiser brackets η*.
fn grid_minimiser(r: &[f64], eps: f64, eta_star: f64) -> bool {
    let max = r.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let g = |eta: f64| eta * eps + eta * (r.iter().map(|x| ((x - max) / eta).exp()).sum::<f64>() / r.len() as f64).ln();
    let (lo, hi) = (eta_star * 0.999, eta_star * 1.001);
    g(eta_star) <= g(lo) && g(eta_star) <= g(hi)
}

/// Sample KL within 1e-3 relative of ε for returns of every scale (spans 1, 1e6 and offsets 1e12),
/// no NaN anywhere; η* is the dual's minimiser on an independent grid check.
#[test]
fn sample_kl_matches_epsilon_across_scales() {
    let mut rng = Rng::new(51);
    let mut worst = 0.0f64;
    for (scale, offset) in [(1.0, 0.0), (1e6, 0.0), (1e-3, 1e12), (1e6, -1e12), (1.0, 5.0)] {
        for eps in [0.1, 0.5, 1.0] {
            let r: Vec<f64> = (0..30).map(|_| offset + scale * rng.normal()).collect();
            let w = reps_weights(&r, eps).unwrap();
            assert!(w.solved && w.weights.iter().all(|v| v.is_finite()) && w.eta.is_finite());
            let kl = sample_kl(&w.weights);
            assert!((kl - w.sample_kl).abs() < 1e-12);
            worst = worst.max((kl - eps).abs() / eps);
            if offset.abs() < 1e9 {
                assert!(grid_minimiser(&r, eps, w.eta), "scale {scale}: η* = {} is not the dual minimiser", w.eta);
            }
        }
    }
    println!("REPS sample KL vs ε: worst relative error {worst:.2e}");
    assert!(worst < 1e-3);
}

/// Returns spanning 1e6 in magnitude (1e-3 … 1e6 mixed signs), all equal, one finite among −1e300s.
#[test]
fn extreme_returns_are_numerically_safe() {
    let r: Vec<f64> = (0..20).map(|i| (if i % 2 == 0 { 1.0 } else { -1.0 }) * 10f64.powi(i % 10 - 3)).collect();
    let w = reps_weights(&r, 0.5).unwrap();
    assert!(w.weights.iter().all(|v| v.is_finite()) && (w.sample_kl - 0.5).abs() < 5e-4, "{w:?}");
    let eq = reps_weights(&[3.0; 10], 0.5).unwrap();
    assert!(eq.weights.iter().all(|&v| v == 1.0) && eq.sample_kl == 0.0 && eq.eta.is_infinite());
    let mut r = vec![-1e300; 15];
    r[7] = -3.0;
    let w = reps_weights(&r, 0.5).unwrap();
    println!(
        "one finite among -1e300: sample KL {:.6}, best weight {}, others {:.3e}",
        w.sample_kl, w.weights[7], w.weights[0]
    );
    assert!(
        w.weights.iter().all(|v| v.is_finite() && *v >= 0.0) && w.weights[7] == 1.0 && (w.sample_kl - 0.5).abs() < 5e-4
    );
    let wide = reps_weights(&[1e308, -1e308, 0.0], 0.3).unwrap();
    assert!(wide.weights.iter().all(|v| v.is_finite()));
    // ε not attainable: one best sample of K = 2 reaches at most ln 2 < 1.
    let un = reps_weights(&[0.0, -1.0], 1.0).unwrap();
    assert!(!un.solved && (un.sample_kl - 2f64.ln()).abs() < 1e-9);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let e = reps_weights(&[0.0, bad, 1.0], 0.5).unwrap_err();
        assert!(
            matches!(&e, PrompError::Invalid { what, problem } if what == "REPS" && problem.contains("not finite")),
            "{e}"
        );
    }
    assert!(reps_weights(&[0.0, 1.0], 0.0).is_err() && reps_weights(&[0.0], 0.5).is_err());
}

/// The normalised weighted ML update against a hand computation.
#[test]
fn weighted_update_is_normalised() {
    let samples = vec![vec![0.0, 1.0], vec![2.0, 3.0], vec![4.0, -1.0]];
    let d = [1.0, 3.0, 0.0];
    let (m, c) = weighted_update(&samples, &d, &[0.1, 0.2]).unwrap();
    assert!((m[0] - 1.5).abs() < 1e-15 && (m[1] - 2.5).abs() < 1e-15);
    // Σ = (1·(−1.5, −1.5)(..)ᵀ + 3·(0.5, 0.5)(..)ᵀ)/4 = 0.75 · 11ᵀ, plus diag(0.1, 0.2).
    assert!((c[(0, 0)] - 0.85).abs() < 1e-15 && (c[(1, 1)] - 0.95).abs() < 1e-15 && (c[(0, 1)] - 0.75).abs() < 1e-15);
    assert!(weighted_update(&samples, &[0.0; 3], &[0.0; 2]).is_err());
}

/// REPS on `R(w) = −‖w − w*‖²` (5-D, K = 30, ε = 0.5, λ = 1e-6) converges to w*.
#[test]
fn reps_converges_on_a_quadratic() {
    let target = [0.5, -1.0, 2.0, 0.0, 1.5];
    let cov = Mat::from_fn(5, 5, |i, j| if i == j { 1.0 } else { 0.0 });
    let mut reps = Reps::new(vec![0.0; 5], cov.as_ref(), &[(5, 1e-6)]).unwrap();
    let mut rng = Rng::new(52);
    let mut kls = Vec::new();
    for _ in 0..150 {
        let s = reps.sample(&mut rng, 30).unwrap();
        let r: Vec<f64> = s.iter().map(|w| -w.iter().zip(&target).map(|(a, b)| (a - b).powi(2)).sum::<f64>()).collect();
        kls.push(reps.update(&s, &r).unwrap().weights.sample_kl);
    }
    let err = reps.mean().iter().zip(&target).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
    let worst_kl = kls.iter().map(|k| (k - 0.5).abs()).fold(0.0, f64::max);
    println!("REPS quadratic: |μ − w*| = {err:.2e} after 150 iterations, sample KL within {worst_kl:.1e} of ε");
    assert!(err < 1e-2 && worst_kl < 5e-4);
    assert_eq!(reps.iteration(), 150);
}

/// H.6 building blocks: DL over [w₁; w₂], SL over w₁, RSL over [w₁; ρ] with λ_ρ on the ρ block only.
#[test]
fn learning_variant_building_blocks() {
    let mut rng = Rng::new(53);
    let d1 = demos_arm1(&mut rng, 8, 120, &plane_base, 0.02, 2e-4);
    let d2 = reflect_demos(&mut rng, &d1, &plane(), 2e-4);
    let (p1, p2) = (learn(&d1, 6), learn(&d2, 6));
    let dl = Reps::double_learning(&p1, &p2, 1e-4).unwrap();
    assert_eq!(dl.mean().len(), 36);
    assert_eq!(dl.cov()[(0, 20)], 0.0);
    let sl = Reps::symmetric_learning(&p1, 1e-4).unwrap();
    assert_eq!(sl.mean().len(), 18);
    let rho = plane().params();
    let cov_rho = vec![
        vec![1e-4, 0.0, 0.0, 0.0],
        vec![0.0, 1e-4, 0.0, 0.0],
        vec![0.0, 0.0, 1e-4, 0.0],
        vec![0.0, 0.0, 0.0, 1e-4],
    ];
    let mut rsl = Reps::robust_symmetric(&p1, &rho, &cov_rho, 0.0, 1e-3).unwrap();
    let sym = Symmetriser::new(p1.basis(), SymmetriseOptions::default()).unwrap();
    let samples = rsl.sample(&mut rng, 20).unwrap();
    let (w1, surf, w2) = split_robust_sample(&samples[0], SurfaceKind::Plane, &sym).unwrap();
    assert!(matches!(surf, Surface::Plane { .. }) && w1.len() == 18 && w2 == sym.weights(&w1, &surf).unwrap());
    // All returns equal: the update is the (biased) sample covariance + λ on ρ only.
    rsl.update(&samples, &[1.0; 20]).unwrap();
    let mean18: f64 = samples.iter().map(|s| s[18]).sum::<f64>() / 20.0;
    let var18: f64 = samples.iter().map(|s| (s[18] - mean18).powi(2)).sum::<f64>() / 20.0;
    let mean0: f64 = samples.iter().map(|s| s[0]).sum::<f64>() / 20.0;
    let var0: f64 = samples.iter().map(|s| (s[0] - mean0).powi(2)).sum::<f64>() / 20.0;
    assert!((rsl.cov()[(18, 18)] - var18 - 1e-3).abs() < 1e-12 && (rsl.cov()[(0, 0)] - var0).abs() < 1e-12);
}
