//! §J.4: the prioritised IK against an SVD reference, and the controller in closed loop on the learned
//! two-WAM model: primary tasks (closure, limits, clearance) held to tolerance, the mesh cost falling
//! from a perturbed start, a joint limit moved inside the motion respected.

use super::super::controller::{DistanceMesh, Settings, StepInput};
use super::super::ik::{IkSettings, PrioritisedIk, Row, Secondary};
use super::super::mesh::Row14;
use super::{absolute_frame, learned, wam_rig, OFFSET};
use crate::numerics::Rng;
use crate::robot::Frame;
use nalgebra::{DMatrix, DVector};

fn random_row(rng: &mut Rng) -> Row14 {
    Row14::from_fn(|_, _| rng.symmetric())
}

#[test]
fn primary_is_exact_and_secondary_matches_the_damped_pseudo_inverse() {
    let mut rng = Rng::new(5);
    let lambda = 0.01;
    let (mut primary, mut versus) = (0.0f64, 0.0f64);
    for _ in 0..50 {
        let mut ik = PrioritisedIk::new(IkSettings { lambda, ..IkSettings::default() }, 6, 0);
        let j1: Vec<Row> = (0..6).map(|_| Row { row: random_row(&mut rng), rhs: rng.symmetric() }).collect();
        for r in &j1 {
            ik.push_equality(*r);
        }
        let m = 40;
        let j2 = DMatrix::from_fn(m, 14, |_, _| rng.symmetric());
        let r2 = DVector::from_fn(m, |_, _| rng.symmetric());
        let g = j2.transpose() * &j2;
        let h = j2.transpose() * &r2;
        let sec = Secondary {
            g: nalgebra::SMatrix::from_fn(|i, j| g[(i, j)]),
            h: Row14::from_fn(|i, _| h[i]),
            rr: r2.norm_squared(),
        };
        let out = ik.solve(&sec);
        primary = primary.max(out.primary_residual);
        // Reference: the formulas of §J.4 with the SVD pseudo-inverse and an explicit J₂ (m rows).
        let a1 = DMatrix::from_fn(6, 14, |i, j| j1[i].row[j]);
        let b1 = DVector::from_fn(6, |i, _| j1[i].rhs);
        let p1 = a1.clone().pseudo_inverse(1e-12).unwrap();
        let qd1 = &p1 * &b1;
        let n1 = DMatrix::identity(14, 14) - &p1 * &a1;
        let a = &j2 * &n1;
        let damped =
            a.transpose() * (&a * a.transpose() + DMatrix::identity(m, m) * lambda * lambda).try_inverse().unwrap();
        let reference = &qd1 + damped * (&r2 - &j2 * &qd1);
        versus = versus.max((0..14).map(|i| (reference[i] - out.qd[i]).abs()).fold(0.0, f64::max));
    }
    eprintln!("50 random hierarchies: primary residual {primary:.1e}, |θ̇ − reference| {versus:.1e}");
    // Measured 5.6e-16 and 1.1e-10 (§J.4's prototype: 1.3e-12 for the primary).
    assert!(primary < 1e-11 && versus < 1e-9, "{primary:e} {versus:e}");
}

#[test]
fn violated_inequalities_become_active_and_hold() {
    let mut rng = Rng::new(8);
    let mut ik = PrioritisedIk::new(IkSettings::default(), 6, 4);
    let g = Row14::from_fn(|_, _| rng.symmetric());
    let sec = Secondary { g: nalgebra::SMatrix::identity(), h: g, rr: g.norm_squared() };
    // The unconstrained answer is θ̇ = h/(1 + λ²); bound two joints below it.
    ik.push_inequality(Row { row: -Row14::ith(3, 1.0), rhs: -0.5 * g[3].abs() });
    ik.push_inequality(Row { row: Row14::ith(5, 1.0), rhs: 0.5 * g[5].abs() });
    let out = ik.solve(&sec);
    assert!(out.qd[3] <= 0.5 * g[3].abs() + 1e-12 && out.qd[5] >= 0.5 * g[5].abs() - 1e-12, "{:?}", out.qd);
    assert!(out.active >= 1 && out.primary_residual < 1e-12, "{out:?}");
}

