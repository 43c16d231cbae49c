//! Tests of the differential IK (docs/methods.md §F.2) on the WAM and the LWR-4: limits, tracking,
//! singular poses, a position-only task with posture, typed errors, agreement of the active-set
//! solver with clarabel, and allocation counts. Deterministic seeds (`numerics::Rng`).

use super::*;
use crate::numerics::Rng;
use nalgebra::{Matrix3, Vector3};

const WAM: &str = include_str!("../../../../robots/wam.json");
const LWR4: &str = include_str!("../../../../robots/lwr4.json");

fn robots() -> [(&'static str, Arm<7>); 2] {
    [
        ("wam", Arm::from_json(WAM, "robots/wam.json").unwrap()),
        ("lwr4", Arm::from_json(LWR4, "robots/lwr4.json").unwrap()),
    ]
}

/// A comfortable configuration of each arm (elbow bent, wrist bent), far from limits and singularities.
fn home(name: &str) -> [f64; 7] {
    match name {
        "wam" => [0.2, 0.6, -0.1, 1.6, -0.3, 0.6, 0.2],
        _ => [0.2, 0.6, -0.1, -1.4, 0.2, 0.8, 0.1],
    }
}

// ---- counting allocator (thread-local arming: other tests run concurrently) -------------------

// The counting allocator shared by every no-allocation test (alloc-counter/).
#[global_allocator]
static GLOBAL: alloc_counter::Counting = alloc_counter::Counting;
use alloc_counter::count as count_allocs;

// ---- helpers ------------------------------------------------------------------------------------

/// Random configurations within `shrink` of every joint's half range, from the seeded [`Rng`].
fn joints(rng: &mut Rng, arm: &Arm<7>, shrink: f64) -> [f64; 7] {
    std::array::from_fn(|i| {
        let l = &arm.links[i];
        0.5 * (l.lower + l.upper) + shrink * 0.5 * (l.upper - l.lower) * rng.symmetric()
    })
}

/// Rotation vector (axis·angle) of `r`, by the atan2 form of docs/methods.md's conventions (acos-based
/// formulas lose every digit below ~1e-8 rad), shortest rotation (w ≥ 0).
fn rotation_vector(r: &Matrix3<f64>) -> Vector3<f64> {
    let q = nalgebra::UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(*r));
    let (w, u) = if q.w < 0.0 { (-q.w, -q.imag()) } else { (q.w, q.imag()) };
    let n = u.norm();
    if n == 0.0 {
        Vector3::zeros()
    } else {
        u * (2.0 * n.atan2(w) / n)
    }
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

fn achieved_twist(arm: &Arm<7>, q: &[f64; 7], qd: &[f64; 7]) -> Vector6<f64> {
    arm.tool_jacobian(q) * SVector::<f64, 7>::from(*qd)
}

const ALL: [bool; 6] = [true; 6];
const POSITION: [bool; 6] = [true, true, true, false, false, false];

// ---- (a) limits --------------------------------------------------------------------------------

/// Constant twists (up to 1 m/s and 2 rad/s) held for 3 s drive the arms into their limits: no
/// joint ever leaves [lower + margin, upper − margin] and no |q̇ᵢ| exceeds v_max,i.
#[test]
fn limits_hold_on_paths_that_push_into_them() {
    for (name, arm) in robots() {
        let mut ik = DiffIk::new(&arm, DiffIkSettings::new(1e-3, home(name))).unwrap();
        let m = ik.settings().position_margin;
        let mut rng = Rng::new(11);
        let (mut worst_margin, mut steps_at_position_limit) = (f64::INFINITY, 0usize);
        for _ in 0..16 {
            let twist = Vector6::from_fn(|r, _| if r < 3 { 1.0 } else { 2.0 } * rng.symmetric());
            let mut q = home(name);
            for _ in 0..3000 {
                let qd = ik.step(&q, &twist, ALL).unwrap();
                let next = ik.integrate(&q, &qd);
                for i in 0..7 {
                    let l = &arm.links[i];
                    assert!(qd[i].abs() <= ik.velocity_limits()[i] * (1.0 + 1e-12), "{name} q̇{i} = {}", qd[i]);
                    assert!(
                        next[i] >= l.lower + m - 1e-12 && next[i] <= l.upper - m + 1e-12,
                        "{name} q{i} = {}",
                        next[i]
                    );
                    worst_margin = worst_margin.min(next[i] - l.lower).min(l.upper - next[i]);
                }
                let (lo, hi) = ik.bounds(&q);
                if (0..7).any(|i| {
                    lo[i] > -ik.velocity_limits()[i] && qd[i] <= lo[i]
                        || hi[i] < ik.velocity_limits()[i] && qd[i] >= hi[i]
                }) {
                    steps_at_position_limit += 1;
                }
                q = next;
            }
        }
        eprintln!("{name}: min distance to a hard limit {worst_margin:.3e} rad; {steps_at_position_limit} steps with a position bound active");
        assert!(steps_at_position_limit > 1000, "{name}: the paths must actually push into the limits");
        assert!(worst_margin >= m - 1e-12);
    }
}

/// A state inside the margin band (or even past a hard limit) gives a non-empty box that returns
/// the joint toward the band at ≤ v_max.
#[test]
fn state_outside_the_margin_band_recovers() {
    for (name, arm) in robots() {
        let mut ik = DiffIk::new(&arm, DiffIkSettings::new(1e-3, home(name))).unwrap();
        let mut q = home(name);
        q[1] = arm.links[1].upper + 0.05; // past the hard limit
        q[3] = arm.links[3].lower + 1e-4; // inside the margin
        let (lo, hi) = ik.bounds(&q);
        assert!((0..7).all(|i| lo[i] <= hi[i]));
        let v = *ik.velocity_limits();
        assert_eq!((lo[1], hi[1]), (-v[1], -v[1]));
        assert!(lo[3] > 0.0 && hi[3] > 0.0);
        let qd = ik.step(&q, &Vector6::zeros(), ALL).unwrap();
        assert_eq!(qd[1], -v[1]);
        assert!(qd[3] > 0.0);
    }
}

// ---- (b) tracking ------------------------------------------------------------------------------

/// A 5 cm circle (period 2 s) while the tool turns at 0.2 rad/s about world z, at dt = 1 ms for
/// 4 s. Each step commands the twist that reaches the next path sample,
/// `v = [(p_d(t+dt) − p)/dt; rotvec(R_d(t+dt) Rᵀ)/dt]`, and two per-step errors are measured:
/// the task-space tracking error `‖J q̇ − v‖·dt` (what the IK controls; asserted ≤ 1e-6 m / 1e-6 rad)
/// and the pose error after the step, `x(q + q̇ dt)` against the path sample (adds the O(dt²)
/// curvature of the forward kinematics; also asserted ≤ 1e-6 m / 1e-6 rad). QP and DLS paths.
#[test]
fn reachable_paths_are_tracked_to_1e_6_per_step() {
    for (name, arm) in robots() {
        let q0 = home(name);
        let dt = 1e-3;
        let mut ik = DiffIk::new(&arm, DiffIkSettings::new(dt, q0)).unwrap();
        for path in ["qp", "dls"] {
            let x0 = arm.tool_pose(&q0);
            let (r, w, wz) = (0.05, std::f64::consts::PI, 0.2);
            let desired = |t: f64| {
                let p = x0.p + Vector3::new(r * ((w * t).cos() - 1.0), r * (w * t).sin(), 0.0);
                let rot = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), wz * t).into_inner() * x0.r;
                (p, rot)
            };
            let mut q = q0;
            let (mut e_lin, mut e_ang, mut p_lin, mut p_ang, mut qd_max) = (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
            for n in 0..4000 {
                let (pd, rd) = desired((n + 1) as f64 * dt);
                let x = arm.tool_pose(&q);
                let lin = (pd - x.p) / dt;
                let ang = rotation_vector(&(rd * x.r.transpose())) / dt;
                let twist = Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z);
                let qd = if path == "qp" {
                    ik.step(&q, &twist, ALL).unwrap()
                } else {
                    ik.step_dls(&q, &twist, ALL, true).unwrap()
                };
                if path == "qp" {
                    assert!(
                        ik.last_active().iter().all(|b| *b == Bound::Free),
                        "{name}: no limit may be active on this path"
                    );
                }
                qd_max = qd_max.max(norm(&qd));
                let err = achieved_twist(&arm, &q, &qd) - twist;
                e_lin = e_lin.max(err.fixed_rows::<3>(0).norm() * dt);
                e_ang = e_ang.max(err.fixed_rows::<3>(3).norm() * dt);
                q = ik.integrate(&q, &qd);
                let xn = arm.tool_pose(&q);
                p_lin = p_lin.max((xn.p - pd).norm());
                p_ang = p_ang.max(rotation_vector(&(xn.r * rd.transpose())).norm());
            }
            eprintln!(
                "{name} {path}: per-step tracking error ‖Jq̇ − v‖·dt ≤ {e_lin:.2e} m / {e_ang:.2e} rad; pose error after each step ≤ {p_lin:.2e} m / {p_ang:.2e} rad (max ‖q̇‖ {qd_max:.3} rad/s)"
            );
            assert!(e_lin <= 1e-6 && e_ang <= 1e-6, "{name} {path}");
            assert!(p_lin <= 1e-6 && p_ang <= 1e-6, "{name} {path}");
        }
    }
}

