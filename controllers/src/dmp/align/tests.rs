//! Tests of the DTW-to-medoid alignment (docs/methods.md §B.1) on synthetic time-warped copies of one curve.

use super::*;
use std::f64::consts::PI;

/// The shared shape, s ∈ [0, 1] (3 dimensions, amplitudes ~1, different units on purpose: the third
/// dimension is a "stiffness" in the hundreds).
fn shape(s: f64) -> [f64; 3] {
    [0.3 * (2.0 * PI * s).sin() + s, 0.2 * (3.0 * PI * s).cos(), 300.0 + 200.0 * s * s]
}

/// Monotone warp of [0, 1] onto itself: w(τ) = τ + a sin(2πτ)/(2π), |a| < 1.
fn warp(a: f64, tau: f64) -> f64 {
    tau + a * (2.0 * PI * tau).sin() / (2.0 * PI)
}

/// Inverse of `warp` by bisection.
fn unwarp(a: f64, s: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if warp(a, mid) < s {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

/// Demonstration of duration `dur`, `n` samples, warp `a`, starting at time `t0`.
fn demo(n: usize, dur: f64, a: f64, t0: f64) -> Demo {
    let t: Vec<f64> = (0..n).map(|k| t0 + dur * k as f64 / (n - 1) as f64).collect();
    let mut y = vec![vec![]; 3];
    for &tk in &t {
        let v = shape(warp(a, (tk - t0) / dur));
        for d in 0..3 {
            y[d].push(v[d]);
        }
    }
    Demo { t, y }
}

const WARPS: [(usize, f64, f64); 4] = [(400, 2.0, 0.5), (500, 2.5, -0.4), (360, 1.8, 0.1), (600, 3.0, 0.7)];

fn demos() -> Vec<Demo> {
    WARPS.iter().enumerate().map(|(i, &(n, dur, a))| demo(n, dur, a, 0.1 * i as f64)).collect()
}

fn second_difference(v: &[f64], dt: f64) -> Vec<f64> {
    v.windows(3).map(|w| (w[2] - 2.0 * w[1] + w[0]) / (dt * dt)).collect()
}

/// Four time-warped copies (different durations, sample counts, start times and warps up to a 1.7 : 0.3
/// speed ratio): after alignment every demonstration matches the medoid on the common grid within
/// 0.5 % of each dimension's range (max) — the shared shape is recovered — and the recovered time
/// warps match the true ones within 0.5 % of the duration (measured: ≤ 0.17 % of the range). Second
/// derivatives (what f_target needs) agree within 15 % RMS of the medoid's (measured ≤ 9.4 %; DTW's
/// one-sample quantisation is what remains after the warp smoothing).
#[test]
fn alignment_recovers_the_shared_shape() {
    let demos = demos();
    let al = align_to_medoid(&demos, &AlignOptions::default()).unwrap();
    let r = al.medoid;
    // The medoid has the least total DTW cost.
    let totals: Vec<f64> = al.cost.iter().map(|c| c.iter().sum()).collect();
    assert!(totals.iter().all(|&t| t >= totals[r]));
    let (_, dur_r, a_r) = WARPS[r];
    assert_eq!(al.t.len(), WARPS[r].0);
    assert!((al.duration() - dur_r).abs() < 1e-12);
    let ranges = [1.3, 0.4, 200.0];
    let dt = al.t[1] - al.t[0];
    for (i, &(_, dur_i, a_i)) in WARPS.iter().enumerate() {
        let mut worst = [0.0f64; 3];
        for j in 0..al.t.len() {
            let s = warp(a_r, al.t[j] / dur_r);
            let truth = shape(s);
            for d in 0..3 {
                worst[d] = worst[d].max((al.y[i][d][j] - truth[d]).abs() / ranges[d]);
            }
            // Demonstration i's own time at which it was at shape parameter s.
            let t_true = 0.1 * i as f64 + dur_i * unwarp(a_i, s);
            assert!(
                (al.warp[i][j] - t_true).abs() < 0.005 * dur_i,
                "demo {i} sample {j}: warp {} vs {t_true}",
                al.warp[i][j]
            );
        }
        eprintln!("demo {i}: max error / range = {worst:?}");
        assert!(worst.iter().all(|&e| e < 0.005), "demo {i}: {worst:?}");
        if i != r {
            let acc_i = second_difference(&al.y[i][0], dt);
            let acc_r = second_difference(&al.y[r][0], dt);
            let num = acc_i.iter().zip(&acc_r).map(|(a, b)| (a - b).powi(2)).sum::<f64>();
            let den = acc_r.iter().map(|b| b * b).sum::<f64>();
            let rel = (num / den).sqrt();
            eprintln!("demo {i}: relative RMS error of ÿ = {rel:.4}");
            assert!(rel < 0.15, "demo {i}: ÿ relative RMS error {rel}");
        }
    }
}

/// The medoid itself is only resampled (to the requested length): exact at the original samples for
/// the default length, and a single demonstration aligns to itself.
#[test]
fn medoid_and_single_demo_are_resampled_exactly() {
    let d = demo(300, 2.0, 0.3, 5.0);
    let al = align_to_medoid(std::slice::from_ref(&d), &AlignOptions::default()).unwrap();
    assert_eq!(al.medoid, 0);
    for dim in 0..3 {
        for k in 0..300 {
            assert!((al.y[0][dim][k] - d.y[dim][k]).abs() < 1e-9 * (1.0 + d.y[dim][k].abs()));
        }
    }
    assert!((al.t[299] - 2.0).abs() < 1e-12 && al.t[0] == 0.0);
    let al =
        align_to_medoid(std::slice::from_ref(&d), &AlignOptions { len: Some(1000), ..Default::default() }).unwrap();
    assert_eq!(al.t.len(), 1000);
    for j in 0..1000 {
        let v = shape(warp(0.3, al.t[j] / 2.0));
        assert!((al.y[0][0][j] - v[0]).abs() < 1e-4, "{j}");
    }
}

/// DTW of a curve with itself is zero on the diagonal path; DTW of a demo against a slower copy is
/// symmetric in cost.
#[test]
fn dtw_basics() {
    let a = demo(50, 1.0, 0.0, 0.0);
    let (c, path) = dtw(&a, &a, &[1.0, 1.0, 0.0]).unwrap();
    assert_eq!(c, 0.0);
    assert!(path.iter().enumerate().all(|(k, &(i, j))| i == k && j == k));
    let b = demo(80, 1.0, 0.5, 0.0);
    let w = [1.0, 1.0, 1e-4];
    let (cab, pab) = dtw(&a, &b, &w).unwrap();
    let (cba, _) = dtw(&b, &a, &w).unwrap();
    assert!((cab - cba).abs() < 1e-12 * cab.max(1.0));
    assert_eq!(pab[0], (0, 0));
    assert_eq!(*pab.last().unwrap(), (49, 79));
    assert!(pab.windows(2).all(|p| p[1].0 >= p[0].0 && p[1].1 >= p[0].1 && p[1].0 - p[0].0 + p[1].1 - p[0].1 >= 1));
}

#[test]
fn errors_name_what_is_wrong() {
    let o = AlignOptions::default();
    let e = align_to_medoid(&[], &o).unwrap_err().to_string();
    assert!(e.contains("no demonstrations"), "{e}");
    let good = demo(10, 1.0, 0.0, 0.0);
    let mut bad = good.clone();
    bad.y[1][4] = f64::NAN;
    let e = align_to_medoid(&[good.clone(), bad], &o).unwrap_err().to_string();
    assert!(e.contains("demonstration 1") && e.contains("y[1][4]"), "{e}");
    let mut bad = good.clone();
    bad.t[3] = bad.t[2];
    let e = align_to_medoid(&[good.clone(), bad], &o).unwrap_err().to_string();
    assert!(e.contains("not strictly increasing at sample 3"), "{e}");
    let mut bad = good.clone();
    bad.y[2].pop();
    let e = align_to_medoid(&[bad], &o).unwrap_err().to_string();
    assert!(e.contains("dimension 2 has 9 values for 10 time stamps"), "{e}");
    let mut bad = good.clone();
    bad.y.pop();
    let e = align_to_medoid(&[good.clone(), bad], &o).unwrap_err().to_string();
    assert!(e.contains("2 dimensions, demonstration 0 has 3"), "{e}");
    let e =
        align_to_medoid(std::slice::from_ref(&good), &AlignOptions { weights: Some(vec![1.0]), ..Default::default() })
            .unwrap_err()
            .to_string();
    assert!(e.contains("1 DTW weights for 3 dimensions"), "{e}");
    let e = align_to_medoid(&[Demo { t: vec![0.0], y: vec![vec![1.0]] }], &o).unwrap_err().to_string();
    assert!(e.contains("1 samples"), "{e}");
}
