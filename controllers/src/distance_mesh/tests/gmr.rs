//! §J.2: EM and GMR on synthetic signals with a known conditional mean and variance, the analytic ḋ̂
//! against finite differences of d̂, and the degenerate-GMM refusals.

use super::super::error::MeshError;
use super::super::gmm::{fit, Element, GmmOptions, State};
use super::super::gmr::regress;
use crate::numerics::Rng;

/// `demos` noisy copies of `f` on `samples` phases: d = f(t) + σ z (z standard normal per sample).
fn signal(f: impl Fn(f64) -> f64, sigma: f64, demos: usize, samples: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = Rng::new(seed);
    let (mut t, mut d) = (Vec::new(), Vec::new());
    for _ in 0..demos {
        for i in 0..samples {
            let s = i as f64 / (samples - 1) as f64;
            t.push(s);
            d.push(f(s) + sigma * rng.normal());
        }
    }
    (t, d)
}

fn el() -> Element<'static> {
    Element { edge: 0, points: "a–b" }
}

/// Worst |d̂ − f| in units of σ and the range of σ̂/σ over interior phases.
fn errors(states: &[State], f: impl Fn(f64) -> f64, sigma: f64) -> (f64, f64, f64) {
    let (mut mean, mut lo, mut hi) = (0.0f64, f64::INFINITY, 0.0f64);
    for i in 0..=100 {
        let s = 0.05 + 0.9 * i as f64 / 100.0;
        let r = regress(states, s);
        mean = mean.max((r.mean - f(s)).abs() / sigma);
        let ratio = r.var.sqrt() / sigma;
        lo = lo.min(ratio);
        hi = hi.max(ratio);
    }
    (mean, lo, hi)
}

#[test]
fn gmr_recovers_a_known_mean_and_variance() {
    let sigma = 0.02;
    let opts = GmmOptions { states: 6, sigma_floor: 1e-3, ..GmmOptions::default() };
    // A straight line: every state is an exact local model; only sampling error remains.
    let line = |s: f64| 0.4 + 0.1 * s;
    let (t, d) = signal(line, sigma, 30, 50, 11);
    let (states, rep) = fit(&t, &d, &opts, el()).unwrap();
    let (mean, lo, hi) = errors(&states, line, sigma);
    eprintln!(
        "line: |d̂ − f| ≤ {mean:.3} σ, σ̂/σ in [{lo:.3}, {hi:.3}], {} EM iterations, monotone {}",
        rep.iterations, rep.monotone
    );
    // Measured 0.25 σ and [0.90, 1.11] (1500 samples: a state's mean has a standard error of ≈ 0.06 σ,
    // the worst of 101 phases sits near 4 of them).
    assert!(mean < 0.35 && lo > 0.8 && hi < 1.2, "{mean} {lo} {hi}");
    assert!(rep.monotone);
    // A curved mean with K = 10: the piecewise-linear GMR bias adds to the sampling error.
    let curve = |s: f64| 0.4 + 0.1 * (std::f64::consts::PI * s).sin();
    let (t, d) = signal(curve, sigma, 30, 50, 12);
    let (states, _) = fit(&t, &d, &GmmOptions { states: 10, ..opts }, el()).unwrap();
    let (mean, lo, hi) = errors(&states, curve, sigma);
    eprintln!("sine: |d̂ − f| ≤ {mean:.3} σ, σ̂/σ in [{lo:.3}, {hi:.3}]");
    // Measured 0.11 σ and [0.85, 1.08].
    assert!(mean < 0.35 && lo > 0.75 && hi < 1.2, "{mean} {lo} {hi}");
}

#[test]
fn analytic_rate_matches_finite_differences_and_floors_hold() {
    let curve = |s: f64| 0.4 + 0.1 * (std::f64::consts::PI * s).sin();
    let (t, d) = signal(curve, 0.01, 5, 40, 13);
    let opts = GmmOptions { states: 8, sigma_floor: 5e-3, ..GmmOptions::default() };
    let (states, _) = fit(&t, &d, &opts, el()).unwrap();
    let h = 1e-6;
    let mut worst = 0.0f64;
    for i in 0..=50 {
        let s = i as f64 / 50.0;
        let fd = (regress(&states, s + h).mean - regress(&states, s - h).mean) / (2.0 * h);
        worst = worst.max((regress(&states, s).rate - fd).abs());
    }
    eprintln!("ḋ̂ vs central differences: {worst:.2e}");
    // Measured 1.9e-10 (§J.2 reports 3e-9 in the prototype).
    assert!(worst < 1e-8, "{worst:e}");
    for s in &states {
        assert!(s.s_tt >= opts.time_floor && s.s_dd - s.s_td * s.s_td / s.s_tt >= 0.999_999 * 25e-6, "{s:?}");
    }
}

#[test]
fn degenerate_gmms_are_refused_by_name() {
    let (t, d) = signal(|s| s, 0.01, 2, 5, 1);
    let e = fit(&t, &d, &GmmOptions { states: 6, ..GmmOptions::default() }, el()).unwrap_err();
    assert!(matches!(e, MeshError::GmmTooManyStates { states: 6, distinct: 5, .. }), "{e}");
    assert!(e.to_string().contains("a–b"), "{e}");
    let e = fit(&t, &d, &GmmOptions { states: 0, ..GmmOptions::default() }, el()).unwrap_err();
    assert!(matches!(e, MeshError::GmmTooManyStates { states: 0, .. }), "{e}");
}
