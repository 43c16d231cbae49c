//! Discrete DMP (docs/methods.md §A, §D.1 where ν enters).
#![allow(clippy::needless_range_loop)] // index loops over dimensions read clearer in tests

use super::{min_jerk, Rng};
use crate::dmp::basis::{RbfBasis, RbfFit, RbfForcing};
use crate::dmp::canonical::{DmpParams, Speed, TransformationSystem};
use crate::dmp::discrete::{forcing_targets, learn_rbf, Demonstration, DiscreteDmp, DiscreteSpec, Scaling};
use crate::dmp::forcing::{Forcing, ForcingData};

const T: f64 = 1.5;

/// A smooth two-dimensional demonstration, at rest at both ends, sampled at 1 ms.
fn demo() -> (Vec<f64>, Vec<Vec<f64>>) {
    let t: Vec<f64> = (0..=1500).map(|k| k as f64 * 1e-3).collect();
    let y0 = t.iter().map(|t| {
        let s = t / T;
        0.2 + 0.5 * min_jerk(s) + 0.4 * (2.0 * std::f64::consts::PI * s).sin() * s * (1.0 - s)
    });
    let y1 = t.iter().map(|t| {
        let s = t / T;
        -0.3 - 0.4 * min_jerk(s) + 0.1 * (1.0 - (2.0 * std::f64::consts::PI * s).cos())
    });
    (t.clone(), vec![y0.collect(), y1.collect()])
}

fn zero_dmp(start: Vec<f64>, goal: Vec<f64>, scaling: Scaling, tau: f64) -> DiscreteDmp<RbfForcing> {
    let params = DmpParams { tau, ..DmpParams::default() };
    let f = RbfForcing::zeros(RbfBasis::new(10, params.alpha_x, 1.0).unwrap(), start.len());
    DiscreteDmp::new(DiscreteSpec { params, scaling, start, goal, unit_scaling: Vec::new() }, Box::new(f)).unwrap()
}

fn rms(a: &[f64], b: &[f64]) -> f64 {
    (a.iter().zip(b).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / a.len() as f64).sqrt()
}

#[test]
fn converges_to_the_goal_from_any_start_without_overshoot() {
    // f = 0: critically damped (β_z = α_z/4), so from rest y approaches g monotonically (§A.6).
    let mut rng = Rng::new(42);
    for _ in 0..50 {
        let start: Vec<f64> = (0..3).map(|_| 2.0 * rng.symmetric()).collect();
        let goal: Vec<f64> = (0..3).map(|_| 2.0 * rng.symmetric()).collect();
        let tau = 0.5 + rng.symmetric().abs();
        for scaling in [Scaling::Amplitude, Scaling::None] {
            let mut dmp = zero_dmp(start.clone(), goal.clone(), scaling, tau);
            let r = dmp.rollout(1e-3, 4.0 * tau);
            for d in 0..3 {
                let sign = (goal[d] - start[d]).signum();
                for (k, y) in r.y[d].iter().enumerate() {
                    assert!(sign * (goal[d] - y) >= -1e-12, "overshoot in dim {d} at sample {k}");
                }
                for w in r.y[d].windows(2) {
                    assert!(sign * (w[1] - w[0]) >= -1e-15, "not monotone in dim {d}");
                }
                // (1 + λt)e^{−λt} with λ = α_z/(2τ) = 12.5/τ at t = 4τ: 51 e^{−50} ≈ 1e-20.
                assert!((r.y[d].last().unwrap() - goal[d]).abs() < 1e-12 * (1.0 + (goal[d] - start[d]).abs()));
            }
        }
    }
}

#[test]
fn f_zero_matches_the_closed_form_critically_damped_solution() {
    // y = g + (y₀ − g)(1 + λt)e^{−λt}, λ = α_z/(2τ); RK4 is fourth order: halving the internal step
    // divides the error by ≈ 16 (measured 8.7e-10 at 1 ms for λ = 15.6/s, amplitude 1.5).
    let lam = 25.0 / (2.0 * 0.8);
    let err = |max_step: f64| {
        let mut dmp = zero_dmp(vec![1.0], vec![-0.5], Scaling::None, 0.8);
        let mut canon = dmp.canonical();
        canon.max_step = max_step;
        let r = dmp.rollout_with(&mut canon, 1e-3, 2.0, Speed::NOMINAL);
        r.t.iter()
            .zip(&r.y[0])
            .map(|(t, y)| (y - (-0.5 + 1.5 * (1.0 + lam * t) * (-lam * t).exp())).abs())
            .fold(0.0, f64::max)
    };
    let (e1, e2) = (err(1e-3), err(5e-4));
    eprintln!("f = 0 closed form: max error {e1:.2e} (1 ms), {e2:.2e} (0.5 ms)");
    assert!(e1 < 2e-9 && e1 / e2 > 12.0, "closed-form error {e1:e}, {e2:e}");
}

