//! A pose pair on a speed-scaled phase (docs/methods.md §D.1) and speed learning (§D.4).
//! Deterministic: synthetic demonstrations, no random numbers.
#![allow(clippy::needless_range_loop)]

use super::*;
use crate::dmp::canonical::Speed;
use crate::dmp::speed_profile::SpeedProfile;
use crate::dmp::speed_scaled::{PhaseState, SpeedScaledPhase};
use crate::math::quaternion::rotation_vector_between;
use std::f64::consts::PI;

/// One pose pair on its own speed-scaled phase (the bimanual DMP runs two on one phase).
struct SsPose {
    config: SsConfig,
    phase: SpeedScaledPhase,
    pose: PosePair,
}

type SsPoseState = (PhaseState, PosePairState);

/// A sampled run (forward phase, total ν, direction, pose and rates per sample).
#[derive(Default)]
struct CartesianRollout {
    t: Vec<f64>,
    x: Vec<f64>,
    nu: Vec<f64>,
    reversed: Vec<bool>,
    p: Vec<Vector3<f64>>,
    v: Vec<Vector3<f64>>,
    a: Vec<Vector3<f64>>,
    q: Vec<Quat>,
    omega: Vec<Vector3<f64>>,
    omega_dot: Vec<Vector3<f64>>,
}

impl SsPose {
    fn learn(t: &[f64], p: &[Vector3<f64>], q: &[Quat], config: SsConfig) -> Result<Self, String> {
        Self::new(config, PosePair::learn(t, p, q, &config)?)
    }
    fn new(config: SsConfig, pose: PosePair) -> Result<Self, String> {
        let params = pose.params();
        let profile = SpeedProfile::nominal(RbfBasis::new(config.n_speed_basis, params.alpha_x, config.overlap)?);
        Ok(Self { config, phase: SpeedScaledPhase::new(params, profile)?, pose })
    }
    fn phase(&self) -> &SpeedScaledPhase {
        &self.phase
    }
    fn phase_mut(&mut self) -> &mut SpeedScaledPhase {
        &mut self.phase
    }
    fn pose(&self) -> &PosePair {
        &self.pose
    }
    fn pose_mut(&mut self) -> &mut PosePair {
        &mut self.pose
    }
    fn learn_speed(&mut self, phase: &[f64], nu: &[f64]) -> Result<(), String> {
        let basis = self.phase.profile.basis.clone();
        self.phase.profile = SpeedProfile::fit(basis, phase, nu, self.config.speed_ridge)?;
        Ok(())
    }
    fn step(&mut self, dt: f64, ext: Speed) {
        let Self { phase, pose, .. } = self;
        phase.step(dt, ext, &mut [pose]);
    }
    fn reset(&mut self) {
        self.phase.reset();
        self.pose.reset();
        let Self { phase, pose, .. } = self;
        phase.refresh(Speed::NOMINAL, &mut [pose]);
    }
    fn state(&self) -> SsPoseState {
        (self.phase.state(), self.pose.state())
    }
    fn set_state(&mut self, s: &SsPoseState) {
        self.phase.set_state(&s.0);
        self.pose.set_state(&s.1).unwrap();
    }
    /// Resets, then samples every `dt` for `duration`; `ext(t)` is the external speed of the step
    /// starting at t (sample 0 is the state after reset, refreshed with `ext(0)`).
    fn rollout(&mut self, dt: f64, duration: f64, mut ext: impl FnMut(f64) -> Speed) -> CartesianRollout {
        self.reset();
        let steps = (duration / dt).round() as usize;
        let mut r = CartesianRollout::default();
        {
            let Self { phase, pose, .. } = self;
            phase.refresh(ext(0.0), &mut [pose]);
        }
        for k in 0..=steps {
            if k > 0 {
                self.step(dt, ext((k - 1) as f64 * dt));
            }
            r.t.push(k as f64 * dt);
            r.x.push(self.phase.forward_phase());
            r.nu.push(self.phase.nu());
            r.reversed.push(self.phase.reversed());
            r.p.push(self.pose.p());
            r.v.push(self.pose.v());
            r.a.push(self.pose.a());
            r.q.push(self.pose.q());
            r.omega.push(self.pose.omega());
            r.omega_dot.push(self.pose.omega_dot());
        }
        r
    }
}

