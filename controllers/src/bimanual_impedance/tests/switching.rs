//! The estimator's wrench pre-filter and the W_a switch (re-anchoring, minimum-jerk blend back).

use super::{free_input, rig, work_offset, Q_WORK};
use crate::bimanual_impedance::jacobians::{PairKinematics, Vec12};
use crate::bimanual_impedance::task_switch::TaskSwitch;
use crate::bimanual_impedance::wrench_filter::WrenchFilter;
use crate::bimanual_impedance::{BimanualImpedance, BimanualImpedanceParams, Nominal};
use crate::dmp::bimanual::{AbsRel, AbsRelRates, Twist};
use crate::math::quaternion::Quat;
use nalgebra::{SVector, Vector3};

#[test]
fn the_pre_filter_is_the_first_order_low_pass() {
    // A unit step after a first sample of 0: y_k = 1 − (τ/(τ + h))^k, the discretised e^(−t/τ).
    let (tau, h) = (0.01, 1e-3);
    let mut f = WrenchFilter::default();
    let zero = Vec12::zeros();
    assert_eq!(f.apply(&zero, tau, h), zero, "starts at the first sample");
    let one = Vec12::repeat(1.0);
    let mut worst = 0.0f64;
    for k in 1..=50 {
        let y = f.apply(&one, tau, h);
        worst = worst.max((y[5] - (1.0 - (tau / (tau + h)).powi(k))).abs());
    }
    assert!(worst < 1e-15, "{worst}");
    // 10 ms at 1 kHz: 63 % after ~τ (11 samples), and τ = 0 passes the input through.
    let mut raw = WrenchFilter::default();
    raw.apply(&zero, 0.0, h);
    assert_eq!(raw.apply(&one, 0.0, h), one);
}

fn nominal_at(t: f64) -> Nominal {
    // A moving absolute nominal (translation and a rotation about a fixed tilted axis).
    let axis = Vector3::new(0.2, -0.4, 0.9).normalize();
    let (th, thd, thdd) = (0.3 * t * t, 0.6 * t, 0.6);
    let q_a = Quat::from_rotation_vector(&(axis * th)) * Quat::from_axis_angle(&Vector3::x(), 0.4);
    Nominal {
        pose: AbsRel {
            p_a: Vector3::new(0.5 + 0.1 * t, 0.02 * t * t, 1.0),
            q_a,
            p_r: Vector3::new(0.0, 0.0, 0.24),
            q_r: Quat::IDENTITY,
        },
        velocity: AbsRelRates {
            abs: Twist { linear: Vector3::new(0.1, 0.04 * t, 0.0), angular: axis * thd },
            rel: Twist::default(),
        },
        acceleration: AbsRelRates {
            abs: Twist { linear: Vector3::new(0.0, 0.04, 0.0), angular: axis * thdd },
            rel: Twist::default(),
        },
    }
}

#[test]
fn a_w_a_change_re_anchors_and_blends_back_with_consistent_rates() {
    let (blend, h) = (0.5, 1e-3);
    let actual = AbsRel {
        p_a: Vector3::new(0.53, -0.01, 0.98),
        q_a: Quat::from_axis_angle(&Vector3::new(1.0, 0.3, 0.0), 0.45),
        ..nominal_at(0.0).pose
    };
    let mut sw = TaskSwitch::default();
    let mut refs = Vec::new();
    for k in 0..800 {
        let t = k as f64 * h;
        let w = if t < 0.1 { [0.0; 6] } else { [1.0; 6] };
        refs.push(sw.reference(&nominal_at(t), &w, || actual, blend, h));
    }
    // At the switch (t = 0.1 s, k = 100) the reference is the actual pose and moves with the nominal
    // (its angular velocity turned by the anchor rotation Δ = q_a q̄_a,n, constant at that instant).
    let at = &refs[100];
    let n = nominal_at(0.1);
    let delta = actual.q_a * n.pose.q_a.conj();
    let e_p = (at.pose.p_a - actual.p_a).norm();
    let e_q = (at.pose.q_a * actual.q_a.conj()).rotation_vector().norm();
    let e_v = (at.velocity.abs.linear - n.velocity.abs.linear).norm()
        + (at.velocity.abs.angular - delta.rotate(&n.velocity.abs.angular)).norm();
    assert!(e_p < 1e-15 && e_q < 1e-15 && e_v < 1e-15, "{e_p} {e_q} {e_v}");
    // Before the switch and from t = 0.1 + T on it is the nominal exactly.
    assert_eq!(refs[50], nominal_at(0.05));
    assert_eq!(refs[600], nominal_at(0.6));
    assert!(!sw.blending());
    // Rates: central differences of the blended pose against its velocity and acceleration.
    let mut worst = [0.0f64; 4];
    for k in 101..599 {
        let (a, b, c) = (&refs[k - 1], &refs[k], &refs[k + 1]);
        let v = (c.pose.p_a - a.pose.p_a) / (2.0 * h);
        let acc = (c.velocity.abs.linear - a.velocity.abs.linear) / (2.0 * h);
        let w = (c.pose.q_a * a.pose.q_a.conj()).rotation_vector() / (2.0 * h);
        let wd = (c.velocity.abs.angular - a.velocity.abs.angular) / (2.0 * h);
        worst[0] = worst[0].max((v - b.velocity.abs.linear).norm());
        worst[1] = worst[1].max((acc - b.acceleration.abs.linear).norm());
        worst[2] = worst[2].max((w - b.velocity.abs.angular).norm());
        worst[3] = worst[3].max((wd - b.acceleration.abs.angular).norm());
    }
    println!("W_a blend: finite-difference mismatch of v, a, ω, ω̇ = {worst:?}");
    // The O(h²) of central differences: measured 2.4e-6 m/s, 2.9e-5 m/s², 1.0e-5 rad/s, 1.3e-4 rad/s²
    // (dropping R_Δ on ω_n or the cross term of ω̇ would leave ~0.1 rad/s and ~0.5 rad/s²).
    assert!(worst[0] < 1e-5 && worst[1] < 1.2e-4 && worst[2] < 4e-5 && worst[3] < 5e-4, "{worst:?}");
}

