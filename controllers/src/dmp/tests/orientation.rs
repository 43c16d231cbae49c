//! Orientation DMPs (docs/methods.md §C.1, §C.2 with the [correction], conventions, §D.1 where ν enters).

use super::{min_jerk, Rng};
use crate::dmp::basis::{RbfBasis, RbfFit, RbfForcing};
use crate::dmp::canonical::{DmpParams, Speed, TransformationSystem};
use crate::dmp::discrete::{self, Demonstration, Scaling};
use crate::dmp::orientation::{OrientationDemonstration, OrientationSystem};
use crate::dmp::quaternion_dmp::{self as qd, QuaternionDmp, QuaternionSpec};
use crate::dmp::rm_dmp::{self as rm, RmDmp, RmScaling, RmSpec};
use crate::math::quaternion::{rotation_vector_between, Quat};
use nalgebra::Vector3;

const T: f64 = 2.0;
const LS: RbfFit = RbfFit::LeastSquares { ridge: 1e-12 };

/// A smooth orientation demonstration: a rotation by `angle` about a slowly tilting axis, at rest at both
/// ends, sampled at 1 ms.
fn demo(angle: f64) -> (Vec<f64>, Vec<Quat>) {
    let t: Vec<f64> = (0..=2000).map(|k| k as f64 * 1e-3).collect();
    let q_s = Quat::from_rotation_vector(&Vector3::new(0.3, -0.2, 0.5));
    let q = t
        .iter()
        .map(|t| {
            let s = t / T;
            let axis = Vector3::new(
                0.2 * (std::f64::consts::PI * s).sin(),
                0.3 * (1.0 - (2.0 * std::f64::consts::PI * s).cos()),
                1.0,
            )
            .normalize();
            Quat::from_rotation_vector(&(axis * angle * min_jerk(s))) * q_s
        })
        .collect();
    (t, q)
}

fn angle_between(a: &Quat, b: &Quat) -> f64 {
    rotation_vector_between(a, b).norm()
}

fn rms_angle(a: &[Quat], b: &[Quat]) -> f64 {
    (a.iter().zip(b).map(|(a, b)| angle_between(a, b).powi(2)).sum::<f64>() / a.len() as f64).sqrt()
}

fn learn_both(
    t: &[f64],
    q: &[Quat],
    n: usize,
    fit: RbfFit,
    rm_scaling: RmScaling,
) -> (QuaternionDmp<RbfForcing>, RmDmp<RbfForcing>) {
    let d = OrientationDemonstration { t, q };
    (
        qd::learn_rbf(&d, DmpParams::default(), n, 1.0, fit).unwrap(),
        rm::learn_rbf(&d, DmpParams::default(), rm_scaling, n, 1.0, fit).unwrap().0,
    )
}

fn zero(start: Quat, goal: Quat) -> (QuaternionDmp<RbfForcing>, RmDmp<RbfForcing>) {
    let params = DmpParams { tau: 1.0, ..DmpParams::default() };
    let f = || Box::new(RbfForcing::zeros(RbfBasis::new(5, params.alpha_x, 1.0).unwrap(), 3));
    (
        QuaternionDmp::new(QuaternionSpec { params, start, goal }, f()).unwrap(),
        RmDmp::new(RmSpec { params, scaling: RmScaling::Elementwise, unit_scaling: [false; 3], start, goal }, f())
            .unwrap(),
    )
}

fn random_quat(rng: &mut Rng) -> Quat {
    Quat::new(rng.symmetric(), rng.symmetric(), rng.symmetric(), rng.symmetric()).normalized()
}

