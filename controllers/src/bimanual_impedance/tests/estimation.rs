//! §E.4 stiffness estimation: batch equivalence, spring recovery from noisy data, forgetting.

use super::Rng;
use crate::bimanual_impedance::error::BimanualError;
use crate::bimanual_impedance::jacobians::PairGeometry;
use crate::bimanual_impedance::stiffness_estimation::{AxisLs, EstimatorParams, StiffnessEstimator};
use crate::bimanual_impedance::wrenches::abs_rel_wrench;
use crate::dmp::bimanual::ArmPose;
use crate::math::quaternion::Quat;
use nalgebra::{Matrix2, SVector, Vector2, Vector3};

#[test]
fn the_recursion_equals_batch_weighted_least_squares() {
    let mut rng = Rng::new(3);
    let (alpha, ridge, prior, c0) = (0.98, 1e-4, 2.0, 0.7);
    let data: Vec<(f64, f64)> = (0..500).map(|_| (0.01 * rng.symmetric(), 30.0 * rng.symmetric() + 2.0)).collect();
    let mut ls = AxisLs::default();
    let mut worst = 0.0f64;
    for n in 1..=data.len() {
        ls.update(alpha, data[n - 1].0, data[n - 1].1);
        if n % 50 != 0 {
            continue;
        }
        // Independent batch: weights α^(n−1−k), normal equations with the two priors, LU solve.
        let (mut m, mut r) = (Matrix2::new(ridge, 0.0, 0.0, prior), Vector2::new(0.0, prior * c0));
        for (k, (x, y)) in data[..n].iter().enumerate() {
            let w = alpha.powi((n - 1 - k) as i32);
            let phi = Vector2::new(*x, 1.0);
            m += phi * phi.transpose() * w;
            r += phi * (w * y);
        }
        let batch = m.lu().solve(&r).unwrap();
        let (s, c) = ls.estimate(ridge, prior, c0);
        worst = worst.max(((s - batch[0]) / batch[0]).abs()).max(((c - batch[1]) / batch[1]).abs());
    }
    println!("§E.4 recursive vs batch weighted LS: relative difference {worst:.2e}");
    assert!(worst < 1e-10, "{worst}");
}

/// Two hands (orientation identity) at height z, distance w along base y; q_a = I so p_r = (0, w, 0).
fn hands(z: f64, w: f64) -> PairGeometry {
    let (a1, a2) = (
        ArmPose { p: Vector3::new(0.5, -0.5 * w, z), q: Quat::IDENTITY },
        ArmPose { p: Vector3::new(0.5, 0.5 * w, z), q: Quat::IDENTITY },
    );
    PairGeometry::new(&a1, &a2)
}

/// A table at z = 0 under each hand (stiffness `table` each) and a spring of rest length 0.3 m and
/// stiffness `spring` between the hands; wrenches applied to the tools, plus noise of σ = `noise` N.
fn wrenches(z: f64, w: f64, table: f64, spring: f64, noise: f64, rng: &mut Rng) -> (SVector<f64, 6>, SVector<f64, 6>) {
    let up = if z < 0.0 { -table * z } else { 0.0 };
    let push = if w < 0.3 { spring * (0.3 - w) } else { 0.0 }; // pushes the hands apart
    let f1 = SVector::<f64, 6>::new(0.0, -push, up, 0.0, 0.0, 0.0);
    let f2 = SVector::<f64, 6>::new(0.0, push, up, 0.0, 0.0, 0.0);
    let n = |rng: &mut Rng| SVector::<f64, 6>::from_fn(|_, _| noise * rng.normal());
    (f1 + n(rng), f2 + n(rng))
}

