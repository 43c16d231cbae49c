//! Tests of the admittance + finite-time controller stack (docs/methods.md §F), deterministic. The
//! closed-loop checks run the controller on the perturbed arm of `closed_loop.rs` (§F.10 circle,
//! through admittance + joint command).

use super::closed_loop::*;
use super::*;
use crate::math::quaternion::Quat;
use crate::numerics::Rng;

/// The circle on the perturbed arm; `flip` reverses the adaptive law's sign (a test that can fail).
fn run_circle(name: &str, params: AdmittanceFtcParams, secs: f64, flip: bool) -> Metrics {
    run_circle_with(name, params, secs, |c| c.ftc_mut().network_mut().set_flip_sign(flip))
}

// ---- admittance (§F.1) ----------------------------------------------------------------------------

fn moving_target(t: f64) -> CartesianTarget {
    let ax = [0.3f64, -0.5, 0.8];
    let n = (ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]).sqrt();
    let ang = 0.7 * t;
    let r = [ax[0] / n * ang * 0.5, ax[1] / n * ang * 0.5, ax[2] / n * ang * 0.5];
    CartesianTarget {
        p: [0.4 + 0.1 * t.sin(), -0.2 * t, 0.3],
        v: [0.1 * t.cos(), -0.2, 0.0],
        quat: Quat::exp(&nalgebra::Vector3::from(r)).to_array(),
        omega: [ax[0] / n * 0.7, ax[1] / n * 0.7, ax[2] / n * 0.7],
    }
}

#[test]
fn admittance_with_zero_wrench_equals_desired_exactly() {
    for mass in [0.0, 2.0] {
        let p = AdmittanceParams { virtual_mass: [mass; 6], ..AdmittanceParams::default() };
        let mut a = Admittance::new(p).unwrap();
        for k in 0..5000 {
            let t = k as f64 * DT;
            let d = moving_target(t);
            let kk = [300.0 + 200.0 * t.sin(), 800.0, 50.0, 20.0 + 10.0 * t.cos(), 5.0, 0.0];
            let c = a.step(&d, &kk, &[0.0; 6], DT);
            assert_eq!((c.p, c.v, c.quat, c.omega), (d.p, d.v, d.quat, d.omega), "mass {mass}, step {k}");
        }
    }
}

/// Constant push: deflection F/K (exact steady state of the exponential integrator), orientation
/// too, with time-varying stiffness; the command returns after the push; q_e stays unit.
#[test]
fn admittance_push_deflects_by_f_over_k_and_returns() {
    for mass in [0.0, 0.5] {
        let p = AdmittanceParams {
            virtual_mass: [mass, mass, mass, mass * 0.01, mass * 0.01, mass * 0.01],
            ..AdmittanceParams::default()
        };
        let mut a = Admittance::new(p).unwrap();
        let kk = [400.0, 1000.0, 250.0, 30.0, 60.0, 15.0];
        let w = [8.0, -5.0, 3.0, 0.6, -0.9, 0.3];
        let mut c = a.step(&moving_target(0.0), &kk, &w, DT);
        for k in 1..3000 {
            c = a.step(&moving_target(k as f64 * DT), &kk, &w, DT);
            assert!((Quat::from_array(c.quat).norm() - 1.0).abs() < 1e-14);
        }
        let d = moving_target(2999.0 * DT);
        let (dp, dr) = a.deviation();
        for j in 0..3 {
            assert!(
                (c.p[j] - d.p[j] - w[j] / kk[j]).abs() < 1e-9,
                "mass {mass} axis {j}: {} vs {}",
                c.p[j] - d.p[j],
                w[j] / kk[j]
            );
            assert!((dp[j] - w[j] / kk[j]).abs() < 1e-9);
            // rotation: small-angle steady state ≈ τ/K (the coupling with ω_d makes it inexact)
            assert!(
                (dr[j] - w[3 + j] / kk[3 + j]).abs() < 0.02 * (w[3 + j] / kk[3 + j]).abs() + 2e-3,
                "mass {mass} rot {j}: {} vs {}",
                dr[j],
                w[3 + j] / kk[3 + j]
            );
        }
        // the orientation law: B(ω_r − ω_d) + K·2 log(z_r z̄_d) = τ (first order)
        if mass == 0.0 {
            let r = (Quat::from_array(c.quat) * Quat::from_array(d.quat).conj()).shortest().log();
            for j in 0..3 {
                let b = (kk[3 + j]).sqrt();
                let lhs = b * (c.omega[j] - d.omega[j]) + kk[3 + j] * 2.0 * r[j];
                assert!((lhs - w[3 + j]).abs() < 1e-9, "{lhs} vs {}", w[3 + j]);
            }
        }
        for k in 3000..6000 {
            c = a.step(&moving_target(k as f64 * DT), &kk, &[0.0; 6], DT);
        }
        let d = moving_target(5999.0 * DT);
        for j in 0..3 {
            assert!((c.p[j] - d.p[j]).abs() < 1e-6, "returns: {}", c.p[j] - d.p[j]);
        }
        let r = (Quat::from_array(c.quat) * Quat::from_array(d.quat).conj()).shortest().log();
        assert!(r.iter().all(|x| x.abs() < 1e-5), "rotation returns: {r:?}");
    }
}