struct Run {
    cost: Vec<f64>,
    primary: f64,
    closure: f64,
    above_limit: f64,
    active_steps: usize,
    peak_speed: f64,
}

/// Closed loop at dt = 5 ms with perfect tracking, from the medoid's start perturbed by `perturb`.
fn run(mut settings: Settings, perturb: f64, limit: Option<(usize, f64)>) -> Run {
    let (model, _) = learned();
    let mut rig = wam_rig();
    if let Some((joint, lower)) = limit {
        rig.arms[joint / 7].links[joint % 7].lower = lower;
    }
    settings.ik = IkSettings::default();
    let mut c = DistanceMesh::new(model.clone(), rig.clone(), "rig_wam2", settings).unwrap();
    let demo = &super::demos(&wam_rig(), 4, 60, 7)[0];
    let mut q = demo.q[0];
    let mut rng = Rng::new(2);
    for v in q.iter_mut() {
        *v += perturb * rng.symmetric();
    }
    let box_start = demo.objects[0][0];
    let mut obj: Frame = box_start;
    let dt = 5e-3;
    let steps = (model.duration / dt).ceil() as usize;
    let mut r = Run {
        cost: Vec::new(),
        primary: 0.0,
        closure: 0.0,
        above_limit: f64::INFINITY,
        active_steps: 0,
        peak_speed: 0.0,
    };
    let mut grasp_rel: Option<Frame> = None;
    for k in 0..steps {
        let out = c.step(&StepInput { t: k as f64 * dt, q: &q, objects: &[obj] }).unwrap();
        r.cost.push(out.cost);
        r.primary = r.primary.max(out.primary_residual);
        r.active_steps += usize::from(out.active > 0);
        r.peak_speed = out.qd.iter().fold(r.peak_speed, |a, v| a.max(v.abs()));
        for i in 0..14 {
            q[i] += dt * out.qd[i];
        }
        if let Some((joint, lower)) = limit {
            r.above_limit = r.above_limit.min(q[joint] - lower);
        }
        // The box follows the hands while held (a rigid grasp), as in the demonstrations.
        let [t1, t2] = rig.tool_poses(&q);
        let rel = Frame { r: t1.r.transpose() * t2.r, p: t1.r.transpose() * (t2.p - t1.p) };
        if out.held {
            let g = *grasp_rel.get_or_insert(rel);
            r.closure = r.closure.max((rel.p - g.p).norm());
            obj = absolute_frame(&rig, &q);
        } else if grasp_rel.is_some() {
            grasp_rel = None;
        }
    }
    let _ = OFFSET;
    r
}

#[test]
fn closed_loop_holds_the_primary_and_reduces_the_mesh_cost() {
    let r = run(Settings::default(), 0.05, None);
    let early = r.cost[0];
    let later = r.cost[40];
    let mean = r.cost.iter().sum::<f64>() / r.cost.len() as f64;
    eprintln!(
        "closed loop: c_cf {early:.3e} at t = 0 → {later:.3e} at t = 0.2 s (mean {mean:.3e}); primary residual {:.1e}; closure drift {:.2e} m; peak |θ̇| {:.2} rad/s",
        r.primary, r.closure, r.peak_speed
    );
    // Measured: 3.5e-2 → 8.2e-3, mean 4.6e-3 (the demonstration's own c_cf under the learned mean);
    // residual 7.4e-16; drift 3.9e-5 m; peak 0.91 rad/s.
    assert!(later < 0.3 * early && mean < 0.02, "{early} → {later}, mean {mean}");
    assert!(r.primary < 1e-9, "{}", r.primary);
    assert!(r.closure < 1e-3, "{}", r.closure);
}