#[test]
fn reproduces_a_170_degree_rotation() {
    let (t, q) = demo(170f64.to_radians());
    // Bound: as for the discrete DMP the error is the forcing-fit residual low-passed by the
    // transformation system; for the quaternion DMP the only other errors are the O(Δt²) central
    // differences of ω and η̇ and the RKMK4 step. Measured RMS angles (50 basis functions): LWR 7.1e-3
    // (quaternion DMP) / 6.5e-3 rad (RM-DMP), least squares 6.3e-6 / 6.3e-6 rad; bounds ≈ 3 × measured.
    let mut report = Vec::new();
    for (fit, bound) in [(RbfFit::Lwr, 2e-2), (LS, 2e-5)] {
        let (mut a, mut b) = learn_both(&t, &q, 50, fit, RmScaling::Elementwise);
        let ra = a.rollout(1e-3, T);
        let rb = b.rollout(1e-3, T);
        let (ea, eb) = (rms_angle(&ra.q, &q), rms_angle(&rb.q, &q));
        eprintln!("170°: {fit:?} RMS angle quaternion DMP {ea:.2e} rad, RM-DMP {eb:.2e} rad");
        report.push((fit, ea, eb, bound));
    }
    for (fit, ea, eb, bound) in report {
        assert!(ea < bound && eb < bound, "{fit:?}: {ea:e} {eb:e} > {bound:e}");
    }
    // The RM-DMP learner says which components of Log_z0(g) fell back to scaling 1 (none here).
    let l =
        rm::forcing_targets(&OrientationDemonstration { t: &t, q: &q }, DmpParams::default(), RmScaling::Elementwise)
            .unwrap();
    eprintln!("RM scaling notes: {:?}", l.notes);
    let pure_z: Vec<Quat> = t.iter().map(|t| Quat::from_axis_angle(&Vector3::z(), 2.9 * min_jerk(t / T))).collect();
    let l = rm::forcing_targets(
        &OrientationDemonstration { t: &t, q: &pure_z },
        DmpParams::default(),
        RmScaling::Elementwise,
    )
    .unwrap();
    assert_eq!(l.spec.unit_scaling, [true, true, false]);
    assert!(l.notes[0].contains("component x"), "{:?}", l.notes);
}

#[test]
fn unit_norm_over_long_rollouts_and_convergence_with_f_zero() {
    let (t, q) = demo(170f64.to_radians());
    let (mut a, mut b) = learn_both(&t, &q, 30, RbfFit::Lwr, RmScaling::Elementwise);
    for r in [a.rollout(1e-3, 100.0), b.rollout(1e-3, 100.0)] {
        let worst = r.q.iter().map(|q| (q.norm() - 1.0).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-12, "norm drift {worst:e}");
        assert!(angle_between(r.q.last().unwrap(), &q[q.len() - 1]) < 1e-9);
    }
    // f = 0 from any start to any goal (up to ~180°): geodesic, monotone, no overshoot (§C.3).
    let mut rng = Rng::new(7);
    for _ in 0..30 {
        let (s, g) = (random_quat(&mut rng), random_quat(&mut rng));
        let (mut a, mut b) = zero(s, g);
        for r in [a.rollout(1e-3, 4.0), b.rollout(1e-3, 4.0)] {
            let d: Vec<f64> = r.q.iter().map(|q| angle_between(&g, q)).collect();
            assert!(d.windows(2).all(|w| w[1] <= w[0] + 1e-13), "not monotone");
            assert!(d.last().unwrap() < &1e-12, "final {:e}", d.last().unwrap());
            // On the geodesic: the rotation axis from the start stays the goal's.
            let axis = rotation_vector_between(&g, &s).normalize();
            for qk in &r.q[1..r.q.len() / 4] {
                let v = rotation_vector_between(&g, qk);
                assert!(v.normalize().cross(&axis).norm() < 1e-9);
            }
        }
    }
}

#[test]
fn goal_sign_does_not_matter() {
    let (t, q) = demo(120f64.to_radians());
    let (mut a, mut b) = learn_both(&t, &q, 30, RbfFit::Lwr, RmScaling::Elementwise);
    let (ra, rb) = (a.rollout(1e-3, T), b.rollout(1e-3, T));
    let g = q[q.len() - 1];
    a.set_goal(-g).unwrap();
    b.set_goal(-g).unwrap();
    let (ra2, rb2) = (a.rollout(1e-3, T), b.rollout(1e-3, T));
    for k in 0..ra.q.len() {
        assert!(angle_between(&ra.q[k], &ra2.q[k]) < 1e-14 && angle_between(&rb.q[k], &rb2.q[k]) < 1e-14);
    }
    // A demonstration with random sign flips learns the same model (sign continuity first).
    let mut flipped = q.clone();
    for (k, v) in flipped.iter_mut().enumerate() {
        if (k * 7919) % 3 == 0 {
            *v = -*v;
        }
    }
    let (a2, _) = learn_both(&t, &flipped, 30, RbfFit::Lwr, RmScaling::Elementwise);
    let (w1, w2) = (&a.forcing().weights, &a2.forcing().weights);
    for d in 0..3 {
        for i in 0..30 {
            assert!((w1[d][i] - w2[d][i]).abs() < 1e-9 * (1.0 + w1[d][i].abs()));
        }
    }
}