// ---- funnel and barrier (§F.4–F.6) -------------------------------------------------------------

#[test]
fn barrier_is_clamped_near_and_beyond_the_funnel() {
    let p = FunnelParams { mu1: [0.5; 7], mu2: [2.0; 7], ..FunnelParams::default() };
    let (ka, kd) = p.k_a(0.0);
    assert_eq!(ka, 0.2);
    assert!((kd + 0.15).abs() < 1e-15);
    let (ka5, _) = p.k_a(50.0);
    assert!((ka5 - 0.05).abs() < 1e-15);
    // asymmetric: ρ = 0.4 for e ≥ 0, 0.1 for e < 0
    assert_eq!(funnel::barrier(&p, 0, 0.01, ka, kd, 0.6).rho, 0.4);
    assert_eq!(funnel::barrier(&p, 0, -0.01, ka, kd, 0.6).rho, 0.1);
    let inner = funnel::barrier(&p, 0, 0.99 * 0.4, ka, kd, 0.6);
    for e in [0.3999, 0.4, 0.5, 1e6] {
        let b = funnel::barrier(&p, 0, e, ka, kd, 0.6);
        assert!(b.k_v2.is_finite() && b.v1.is_finite() && b.k_v1.is_finite());
        assert_eq!((b.k_v2, b.k_v1, b.v1), (inner.k_v2, inner.k_v1, inner.v1), "e = {e}");
        assert_eq!(b.violation, e >= 0.4);
        assert_eq!(b.near, e < 0.4);
    }
    let b = funnel::barrier(&p, 0, 0.2, ka, kd, 0.6);
    assert!((b.k_v2 - 0.2 / (0.16 - 0.04)).abs() < 1e-12 && !b.near && !b.violation);
    assert!((b.k_v1 - 0.2f64.powf(0.2) * 0.12f64.powf(0.4)).abs() < 1e-12);
    assert_eq!(funnel::spow(-8.0, 1.0 / 3.0), -2.0);
}

// ---- closed loop (§F.10) ------------------------------------------------------------------------