#[test]
fn reproduces_a_smooth_demonstration() {
    let (t, y) = demo();
    let d = Demonstration::new(&t, &y);
    // Bound: the error is the forcing-fit residual filtered by the (low-pass, ≈ 12.5/τ rad/s)
    // transformation system. LWR fits each wᵢ as if f were x·wᵢ around cᵢ, which smooths f_target over
    // a basis width (a bias that does not vanish with more data, only with more basis functions);
    // least squares on the normalised basis removes it, leaving the representation error of 50 Gaussians
    // for a smooth f_target. Derivative (central differences, O(Δt² y⁗) ≈ 1e-7) and RK4 (≈ 1e-9) errors
    // are far below both. Measured (range ≈ 0.5): LWR 7.2e-4 / 1.4e-3 RMS (≤ 3.1e-3 of the range),
    // least squares 7.5e-7 / 1.4e-6 (≤ 2.9e-6). Bounds: 5e-3 and 1e-5 of the range.
    let mut fails = Vec::new();
    for (fit, bound) in [(RbfFit::Lwr, 5e-3), (RbfFit::LeastSquares { ridge: 1e-12 }, 1e-5)] {
        for scaling in [Scaling::Amplitude, Scaling::None] {
            let mut dmp = learn_rbf(&d, DmpParams::default(), scaling, 50, 1.0, fit).unwrap();
            assert!((dmp.spec().params.tau - T).abs() < 1e-12);
            let r = dmp.rollout(1e-3, T);
            for dim in 0..2 {
                let e = rms(&r.y[dim], &y[dim]);
                let range = y[dim].iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                    - y[dim].iter().cloned().fold(f64::INFINITY, f64::min);
                eprintln!("reproduction {fit:?} {scaling:?} dim {dim}: RMS {e:.3e} (range {range:.3})");
                fails.push(
                    (e > bound * range)
                        .then(|| format!("{fit:?} {scaling:?} dim {dim}: RMS {e:e} > {:e}", bound * range)),
                );
            }
        }
    }
    let fails: Vec<String> = fails.into_iter().flatten().collect();
    assert!(fails.is_empty(), "{fails:?}");
}

#[test]
fn temporal_scaling_doubling_tau_gives_the_same_path_in_twice_the_time() {
    let (t, y) = demo();
    let mut dmp =
        learn_rbf(&Demonstration::new(&t, &y), DmpParams::default(), Scaling::Amplitude, 30, 1.0, RbfFit::Lwr).unwrap();
    let r1 = dmp.rollout(1e-3, 2.0 * T);
    let mut canon = dmp.canonical();
    canon.tau = 2.0 * T;
    let r2 = dmp.rollout_with(&mut canon, 2e-3, 4.0 * T, Speed::NOMINAL);
    // ν = ½ is the same as τ doubled (§D.1: ν multiplies every time derivative).
    let mut canon = dmp.canonical();
    let r3 = dmp.rollout_with(&mut canon, 2e-3, 4.0 * T, Speed::constant(0.5));
    let mut worst = [0.0f64; 3];
    for k in 0..r1.t.len() {
        for d in 0..2 {
            worst[0] = worst[0].max((r2.y[d][k] - r1.y[d][k]).abs());
            worst[1] = worst[1].max((2.0 * r2.yd[d][k] - r1.yd[d][k]).abs() / 10.0);
            worst[2] = worst[2].max((r3.y[d][k] - r2.y[d][k]).abs());
        }
    }
    eprintln!("temporal scaling: |Δy| {:.1e}, |Δẏ|/10 {:.1e}, ν=½ vs 2τ {:.1e}", worst[0], worst[1], worst[2]);
    assert!(worst[0] < 1e-9 && worst[1] < 1e-9 && worst[2] < 1e-12, "{worst:?}");
}