#[test]
fn rm_dmp_and_quaternion_dmp_agree_on_small_rotations() {
    // Both reproduce the demonstration; with a new goal (and RM scaling "none", so that only the
    // parallel transport differs) they differ by the transport R(exp(½ Log_z0 z)) ≈ I + O(θ): the
    // difference must shrink like θ² as the rotation amplitude θ shrinks.
    let mut diffs = Vec::new();
    for angle in [0.2, 0.02] {
        let (t, q) = demo(angle);
        let (mut a, mut b) = learn_both(&t, &q, 50, LS, RmScaling::None);
        let g = Quat::from_rotation_vector(&Vector3::new(0.3 * angle, -0.5 * angle, 0.2 * angle)) * q[q.len() - 1];
        a.set_goal(g).unwrap();
        b.set_goal(g).unwrap();
        let (ra, rb) = (a.rollout(1e-3, T), b.rollout(1e-3, T));
        let d = ra.q.iter().zip(&rb.q).map(|(x, y)| angle_between(x, y)).fold(0.0, f64::max);
        eprintln!(
            "RM vs quaternion DMP, rotation {angle} rad, new goal: max difference {d:.2e} rad ({:.1e} of the angle)",
            d / angle
        );
        diffs.push(d);
    }
    // Measured: 5.6e-3 rad at 0.2 rad, 5.7e-5 rad at 0.02 rad (≈ 0.14 θ²).
    assert!(diffs[1] < 1e-4 && diffs[0] / diffs[1] > 50.0, "{diffs:?}");
}

#[test]
fn run_time_goal_change_is_continuous_and_converges() {
    let (t, q) = demo(1.0);
    let (mut a, mut b) = learn_both(&t, &q, 30, RbfFit::Lwr, RmScaling::Elementwise);
    let new_goal = Quat::from_rotation_vector(&Vector3::new(0.4, 0.9, -0.3));
    let sys: [&mut dyn OrientationSystem; 2] = [&mut a, &mut b];
    for s in sys {
        s.reset();
        let mut canon = DmpParams { tau: T, ..DmpParams::default() }.canonical();
        let (mut prev_q, mut prev_w) = (s.q(), s.omega());
        let (mut jq, mut jw, mut max_w, mut max_wd) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for k in 0..8000 {
            if k == 700 {
                s.set_goal(new_goal).unwrap();
            }
            canon.step(1e-3, Speed::NOMINAL, &mut [s.as_transformation()]);
            jq = jq.max(angle_between(&s.q(), &prev_q));
            jw = jw.max((s.omega() - prev_w).norm());
            max_w = max_w.max(s.omega().norm());
            max_wd = max_wd.max(s.omega_dot().norm());
            prev_q = s.q();
            prev_w = s.omega();
        }
        // Continuous: no step moves q or ω by more than the largest |ω| dt or |ω̇| dt seen.
        assert!(jq < 1.05 * max_w * 1e-3 && jw < 1.05 * max_wd * 1e-3, "jumps {jq:e} {jw:e} ({max_w:e}, {max_wd:e})");
        assert!(angle_between(&s.q(), &new_goal) < 1e-6);
    }
}

/// Upcast helper for the test above.
trait AsTransformation {
    fn as_transformation(&mut self) -> &mut dyn TransformationSystem;
}
impl AsTransformation for dyn OrientationSystem + '_ {
    fn as_transformation(&mut self) -> &mut dyn TransformationSystem {
        self
    }
}