/// Free pair (W_a = 0) pushed by 4 N along base y on both tools for 0.6 s (a force the controller does
/// not measure, so it does not cancel it), then W_a steps to 1 at t = 0.8 s; returns the largest 10 ms-filtered |θ̈| after the step and the absolute error at the step.
fn step_of_w_a(blend: f64) -> (f64, f64) {
    let rig = rig();
    let offset = work_offset(&rig);
    let params = BimanualImpedanceParams { tool_offset: offset, wa_blend_time: blend, ..Default::default() };
    let mut c = BimanualImpedance::new(rig.clone(), params).unwrap();
    let (mut q, mut qd) = (Q_WORK, [0.0; 14]);
    let nominal = Nominal::hold(PairKinematics::new(&rig, &q, &qd, &offset).geometry.coords);
    let (dt, tau) = (1e-3, 0.01);
    let (mut qdd_f, mut peak, mut e_at) = ([0.0; 14], 0.0f64, 0.0);
    for k in 0..1300 {
        let t = k as f64 * dt;
        let f = if (0.1..0.7).contains(&t) { 4.0 } else { 0.0 };
        let w = [[0.0, f, 0.0, 0.0, 0.0, 0.0]; 2];
        let w_a = if t < 0.8 { 0.0 } else { 1.0 };
        let u = free_input(q, qd, nominal, w_a, dt);
        let out = c.step(&u).unwrap();
        if k == 799 {
            e_at = out.law.error[..3].iter().map(|e| e * e).sum::<f64>().sqrt();
        }
        let h = rig.rnea(&q, &qd, &[0.0; 14]);
        let ws = SVector::<f64, 12>::from_fn(|i, _| w[i / 6][i % 6]);
        let rhs = SVector::<f64, 14>::from_fn(|i, _| out.law.tau[i] - h[i]) + rig.jacobian(&q).transpose() * ws;
        let qdd = rig.mass_matrix(&q).cholesky().unwrap().solve(&rhs);
        for i in 0..14 {
            qdd_f[i] += dt / (tau + dt) * (qdd[i] - qdd_f[i]);
            qd[i] += dt * qdd[i];
            q[i] += dt * qd[i];
        }
        if t >= 0.8 {
            peak = qdd_f.iter().fold(peak, |m, a| m.max(a.abs()));
        }
    }
    (peak, e_at)
}

#[test]
fn re_anchoring_removes_the_jolt_of_a_w_a_step() {
    let (raw, e_raw) = step_of_w_a(0.0);
    let (blended, _) = step_of_w_a(0.5);
    println!(
        "W_a 0 → 1 step after a free drift of {:.1} mm: filtered peak |θ̈| {raw:.2} rad/s² raw, {blended:.3} with the 0.5 s blend",
        1e3 * e_raw
    );
    // Measured: drift 120.1 mm, 917.6 rad/s² raw, 29.5 with the blend (the min-jerk blend of 120 mm over
    // 0.5 s itself needs ~2.8 m/s² at the tools).
    assert!(e_raw > 0.05, "the free pair should have drifted: {e_raw}");
    assert!(blended < raw / 20.0, "{raw} {blended}");
}