// ---- (c) singular poses ------------------------------------------------------------------------

/// At the stretched pose (WAM q ≈ 0, LWR-4 straight up) and at the wrist singularity (q₆ ≈ 0), the
/// twist along the singular direction (left singular vector of J's smallest singular value, 0.5 in
/// norm) is infeasible. Bounds, held for 1 s of integration from there:
/// QP `|q̇ᵢ| ≤ v_max,i` (so ‖q̇‖ ≤ ‖v_max‖); DLS `‖q̇‖ ≤ ‖v‖/(2λ) + ‖q̇_p‖` with
/// `λ ≥ λ_max √(1 − (σ_min/σ_s)²)`, i.e. ≤ 5.2 rad/s + ‖q̇_p‖ here.
#[test]
fn joint_velocity_stays_bounded_near_singular_poses() {
    for (name, arm) in robots() {
        let stretched = [0.0, 1e-4, 0.0, 1e-4, 0.0, 1e-4, 0.0];
        // A 7-DOF arm keeps rank 6 when only its wrist aligns (q₆ = 0: axes 5 ∥ 7); aligning the
        // shoulder as well (q₂ = 0: axes 1 ∥ 3) makes the 6-D task singular.
        let mut wrist = home(name);
        wrist[1] = 1e-5;
        wrist[5] = 1e-5;
        for (pose, q0) in [("stretched", stretched), ("shoulder+wrist", wrist)] {
            let mut ik = DiffIk::new(&arm, DiffIkSettings::new(1e-3, home(name))).unwrap();
            let svd = arm.tool_jacobian(&q0).svd(true, false);
            let k = svd.singular_values.imin();
            let sigma_min = svd.singular_values[k];
            assert!(sigma_min < 1e-3, "{name} {pose}: σ_min = {sigma_min}");
            let twist: Vector6<f64> = svd.u.unwrap().column(k) * 0.5;
            let s = *ik.settings();
            let lambda_min = s.dls_damping * (1.0 - (0.01f64 / s.dls_singular_threshold).powi(2)).sqrt();
            let (mut qp_max, mut dls_max) = (0.0f64, 0.0f64);
            for path in ["qp", "dls"] {
                let mut q = q0;
                for _ in 0..1000 {
                    let qd = if path == "qp" {
                        ik.step(&q, &twist, ALL).unwrap()
                    } else {
                        ik.step_dls(&q, &twist, ALL, true).unwrap()
                    };
                    let n = norm(&qd);
                    if path == "qp" {
                        qp_max = qp_max.max(n);
                        assert!((0..7).all(|i| qd[i].abs() <= ik.velocity_limits()[i] * (1.0 + 1e-12)));
                    } else {
                        let qp_post: Vec<f64> = (0..7).map(|i| s.posture_gain * (s.rest[i] - q[i])).collect();
                        let sv = arm.tool_jacobian(&q).singular_values().min();
                        if sv < 0.01 {
                            assert!(n <= 0.5 / (2.0 * lambda_min) + norm(&qp_post), "{name} {pose}: ‖q̇‖ = {n}");
                        }
                        dls_max = dls_max.max(n);
                    }
                    q = ik.integrate(&q, &qd);
                }
            }
            eprintln!(
                "{name} {pose}: σ_min = {sigma_min:.1e}, undamped ‖J⁺v‖ = {:.1e}; max ‖q̇‖ QP {qp_max:.3} (‖v_max‖ = {:.3}), DLS {dls_max:.3} rad/s",
                0.5 / sigma_min,
                norm(ik.velocity_limits())
            );
            assert!(qp_max <= norm(ik.velocity_limits()) * (1.0 + 1e-12));
            assert!(dls_max <= 0.5 / (2.0 * lambda_min) + 2.0 * norm(ik.velocity_limits()));
        }
    }
}