/// (b) Γ = 0 and (c) adaptation on the perturbed WAM, seed gains: the funnel holds throughout,
/// adaptation lowers the second-half error, the weights stay bounded; the wrong adaptive-law sign
/// makes the metrics worse (so this test can fail).
#[test]
fn circle_on_perturbed_wam_holds_funnel_and_adaptation_helps() {
    let b = run_circle("wam", params("wam", 0.0, 0.05), 20.0, false);
    report("wam (b) Γ=0, k∞=0.05", &b);
    let c = run_circle("wam", params("wam", 100.0, 0.05), 20.0, false);
    report("wam (c) Γ=100, k∞=0.05", &c);
    let w = run_circle("wam", params("wam", 100.0, 0.05), 20.0, true);
    report("wam wrong-sign Γ=100, k∞=0.05", &w);
    eprintln!("wrong sign: refused at {:?}", w.refused_at);
    for (l, m) in [("b", &b), ("c", &c)] {
        assert!(m.max_ratio < 1.0 && m.counters.violation_steps == 0, "({l}) left the funnel: {}", m.max_ratio);
    }
    assert_eq!(b.max_weight, 0.0, "Γ = 0 must not adapt");
    assert!(
        c.rmse_joint[1] < 0.5 * b.rmse_joint[1],
        "adaptation must lower the 2nd-half error: {} vs {}",
        c.rmse_joint[1],
        b.rmse_joint[1]
    );
    assert!(c.rmse_cart[1] < b.rmse_cart[1]);
    // bounded: finite and far below the σ-cap; still growing slowly on the 2nd lap (not converged)
    assert!(
        c.max_weight.is_finite() && c.max_weight < 1e3 && c.max_weight < 3.0 * c.max_weight_first_half,
        "weights: {} (1st half {})",
        c.max_weight,
        c.max_weight_first_half
    );
    assert!(b.refused_at.is_none() && c.refused_at.is_none());
    // With the network at the reference the wrong sign is positive feedback through the weights
    // alone: the plant runs away (measured: refused at t = 11.4 s); a slower failure would
    // have to show as a larger error.
    assert!(
        w.refused_at.is_some() || (w.rmse_joint[1] > 1.5 * c.rmse_joint[1] && w.rmse_joint[1] > b.rmse_joint[1]),
        "wrong sign must be worse: {} vs {} / {}",
        w.rmse_joint[1],
        c.rmse_joint[1],
        b.rmse_joint[1]
    );
}

/// The tightened funnel of the issue (k∞ = 0.01): (b) and (c) hold it; (c) better in the 2nd half.
#[test]
fn circle_on_perturbed_wam_tight_funnel() {
    let b = run_circle("wam", params("wam", 0.0, 0.01), 20.0, false);
    report("wam (b) Γ=0, k∞=0.01", &b);
    let c = run_circle("wam", params("wam", 100.0, 0.01), 20.0, false);
    report("wam (c) Γ=100, k∞=0.01", &c);
    for m in [&b, &c] {
        assert!(m.max_ratio < 1.0 && m.counters.violation_steps == 0);
    }
    assert!(c.rmse_joint[1] < b.rmse_joint[1]);
}

#[test]
fn circle_on_perturbed_lwr4_holds_funnel_and_adaptation_helps() {
    let b = run_circle("lwr4", params("lwr4", 0.0, 0.05), 20.0, false);
    report("lwr4 (b) Γ=0, k∞=0.05", &b);
    let c = run_circle("lwr4", params("lwr4", 100.0, 0.05), 20.0, false);
    report("lwr4 (c) Γ=100, k∞=0.05", &c);
    for m in [&b, &c] {
        assert!(m.max_ratio < 1.0 && m.counters.violation_steps == 0);
    }
    assert!(c.rmse_joint[1] < b.rmse_joint[1]);
}

/// §F.5: the analytic α̇ contains |e₁|^(2γ−2) ė₁ and spikes where e₁ crosses 0 (at the start e₁ = 0
/// exactly while ė₁ ≠ 0); the filtered α̇ keeps the torque bounded.
#[test]
fn filtered_alpha_dot_keeps_torque_bounded_where_analytic_spikes() {
    let f = run_circle("wam", params("wam", 0.0, 0.05), 3.0, false);
    report("wam filtered α̇ (3 s)", &f);
    let mut pa = params("wam", 0.0, 0.05);
    pa.ftc.alpha_dot = AlphaDot::Analytic;
    let a = run_circle("wam", pa, 3.0, false);
    report("wam analytic α̇ (3 s)", &a);
    assert!(a.max_alpha_dot > 100.0 * f.max_alpha_dot, "{} vs {}", a.max_alpha_dot, f.max_alpha_dot);
    assert!(a.max_tau_raw > 10.0 * f.max_tau_raw, "{} vs {}", a.max_tau_raw, f.max_tau_raw);
    assert!(a.counters.saturated_steps > 0 && f.counters.saturated_steps == 0);
}