#[test]
fn recovers_a_spring_environment_from_noisy_data() {
    let mut est = StiffnessEstimator::new(EstimatorParams::default()).unwrap();
    let mut rng = Rng::new(17);
    let (table, spring, dt) = (1500.0, 800.0, 1e-3);
    let mut contact_at = [None, None];
    for k in 0..4000 {
        let t = k as f64 * dt;
        // Approach from above / from apart during the first second, then press and oscillate.
        let ramp = t.min(1.0);
        let z = 0.005 - 0.012 * ramp - 0.004 * (std::f64::consts::TAU * 1.3 * t).sin() * ramp;
        let w = 0.305 - 0.02 * ramp - 0.006 * (std::f64::consts::TAU * 0.7 * t).sin() * ramp;
        let g = hands(z, w);
        let (w1, w2) = wrenches(z, w, table, spring, 0.5, &mut rng);
        est.update(&g, &abs_rel_wrench(&g, &w1, &w2));
        for (at, now) in contact_at.iter_mut().zip(est.contact()) {
            if now && at.is_none() {
                *at = Some(t);
            }
        }
    }
    let s = est.sigma();
    println!("§E.4 noisy spring (σ_F = 0.5 N): Σ_a,z = {:.1} (true {}), Σ_r,y = {:.1} (true {}), contacts at {contact_at:?} s, other axes {:?}", s[2], 2.0 * table, s[7], spring, [s[0], s[1], s[6], s[8]].map(|v| (v * 10.0).round() / 10.0));
    assert!(est.contact() == [true, true]);
    assert!((s[2] / (2.0 * table) - 1.0).abs() < 0.02 && (s[7] / spring - 1.0).abs() < 0.02);
    // Unexcited axes (no displacement) stay at their prior 0 up to noise; none is negative (§E.4 clip).
    assert!(s.iter().all(|v| *v >= 0.0) && [s[0], s[1], s[6], s[8]].iter().all(|v| *v < 50.0));
    // Leaving contact releases it and clears Σ (free space).
    for _ in 0..10 {
        let g = hands(0.02, 0.35);
        let (w1, w2) = wrenches(0.02, 0.35, table, spring, 0.5, &mut rng);
        est.update(&g, &abs_rel_wrench(&g, &w1, &w2));
    }
    assert!(est.contact() == [false, false] && est.sigma().iter().all(|v| *v == 0.0));
}

#[test]
fn forgetting_tracks_a_stiffness_step() {
    let params = EstimatorParams::default();
    let mut est = StiffnessEstimator::new(params).unwrap();
    let mut rng = Rng::new(23);
    let dt = 1e-3;
    let at = |t_end: f64, k0: usize, table: f64, est: &mut StiffnessEstimator, rng: &mut Rng| {
        for k in k0..(t_end / dt) as usize {
            let t = k as f64 * dt;
            let z = -0.008 - 0.004 * (std::f64::consts::TAU * 2.0 * t).sin(); // 4–12 N: stays in contact
            let g = hands(z, 0.4);
            let (w1, w2) = wrenches(z, 0.4, table, 0.0, 0.2, rng);
            est.update(&g, &abs_rel_wrench(&g, &w1, &w2));
        }
        est.sigma()[2]
    };
    let before = at(2.0, 0, 500.0, &mut est, &mut rng);
    // The table stiffens by 3× at t = 2 s (same contact): after 5 windows (1 s, α^1000 = 0.7 %) the
    // estimate has followed.
    let after = at(3.0, 2000, 1500.0, &mut est, &mut rng);
    println!(
        "§E.4 forgetting α_s = {}: Σ_a,z = {before:.1} before (true 1000), {after:.1} 1 s after the step (true 3000)",
        params.forgetting
    );
    assert!((before / 1000.0 - 1.0).abs() < 0.02 && (after / 3000.0 - 1.0).abs() < 0.02);
}

#[test]
fn invalid_estimator_parameters_are_rejected() {
    let d = EstimatorParams::default();
    let forgetting = |e: &BimanualError| matches!(e, BimanualError::Forgetting { .. });
    let release = |e: &BimanualError| matches!(e, BimanualError::ReleaseForce { release: 6.0, .. });
    let contact = |e: &BimanualError| matches!(e, BimanualError::ContactForce { value: -1.0 });
    let ridge = |e: &BimanualError| matches!(e, BimanualError::EstimatorParam { name: "ridge_translation", .. });
    let cases: [(EstimatorParams, &dyn Fn(&BimanualError) -> bool); 5] = [
        (EstimatorParams { forgetting: 1.5, ..d }, &forgetting),
        (EstimatorParams { forgetting: f64::NAN, ..d }, &forgetting),
        (EstimatorParams { release_force: 6.0, ..d }, &release),
        (EstimatorParams { contact_force: -1.0, ..d }, &contact),
        (EstimatorParams { ridge_translation: 0.0, ..d }, &ridge),
    ];
    for (p, expected) in cases {
        let e = StiffnessEstimator::new(p).unwrap_err();
        assert!(expected(&e), "{e}");
    }
}
