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
    /// The step the controller refused (the plant ran away), if any.
    refused_at: Option<f64>,
}

/// Joint 4 starts `e0` off its reference (inside ρ(0) = 0.2 rad), its torque limit `lim4` [N·m]
/// (the WAM's is 26.8), 5 s.
fn saturating_recovery(p: FtcParams, e0: f64, lim4: f64) -> Recovery {
    let name = "wam";
    let nom = nominal(name);
    let mut p = p;
    let mut lim: [f64; 7] = std::array::from_fn(|i| nom.links[i].torque_limit);
    lim[3] = lim4;
    p.torque_limit = Some(lim);
    let mut ftc = Ftc::new(&nom, p, DT).unwrap();
    let q0 = home(name);
    let mut plant = Plant { arm: perturbed(name), q: q0, qd: [0.0; 7] };
    plant.q[3] += e0;
    let r = JointRef { q: q0, qd: [0.0; 7], qdd: [0.0; 7] };
    let mut out = Recovery {
        late_violation_steps: 0,
        max_widening: 0.0,
        widened_s: 0.0,
        back_to_nominal_at: 0.0,
        saturated_steps: 0,
        refused_at: None,
    };
    let mut inside_once = false;
    for k in 0..5000 {
        let t = k as f64 * DT;
        let Ok(o) = ftc.step(t, &plant.q, &plant.qd, &r, &[0.0; 6]).copied() else {
            out.refused_at = Some(t);
            break;
        };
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

/// Over a grid of initial errors of joint 4 (0.19 rad inside ρ(0) = 0.2 rad; 0.3 rad outside it, where
/// the recovery starts in violation) and joint-4 torque limits: wherever the torque saturates, the
/// funnel in force widens, the error stays inside it once inside, and the funnel is back within 1 %
/// of the nominal one well before the end; where nothing saturates nothing widens. Some cases must
/// saturate (measured: e.g. 0.19 rad at 12 N·m, 75 saturated steps, widening 0.092 rad, back at 1.58 s),
/// and from 0.3 rad the law without the widening must re-cross the shrinking funnel during the
/// saturated recovery (measured: 76, 146 steps outside at 26.8, 15 N·m; at 12 N·m the plant runs away)
/// while the law with it stays inside (widening 0.30, 0.60, 0.91 rad, back at 1.86, 2.04, 2.16 s).
#[test]
fn under_saturation_the_error_stays_in_the_widened_funnel_which_returns_to_nominal() {
    let mut saturating = 0;
    for e0 in [0.19, 0.3] {
        for lim4 in [12.0, 15.0, 26.8] {
            let on = saturating_recovery(FtcParams::default(), e0, lim4);
            let off = saturating_recovery(without_widening(FtcParams::default()), e0, lim4);
            eprintln!(
                "e0 {e0} rad, joint-4 limit {lim4} N·m: widening on: {} late steps outside, max widening {:.4} rad, \
                 widened {:.3} s, back to nominal (1 %) at {:.3} s, {} saturated steps, refused {:?}; \
                 off: {} late steps outside, {} saturated steps, refused {:?}",
                on.late_violation_steps,
                on.max_widening,
                on.widened_s,
                on.back_to_nominal_at,
                on.saturated_steps,
                on.refused_at,
                off.late_violation_steps,
                off.saturated_steps,
                off.refused_at
            );
            assert_eq!(off.max_widening, 0.0);
            if on.saturated_steps == 0 {
                assert_eq!(on.max_widening, 0.0, "no saturation, no widening");
                continue;
            }
            saturating += 1;
            if e0 > 0.2 {
                assert!(
                    off.late_violation_steps > 0 || off.refused_at.is_some(),
                    "e0 {e0}, lim {lim4}: without the widening the recovery should leave the funnel"
                );
            }
            assert!(on.refused_at.is_none(), "e0 {e0}, lim {lim4}: the plant ran away with the widening");
            assert_eq!(on.late_violation_steps, 0, "e0 {e0}, lim {lim4}: left the funnel in force");
            assert!(on.max_widening > 0.0);
            assert!(on.back_to_nominal_at < 4.0, "e0 {e0}, lim {lim4}: not back to nominal: {}", on.back_to_nominal_at);
        }
    }
    assert!(saturating >= 2, "the grid must saturate somewhere (else the test proves nothing)");
}