// ---- push through the whole stack ---------------------------------------------------------------

/// Holding the home pose, a 10 N push along x (and 8 N along z) for 1 s, measured by the
/// controller and applied to the plant: the tool yields by ≈ F/K and returns afterwards.
#[test]
fn push_moves_the_command_and_the_arm_returns() {
    let name = "wam";
    let nom = nominal(name);
    // Tightened funnel (k∞ = 0.01): at the seed's k∞ = 0.05 the WAM wrist already sits at ≈ 0.85ρ
    // from the model error alone (see the circle tests), so any motion of the command breaches it.
    let mut ctl = AdmittanceFtc::new(&nom, params(name, 100.0, 0.01)).unwrap();
    let q0 = home(name);
    let pose = nom.tool_pose(&q0);
    let quat = Quat::from_rotation_matrix(&pose.r).to_array();
    let p0 = [pose.p.x, pose.p.y, pose.p.z];
    let mut plant = Plant { arm: perturbed(name), q: q0, qd: [0.0; 7] };
    let f = [10.0, 0.0, 8.0];
    let mut max_ratio = 0.0f64;
    let (mut during, mut cmd_during, mut after) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    for k in 0..10000 {
        let t = k as f64 * DT;
        // a hand-like push: 0.3 s smooth ramps, 1 s at full force from t = 5 s (after the network
        // has learnt the payload at the held pose)
        let ramp = |x: f64| {
            let x = x.clamp(0.0, 1.0);
            x * x * (3.0 - 2.0 * x)
        };
        let level = ramp((t - 4.7) / 0.3) * (1.0 - ramp((t - 6.0) / 0.3));
        let push = f.map(|x| x * level);
        let o = *ctl.step(t, &input(p0, [0.0; 3], quat, plant.q, plant.qd, push)).unwrap();
        let tp = plant.arm.tool_pose(&plant.q).p;
        if k == 5999 {
            during = [tp.x - p0[0], tp.y - p0[1], tp.z - p0[2]];
            cmd_during = [o.pose.p[0] - p0[0], o.pose.p[1] - p0[1], o.pose.p[2] - p0[2]];
        }
        if k == 9999 {
            after = [tp.x - p0[0], tp.y - p0[1], tp.z - p0[2]];
        }
        assert!(o.ftc.violation.iter().all(|v| !v), "t = {t}: e1 {:?} rho {:?}", o.ftc.e1, o.ftc.rho);
        max_ratio = max_ratio.max((0..7).map(|i| o.ftc.e1[i].abs() / o.ftc.rho[i]).fold(0.0, f64::max));
        plant.step(&o.ftc.tau, &[push[0], push[1], push[2], 0.0, 0.0, 0.0], DT);
    }
    // Before the push (t = 3 s) the arm sits at the held pose with the model-error offset; measure
    // the deflection relative to that.
    eprintln!("push: command deflection {cmd_during:?} m, tool deflection {during:?} m (F/K = [0.02, 0, 0.016]), at t = 10 s {after:?} m, max |e|/ρ {max_ratio:.3}");
    assert!((cmd_during[0] - 0.02).abs() < 1e-6 && (cmd_during[2] - 0.016).abs() < 1e-6 && cmd_during[1].abs() < 1e-9);
    assert!(
        (during[0] - 0.02).abs() < 0.002 && (during[2] - 0.016).abs() < 0.002 && during[1].abs() < 0.002,
        "{during:?}"
    );
    assert!(after.iter().all(|x| x.abs() < 0.002), "{after:?}");
}

