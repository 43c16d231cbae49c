//! Tests of the GPR forcing term (docs/methods.md §B.2–§B.4). Deterministic (xorshift + Box–Muller).
//! The no-allocation test of `eval` is the integration test `controllers/tests/gpr_no_alloc.rs`.

use super::*;
use nalgebra::{DMatrix, DVector};

use crate::numerics::Rng;

/// Phases of `n` samples evenly in time over a movement with α_x = −ln 0.01 (x from 1 to 0.01).
fn phases(n: usize) -> Vec<f64> {
    let ax = -(0.01f64).ln();
    (0..n).map(|k| (-ax * k as f64 / (n - 1) as f64).exp()).collect()
}

fn truth(x: f64) -> f64 {
    50.0 * (2.0 * std::f64::consts::PI * x).sin() + 20.0 * x
}

/// `demos` noisy copies (noise std `noise`) of `truth` on the common phases of `n` samples.
fn noisy(demos: usize, n: usize, noise: f64, seed: u64) -> ForcingData {
    let mut rng = Rng::new(seed);
    let mut data = ForcingData { phase: vec![], target: vec![vec![]] };
    for _ in 0..demos {
        for x in phases(n) {
            data.phase.push(x);
            data.target[0].push(truth(x) + noise * rng.normal());
        }
    }
    data
}

fn eval1(g: &GprForcing, x: f64) -> f64 {
    let mut o = [0.0];
    g.eval(x, &mut o);
    o[0]
}

/// A smooth function from 4 × 250 samples with noise std 2 (4 % of its amplitude): the posterior mean
/// is within RMS 0.5 and max 1.5 of the truth over the demonstrated phases (the per-sample noise
/// averaged over 4 demonstrations alone would leave std 1; the GP smooths below that).
#[test]
fn posterior_mean_reproduces_a_smooth_function_from_noisy_samples() {
    let data = noisy(4, 250, 2.0, 7);
    let g = GprForcing::fit(&data, &GprOptions::default()).unwrap();
    let xs = phases(250);
    let err: Vec<f64> = xs.iter().map(|&x| eval1(&g, x) - truth(x)).collect();
    let rms = (err.iter().map(|e| e * e).sum::<f64>() / err.len() as f64).sqrt();
    let max = err.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    eprintln!("noisy fit: rms {rms:.4}, max {max:.4}, hyper {:?}, support {}", g.hyper(), g.support_len());
    assert!(rms < 0.5, "rms {rms}");
    assert!(max < 1.5, "max {max}");
    // The noise estimate is the true one within 20 % (σ_n is relative to the RMS scale).
    let sigma_n = g.hyper().sigma_n * g.scale()[0];
    assert!((sigma_n - 2.0).abs() < 0.4, "sigma_n {sigma_n}");
}

/// Noise-free samples are interpolated to 1e-3 relative (noise floor σ_n/σ_f ≥ 1e-4).
#[test]
fn noise_free_samples_are_interpolated() {
    let data = noisy(1, 400, 0.0, 1);
    let g = GprForcing::fit(&data, &GprOptions::default()).unwrap();
    let max = phases(997).iter().filter(|&&x| x > 0.011).fold(0.0f64, |m, &x| m.max((eval1(&g, x) - truth(x)).abs()));
    eprintln!("noise-free: max err {max:e}, hyper {:?}", g.hyper());
    assert!(max < 0.05, "max {max}");
}

/// Draws of a GP prior with ℓ = 0.08 (3 dimensions, 300 phases, σ_n/σ_f = 0.05): the maximum of the
/// marginal likelihood recovers ℓ within ±30 %, and its likelihood beats fixed bad hyper-parameters.
#[test]
fn marginal_likelihood_recovers_the_length_scale_and_beats_bad_choices() {
    let n = 300;
    let ell = 0.08;
    let xs: Vec<f64> = (0..n).map(|k| k as f64 / (n - 1) as f64).collect();
    let k = DMatrix::from_fn(n, n, |i, j| {
        (-(xs[i] - xs[j]).powi(2) / (2.0 * ell * ell)).exp() + if i == j { 1e-10 } else { 0.0 }
    });
    let l = k.cholesky().unwrap().l();
    let mut rng = Rng::new(99);
    let mut data = ForcingData { phase: xs.clone(), target: vec![] };
    for _ in 0..3 {
        let z = DVector::from_fn(n, |_, _| rng.normal());
        let f = &l * z;
        data.target.push((0..n).map(|i| 3.0 * f[i] + 0.15 * rng.normal()).collect());
    }
    let g = GprForcing::fit(&data, &GprOptions::default()).unwrap();
    let h = g.hyper();
    eprintln!("recovered {h:?}");
    assert!((h.length_scale / ell - 1.0).abs() < 0.3, "length scale {}", h.length_scale);
    let best = log_marginal_likelihood(&data, &h).unwrap();
    assert!((best - g.log_likelihood()).abs() < 1e-6 * best.abs(), "{best} vs {}", g.log_likelihood());
    for bad in [
        GprHyper { length_scale: 0.005, ..h },
        GprHyper { length_scale: 1.0, ..h },
        GprHyper { sigma_n: h.sigma_f * 1e-3, ..h },
        GprHyper { sigma_n: h.sigma_f, ..h },
        GprHyper { sigma_f: h.sigma_f * 10.0, sigma_n: h.sigma_n * 10.0, ..h },
        GprHyper { sigma_f: 1.0, length_scale: 0.3, sigma_n: 0.1 },
    ] {
        let v = log_marginal_likelihood(&data, &bad).unwrap();
        assert!(v < best, "{bad:?}: {v} >= {best}");
    }
}