// ---- (d) position-only task with posture -------------------------------------------------------

/// axes = position only: the tool holds (then moves along) a line while its orientation is free,
/// and the posture term pulls q toward a rest posture 0.4 rad away in every joint; the position
/// rows are tracked to ≤ 1e-6 m per step (twist error · dt), ‖q − q_rest‖ decreases (monotonically
/// while the tool holds; it cannot reach 0 because q_rest puts the tool elsewhere), and the
/// orientation drifts (it is free). Both the QP and the DLS path.
#[test]
fn position_only_task_with_posture_converges_in_the_null_space() {
    for (name, arm) in robots() {
        let q0 = home(name);
        let rest: [f64; 7] = std::array::from_fn(|i| q0[i] + if i % 2 == 0 { 0.4 } else { -0.4 });
        let mut ik = DiffIk::new(&arm, DiffIkSettings::new(1e-3, rest)).unwrap();
        for path in ["qp", "dls"] {
            let mut q = q0;
            let d0 = norm(&std::array::from_fn::<f64, 7, _>(|i| q[i] - rest[i]));
            let (mut e_lin, mut e_ang_leak) = (0.0f64, 0.0f64);
            let r0 = arm.tool_pose(&q0).r;
            let mut d_prev = d0;
            for n in 0..5000 {
                // hold for 2.5 s, then 5 cm/s along world x
                let twist = if n < 2500 { Vector6::zeros() } else { Vector6::new(0.05, 0.0, 0.0, 0.0, 0.0, 0.0) };
                let qd = if path == "qp" {
                    ik.step(&q, &twist, POSITION).unwrap()
                } else {
                    ik.step_dls(&q, &twist, POSITION, true).unwrap()
                };
                let err = achieved_twist(&arm, &q, &qd) - twist;
                e_lin = e_lin.max(err.fixed_rows::<3>(0).norm() * 1e-3);
                e_ang_leak = e_ang_leak.max(err.fixed_rows::<3>(3).norm());
                q = ik.integrate(&q, &qd);
                if n < 2500 {
                    // while the tool holds still, the posture distance only decreases
                    let d = norm(&std::array::from_fn::<f64, 7, _>(|i| q[i] - rest[i]));
                    assert!(d <= d_prev + 1e-12, "{name} {path}: posture distance grew at step {n}");
                    d_prev = d;
                }
            }
            let d1 = norm(&std::array::from_fn::<f64, 7, _>(|i| q[i] - rest[i]));
            let turned = rotation_vector(&(arm.tool_pose(&q).r * r0.transpose())).norm();
            eprintln!("{name} {path}: position error·dt ≤ {e_lin:.2e} m; ‖q − q_rest‖ {d0:.3} → {d1:.3} rad; orientation turned {turned:.3} rad");
            assert!(e_lin <= 1e-6, "{name} {path}");
            assert!(d1 < 0.85 * d0, "{name} {path}: posture must converge");
            assert!(turned > 1e-2, "{name} {path}: orientation is free");
            assert!(e_ang_leak > 1e-3, "{name} {path}: angular rows must not be tracked");
        }
    }
}