/// Sensor noise on the wrench (white, 0.5 N per force axis, 0.05 N m per moment axis, 1 kHz; the
/// issue's robustness level) must not become a white velocity command (wrench_filter.rs): the
/// default filter (two 10 ms stages) lowers the command's velocity noise by at most the predicted
/// factor √(g⁴(1 + a²)/(1 − a²)³) ≈ 0.16 (g = 1 − e^{−Δt/τ}, a = 1 − g; the admittance's own K δ
/// term lowers it a bit more: 0.135 measured),
/// and leaves the static deflection F/K of a steady push unchanged.
#[test]
fn wrench_noise_is_filtered_before_the_admittance() {
    let name = "wam";
    let nom = nominal(name);
    let q0 = home(name);
    let pose = nom.tool_pose(&q0);
    let quat = Quat::from_rotation_matrix(&pose.r).to_array();
    let p0 = [pose.p.x, pose.p.y, pose.p.z];
    let velocity_noise = |tau: f64, bias: [f64; 3]| -> (f64, [f64; 3]) {
        let mut p = params(name, 0.0, 0.05);
        p.wrench_filter_tau = tau;
        let mut ctl = AdmittanceFtc::new(&nom, p).unwrap();
        let mut rng = Rng::new(0x2545F4914F6CDD1D);
        let mut gauss = || rng.normal();
        let (mut acc, mut n, mut dev) = (0.0, 0, [0.0; 3]);
        for k in 0..4000 {
            let f = [bias[0] + 0.5 * gauss(), bias[1] + 0.5 * gauss(), bias[2] + 0.5 * gauss()];
            let mut x = input(p0, [0.0; 3], quat, q0, [0.0; 7], f);
            x.m_ext = [0.05 * gauss(), 0.05 * gauss(), 0.05 * gauss()];
            let o = *ctl.step(k as f64 * DT, &x).unwrap();
            if k >= 1000 {
                acc += o.pose.v.iter().map(|v| v * v).sum::<f64>() / 3.0;
                n += 1;
                for j in 0..3 {
                    dev[j] += (o.pose.p[j] - p0[j]) / 3000.0;
                }
            }
        }
        ((acc / n as f64).sqrt(), dev)
    };
    let (raw, _) = velocity_noise(0.0, [0.0; 3]);
    let (filtered, _) = velocity_noise(0.01, [0.0; 3]);
    let (_, dev) = velocity_noise(0.01, [10.0, -5.0, 2.5]);
    eprintln!("command velocity noise: unfiltered {:.2} mm/s, 10 ms filter {:.2} mm/s; mean deflection under a 10 N push {dev:?}", 1e3 * raw, 1e3 * filtered);
    // unfiltered: ≈ σ/B = 0.5/√500 = 22 mm/s
    assert!((raw - 0.5 / 500f64.sqrt()).abs() < 0.1 * raw, "{raw}");
    assert!(filtered < 0.17 * raw, "{filtered} vs {raw}");
    for (d, f) in dev.iter().zip([10.0, -5.0, 2.5]) {
        assert!((d - f / 500.0).abs() < 2e-4, "{dev:?}");
    }
}

// ---- safety: violation, bad inputs --------------------------------------------------------------