/// The likelihood (with duplicate phases merged, §B.4) and the posterior mean and variance equal a
/// naive O(N³) computation of §B.2–§B.3 on the unmerged data (nalgebra Cholesky, K + σ_n² I).
#[test]
fn merged_duplicates_equal_the_naive_full_gp() {
    let data = noisy(3, 40, 3.0, 5);
    let h = GprHyper { sigma_f: 0.9, length_scale: 0.07, sigma_n: 0.05 };
    let g = GprForcing::fit_full(&data, &GprOptions { hyper: Some(h), ..Default::default() }).unwrap();
    assert_eq!(g.support_len(), 40);
    let s = g.scale()[0];
    let (sf, sn) = (h.sigma_f * s, h.sigma_n * s);
    let n = data.phase.len();
    let kf = |a: f64, b: f64| sf * sf * (-(a - b).powi(2) / (2.0 * h.length_scale.powi(2))).exp();
    let ky = DMatrix::from_fn(n, n, |i, j| kf(data.phase[i], data.phase[j]) + if i == j { sn * sn } else { 0.0 });
    let chol = ky.clone().cholesky().unwrap();
    let y = DVector::from_vec(data.target[0].clone());
    let alpha = chol.solve(&y);
    let lml = -0.5 * y.dot(&alpha)
        - chol.l().diagonal().iter().map(|v| v.ln()).sum::<f64>()
        - 0.5 * n as f64 * (2.0 * std::f64::consts::PI).ln();
    let ours = log_marginal_likelihood(&data, &h).unwrap();
    assert!((ours - lml).abs() < 1e-9 * lml.abs(), "{ours} vs naive {lml}");
    assert!((g.log_likelihood() - lml).abs() < 1e-9 * lml.abs());
    let mut scratch = g.scratch();
    for x in [0.0, 0.013, 0.2, 0.5, 0.77, 1.0, 1.3] {
        let kx = DVector::from_fn(n, |i, _| kf(x, data.phase[i]));
        let mean = kx.dot(&alpha);
        let var = sf * sf - kx.dot(&chol.solve(&kx));
        assert!((eval1(&g, x) - mean).abs() < 1e-8 * (1.0 + mean.abs()), "mean at {x}");
        let mut v = [0.0];
        g.variance(x, &mut scratch, &mut v);
        assert!((v[0] - var).abs() < 1e-8 * sf * sf, "variance at {x}: {} vs {var}", v[0]);
    }
}

/// The posterior variance (§B.2) is small where the data are dense and near the prior variance
/// between two clusters of data and outside them.
#[test]
fn posterior_variance_is_small_at_data_and_large_between() {
    let mut data = ForcingData { phase: vec![], target: vec![vec![], vec![]] };
    for k in 0..100 {
        let x = if k < 50 { 0.1 + 0.2 * k as f64 / 49.0 } else { 0.7 + 0.2 * (k - 50) as f64 / 49.0 };
        data.phase.push(x);
        data.target[0].push(truth(x));
        data.target[1].push(1e-3 * truth(x));
    }
    let h = GprHyper { sigma_f: 1.0, length_scale: 0.05, sigma_n: 0.01 };
    let g = GprForcing::fit(&data, &GprOptions { hyper: Some(h), ..Default::default() }).unwrap();
    let prior: Vec<f64> = g.scale().iter().map(|s| s * s).collect();
    let v_dense = g.variance_vec(0.2);
    let v_gap = g.variance_vec(0.5);
    let v_out = g.variance_vec(1.5);
    for d in 0..2 {
        assert!(v_dense[d] < 1e-3 * prior[d], "dense {d}: {} vs prior {}", v_dense[d], prior[d]);
        assert!(v_gap[d] > 0.9 * prior[d], "gap {d}: {}", v_gap[d]);
        assert!((v_out[d] - prior[d]).abs() < 1e-9 * prior[d], "outside {d}: {}", v_out[d]);
    }
    // Two demonstrations that disagree in the middle only: larger variance there (ML hyper-parameters).
    let mut data = ForcingData { phase: vec![], target: vec![vec![]] };
    for sign in [-1.0, 1.0] {
        for x in phases(300) {
            data.phase.push(x);
            data.target[0].push(truth(x) + sign * 8.0 * (-((x - 0.5) / 0.05).powi(2)).exp());
        }
    }
    let g = GprForcing::fit(&data, &GprOptions::default()).unwrap();
    let mut m = [0.0];
    g.eval(0.5, &mut m);
    assert!((m[0] - truth(0.5)).abs() < 1.0, "mean of disagreeing demos {} vs {}", m[0], truth(0.5));
}