// ---- (e) typed errors --------------------------------------------------------------------------

#[test]
fn non_finite_inputs_give_a_typed_error() {
    for (name, arm) in robots() {
        let mut ik = DiffIk::new(&arm, DiffIkSettings::new(1e-3, home(name))).unwrap();
        let mut q = home(name);
        let twist = Vector6::new(0.1, 0.0, 0.0, 0.0, 0.0, 0.0);
        let bad_q = DiffIkError::NonFinite { what: "q" };
        let bad_v = DiffIkError::NonFinite { what: "twist" };
        q[2] = f64::NAN;
        assert_eq!(ik.step(&q, &twist, ALL), Err(bad_q));
        assert_eq!(ik.step_dls(&q, &twist, ALL, true), Err(bad_q));
        assert_eq!(ik.step_clarabel(&q, &twist, ALL), Err(bad_q));
        q[2] = f64::INFINITY;
        assert_eq!(ik.step(&q, &twist, ALL), Err(bad_q));
        let q = home(name);
        for bad in [f64::NAN, f64::NEG_INFINITY] {
            let mut v = twist;
            v[4] = bad;
            assert_eq!(ik.step(&q, &v, ALL), Err(bad_v));
            assert_eq!(ik.step_dls(&q, &v, POSITION, false), Err(bad_v));
        }
        // and the object still works afterwards
        assert!(ik.step(&q, &twist, ALL).is_ok());
        assert!(DiffIk::new(&arm, DiffIkSettings { dt: f64::NAN, ..DiffIkSettings::new(1e-3, home(name)) }).is_err());
    }
}