/// The arm starts outside the funnel (e₁ = 0.3 rad on joint 4 > ρ(0) = 0.2): the fallback law
/// (barrier terms at their (1 − ε)ρ value) keeps every torque finite and within the limits, the
/// violation is flagged and counted, and the error comes back inside the funnel.
#[test]
fn funnel_violation_falls_back_and_recovers() {
    let name = "wam";
    let nom = nominal(name);
    let mut ftc = Ftc::new(&nom, FtcParams::default(), DT).unwrap();
    let q0 = home(name);
    let mut plant = Plant { arm: perturbed(name), q: q0, qd: [0.0; 7] };
    plant.q[3] += 0.3;
    let r = JointRef { q: q0, qd: [0.0; 7], qdd: [0.0; 7] };
    let (mut first_violation, mut inside_at) = (None, None);
    let mut max_ratio_late = 0.0f64;
    for k in 0..5000 {
        let t = k as f64 * DT;
        let o = *ftc.step(t, &plant.q, &plant.qd, &r, &[0.0; 6]).unwrap();
        for i in 0..7 {
            assert!(o.tau[i].is_finite() && o.tau[i].abs() <= nom.links[i].torque_limit);
        }
        if k == 0 {
            first_violation = Some(o.violation[3]);
            assert!(o.violation_started[3] && o.saturated.iter().any(|&s| s));
        }
        if inside_at.is_none() && o.violation.iter().all(|v| !v) {
            inside_at = Some(t);
        }
        if t >= 2.0 {
            max_ratio_late = max_ratio_late.max((0..7).map(|i| o.e1[i].abs() / o.rho[i]).fold(0.0, f64::max));
        }
        plant.step(&o.tau, &[0.0; 6], DT);
    }
    let c = ftc.counters();
    eprintln!("violation: first back inside at t = {inside_at:?} s, max |e|/ρ for t ≥ 2 s {max_ratio_late:.3}, counters {c:?}");
    assert_eq!(first_violation, Some(true));
    assert!(c.violation_steps > 0 && c.violation_episodes >= 1 && c.saturation_episodes >= 1);
    assert!(inside_at.unwrap() < 1.0);
    // With torque limits the theory's invariance does not hold while saturated (§F.10): the error
    // may re-cross the shrinking funnel during the recovery, but it settles inside.
    assert!(max_ratio_late < 1.0, "settles inside the funnel");
}

/// NaN / Inf / huge inputs: typed errors, no state change (the next good step is bit-identical to a
/// controller that never saw them), never a NaN torque.
#[test]
fn bad_inputs_are_rejected_without_state_change() {
    let name = "wam";
    let nom = nominal(name);
    let mk = || AdmittanceFtc::new(&nom, params(name, 100.0, 0.05)).unwrap();
    let (mut a, mut b) = (mk(), mk());
    let q0 = home(name);
    let pose = nom.tool_pose(&q0);
    let quat = Quat::from_rotation_matrix(&pose.r).to_array();
    let pc = [pose.p.x, pose.p.y, pose.p.z];
    let mut plant = Plant { arm: perturbed(name), q: q0, qd: [0.0; 7] };
    let nan = f64::NAN;
    for k in 0..1500 {
        let t = k as f64 * DT;
        let (p, v) = circle(&pc, t);
        let good = input(p, v, quat, plant.q, plant.qd, [0.0; 3]);
        if k % 100 == 50 {
            let mut bads = Vec::new();
            let mut x = good;
            x.q[2] = nan;
            bads.push((x, StepError::NonFinite { what: "q" }));
            let mut x = good;
            x.qd[0] = f64::INFINITY;
            bads.push((x, StepError::NonFinite { what: "qd" }));
            let mut x = good;
            x.q[1] = 1e200;
            bads.push((x, StepError::OutOfRange { what: "q" }));
            let mut x = good;
            x.qd[6] = -1e300;
            bads.push((x, StepError::OutOfRange { what: "qd" }));
            let mut x = good;
            x.f_ext[1] = 1e30;
            bads.push((x, StepError::OutOfRange { what: "f_ext" }));
            let mut x = good;
            x.m_ext[1] = nan;
            bads.push((x, StepError::NonFinite { what: "m_ext" }));
            let mut x = good;
            x.k_ref[3] = -1.0;
            bads.push((x, StepError::OutOfRange { what: "K_ref" }));
            let mut x = good;
            x.quat_ref = [0.0; 4];
            bads.push((x, StepError::BadQuaternion));
            let mut x = good;
            x.p_ref[0] = nan;
            bads.push((x, StepError::NonFinite { what: "p_ref" }));
            for (x, want) in bads {
                assert_eq!(a.step(t, &x).map(|_| ()), Err(want));
            }
            assert_eq!(a.step(nan, &good).map(|_| ()), Err(StepError::NonFinite { what: "t" }));
            let h = a.hold_torque(&plant.q);
            assert!(h.iter().enumerate().all(|(i, x)| x.is_finite() && x.abs() <= nom.links[i].torque_limit));
        }
        let oa = *a.step(t, &good).unwrap();
        let ob = *b.step(t, &good).unwrap();
        assert_eq!(oa, ob, "step {k}: a rejected input changed the state");
        plant.step(&oa.ftc.tau, &[0.0; 6], DT);
    }
    assert_eq!(a.ftc().counters().rejected_inputs, 15 * 10);
    assert_eq!(b.ftc().counters().rejected_inputs, 0);
}

