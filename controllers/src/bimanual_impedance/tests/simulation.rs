//! Closed loop on the rig's own dynamics (semi-implicit Euler): tracking and the target impedance.

use super::{nominal_of, rig, work_offset, Q_WORK};
use crate::bimanual_impedance::{BimanualImpedance, BimanualImpedanceParams, StepInput};
use nalgebra::SVector;

/// Joint reference around Q_WORK: q_ref = Q + A sin(ωt) per joint (its abs/rel motion is the nominal).
fn reference(t: f64) -> ([f64; 14], [f64; 14], [f64; 14]) {
    let a = |i: usize| 0.15 * (1.0 + (i % 7) as f64 / 7.0) * if i < 7 { 1.0 } else { -1.0 };
    let w = |i: usize| 1.0 + 0.2 * (i % 5) as f64;
    (
        std::array::from_fn(|i| Q_WORK[i] + a(i) * (w(i) * t).sin()),
        std::array::from_fn(|i| a(i) * w(i) * (w(i) * t).cos()),
        std::array::from_fn(|i| -a(i) * w(i) * w(i) * (w(i) * t).sin()),
    )
}

/// Runs `secs` of closed loop; `wrench(t)` is applied to both tools (perfectly measured). Returns
/// the history of task errors.
fn run(
    secs: f64,
    dt: f64,
    q0: [f64; 14],
    moving: bool,
    lambda: f64,
    wrench: impl Fn(f64) -> [[f64; 6]; 2],
) -> Vec<[f64; 12]> {
    let rig = rig();
    let params =
        BimanualImpedanceParams { tool_offset: work_offset(&rig), lambda, ..BimanualImpedanceParams::default() };
    let mut c = BimanualImpedance::new(rig.clone(), params).unwrap();
    let (mut q, mut qd) = (q0, [0.0; 14]);
    let mut errors = Vec::new();
    for k in 0..(secs / dt).round() as usize {
        let t = k as f64 * dt;
        let (qr, qdr, qddr) = if moving { reference(t) } else { (Q_WORK, [0.0; 14], [0.0; 14]) };
        let nominal = nominal_of(&rig, &params.tool_offset, &qr, &qdr, &qddr);
        let w = wrench(t);
        let u = StepInput {
            q,
            qd,
            wrench: w,
            nominal,
            desired_wrench: [0.0; 12],
            w_a: [1.0; 6],
            phase: 1.0,
            adapt: false,
            estimate: true,
            dt,
        };
        let out = c.step(&u).unwrap();
        errors.push(out.law.error);
        // Plant: H θ̈ = ρ − h + [J₁ᵀw₁; J₂ᵀw₂] (the rig's dynamics), semi-implicit Euler.
        let h = rig.rnea(&q, &qd, &[0.0; 14]);
        let ws = SVector::<f64, 12>::from_fn(|i, _| w[i / 6][i % 6]);
        let rhs = SVector::<f64, 14>::from_fn(|i, _| out.law.tau[i] - h[i]) + rig.jacobian(&q).transpose() * ws;
        let qdd = rig.mass_matrix(&q).cholesky().unwrap().solve(&rhs);
        for i in 0..14 {
            qd[i] += dt * qdd[i];
            q[i] += dt * qd[i];
        }
    }
    errors
}

fn max_norm(e: &[[f64; 12]], block: usize) -> f64 {
    e.iter()
        .map(|e| (e[3 * block].powi(2) + e[3 * block + 1].powi(2) + e[3 * block + 2].powi(2)).sqrt())
        .fold(0.0, f64::max)
}

#[test]
fn the_closed_loop_tracks_a_moving_nominal() {
    // Start 0.03 rad off the reference in every joint, at rest.
    let q0: [f64; 14] = std::array::from_fn(|i| reference(0.0).0[i] + if i % 2 == 0 { 0.03 } else { -0.03 });
    // Two sources of the residual error, separated by varying one at a time: the λ damping (λ = 1e-6
    // divides the p_a error by ≈ 2.2 at the default M_d = 2 kg) and the first-order plant integrator (it
    // dominates the relative errors: dt/4 divides them by ≈ 4).
    let names = ["p_a [m]", "o_a [rad]", "p_r [m]", "o_r [rad]"];
    let mut late_max = Vec::new();
    for (dt, lambda) in [(1e-3, 1e-3), (1e-3, 1e-6), (2.5e-4, 1e-3)] {
        let e = run(4.0, dt, q0, true, lambda, |_| [[0.0; 6]; 2]);
        let (first, late) = (&e[..1], &e[(2.0 / dt) as usize..]);
        let mut report = String::new();
        for (b, name) in names.iter().enumerate() {
            report += &format!("{name}: {:.2e} → {:.2e}; ", max_norm(first, b), max_norm(late, b));
        }
        println!(
            "§E.6 closed loop (dt = {dt:.1e} s, λ = {lambda:.0e}, K = κ, ξ = 1), initial → max over 2–4 s: {report}"
        );
        assert!(max_norm(first, 0) > 1e-2 && max_norm(first, 2) > 1e-1, "the start is off the nominal");
        late_max.push([0, 1, 2, 3].map(|b| max_norm(late, b)));
    }
    // Defaults, dt = 1 ms: below 0.3 mm and 0.2 mrad after 2 s.
    assert!(
        late_max[0][0] < 3e-4 && late_max[0][2] < 3e-4 && late_max[0][1] < 2e-4 && late_max[0][3] < 2e-4,
        "{late_max:?}"
    );
    assert!(late_max[1][0] < late_max[0][0] / 2.0, "λ → 0 reduces the absolute error: {late_max:?}");
    assert!(
        late_max[2][2] < late_max[0][2] / 3.0 && late_max[2][3] < late_max[0][3] / 3.0,
        "dt/4 reduces the relative errors: {late_max:?}"
    );
}

#[test]
fn a_constant_push_deflects_by_force_over_stiffness() {
    // 10 N along base x on each tool: F_a = 20 N, F_r = 0; the target impedance M ë + D ė + K e = −F
    // settles at p_a − p_a,n = F_a/K = 20 mm, with no relative deflection.
    let e = run(3.0, 1e-3, Q_WORK, false, 1e-3, |t| {
        let f = if t > 0.2 { 10.0 } else { 0.0 };
        [[f, 0.0, 0.0, 0.0, 0.0, 0.0]; 2]
    });
    let last = e.last().unwrap();
    let deflection = -last[0];
    println!("§E.6 push F_a,x = 20 N, K = 1000 N/m: deflection {:.3} mm (F/K = 20 mm), |p_r error| {:.2e} m, |o_a error| {:.2e} rad", deflection * 1e3, (last[6].powi(2) + last[7].powi(2) + last[8].powi(2)).sqrt(), (last[3].powi(2) + last[4].powi(2) + last[5].powi(2)).sqrt());
    assert!((deflection - 0.02).abs() < 2e-4, "{deflection}");
    assert!(last[6..9].iter().all(|v| v.abs() < 1e-4));
}