// ---- solver agreement and allocation -----------------------------------------------------------

fn random_box_qp(rng: &mut Rng) -> BoxQp<7> {
    // H = BᵀB + μI, μ ∈ [1e-2, 1], B uniform in [−1, 1]; boxes that cut the unconstrained optimum in
    // a random subset of coordinates; ~5 % fixed variables (lo = hi).
    let b = SMatrix::<f64, 7, 7>::from_fn(|_, _| rng.symmetric());
    let mu = 10f64.powf(rng.symmetric() - 1.0); // 1e-2 … 1
    let h = b.transpose() * b + Mat::<7>::identity() * mu;
    let g = SVector::<f64, 7>::from_fn(|_, _| 3.0 * rng.symmetric());
    let mut lo = [0.0; 7];
    let mut hi = [0.0; 7];
    for i in 0..7 {
        let c = rng.symmetric();
        let w = 0.05 + rng.symmetric().abs();
        lo[i] = c - w;
        hi[i] = c + w;
        if rng.symmetric() > 0.9 {
            hi[i] = lo[i];
        }
    }
    BoxQp { h, g, lo, hi }
}

/// KKT residual of a box QP at x (projected gradient, ∞-norm) and the box violation.
fn kkt(qp: &BoxQp<7>, x: &[f64; 7]) -> (f64, f64) {
    let xv = SVector::<f64, 7>::from(*x);
    let grad = qp.h * xv + qp.g;
    let mut r = 0.0f64;
    let mut viol = 0.0f64;
    for i in 0..7 {
        let proj = (x[i] - grad[i]).clamp(qp.lo[i], qp.hi[i]) - x[i];
        r = r.max(proj.abs());
        viol = viol.max(qp.lo[i] - x[i]).max(x[i] - qp.hi[i]);
    }
    (r, viol)
}