#[test]
fn goal_and_start_changes_scale_the_shape_with_amplitude_scaling() {
    // Ijspeert et al. 2013: with s = g − y₀ the system is invariant under affine maps of (y₀, g):
    // y'(t) − y₀' = (g' − y₀')/(g − y₀) (y(t) − y₀), exactly (linear ODE), also for a mirrored goal.
    let (t, y) = demo();
    let mut dmp =
        learn_rbf(&Demonstration::new(&t, &y), DmpParams::default(), Scaling::Amplitude, 30, 1.0, RbfFit::Lwr).unwrap();
    let r = dmp.rollout(1e-3, T);
    let (y0, g) = (dmp.start().to_vec(), dmp.goal().to_vec());
    for (new_start, new_goal) in [(y0.clone(), vec![1.2, -1.0]), (vec![0.0, 0.5], vec![-0.4, 0.1])] {
        dmp.set_goal(&new_goal).unwrap();
        dmp.reset();
        dmp.set_start(&new_start).unwrap();
        let r2 = dmp.rollout(1e-3, T);
        for d in 0..2 {
            let k = (new_goal[d] - new_start[d]) / (g[d] - y0[d]);
            let worst =
                (0..r.t.len()).map(|i| (r2.y[d][i] - new_start[d] - k * (r.y[d][i] - y0[d])).abs()).fold(0.0, f64::max);
            assert!(worst < 1e-12, "dim {d}: {worst:e}");
        }
    }
    // Start override is refused once moving.
    let mut canon = dmp.canonical();
    canon.step(0.01, Speed::NOMINAL, &mut [&mut dmp]);
    assert!(matches!(dmp.set_start(&[0.0, 0.0]), Err(crate::dmp::error::DmpError::AlreadyStarted { .. })));
}

#[test]
fn run_time_goal_change_is_continuous_and_converges() {
    let (t, y) = demo();
    for scaling in [Scaling::Amplitude, Scaling::None] {
        let mut dmp =
            learn_rbf(&Demonstration::new(&t, &y), DmpParams::default(), scaling, 30, 1.0, RbfFit::Lwr).unwrap();
        let mut canon = dmp.canonical();
        dmp.reset();
        canon.refresh(Speed::NOMINAL, &mut [&mut dmp]);
        let new_goal = [0.9, 0.2];
        let (mut prev_y, mut prev_yd) = (dmp.y().to_vec(), dmp.yd().to_vec());
        let mut max_jump = [0.0f64; 2];
        for k in 0..6000 {
            if k == 600 {
                dmp.set_goal(&new_goal).unwrap();
            }
            canon.step(1e-3, Speed::NOMINAL, &mut [&mut dmp]);
            for d in 0..2 {
                max_jump[0] = max_jump[0].max((dmp.y()[d] - prev_y[d]).abs());
                max_jump[1] = max_jump[1].max((dmp.yd()[d] - prev_yd[d]).abs());
            }
            prev_y.copy_from_slice(dmp.y());
            prev_yd.copy_from_slice(dmp.yd());
        }
        // y and ẏ stay continuous (one 1 ms step moves y by ≤ |ẏ| dt and ẏ by ≤ |ÿ| dt).
        assert!(max_jump[0] < 5e-3 && max_jump[1] < 0.1, "{scaling:?}: jumps {max_jump:?}");
        for d in 0..2 {
            assert!((dmp.y()[d] - new_goal[d]).abs() < 1e-6, "{scaling:?}: {} vs {}", dmp.y()[d], new_goal[d]);
        }
    }
}