// ---- state export -------------------------------------------------------------------------------

#[test]
fn state_round_trip_continues_bit_identically() {
    let name = "wam";
    let nom = nominal(name);
    let mk = || AdmittanceFtc::new(&nom, params(name, 100.0, 0.05)).unwrap();
    let mut a = mk();
    let q0 = home(name);
    let pose = nom.tool_pose(&q0);
    let quat = Quat::from_rotation_matrix(&pose.r).to_array();
    let pc = [pose.p.x, pose.p.y, pose.p.z];
    let mut plant = Plant { arm: perturbed(name), q: q0, qd: [0.0; 7] };
    let run =
        |c: &mut AdmittanceFtc, plant: &mut Plant, from: usize, to: usize, push: bool| -> Vec<AdmittanceFtcOutput> {
            let mut v = Vec::new();
            for k in from..to {
                let t = k as f64 * DT;
                let (p, vv) = circle(&pc, t);
                let f = if push && k % 700 < 300 { [5.0, -3.0, 2.0] } else { [0.0; 3] };
                let o = *c.step(t, &input(p, vv, quat, plant.q, plant.qd, f)).unwrap();
                v.push(o);
                plant.step(&o.ftc.tau, &[f[0], f[1], f[2], 0.0, 0.0, 0.0], DT);
            }
            v
        };
    run(&mut a, &mut plant, 0, 3000, true);
    let mut buf = vec![0.0; a.state_len()];
    a.save(&mut buf).unwrap();
    let plant_q = (plant.q, plant.qd);
    let cont_a = run(&mut a, &mut plant, 3000, 4000, true);
    let mut b = mk();
    b.load(&buf).unwrap();
    assert_eq!(*b.output(), {
        // the restored output is the one at the save point
        let mut c = mk();
        c.load(&buf).unwrap();
        *c.output()
    });
    let mut buf2 = vec![0.0; b.state_len()];
    b.save(&mut buf2).unwrap();
    assert_eq!(buf, buf2);
    let mut plant_b = Plant { arm: perturbed(name), q: plant_q.0, qd: plant_q.1 };
    let cont_b = run(&mut b, &mut plant_b, 3000, 4000, true);
    assert_eq!(cont_a, cont_b, "restored controller must continue bit-identically");
    assert!(b.ftc().network().count() > 0 && b.ftc().network().weight_norms().iter().any(|&w| w > 0.0));
    eprintln!(
        "state: {} f64 values ({} RBF nodes of capacity {})",
        a.state_len(),
        b.ftc().network().count(),
        b.params().ftc.rbf.capacity
    );
    // rejections: length, header, NaN, bad flag — all leave the controller unchanged
    let mut c = mk();
    let mut before = vec![0.0; c.state_len()];
    c.save(&mut before).unwrap();
    assert!(matches!(c.load(&buf[1..]), Err(StateError::Length { .. })));
    let mut bad = buf.clone();
    bad[2] += 1.0;
    assert_eq!(c.load(&bad), Err(StateError::Header));
    let mut bad = buf.clone();
    let last = bad.len() - 30;
    bad[last] = f64::NAN;
    assert!(matches!(c.load(&bad), Err(StateError::Invalid { .. })));
    let mut bad = buf.clone();
    bad[3 + WrenchFilter::STATE_LEN + Admittance::STATE_LEN + JointCommand::<7>::STATE_LEN] = 0.5; // `started` flag of the controller
    assert!(matches!(c.load(&bad), Err(StateError::Invalid { .. })));
    let mut bad = buf.clone();
    bad[3 + 12] = 2.0; // `started` flag of the wrench filter
    assert!(matches!(c.load(&bad), Err(StateError::Invalid { .. })));
    let mut after = vec![0.0; c.state_len()];
    c.save(&mut after).unwrap();
    assert_eq!(before, after, "failed loads must not change the controller");
}

