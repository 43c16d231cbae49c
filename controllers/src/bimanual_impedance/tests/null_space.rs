//! §E.6 joint-limit null-space motion on the rig's own dynamics: with the task held the joint-limit cost
//! c decreases, and a free pair (W_a = 0) holds its absolute pose. c and the tool positions are computed
//! here from q alone (the joint ranges of robots/lwr4.json and the rig's forward kinematics), not from the
//! controller's internals.

use super::{free_input, rig};
use crate::bimanual_impedance::jacobians::PairKinematics;
use crate::bimanual_impedance::{BimanualImpedance, BimanualImpedanceParams, Nominal};
use crate::math::quaternion::Quat;
use crate::robot::Rig;
use nalgebra::{SVector, Vector3};

/// The FMU's default configuration and tool offset (modelDescription/BimanualImpedance.xml start values).
const Q_FMU: [f64; 14] = [
    -1.627912, 1.579557, 0.087555, -1.169725, -0.225691, 0.401433, -1.03702, -1.382684, 1.604651, -0.290527, -1.169725,
    0.696005, 0.462878, 0.743711,
];
const OFFSET_FMU: [f64; 4] = [0.0, 1.0, 0.0, 0.0];

/// c(q) = ½ Σᵢ ((qᵢ − mᵢ)/hᵢ)², mᵢ mid-range, hᵢ half-range (§E.6 θ̇₀).
fn joint_limit_cost(rig: &Rig, q: &[f64; 14]) -> f64 {
    (0..14)
        .map(|i| {
            let l = &rig.arms[i / 7].links[i % 7];
            let (m, h) = (0.5 * (l.lower + l.upper), 0.5 * (l.upper - l.lower));
            0.5 * ((q[i] - m) / h).powi(2)
        })
        .sum()
}

/// Midpoint of the two tool positions (the absolute position of §E.1) by the rig's forward kinematics.
fn tool_midpoint(rig: &Rig, q: &[f64; 14]) -> Vector3<f64> {
    let f = rig.tool_poses(q);
    0.5 * (f[0].p + f[1].p)
}

struct Trace {
    cost: Vec<f64>,
    midpoint: Vec<Vector3<f64>>,
    rel_error: Vec<f64>,
    q: Vec<[f64; 14]>,
}

/// Holds the nominal at the start pose for `secs` (semi-implicit Euler on H θ̈ + h = ρ, dt = 1 ms, no
/// contact), with the controller defaults except `w_a` and `k_jl`.
fn hold(secs: f64, w_a: f64, k_jl: f64) -> Trace {
    let rig = rig();
    let offset = Quat::from_array(OFFSET_FMU);
    let params = BimanualImpedanceParams { tool_offset: offset, joint_limit_gain: k_jl, ..Default::default() };
    let mut c = BimanualImpedance::new(rig.clone(), params).unwrap();
    let (mut q, mut qd) = (Q_FMU, [0.0; 14]);
    let nominal = Nominal::hold(PairKinematics::new(&rig, &q, &qd, &offset).geometry.coords);
    let dt = 1e-3;
    let mut tr = Trace { cost: vec![], midpoint: vec![], rel_error: vec![], q: vec![] };
    for _ in 0..(secs / dt).round() as usize {
        let u = free_input(q, qd, nominal, w_a, dt);
        let out = c.step(&u).unwrap();
        tr.cost.push(joint_limit_cost(&rig, &q));
        tr.midpoint.push(tool_midpoint(&rig, &q));
        tr.rel_error.push(out.law.error[6..9].iter().map(|e| e * e).sum::<f64>().sqrt());
        tr.q.push(q);
        let h = rig.rnea(&q, &qd, &[0.0; 14]);
        let rhs = SVector::<f64, 14>::from_fn(|i, _| out.law.tau[i] - h[i]);
        let qdd = rig.mass_matrix(&q).cholesky().unwrap().solve(&rhs);
        for i in 0..14 {
            qd[i] += dt * qdd[i];
            q[i] += dt * qd[i];
        }
    }
    tr
}

fn max_joint_motion(tr: &Trace) -> f64 {
    tr.q.iter().flat_map(|q| (0..14).map(move |i| (q[i] - tr.q[0][i]).abs())).fold(0.0, f64::max)
}

/// The largest rise of c above its running minimum (0 for a non-increasing c).
fn max_cost_increase(tr: &Trace) -> f64 {
    let mut low = f64::INFINITY;
    tr.cost
        .iter()
        .map(|c| {
            low = low.min(*c);
            c - low
        })
        .fold(0.0, f64::max)
}

#[test]
fn with_the_task_held_the_joint_limit_cost_decreases() {
    // The FMU defaults, task held for 10 s. Before θ̇₀ = −k₀ N H⁻¹ ∇c (with θ̇₀ = −k₀ ∇c): c 1.3198 →
    // 1.4629 (a rise of 0.143), joints moving 1.08 rad. Now: 1.3198 → 1.3148 (settled by 2 s), the largest
    // rise above the running minimum 1.7e-5 (the K_n velocity lag overshoots the minimum of c along the
    // self-motion), joints 0.188 rad, |e_r| ≤ 6.2e-7 m.
    let tr = hold(10.0, 1.0, 0.5);
    let (c0, c1) = (tr.cost[0], *tr.cost.last().unwrap());
    println!(
        "§E.6 θ̇₀, task held 10 s: c {c0:.4} → {c1:.4}, largest rise above the running minimum {:.1e}, joints moved ≤ {:.3} rad, |e_r| ≤ {:.1e} m",
        max_cost_increase(&tr),
        max_joint_motion(&tr),
        tr.rel_error.iter().fold(0.0f64, |a, b| a.max(*b))
    );
    assert!(c1 < c0 - 0.004, "c must decrease: {c0} → {c1}");
    assert!(max_cost_increase(&tr) < 1e-4, "{}", max_cost_increase(&tr));
    assert!(max_joint_motion(&tr) < 0.3, "{}", max_joint_motion(&tr));
    assert!(tr.rel_error.iter().all(|e| *e < 5e-6));
}

#[test]
fn a_free_pair_holds_its_absolute_pose() {
    // W_a = 0, k₀ = 0.5, no contact. Before: the tool midpoint moved 56.7 mm in 2 s (c 1.3198 → 1.3504) and
    // 51.4 mm with θ̇₀ = −k₀ H⁻¹ ∇c alone (the free absolute coordinates are in N_e's range). With the
    // self-motion projection: 0.305 mm by 2 s, 0.306 mm at 4 s (settled), c 1.3198 → 1.3147.
    let tr = hold(4.0, 0.0, 0.5);
    let drift_at = |k: usize| tr.midpoint[..k].iter().map(|p| (p - tr.midpoint[0]).norm()).fold(0.0, f64::max);
    let (d2, d4) = (drift_at(2000), drift_at(4000));
    println!(
        "§E.6 free pair (W_a = 0): midpoint drift {:.3} mm by 2 s, {:.3} mm by 4 s; c {:.4} → {:.4}",
        1e3 * d2,
        1e3 * d4,
        tr.cost[0],
        tr.cost.last().unwrap()
    );
    assert!(d4 < 1e-3, "{d4}");
    assert!(d4 - d2 < 1e-5, "still drifting: {d2} → {d4}");
    assert!(tr.cost.last().unwrap() < &tr.cost[0]);
}