/// The active-set solver agrees with clarabel to ≤ 1e-9 (∞-norm of x; clarabel's point polished on
/// its own active set, see `solve_polished`; the raw IPM point to ≤ 1e-6) on 3000 random box QPs and
/// on 2000 IK QPs of random states of both arms (random twists up to 2 m/s, 4 rad/s, so that many
/// bounds are active, random axis subsets); it is exact (KKT residual ~1e-15) and never infeasible.
#[test]
fn active_set_solver_agrees_with_clarabel() {
    let mut rng = Rng::new(2024);
    let (mut worst, mut worst_raw, mut worst_kkt, mut active_total, mut max_iter) =
        (0.0f64, 0.0f64, 0.0f64, 0usize, 0usize);
    let mut check = |qp: &BoxQp<7>, what: &str| {
        let ours = solve_box_qp(&qp.h, &qp.g, &qp.lo, &qp.hi).unwrap();
        let x: [f64; 7] = ours.x.into();
        let (r, viol) = kkt(qp, &x);
        assert!(viol <= 0.0, "{what}: infeasible by {viol}");
        worst_kkt = worst_kkt.max(r);
        let mut cl = ClarabelBoxQp::new(qp).unwrap();
        let raw = cl.solve().unwrap();
        let reference = cl.solve_polished(qp).unwrap();
        let dist = |a: &[f64; 7], b: &[f64; 7]| (0..7).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max);
        let (d, d_raw) = (dist(&x, &reference), dist(&x, &raw));
        assert!(d_raw <= 1e-6, "{what}: raw IPM |Δx| = {d_raw:e}");
        assert!(d <= 1e-9, "{what}: |Δx| = {d:e}, ours {x:?} clarabel {reference:?}");
        worst = worst.max(d);
        worst_raw = worst_raw.max(d_raw);
        active_total += ours.active.iter().filter(|b| **b != Bound::Free).count();
        max_iter = max_iter.max(ours.iterations);
    };
    for _ in 0..3000 {
        let qp = random_box_qp(&mut rng);
        check(&qp, "random");
    }
    for (name, arm) in robots() {
        let ik = DiffIk::new(&arm, DiffIkSettings::new(1e-3, home(name))).unwrap();
        for _ in 0..1000 {
            let q = joints(&mut rng, &arm, 0.999);
            let twist = Vector6::from_fn(|r, _| if r < 3 { 2.0 } else { 4.0 } * rng.symmetric());
            let axes = std::array::from_fn(|_| rng.symmetric() > -0.6);
            let qp = ik.qp(&q, &twist, axes).unwrap();
            check(&qp, name);
        }
    }
    eprintln!("active set vs clarabel: max |Δx| {worst:.2e} (polished), {worst_raw:.2e} (raw IPM), max KKT residual {worst_kkt:.2e}, {active_total} active bounds in 5000 problems, ≤ {max_iter} iterations");
}

/// Finding: clarabel allocates when re-solving after a data update (update_P/update_q/update_b on
/// a solver built once, presolve off) — so it stays the reference, and `step` uses the active-set
/// solver, which allocates nothing (nor do `step_dls` and `integrate`).
#[test]
fn clarabel_resolve_allocates_and_step_does_not() {
    let (name, arm) = robots().into_iter().next().unwrap();
    let mut ik = DiffIk::new(&arm, DiffIkSettings::new(1e-3, home(name))).unwrap();
    let q = home(name);
    let twist = Vector6::new(0.3, -0.2, 0.1, 0.5, 0.0, -0.4);
    let mut cl = ClarabelBoxQp::new(&ik.qp(&q, &twist, ALL).unwrap()).unwrap();
    cl.solve().unwrap();
    let qp2 = ik.qp(&ik.integrate(&q, &[0.01; 7]), &twist, ALL).unwrap();
    let (n_update, _) = count_allocs(|| cl.update(&qp2).unwrap());
    let (n_solve, x) = count_allocs(|| cl.solve().unwrap());
    let ours: [f64; 7] = solve_box_qp(&qp2.h, &qp2.g, &qp2.lo, &qp2.hi).unwrap().x.into();
    assert!((0..7).all(|i| (x[i] - ours[i]).abs() < 1e-9), "the updated clarabel problem is the new one");
    eprintln!("clarabel re-solve after a data update: {n_update} allocations in update, {n_solve} in solve");
    assert!(n_solve > 0, "clarabel's re-solve was found to allocate; if this changes, revisit diff_ik.rs");

    // step / step_dls / integrate: nothing, over steps with and without active bounds.
    let mut q = q;
    let push = Vector6::new(1.0, 1.0, -1.0, 2.0, 0.0, 0.0);
    ik.step(&q, &push, ALL).unwrap();
    let (n, _) = count_allocs(|| {
        for _ in 0..2000 {
            let qd = ik.step(&q, &push, ALL).unwrap();
            let _ = ik.step_dls(&q, &push, POSITION, true).unwrap();
            q = ik.integrate(&q, &qd);
        }
        let mut bad = q;
        bad[0] = f64::NAN;
        ik.step(&bad, &push, ALL).unwrap_err()
    });
    assert!(ik.last_active().iter().any(|b| *b != Bound::Free), "the run must reach a bound");
    assert_eq!(n, 0, "DiffIk::step must not allocate");
}