#[test]
fn amplitude_scaling_uses_unit_scale_where_start_equals_goal() {
    // Dimension 1 returns to its start (an arc): s = 1 there, s = g − y₀ in dimension 0 (§A.2).
    let t: Vec<f64> = (0..=1000).map(|k| k as f64 * 1e-3).collect();
    let y = vec![
        t.iter().map(|t| 0.3 * min_jerk(*t)).collect::<Vec<_>>(),
        t.iter().map(|t| 0.1 * (std::f64::consts::PI * min_jerk(*t)).sin()).collect(),
    ];
    let d = Demonstration::new(&t, &y);
    assert_eq!(crate::dmp::discrete::singular_amplitude_dims(&d), vec![1]);
    let (spec, data) = forcing_targets(&d, DmpParams::default(), Scaling::Amplitude).unwrap();
    assert_eq!(spec.unit_scaling, vec![1]);
    let (none, raw) = forcing_targets(&d, DmpParams::default(), Scaling::None).unwrap();
    assert!(none.unit_scaling.is_empty());
    for k in 0..t.len() {
        assert!((data.target[0][k] * 0.3 - raw.target[0][k]).abs() <= 1e-12 * raw.target[0][k].abs().max(1.0));
        assert_eq!(data.target[1][k], raw.target[1][k]);
    }
    // The reproduction is that of s = 1 (LWR is linear in the targets), and a goal change translates
    // the unit-scaled dimension instead of blowing it up by 1/(g − y₀).
    let mut a = learn_rbf(&d, DmpParams::default(), Scaling::Amplitude, 30, 1.0, RbfFit::Lwr).unwrap();
    let mut b = learn_rbf(&d, DmpParams::default(), Scaling::None, 30, 1.0, RbfFit::Lwr).unwrap();
    let (ra, rb) = (a.rollout(1e-3, 1.0), b.rollout(1e-3, 1.0));
    for i in 0..2 {
        let e = ra.y[i].iter().zip(&rb.y[i]).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max);
        eprintln!("dimension {i}: amplitude vs none max |Δy| {e:.1e}");
        assert!(e < 1e-12, "dimension {i}: {e}"); // measured 1.9e-16 m, 0
    }
    a.set_goal(&[0.3, 0.05]).unwrap();
    let r = a.rollout(1e-3, 1.0);
    let peak = r.y[1].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    eprintln!("goal moved 5 cm in the arc's dimension: peak {peak:.3} m");
    assert!(peak < 0.2, "peak {peak}"); // the arc's 0.1 m plus the 5 cm shift: measured 0.146 m
                                        // A dimension wrongly left out of the unit-scaled list is named.
    let err = crate::dmp::discrete::forcing_targets_with(
        &Demonstration::new(&t, &[y[0].clone(), vec![0.5; t.len()]]),
        DmpParams::default(),
        Scaling::Amplitude,
        Vec::new(),
    )
    .unwrap_err();
    assert!(matches!(err, crate::dmp::error::DmpError::SingularAmplitude { dim: 1, .. }), "{err}");
}

#[test]
fn nu_zero_stands_still_and_varying_nu_is_continuous_with_consistent_acceleration() {
    let (t, y) = demo();
    let mut dmp =
        learn_rbf(&Demonstration::new(&t, &y), DmpParams::default(), Scaling::Amplitude, 30, 1.0, RbfFit::Lwr).unwrap();
    let mut canon = dmp.canonical();
    dmp.reset();
    canon.step(0.4, Speed::NOMINAL, &mut [&mut dmp]);
    let (y_before, x_before) = (dmp.y().to_vec(), canon.x());
    canon.step(1.0, Speed::STILL, &mut [&mut dmp]);
    assert_eq!(dmp.y(), &y_before[..]);
    assert_eq!(canon.x(), x_before);
    assert!(dmp.yd().iter().all(|v| *v == 0.0));

    // ν(t) = 1 − 0.6 sin²(πt/1.2), smooth, given with ν̇ at the start of each communication step.
    // The streamed ÿ (incl. the ν̇ term, §D.1) must equal dẏ/dt. Over a step ν is held first-order
    // (ν̇ constant), so ÿ jumps by ν̈ dt z/τ at step boundaries and a central difference of ẏ differs
    // from it by ≈ ½ ν̈ dt z/τ: the mismatch must shrink linearly with dt, while leaving out ν̇ z/τ
    // would leave an O(ν̇ ẏ) error that does not.
    let nu = |t: f64| 1.0 - 0.6 * (std::f64::consts::PI * t / 1.2).sin().powi(2);
    let nu_dot = |t: f64| -0.6 * std::f64::consts::PI / 1.2 * (2.0 * std::f64::consts::PI * t / 1.2).sin();
    let mut run = |dt: f64| {
        dmp.reset();
        canon.reset();
        let (mut ys, mut yd, mut ydd) = (Vec::new(), Vec::new(), Vec::new());
        let n = (3.0 / dt).round() as usize;
        for k in 0..n {
            let tk = k as f64 * dt;
            canon.step(dt, Speed { nu: nu(tk), nu_dot: nu_dot(tk) }, &mut [&mut dmp]);
            ys.push(dmp.y()[0]);
            yd.push(dmp.yd()[0]);
            ydd.push(dmp.ydd()[0]);
        }
        let scale = ydd.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let (mut worst, mut worst_v, mut missing) = (0.0f64, 0.0f64, 0.0f64);
        for k in 1..yd.len() - 1 {
            worst = worst.max(((yd[k + 1] - yd[k - 1]) / (2.0 * dt) - ydd[k]).abs() / scale);
            worst_v = worst_v.max(((ys[k + 1] - ys[k - 1]) / (2.0 * dt) - yd[k]).abs());
            missing = missing.max((nu_dot((k + 1) as f64 * dt) * yd[k] / nu((k + 1) as f64 * dt)).abs() / scale);
        }
        (worst, worst_v, missing)
    };
    let (w1, v1, missing) = run(1e-3);
    let (w2, v2, _) = run(2.5e-4);
    eprintln!("varying ν: |dẏ/dt − ÿ|/max|ÿ| = {w1:.1e} (dt 1 ms), {w2:.1e} (0.25 ms); |dy/dt − ẏ| = {v1:.1e}, {v2:.1e}; ν̇ term ≈ {missing:.1e}");
    assert!(w1 < 3e-3 && w1 / w2 > 3.5 && missing > 30.0 * w1, "{w1:e} {w2:e} {missing:e}");
    assert!(v1 < 3e-5 && v1 / v2 > 3.5, "{v1:e} {v2:e}");
}