/// The bounded support set (§B.4: ≤ 500 points, evenly in phase) agrees with the full-data model
/// (3994 distinct phases, same hyper-parameters) within 0.1 % of the targets' RMS (measured: 1e-4).
#[test]
fn support_set_model_agrees_with_full_model() {
    let mut rng = Rng::new(3);
    let mut data = ForcingData { phase: vec![], target: vec![vec![], vec![]] };
    for _ in 0..4 {
        for (k, x) in phases(1000).into_iter().enumerate() {
            // Jitter every phase so that no two demonstrations share an input.
            let x = if k == 0 || k == 999 { x } else { x * (1.0 + 1e-3 * rng.normal()) };
            data.phase.push(x);
            data.target[0].push(truth(x) + 2.0 * rng.normal());
            data.target[1].push(30.0 * (3.0 * x).cos() + 1.0 * rng.normal());
        }
    }
    let small = GprForcing::fit(&data, &GprOptions::default()).unwrap();
    assert!(small.support_len() <= 500 && small.support_len() > 400, "support {}", small.support_len());
    let full = GprForcing::fit_full(&data, &GprOptions { hyper: Some(small.hyper()), ..Default::default() }).unwrap();
    eprintln!("support set {} points, full model {} points", small.support_len(), full.support_len());
    // Every phase but the (shared) first and last is distinct: 2 + 4 × 998 support points.
    assert_eq!(full.support_len(), 3994);
    let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
    let mut worst = [0.0f64; 2];
    for x in phases(2000) {
        small.eval(x, &mut a);
        full.eval(x, &mut b);
        for d in 0..2 {
            worst[d] = worst[d].max((a[d] - b[d]).abs() / small.scale()[d]);
        }
    }
    eprintln!("support vs full: max |diff|/RMS = {worst:?}");
    assert!(worst[0] < 1e-3 && worst[1] < 1e-3, "{worst:?}");
    // The variance agrees too (same hyper-parameters): within 1 % of the prior variance.
    for x in [0.02, 0.1, 0.5, 0.9] {
        let (va, vb) = (small.variance_vec(x), full.variance_vec(x));
        for d in 0..2 {
            let prior = (small.scale()[d] * small.hyper().sigma_f).powi(2);
            assert!((va[d] - vb[d]).abs() < 0.01 * prior, "variance at {x}: {} vs {}", va[d], vb[d]);
        }
    }
}

/// 4 × 1000 aligned samples of 7 dimensions (a Cartesian skill with stiffness): the fit merges the
/// repeated phases and keeps a 500-point support set. (Its time, ≤ 1 s in the issue, is measured by
/// the criterion bench `gpr`, not asserted here: tests assert behaviour, benches measure speed.)
#[test]
fn learning_4x1000_merges_phases_into_the_support_set() {
    let mut rng = Rng::new(11);
    let mut data = ForcingData { phase: vec![], target: vec![vec![]; 7] };
    for demo in 0..4 {
        for x in phases(1000) {
            data.phase.push(x);
            for d in 0..7 {
                data.target[d]
                    .push((1.0 + d as f64) * truth(x + 0.1 * d as f64) + (demo as f64 - 1.5) * 2.0 + rng.normal());
            }
        }
    }
    let g = GprForcing::fit(&data, &GprOptions::default()).unwrap();
    assert_eq!(g.support_len(), 500);
    assert!(g.log_likelihood().is_finite());
}