// ---- n = 6: no redundancy (docs/methods.md §F.2) ----------------------------------------------------

/// The joint command of an arm tracking a 5 cm circle (0.2 Hz, orientation held) from `q0` with the
/// IK's posture term pulling towards `rest_a` and `rest_b`: (max |q̇_r(a) − q̇_r(b)| [rad/s], max
/// position error of FK(q_r) [m]).
fn circle_with_two_rest_postures<const N: usize>(arm: &Arm<N>, q0: [f64; N], rest_b: [f64; N]) -> (f64, f64) {
    let dt = 1e-3;
    let make = |rest| JointCommand::new(arm, DiffIkSettings::new(dt, rest), JointCommandParams::default()).unwrap();
    let (mut a, mut b) = (make(q0), make(rest_b));
    let start = arm.tool_pose(&q0);
    let quat = Quat::from_rotation_matrix(&start.r).to_array();
    let (r, w) = (0.05, 2.0 * std::f64::consts::PI * 0.2);
    let (mut qd_gap, mut track) = (0.0f64, 0.0f64);
    for k in 0..5000 {
        let t = k as f64 * dt;
        let p = [start.p[0] + r * ((w * t).cos() - 1.0), start.p[1] + r * (w * t).sin(), start.p[2]];
        let cmd = CommandPose { p, v: [-r * w * (w * t).sin(), r * w * (w * t).cos(), 0.0], quat, omega: [0.0; 3] };
        let (ja, jb) = (a.step(&q0, &cmd).unwrap(), b.step(&q0, &cmd).unwrap());
        qd_gap = (0..N).fold(qd_gap, |m, i| m.max((ja.qd[i] - jb.qd[i]).abs()));
        let at = arm.tool_pose(&ja.q).p;
        track = track.max(((at[0] - p[0]).powi(2) + (at[1] - p[1]).powi(2) + (at[2] - p[2]).powi(2)).sqrt());
    }
    (qd_gap, track)
}

#[test]
fn a_six_joint_arm_tracks_and_its_posture_term_has_no_null_space_to_act_in() {
    let ur5e: Arm<6> = Arm::from_json(include_str!("../../../robots/ur5e.json"), "ur5e.json").unwrap();
    // Elbow up, wrist bent: away from the UR's shoulder, elbow and wrist singularities.
    let q0 = [0.0, -1.2, 1.5, -1.9, -1.57, 0.3];
    let (gap, track) = circle_with_two_rest_postures(&ur5e, q0, [0.8, -0.4, 0.6, -0.5, -0.8, 1.2]);
    println!("UR5e: max |qd_r(rest a) - qd_r(rest b)| = {gap:.3e} rad/s, max tracking error {track:.3e} m");
    // The 6x6 task Jacobian has full rank: the task fixes qd_r, the posture term (projected into
    // the null space) has nothing left to act on; what remains is the QP's tolerance.
    assert!(gap < 1e-6, "{gap}"); // measured 6.6e-9 rad/s
    assert!(track < 1e-5, "{track}"); // measured 4.4e-7 m
                                      // The same circle on the 7-joint LWR-4: the redundant joint follows the posture (a test that can fail).
    let lwr4: Arm<7> = Arm::from_json(include_str!("../../../robots/lwr4.json"), "lwr4.json").unwrap();
    let q7 = [0.0, 0.6, 0.0, -1.4, 0.0, 0.9, 0.0];
    let (gap7, track7) = circle_with_two_rest_postures(&lwr4, q7, [0.8, 0.2, 0.7, -1.0, 0.5, 0.4, 0.6]);
    println!("LWR-4: max |qd_r(rest a) - qd_r(rest b)| = {gap7:.3e} rad/s, max tracking error {track7:.3e} m");
    assert!(gap7 > 1e-3, "with a null space the posture changes qd_r: {gap7}"); // measured 4.0e-2 rad/s
    assert!(track7 < 1e-5, "{track7}"); // measured 4.5e-7 m
}
