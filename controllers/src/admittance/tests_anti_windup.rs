//! The anti-windup funnel widening (docs/methods.md §F.11) in closed loop on the perturbed arm of
//! `closed_loop.rs`: bit-identical to the law without it while nothing saturates; under saturation
//! the error stays inside the funnel in force and the funnel returns to the nominal one.

use super::closed_loop::*;
use super::*;

fn without_widening(mut p: FtcParams) -> FtcParams {
    p.anti_windup.gain = 0.0;
    p
}

/// The §F.10 circle (no saturation on it, checked): every output of every step is the same, bit for
/// bit, with the widening on (default) and off.
#[test]
fn no_saturation_means_bit_identical_to_the_law_without_widening() {
    let on = params("wam", 100.0, 0.01);
    let mut off = on;
    off.ftc = without_widening(on.ftc);
    let nom = nominal("wam");
    let (mut a, mut b) = (AdmittanceFtc::new(&nom, on).unwrap(), AdmittanceFtc::new(&nom, off).unwrap());
    let q0 = home("wam");
    let pose = nom.tool_pose(&q0);
    let quat = crate::math::quaternion::Quat::from_rotation_matrix(&pose.r).to_array();
    let pc = [pose.p.x, pose.p.y, pose.p.z];
    let mut plant = Plant { arm: perturbed("wam"), q: q0, qd: [0.0; 7] };
    for k in 0..6000 {
        let t = k as f64 * DT;
        let (p, v) = circle(&pc, t);
        let x = input(p, v, quat, plant.q, plant.qd, [0.0; 3]);
        let (oa, ob) = (*a.step(t, &x).unwrap(), *b.step(t, &x).unwrap());
        assert_eq!(oa, ob, "step {k}");
        assert_eq!(oa.ftc.rho_widened, oa.ftc.rho, "step {k}");
        plant.step(&oa.ftc.tau, &[0.0; 6], DT);
    }
    assert_eq!(a.ftc().counters().saturation_episodes, 0, "the comparison needs a run without saturation");
}

struct Recovery {
    /// Steps with |e₁| ≥ the funnel in force after the error first came back inside.
    late_violation_steps: usize,
    /// max over joints and steps of the widening χ₁ [rad] and the time it was > 1e-3 ρ [s].
    max_widening: f64,
    widened_s: f64,
    /// Last time the funnel in force differed from the nominal one by more than 1 % of ρ [s].
    back_to_nominal_at: f64,
    saturated_steps: u64,
}

/// Joint 4 starts 0.15 rad off its reference, inside ρ(0) = 0.2 rad: the law's first torques exceed
/// the WAM's limits, so the recovery saturates for a while.
fn saturating_recovery(p: FtcParams) -> Recovery {
    let name = "wam";
    let nom = nominal(name);
    let mut ftc = Ftc::new(&nom, p, DT).unwrap();
    let q0 = home(name);
    let mut plant = Plant { arm: perturbed(name), q: q0, qd: [0.0; 7] };
    plant.q[3] += 0.15;
    let r = JointRef { q: q0, qd: [0.0; 7], qdd: [0.0; 7] };
    let mut out =
        Recovery { late_violation_steps: 0, max_widening: 0.0, widened_s: 0.0, back_to_nominal_at: 0.0, saturated_steps: 0 };
    let mut inside_once = false;
    for k in 0..5000 {
        let t = k as f64 * DT;
        let o = *ftc.step(t, &plant.q, &plant.qd, &r, &[0.0; 6]).unwrap();
        let inside = (0..7).all(|i| o.e1[i].abs() < o.rho_widened[i]);
        inside_once |= inside;
        if inside_once && !inside {
            out.late_violation_steps += 1;
        }
        let w = (0..7).map(|i| o.rho_widened[i] - o.rho[i]).fold(0.0, f64::max);
        out.max_widening = out.max_widening.max(w);
        if (0..7).any(|i| o.rho_widened[i] - o.rho[i] > 1e-3 * o.rho[i]) {
            out.widened_s += DT;
        }
        if (0..7).any(|i| o.rho_widened[i] - o.rho[i] > 1e-2 * o.rho[i]) {
            out.back_to_nominal_at = t + DT;
        }
        plant.step(&o.tau, &[0.0; 6], DT);
    }
    out.saturated_steps = ftc.counters().saturated_steps;
    out
}

#[test]
fn under_saturation_the_error_stays_in_the_widened_funnel_which_returns_to_nominal() {
    let on = saturating_recovery(FtcParams::default());
    let off = saturating_recovery(without_widening(FtcParams::default()));
    eprintln!(
        "saturating recovery: widening on: {} late steps outside, max widening {:.4} rad, widened {:.3} s, \
         back to nominal (1 %) at {:.3} s, {} saturated steps; off: {} late steps outside, {} saturated steps",
        on.late_violation_steps,
        on.max_widening,
        on.widened_s,
        on.back_to_nominal_at,
        on.saturated_steps,
        off.late_violation_steps,
        off.saturated_steps
    );
    assert!(off.saturated_steps > 0 && on.saturated_steps > 0, "the case must saturate");
    assert!(off.late_violation_steps > 0, "without the widening the error must leave the funnel (else the case proves nothing)");
    assert_eq!(on.late_violation_steps, 0, "the error must stay inside the funnel in force");
    assert_eq!(off.max_widening, 0.0);
    assert!(on.max_widening > 0.0);
    assert!(on.back_to_nominal_at < 4.0, "the widening must decay back: {} s", on.back_to_nominal_at);
}