/// A model file round-trips bit-exactly; corrupt files are refused with a message naming the field.
#[test]
fn model_file_round_trip_and_corruption() {
    let data = noisy(2, 200, 1.0, 13);
    let g = GprForcing::fit(&data, &GprOptions { max_support: 120, ..Default::default() }).unwrap();
    assert!(g.support_len() <= 120);
    let json = serde_json::to_string(&g).unwrap();
    let back: GprForcing = serde_json::from_str(&json).unwrap();
    for x in phases(50) {
        assert_eq!(eval1(&g, x).to_bits(), eval1(&back, x).to_bits());
        assert_eq!(g.variance_vec(x)[0].to_bits(), back.variance_vec(x)[0].to_bits());
    }
    assert_eq!(back.log_likelihood(), g.log_likelihood());
    let mut v: serde_json::Value = serde_json::from_str(&json).unwrap();
    v["support"]["count"].as_array_mut().unwrap().pop();
    let e = serde_json::from_value::<GprForcing>(v).unwrap_err().to_string().to_string();
    assert!(e.contains("support counts"), "{e}");
    let mut v: serde_json::Value = serde_json::from_str(&json).unwrap();
    v["hyper"]["length_scale"] = serde_json::json!(-1.0);
    let e = serde_json::from_value::<GprForcing>(v).unwrap_err().to_string().to_string();
    assert!(e.contains("length_scale"), "{e}");
    let mut v: serde_json::Value = serde_json::from_str(&json).unwrap();
    v["scale"] = serde_json::json!([1.0, 2.0]);
    let e = serde_json::from_value::<GprForcing>(v).unwrap_err().to_string().to_string();
    assert!(e.contains("2 scales for 1 dimensions"), "{e}");
}

#[test]
fn errors_name_what_is_wrong() {
    let o = GprOptions::default();
    let err = |d: &ForcingData, o: &GprOptions| GprForcing::fit(d, o).unwrap_err().to_string();
    let e = err(&ForcingData::default(), &o);
    assert!(e.contains("no samples"), "{e}");
    let e = err(&ForcingData { phase: vec![0.1, 0.2], target: vec![] }, &o);
    assert!(e.contains("no dimensions"), "{e}");
    let e = err(&ForcingData { phase: vec![0.1, f64::NAN], target: vec![vec![1.0, 2.0]] }, &o);
    assert!(e.contains("phase[1]"), "{e}");
    let e = err(&ForcingData { phase: vec![0.1, 0.2], target: vec![vec![1.0, 2.0], vec![1.0]] }, &o);
    assert!(e.contains("dimension 1 has 1 targets for 2 phases"), "{e}");
    let e = err(&ForcingData { phase: vec![0.1, 0.2], target: vec![vec![1.0, f64::INFINITY]] }, &o);
    assert!(e.contains("target[0][1]"), "{e}");
    let e = err(&ForcingData { phase: vec![0.3, 0.3, 0.3], target: vec![vec![1.0, 2.0, 3.0]] }, &o);
    assert!(e.contains("same phase"), "{e}");
    let d = noisy(1, 20, 0.0, 1);
    let e = err(
        &d,
        &GprOptions { hyper: Some(GprHyper { sigma_f: 1.0, length_scale: 0.1, sigma_n: 1e-6 }), ..Default::default() },
    );
    assert!(e.contains("noise floor"), "{e}");
    let e = err(&d, &GprOptions { max_support: 1, ..Default::default() });
    assert!(e.contains("max_support"), "{e}");
    let e = err(
        &ForcingData { phase: vec![0.0, 0.5], target: vec![vec![1.0, 2.0]] },
        &GprOptions { spacing: SupportSpacing::LogPhase, ..Default::default() },
    );
    assert!(e.contains("phase[0]") && e.contains("LogPhase"), "{e}");
}

/// Log-phase spacing puts more support points near x → 0 (the end of the motion) than phase spacing.
#[test]
fn log_phase_spacing_refines_the_end_of_the_motion() {
    let data = noisy(4, 1000, 1.0, 17);
    let lin = GprForcing::fit(&data, &GprOptions { max_support: 200, ..Default::default() }).unwrap();
    let log = GprForcing::fit(
        &data,
        &GprOptions { max_support: 200, spacing: SupportSpacing::LogPhase, ..Default::default() },
    )
    .unwrap();
    let near_end = |g: &GprForcing| g.support().phase.iter().filter(|&&x| x < 0.05).count();
    assert!(near_end(&log) > 3 * near_end(&lin), "{} vs {}", near_end(&log), near_end(&lin));
    assert!(lin.support_len() <= 200 && log.support_len() <= 200);
    assert_eq!(lin.support().count.iter().sum::<f64>(), 4000.0);
}