/// A forcing term that is not an RBF (piecewise-linear interpolation of the targets) plugged in
/// through `Box<dyn Forcing>`: any learner of `ForcingData` (e.g. the GPR) works the same way.
#[derive(Debug)]
struct Interp(ForcingData);
impl Forcing for Interp {
    fn dims(&self) -> usize {
        self.0.dims()
    }
    fn eval(&self, x: f64, out: &mut [f64]) {
        // phase is decreasing in the data
        let p = &self.0.phase;
        let k = p.partition_point(|v| *v > x).clamp(1, p.len() - 1);
        let a = ((x - p[k]) / (p[k - 1] - p[k])).clamp(0.0, 1.0);
        for (d, o) in out.iter_mut().enumerate() {
            *o = a * self.0.target[d][k - 1] + (1.0 - a) * self.0.target[d][k];
        }
        if x < p[p.len() - 1] {
            for (d, o) in out.iter_mut().enumerate() {
                *o = self.0.target[d][p.len() - 1] * x / p[p.len() - 1];
            }
        }
    }
}

#[test]
fn any_forcing_plugs_in_and_state_round_trips() {
    let (t, y) = demo();
    let (spec, data) = forcing_targets(&Demonstration::new(&t, &y), DmpParams::default(), Scaling::Amplitude).unwrap();
    let mut dmp: DiscreteDmp = DiscreteDmp::<dyn Forcing>::new(spec, Box::new(Interp(data))).unwrap();
    let r = dmp.rollout(1e-3, T);
    let e = rms(&r.y[0], &y[0]);
    assert!(e < 1e-4, "interpolated forcing reproduces: {e:e}");
    // FMU-state style round trip: save mid-motion, continue, restore, continue again: identical.
    let mut canon = dmp.canonical();
    dmp.reset();
    canon.step(0.3, Speed::NOMINAL, &mut [&mut dmp]);
    let (saved, saved_c) = (dmp.state().clone(), canon);
    canon.step(0.5, Speed::NOMINAL, &mut [&mut dmp]);
    let a = dmp.y().to_vec();
    dmp.set_state(&saved).unwrap();
    canon = saved_c;
    canon.step(0.5, Speed::NOMINAL, &mut [&mut dmp]);
    assert_eq!(dmp.y(), &a[..]);
    // A wrong-sized forcing term is refused.
    let spec = dmp.spec().clone();
    let f = RbfForcing::zeros(RbfBasis::new(5, 4.6, 1.0).unwrap(), 3);
    assert!(DiscreteDmp::new(spec, Box::new(f)).unwrap_err().to_string().contains("3 dimensions"));
}

#[test]
fn one_phase_drives_several_systems_identically() {
    let (t, y) = demo();
    let d = Demonstration::new(&t, &y);
    let mut a = learn_rbf(&d, DmpParams::default(), Scaling::Amplitude, 30, 1.0, RbfFit::Lwr).unwrap();
    let mut b = learn_rbf(&d, DmpParams::default(), Scaling::None, 20, 1.0, RbfFit::Lwr).unwrap().into_dyn();
    let ra = a.rollout(1e-3, T);
    let rb = b.rollout(1e-3, T);
    a.reset();
    b.reset();
    let mut canon = a.canonical();
    for k in 1..ra.t.len() {
        let systems: &mut [&mut dyn TransformationSystem] = &mut [&mut a, &mut b];
        canon.step(1e-3, Speed::NOMINAL, systems);
        assert_eq!(a.y()[1], ra.y[1][k]);
        assert_eq!(b.y()[0], rb.y[0][k]);
    }
}