#[test]
fn nu_zero_stands_still_and_outputs_are_consistent_under_varying_nu() {
    let (t, q) = demo(2.0);
    let (mut a, mut b) = learn_both(&t, &q, 30, RbfFit::Lwr, RmScaling::Elementwise);
    let nu = |t: f64| 1.0 - 0.6 * (std::f64::consts::PI * t / 1.2).sin().powi(2);
    let nu_dot = |t: f64| -0.6 * std::f64::consts::PI / 1.2 * (2.0 * std::f64::consts::PI * t / 1.2).sin();
    let sys: [&mut dyn OrientationSystem; 2] = [&mut a, &mut b];
    for (i, s) in sys.into_iter().enumerate() {
        let mut canon = DmpParams { tau: T, ..DmpParams::default() }.canonical();
        s.reset();
        canon.step(0.5, Speed::NOMINAL, &mut [s.as_transformation()]);
        let q_before = s.q();
        canon.step(1.0, Speed::STILL, &mut [s.as_transformation()]);
        assert_eq!(s.q(), q_before);
        assert_eq!(s.omega(), Vector3::zeros());
        // Varying ν: ω must be the base-frame angular velocity of q, and ω̇ its derivative
        // (checks the transport terms of the RM-DMP outputs), to O(dt) (first-order hold of ν).
        let dt = 1e-3;
        s.reset();
        canon.reset();
        let (mut qs, mut ws, mut wds) = (Vec::new(), Vec::new(), Vec::new());
        for k in 0..3000 {
            let tk = k as f64 * dt;
            canon.step(dt, Speed { nu: nu(tk), nu_dot: nu_dot(tk) }, &mut [s.as_transformation()]);
            qs.push(s.q());
            ws.push(s.omega());
            wds.push(s.omega_dot());
        }
        let scale_w = ws.iter().fold(0.0f64, |m, w| m.max(w.norm()));
        let scale_wd = wds.iter().fold(0.0f64, |m, w| m.max(w.norm()));
        let (mut ew, mut ewd) = (0.0f64, 0.0f64);
        for k in 1..qs.len() - 1 {
            let w_fd = rotation_vector_between(&qs[k + 1], &qs[k - 1]) / (2.0 * dt);
            ew = ew.max((w_fd - ws[k]).norm() / scale_w);
            ewd = ewd.max(((ws[k + 1] - ws[k - 1]) / (2.0 * dt) - wds[k]).norm() / scale_wd);
        }
        eprintln!(
            "{}: varying ν, |ω_fd − ω|/max|ω| = {ew:.1e}, |ω̇_fd − ω̇|/max|ω̇| = {ewd:.1e}",
            ["quaternion DMP", "RM-DMP"][i]
        );
        assert!(ew < 1e-4 && ewd < 3e-3, "{ew:e} {ewd:e}");
    }
}

#[test]
fn one_canonical_system_drives_position_and_both_orientations() {
    let (t, q) = demo(1.0);
    let (mut a, mut b) = learn_both(&t, &q, 30, RbfFit::Lwr, RmScaling::Elementwise);
    let y = vec![t.iter().map(|t| 0.3 * min_jerk(t / T)).collect::<Vec<_>>(); 3];
    let mut p = discrete::learn_rbf(
        &Demonstration::new(&t, &y),
        DmpParams::default(),
        Scaling::Amplitude,
        30,
        1.0,
        RbfFit::Lwr,
    )
    .unwrap();
    let (ra, rb, rp) = (a.rollout(1e-3, T), b.rollout(1e-3, T), p.rollout(1e-3, T));
    OrientationSystem::reset(&mut a);
    OrientationSystem::reset(&mut b);
    p.reset();
    let mut canon = p.canonical();
    for k in 1..ra.t.len() {
        canon.step(1e-3, Speed::NOMINAL, &mut [&mut p, &mut a, &mut b]);
        assert_eq!((a.q(), b.q(), p.y()[2]), (ra.q[k], rb.q[k], rp.y[2][k]));
    }
    // FMU-state style round trip of an orientation DMP.
    let saved = *b.state();
    let c = canon;
    canon.step(0.2, Speed::NOMINAL, &mut [&mut b]);
    let after = b.q();
    b.set_state(&saved);
    canon = c;
    canon.step(0.2, Speed::NOMINAL, &mut [&mut b]);
    assert_eq!(b.q(), after);
}