const T: f64 = 2.0;
const DT: f64 = 1e-3;

fn min_jerk(s: f64) -> f64 {
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

/// A smooth 3-D path with a loop-like wiggle and a 120° rotation about a tilting axis, at rest at
/// both ends, 1 ms samples.
fn demo() -> (Vec<f64>, Vec<Vector3<f64>>, Vec<Quat>) {
    let t: Vec<f64> = (0..=2000).map(|k| k as f64 * DT).collect();
    let p = t
        .iter()
        .map(|t| {
            let s = t / T;
            let m = min_jerk(s);
            Vector3::new(
                0.4 + 0.3 * m + 0.05 * (2.0 * PI * m).sin(),
                -0.1 + 0.2 * m + 0.04 * (1.0 - (2.0 * PI * m).cos()),
                0.3 + 0.1 * (PI * m).sin(),
            )
        })
        .collect();
    let q0 = Quat::from_rotation_vector(&Vector3::new(0.2, -0.4, 0.1));
    let q = t
        .iter()
        .map(|t| {
            let s = t / T;
            // The axis tilts with m(s), so the demonstration is at rest (ω = ω̇ = 0) at both ends.
            let axis = Vector3::new(0.3 * (PI * min_jerk(s)).sin(), 0.2, 1.0).normalize();
            Quat::from_rotation_vector(&(axis * 120f64.to_radians() * min_jerk(s))) * q0
        })
        .collect();
    (t, p, q)
}

fn learned() -> SsPose {
    let (t, p, q) = demo();
    SsPose::learn(&t, &p, &q, SsConfig::default()).unwrap()
}

fn angle(a: &Quat, b: &Quat) -> f64 {
    rotation_vector_between(a, b).norm()
}

/// The demonstration at the forward phase x (time −τ ln x/α_x), linear/slerp between samples.
fn demo_at_phase(x: f64, t: &[f64], p: &[Vector3<f64>], q: &[Quat]) -> (Vector3<f64>, Quat) {
    let tt = (-x.ln() / crate::dmp::canonical::default_alpha_x() * T).clamp(0.0, T);
    let k = ((tt / DT).floor() as usize).min(t.len() - 2);
    let w = (tt - t[k]) / DT;
    let qi = Quat::exp(&((q[k + 1] * q[k].conj()).shortest().log() * w)) * q[k];
    (p[k] + (p[k + 1] - p[k]) * w, qi)
}

/// Reproduction error of the forward DMP at ν = 1 (position m, orientation rad).
fn forward_error(dmp: &mut SsPose) -> (f64, f64) {
    let (t, p, q) = demo();
    let r = dmp.rollout(DT, T, |_| Speed::NOMINAL);
    let ep = (0..t.len()).map(|k| (r.p[k] - p[k]).norm()).fold(0.0, f64::max);
    let eq = (0..t.len()).map(|k| angle(&r.q[k], &q[k])).fold(0.0, f64::max);
    (ep, eq)
}

/// Reproduction tolerance of these tests: the measured forward reproduction error (max over the
/// demonstration, 50 Gaussians fitted by least squares) is ~1e-5 m / ~1e-5 rad (printed); 1e-4 m and
/// 1e-4 rad leave a margin for the reverse DMP's own fit residual and its transient after a switch.
const TOL_P: f64 = 1e-4;
const TOL_Q: f64 = 1e-4;

#[test]
fn forward_and_reverse_reproduce_the_demonstration() {
    let mut dmp = learned();
    let (ep, eq) = forward_error(&mut dmp);
    eprintln!("forward reproduction: max position error {ep:.2e} m, orientation {eq:.2e} rad");
    assert!(ep < TOL_P && eq < TOL_Q);
    // The reverse DMP alone (started at the end at rest, x_rev = 1) retraces the demonstration backwards.
    let (_t, p, q) = demo();
    let mut rev = SsPose::learn(
        &reversed_times(&demo().0),
        &p.iter().rev().copied().collect::<Vec<_>>(),
        &q.iter().rev().copied().collect::<Vec<_>>(),
        SsConfig::default(),
    )
    .unwrap();
    let r = rev.rollout(DT, T, |_| Speed::NOMINAL);
    let n = p.len();
    let ep = (0..n).map(|k| (r.p[k] - p[n - 1 - k]).norm()).fold(0.0, f64::max);
    let eq = (0..n).map(|k| angle(&r.q[k], &q[n - 1 - k])).fold(0.0, f64::max);
    eprintln!("reverse DMP reproduction of the reversed demonstration: {ep:.2e} m, {eq:.2e} rad");
    assert!(ep < TOL_P && eq < TOL_Q);
}

#[test]
fn nu_zero_stands_still_and_resumes_as_if_never_paused() {
    let mut a = learned();
    let mut b = learned();
    a.reset();
    b.reset();
    for _ in 0..800 {
        a.step(DT, Speed::NOMINAL);
        b.step(DT, Speed::NOMINAL);
    }
    let (p0, q0, x0) = (a.pose().p(), a.pose().q(), a.phase().x());
    let mut worst = 0.0f64;
    for _ in 0..700 {
        a.step(DT, Speed::STILL);
        worst = worst.max((a.pose().p() - p0).norm()).max(angle(&a.pose().q(), &q0));
        assert_eq!(a.phase().x(), x0);
        assert_eq!(a.pose().v(), Vector3::zeros());
        assert_eq!(a.pose().a(), Vector3::zeros());
        assert_eq!(a.pose().omega(), Vector3::zeros());
        assert_eq!(a.pose().omega_dot(), Vector3::zeros());
    }
    eprintln!("ν = 0 for 0.7 s: pose moved by {worst:.1e}");
    assert!(worst < 1e-15, "moved {worst:e} at ν = 0");
    let mut diff = 0.0f64;
    for _ in 0..600 {
        a.step(DT, Speed::NOMINAL);
        b.step(DT, Speed::NOMINAL);
        diff = diff
            .max((a.pose().p() - b.pose().p()).norm())
            .max(angle(&a.pose().q(), &b.pose().q()))
            .max((a.pose().v() - b.pose().v()).norm());
    }
    eprintln!("after the pause vs uninterrupted: max difference {diff:.1e}");
    assert!(diff < 1e-12);
}

/// ν_ext: 1 until 1.0 s, ramp to −1 over 0.2 s, −1 until 1.9 s, ramp to +1 over 0.2 s, then 1
/// (forward to demonstration time ≈ 1.1 s, back to ≈ 0.2 s, forward to the end).
fn back_and_forth(t: f64) -> Speed {
    let ramp = |t0: f64, from: f64, to: f64| {
        let s = ((t - t0) / 0.2).clamp(0.0, 1.0);
        let inside = t >= t0 && t < t0 + 0.2;
        (from + (to - from) * s, if inside { (to - from) / 0.2 } else { 0.0 })
    };
    let (nu, nu_dot) = if t < 1.5 { ramp(1.0, 1.0, -1.0) } else { ramp(1.9, -1.0, 1.0) };
    Speed { nu, nu_dot }
}

/// Continuity residuals at sample k → k+1: position against its second-order Taylor prediction,
/// velocity against its first-order one (both O(dt³)/O(dt²) on a smooth trajectory).
fn residuals(r: &CartesianRollout, k: usize) -> (f64, f64, f64) {
    let dp = (r.p[k + 1] - r.p[k] - r.v[k] * DT - r.a[k] * (0.5 * DT * DT)).norm();
    let dv = (r.v[k + 1] - r.v[k] - (r.a[k] + r.a[k + 1]) * (0.5 * DT)).norm();
    let dw = (r.omega[k + 1] - r.omega[k] - (r.omega_dot[k] + r.omega_dot[k + 1]) * (0.5 * DT)).norm();
    (dp, dv, dw)
}

#[test]
fn negative_nu_retraces_the_path_continuously_and_forward_again_continues() {
    let (t, p, q) = demo();
    let mut dmp = learned();
    let r = dmp.rollout(DT, 6.0, back_and_forth);
    let switches: Vec<usize> = (1..r.t.len()).filter(|&k| r.reversed[k] != r.reversed[k - 1]).collect();
    assert_eq!(switches.len(), 2, "switch samples {switches:?}");
    eprintln!(
        "switches at t = {:?}, forward phase {:?}",
        switches.iter().map(|&k| r.t[k]).collect::<Vec<_>>(),
        switches.iter().map(|&k| r.x[k]).collect::<Vec<_>>()
    );
    // Continuity: the residuals at the switch steps are compared with the largest residual anywhere
    // else (ordinary smooth steps of the same trajectory).
    let mut elsewhere = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..r.t.len() - 1 {
        if switches.iter().any(|&s| k + 1 == s) {
            continue;
        }
        let (a, b, c) = residuals(&r, k);
        elsewhere = (elsewhere.0.max(a), elsewhere.1.max(b), elsewhere.2.max(c));
    }
    for &s in &switches {
        let (dp, dv, dw) = residuals(&r, s - 1);
        let jump_p = (r.p[s] - r.p[s - 1]).norm();
        eprintln!(
            "switch at {:.3} s: position residual {dp:.1e} m (elsewhere ≤ {:.1e}), velocity residual {dv:.1e} m/s (≤ {:.1e}), ω residual {dw:.1e} rad/s (≤ {:.1e}); |Δp| = {jump_p:.1e}, |v| = {:.1e}",
            r.t[s], elsewhere.0, elsewhere.1, elsewhere.2, r.v[s].norm()
        );
        // Stated tolerances: position 1e-9 m and velocity 1e-6 m/s, ω 1e-5 rad/s per 1 ms step.
        assert!(dp < 1e-9 && dv < 1e-6 && dw < 1e-5, "discontinuous switch: {dp:e} {dv:e} {dw:e}");
    }
    // Retracing: every sample, forward or backward, is at the demonstration's pose of its forward phase
    // (within the demonstration, x_T < x_f < 1; the DMP's tail after t = τ is checked at the end).
    let (mut ep_back, mut eq_back, mut ep_all, mut eq_all) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let x_t = dmp.phase().x_end();
    for k in (0..r.t.len()).filter(|&k| r.x[k] > x_t && r.x[k] < 1.0) {
        let (pd, qd) = demo_at_phase(r.x[k], &t, &p, &q);
        let (ep, eq) = ((r.p[k] - pd).norm(), angle(&r.q[k], &qd));
        ep_all = ep_all.max(ep);
        eq_all = eq_all.max(eq);
        if r.reversed[k] {
            ep_back = ep_back.max(ep);
            eq_back = eq_back.max(eq);
        }
    }
    eprintln!("pose at the forward phase vs demonstration: backward {ep_back:.2e} m / {eq_back:.2e} rad, whole run {ep_all:.2e} m / {eq_all:.2e} rad");
    assert!(ep_back < TOL_P && eq_back < TOL_Q && ep_all < TOL_P && eq_all < TOL_Q);
    // It really went back a long way, and then forward to the goal.
    let x_max_back = r.x.iter().zip(&r.reversed).filter(|(_, rv)| **rv).map(|(x, _)| *x).fold(0.0, f64::max);
    eprintln!(
        "went back to forward phase {x_max_back:.3} (demonstration time {:.3} s)",
        -x_max_back.ln() / dmp.phase().alpha_x() * T
    );
    assert!(x_max_back > 0.5, "returned to forward phase {x_max_back}");
    let n = r.t.len() - 1;
    let (pe, qe) = ((r.p[n] - p[p.len() - 1]).norm(), angle(&r.q[n], &q[q.len() - 1]));
    eprintln!("end: {pe:.1e} m, {qe:.1e} rad from the demonstrated goal; done = {}", dmp.phase().done());
    assert!(pe < TOL_P && qe < TOL_Q && dmp.phase().done());
}

#[test]
fn backward_all_the_way_to_the_start_and_forward_again() {
    // ν = −1 after 1.2 s until the reverse DMP has passed its end (the demonstration's start) and 0.3 s
    // more, then ν = +1 again: the forward DMP restarts at phase 1 (x_T / x_rev clamped) from there.
    let (t, p, q) = demo();
    let mut dmp = learned();
    dmp.reset();
    let mut time = 0.0;
    let mut v_prev = dmp.pose().v();
    let mut worst_dv = 0.0f64;
    while time < 1.2 {
        dmp.step(DT, Speed::NOMINAL);
        time += DT;
    }
    while !dmp.phase().at_start() {
        dmp.step(DT, Speed::constant(-1.0));
        time += DT;
    }
    let (ps, qs) = ((dmp.pose().p() - p[0]).norm(), angle(&dmp.pose().q(), &q[0]));
    eprintln!(
        "back at the start after {:.3} s of ν = −1: {ps:.1e} m, {qs:.1e} rad from the demonstrated start",
        time - 1.2
    );
    assert!(ps < TOL_P && qs < TOL_Q && ((time - 1.2) - 1.2).abs() < 2.0 * DT);
    for _ in 0..300 {
        dmp.step(DT, Speed::constant(-1.0));
    }
    // The reverse DMP's tail (x_rev < x_T): the learned forcing term extrapolates x · w_N there.
    let (ps, qs) = ((dmp.pose().p() - p[0]).norm(), angle(&dmp.pose().q(), &q[0]));
    eprintln!("0.3 s past the start: {ps:.1e} m, {qs:.1e} rad (tail drift of the reverse DMP)");
    assert!(ps < 1e-3 && qs < 3e-3);
    let x_t = dmp.phase().x_end();
    let mut worst = (0.0f64, 0.0f64);
    for k in 0..2500 {
        dmp.step(DT, Speed::NOMINAL);
        if k == 0 {
            assert!(
                !dmp.phase().reversed() && (dmp.phase().x() - (-dmp.phase().alpha_x() * DT / T).exp()).abs() < 1e-12
            );
        }
        worst_dv = worst_dv.max((dmp.pose().v() - v_prev).norm());
        v_prev = dmp.pose().v();
        let x = dmp.phase().forward_phase();
        if x > x_t {
            let (pd, qd) = demo_at_phase(x, &t, &p, &q);
            worst = (worst.0.max((dmp.pose().p() - pd).norm()), worst.1.max(angle(&dmp.pose().q(), &qd)));
        }
    }
    let (pe, qe) = ((dmp.pose().p() - p[p.len() - 1]).norm(), angle(&dmp.pose().q(), &q[q.len() - 1]));
    eprintln!("forward again: vs demonstration at the phase ≤ {:.1e} m / {:.1e} rad (starting from the tail offset); end {pe:.1e} m, {qe:.1e} rad", worst.0, worst.1);
    assert!(worst.0 < 1e-3 && worst.1 < 3e-3 && pe < 1e-3 && qe < 3e-3 && dmp.phase().done());
}

#[test]
fn abrupt_sign_change_reverses_the_velocity() {
    // ν_ext jumps from +1 to −1: position continuous, velocity flips sign (ẏ = ν z_fwd/τ with ν → −ν).
    let mut dmp = learned();
    dmp.reset();
    for _ in 0..700 {
        dmp.step(DT, Speed::NOMINAL);
    }
    let (p0, v0, w0) = (dmp.pose().p(), dmp.pose().v(), dmp.pose().omega());
    dmp.step(0.0, Speed::constant(-1.0)); // refresh only: no switch without a step
    assert!(!dmp.phase().reversed());
    dmp.step(DT, Speed::constant(-1.0));
    assert!(dmp.phase().reversed());
    let (p1, v1, w1) = (dmp.pose().p(), dmp.pose().v(), dmp.pose().omega());
    let ev = (v1 + v0).norm() / v0.norm();
    let ew = (w1 + w0).norm() / w0.norm();
    eprintln!(
        "abrupt ν +1 → −1: |Δp| = {:.1e} m (|v| dt = {:.1e}), |v₁ + v₀|/|v₀| = {ev:.1e}, |ω₁ + ω₀|/|ω₀| = {ew:.1e}",
        (p1 - p0).norm(),
        v0.norm() * DT
    );
    assert!((p1 - (p0 - v0 * DT)).norm() < 0.02 * v0.norm() * DT);
    assert!(ev < 0.02 && ew < 0.02);
}

#[test]
fn streamed_acceleration_includes_the_nu_dot_term() {
    // Non-trivial ν(x) and a ramp of the external factor: a (and ω̇) must be the time derivative of the
    // streamed v (and ω), including ν̇ = ν̇_ext ν(x) + ν_ext ν'(x) ẋ (docs/methods.md §D.1).
    let mut dmp = learned();
    let n = dmp.phase().profile.v.len();
    dmp.phase_mut().profile.v = (0..n).map(|j| 1.0 + 0.4 * (0.9 * j as f64).sin()).collect();
    let r = dmp.rollout(DT, 2.5, |t| Speed { nu: 0.8 + 0.3 * t, nu_dot: 0.3 });
    let (mut ea, mut ew, mut amax, mut wmax) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for k in 1..r.t.len() - 1 {
        let fd = (r.v[k + 1] - r.v[k - 1]) / (2.0 * DT);
        ea = ea.max((fd - r.a[k]).norm());
        amax = amax.max(r.a[k].norm());
        let fd = (r.omega[k + 1] - r.omega[k - 1]) / (2.0 * DT);
        ew = ew.max((fd - r.omega_dot[k]).norm());
        wmax = wmax.max(r.omega_dot[k].norm());
    }
    // Without the ν̇ term the acceleration would be off by ν̇ z/τ = (ν̇/ν) v:
    let without: f64 = (1..r.t.len() - 1)
        .map(|k| (r.v[k] * ((r.nu[k + 1] - r.nu[k - 1]) / (2.0 * DT) / r.nu[k])).norm())
        .fold(0.0, f64::max);
    eprintln!("a vs central difference of v: max {ea:.1e} m/s² (max |a| {amax:.2}), ω̇: {ew:.1e} rad/s² (max {wmax:.2}); a ν̇-less a would be off by up to {without:.2e}");
    // Central differences of a smooth signal at 1 ms: O(dt² · jerk'') — stated tolerance 1e-3 relative.
    assert!(ea < 1e-3 * amax && ew < 1e-3 * wmax);
}

#[test]
fn speed_learning_recovers_a_recorded_profile() {
    // A pass in which ν(x_f) = 0.6 + 0.5 sin²(π s), s = −ln x_f/α_x ∈ [0, 1] (slow, fast in the middle,
    // slow), is recorded and encoded into vⱼ (docs/methods.md §D.4).
    let truth = |x: f64| {
        let s = (-x.ln() / crate::dmp::canonical::default_alpha_x()).clamp(0.0, 1.0);
        0.6 + 0.5 * (PI * s).sin().powi(2)
    };
    let mut dmp = learned();
    dmp.reset();
    let (mut xs, mut nus, mut ps) = (vec![], vec![], vec![]);
    while !dmp.phase().done() {
        let x = dmp.phase().forward_phase();
        xs.push(x);
        nus.push(truth(x));
        ps.push(dmp.pose().p());
        dmp.step(DT, Speed::constant(truth(x)));
    }
    dmp.learn_speed(&xs, &nus).unwrap();
    let grid: Vec<f64> =
        (0..=1000).map(|k| (-crate::dmp::canonical::default_alpha_x() * k as f64 / 1000.0).exp()).collect();
    let errs: Vec<f64> = grid.iter().map(|x| (dmp.phase().profile.eval(*x).0 - truth(*x)).abs()).collect();
    let max = errs.iter().cloned().fold(0.0, f64::max);
    let rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
    eprintln!(
        "speed learning with {} basis functions: |ν(x) − ν_rec(x)| max {max:.2e}, RMS {rms:.2e}",
        dmp.phase().profile.v.len()
    );
    assert!(max < 1e-2 && rms < 3e-3);
    // Replaying with ν_ext = 1 and the learned profile follows the recorded pass.
    dmp.reset();
    let mut ep = 0.0f64;
    for p in &ps {
        ep = ep.max((dmp.pose().p() - p).norm());
        dmp.step(DT, Speed::NOMINAL);
    }
    eprintln!("replay with the learned ν(x) vs the recorded pass: max position difference {ep:.2e} m");
    assert!(ep < 2e-3);
}

#[test]
fn model_json_and_state_round_trips() {
    let mut a = learned();
    let json = serde_json::to_string(&a.pose.model()).unwrap();
    let mut b = SsPose::new(a.config, PosePair::from_model(&serde_json::from_str(&json).unwrap()).unwrap()).unwrap();
    let ra = a.rollout(DT, 3.0, back_and_forth);
    let rb = b.rollout(DT, 3.0, back_and_forth);
    assert_eq!(ra.p, rb.p);
    assert_eq!(ra.q, rb.q);
    // FMU-state style: save while reversed, run on, restore, run on again — identical.
    a.reset();
    let mut t = 0.0;
    for _ in 0..1500 {
        a.step(DT, back_and_forth(t));
        t += DT;
    }
    assert!(a.phase().reversed());
    let s = a.state();
    let s_json: SsPoseState = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
    let run = |d: &mut SsPose| {
        let mut t = 1.5;
        let mut out = vec![];
        for _ in 0..1200 {
            d.step(DT, back_and_forth(t));
            t += DT;
            out.push((d.pose().p(), d.pose().q(), d.pose().a()));
        }
        out
    };
    let first = run(&mut a);
    a.set_state(&s_json);
    assert_eq!(first, run(&mut a));
    // A 10 ms communication step gives the same trajectory as ten 1 ms steps (same internal grid).
    a.reset();
    b.reset();
    for k in 0..200 {
        a.step(10.0 * DT, Speed { nu: 1.0 - 0.01 * k as f64, nu_dot: -1.0 });
        for i in 0..10 {
            b.step(DT, Speed { nu: 1.0 - 0.01 * k as f64 - i as f64 * DT, nu_dot: -1.0 });
        }
        assert!((a.pose().p() - b.pose().p()).norm() < 1e-12 && (a.pose().a() - b.pose().a()).norm() < 1e-9);
    }
}

#[test]
fn goal_change_keeps_reverse_start_mirrored() {
    let mut d = learned();
    let (g, qg) = d.pose().goal();
    let g2 = g + Vector3::new(0.05, -0.02, 0.03);
    d.pose_mut().set_goal(&g2, qg).unwrap();
    let r = d.rollout(DT, 4.0, |_| Speed::NOMINAL);
    eprintln!("goal change: end {:.2e} m from the new goal", (r.p.last().unwrap() - g2).norm());
    assert!((r.p.last().unwrap() - g2).norm() < 1e-4);
    assert!(matches!(d.pose_mut().set_start(&g, qg), Err(crate::dmp::error::DmpError::AlreadyStarted { .. })));
    d.reset();
    d.pose_mut().set_start(&(g - Vector3::new(0.3, 0.2, 0.0)), qg).unwrap();
}