#[test]
fn a_joint_limit_inside_the_motion_is_respected() {
    // Arm 1's joint 4 falls from 1.6 to ≈ 1.2 rad in the demonstrations; a lower limit of 1.4 rad cuts it.
    let free = run(Settings::default(), 0.0, Some((3, -0.9)));
    let limited = run(Settings::default(), 0.0, Some((3, 1.4)));
    eprintln!(
        "joint-4 lower limit 1.4 rad: without it q₄ reaches {:.3} rad; with it q₄ − 1.4 ≥ {:.2e} rad, active on {} steps, primary residual {:.1e}, mean c_cf {:.3e} → {:.3e}",
        -0.9 + free.above_limit,
        limited.above_limit,
        limited.active_steps,
        limited.primary,
        free.cost.iter().sum::<f64>() / free.cost.len() as f64,
        limited.cost.iter().sum::<f64>() / limited.cost.len() as f64
    );
    // Measured: the free motion reaches 1.146 rad; with the limit the margin is 1.3e-6 rad (the damper
    // approaches it), active on 207 steps.
    assert!(-0.9 + free.above_limit < 1.3, "the limit must cut the free motion");
    assert!(limited.above_limit > -1e-9, "{}", limited.above_limit);
    assert!(limited.active_steps > 0);
    assert!(limited.primary < 1e-9);
}

/// Distance between the hands' absolute frame and the box at the learned grasp phase, reproducing
/// with demonstration 0's box shifted by `shift` [m] (static until then): the mesh controller started
/// at that demonstration's first sample, and the replay of its joints.
fn grasp_error(shift: [f64; 3]) -> (f64, f64) {
    let (model, _) = learned();
    let rig = wam_rig();
    let demos = super::demos(&rig, 4, 60, 7);
    let demo = &demos[0];
    let mut obj = demo.objects[0][0];
    obj.p += nalgebra::Vector3::from(shift);
    let mut c = DistanceMesh::new(model.clone(), rig.clone(), "rig_wam2", Settings::default()).unwrap();
    let g = model.grasp.unwrap();
    let dt = 5e-3;
    let mut q = demo.q[0];
    let mut t = 0.0;
    while t / model.duration < g.start - 1e-9 {
        let out = c.step(&StepInput { t, q: &q, objects: &[obj] }).unwrap();
        for i in 0..14 {
            q[i] += dt * out.qd[i];
        }
        t += dt;
    }
    let mesh = (absolute_frame(&rig, &q).p - obj.p).norm();
    // Joint replay: the demonstration's joints at the same phase (its own time axis).
    let k = ((g.start * (demo.t.len() - 1) as f64).round() as usize).min(demo.t.len() - 1);
    let replay = (absolute_frame(&rig, &demo.q[k]).p - obj.p).norm();
    (mesh, replay)
}

#[test]
fn a_moved_box_is_reached_where_joint_replay_misses_it() {
    let (m0, r0) = grasp_error([0.0; 3]);
    let (m1, r1) = grasp_error([0.05, 0.0, 0.0]);
    let (m2, r2) = grasp_error([0.0, 0.0, 0.05]);
    eprintln!(
        "grasp-point error, mesh / joint replay: box as demonstrated {:.1} / {:.1} mm; moved 5 cm in x {:.1} / {:.1} mm; 5 cm up {:.1} / {:.1} mm",
        m0 * 1e3, r0 * 1e3, m1 * 1e3, r1 * 1e3, m2 * 1e3, r2 * 1e3
    );
    // Measured: 8.7 / 4.4 mm (the replay is of this very demonstration), 9.0 / 50.3 mm, 15.2 / 46.0 mm.
    assert!(m0 < 0.02 && m1 < 0.5 * r1 && m2 < 0.5 * r2, "mesh {m0} {m1} {m2}, replay {r1} {r2}");
}
