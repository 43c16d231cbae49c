//! §E.2 Jacobians and J̇θ̇, §E.3 wrenches, §E.6 errors: finite differences and duality.

use super::{random_q, rig, uniform_vec, Rng};
use crate::bimanual_impedance::jacobians::{arm_pose, PairGeometry, PairKinematics, Vec12};
use crate::bimanual_impedance::orientation_error::task_error;
use crate::bimanual_impedance::wrenches::abs_rel_wrench;
use crate::dmp::bimanual::{abs_rel_velocity, AbsRel, ArmPose, Twist};
use crate::math::quaternion::{rotation_vector_between, Quat};
use crate::robot::Rig;
use nalgebra::{SVector, Vector3};

const I: Quat = Quat::IDENTITY;

fn along(q: &[f64; 14], qd: &[f64; 14], s: f64) -> [f64; 14] {
    std::array::from_fn(|i| q[i] + s * qd[i])
}

fn geometry(rig: &Rig, q: &[f64; 14]) -> PairGeometry {
    let f = rig.tool_poses(q);
    PairGeometry::new(&arm_pose(&f[0]), &arm_pose(&f[1]))
}

/// `[ṗ_a; ω_a; ṗ_r; ω_r]` by central differences of the §E.1 coordinates along q + s q̇:
/// ω_a from q_a (base frame), ω_r = R_hᵀ ω_qr with ω_qr the base-frame rate of q_r (§E.2/§E.6).
fn fd_velocity(rig: &Rig, q: &[f64; 14], qd: &[f64; 14], h: f64) -> Vec12 {
    let (m, p) = (geometry(rig, &along(q, qd, -h)).coords, geometry(rig, &along(q, qd, h)).coords);
    let g0 = geometry(rig, q);
    let w_qr = rotation_vector_between(&p.q_r, &m.q_r) / (2.0 * h);
    let parts = [
        (p.p_a - m.p_a) / (2.0 * h),
        rotation_vector_between(&p.q_a, &m.q_a) / (2.0 * h),
        (p.p_r - m.p_r) / (2.0 * h),
        g0.r_h.transpose() * w_qr,
    ];
    Vec12::from_fn(|i, _| parts[i / 3][i % 3])
}

#[test]
fn jacobians_match_finite_differences_of_the_coordinates() {
    let rig = rig();
    let mut rng = Rng::new(7);
    let mut worst = (0.0f64, 0.0f64);
    for _ in 0..20 {
        let q = random_q(&rig, &mut rng);
        let qd: [f64; 14] = uniform_vec(&mut rng, 1.0);
        let k = PairKinematics::new(&rig, &q, &qd, &I);
        let fd = fd_velocity(&rig, &q, &qd, 1e-5);
        worst.0 = worst.0.max((k.velocity - fd).amax() / (1.0 + fd.amax()));
        // J̇θ̇ = d/ds [J(q + s q̇) q̇] at s = 0.
        let (km, kp) = (
            PairKinematics::new(&rig, &along(&q, &qd, -1e-5), &qd, &I),
            PairKinematics::new(&rig, &along(&q, &qd, 1e-5), &qd, &I),
        );
        let fd_bias = (kp.velocity - km.velocity) / 2e-5;
        worst.1 = worst.1.max((k.bias - fd_bias).amax() / (1.0 + fd_bias.amax()));
    }
    println!("§E.2 J θ̇ vs FD: {:.2e}; J̇ θ̇ vs FD: {:.2e}", worst.0, worst.1);
    assert!(worst.0 < 1e-8 && worst.1 < 1e-8, "{worst:?}");
}

#[test]
fn jacobian_equals_the_velocity_map_and_rigid_motion_has_no_relative_velocity() {
    let rig = rig();
    let mut rng = Rng::new(11);
    for _ in 0..20 {
        let q = random_q(&rig, &mut rng);
        let qd: [f64; 14] = uniform_vec(&mut rng, 1.0);
        let k = PairKinematics::new(&rig, &q, &qd, &I);
        let v = [0, 1].map(|a| k.arm_jacobians[a] * SVector::<f64, 7>::from_fn(|i, _| qd[7 * a + i]));
        let tw = v.map(|v| Twist { linear: v.fixed_rows::<3>(0).into(), angular: v.fixed_rows::<3>(3).into() });
        let r = abs_rel_velocity(&k.geometry.coords, &tw[0], &tw[1]);
        let parts = [r.abs.linear, r.abs.angular, r.rel.linear, r.rel.angular];
        let exact = Vec12::from_fn(|i, _| parts[i / 3][i % 3]);
        assert!((k.velocity - exact).amax() < 1e-12 * (1.0 + exact.amax()));
        // §E.2 [correction]: both tools moving as one rigid body (ω₁ = ω₂ = ω, ṗ₂ − ṗ₁ = ω × d) give v_r = 0.
        let (w, vp) = (
            Vector3::new(rng.symmetric(), rng.symmetric(), rng.symmetric()),
            Vector3::new(rng.symmetric(), rng.symmetric(), rng.symmetric()),
        );
        let g = &k.geometry;
        let rigid = [Twist { linear: vp, angular: w }, Twist { linear: vp + w.cross(&g.d), angular: w }];
        let r = abs_rel_velocity(&g.coords, &rigid[0], &rigid[1]);
        assert!(r.rel.linear.norm() < 1e-14 && r.rel.angular.norm() < 1e-14);
    }
}

fn random_pose(rng: &mut Rng) -> ArmPose {
    ArmPose {
        p: Vector3::new(rng.symmetric(), rng.symmetric(), rng.symmetric()),
        q: Quat::new(rng.symmetric(), rng.symmetric(), rng.symmetric(), rng.symmetric()).normalized(),
    }
}

#[test]
fn wrenches_are_dual_to_the_velocities() {
    let rig = rig();
    let mut rng = Rng::new(5);
    let mut worst = (0.0f64, 0.0f64);
    for _ in 0..200 {
        let g = PairGeometry::new(&random_pose(&mut rng), &random_pose(&mut rng));
        let (v1, v2, w1, w2) = (
            SVector::<f64, 6>::from(uniform_vec(&mut rng, 1.0)),
            SVector::<f64, 6>::from(uniform_vec(&mut rng, 1.0)),
            SVector::<f64, 6>::from(uniform_vec(&mut rng, 10.0)),
            SVector::<f64, 6>::from(uniform_vec(&mut rng, 10.0)),
        );
        let tw =
            |v: &SVector<f64, 6>| Twist { linear: v.fixed_rows::<3>(0).into(), angular: v.fixed_rows::<3>(3).into() };
        let r = abs_rel_velocity(&g.coords, &tw(&v1), &tw(&v2));
        let f = abs_rel_wrench(&g, &w1, &w2);
        let va = [r.abs.linear, r.abs.angular, r.rel.linear, r.rel.angular];
        let power_ar: f64 = (0..12).map(|i| va[i / 3][i % 3] * f[i]).sum();
        let power_arms = v1.dot(&w1) + v2.dot(&w2);
        worst.0 = worst.0.max((power_ar - power_arms).abs() / (1.0 + power_arms.abs()));
    }
    for _ in 0..20 {
        let q = random_q(&rig, &mut rng);
        let k = PairKinematics::new(&rig, &q, &[0.0; 14], &I);
        let (w1, w2) = (
            SVector::<f64, 6>::from(uniform_vec(&mut rng, 10.0)),
            SVector::<f64, 6>::from(uniform_vec(&mut rng, 10.0)),
        );
        let tau = k.jacobian.transpose() * abs_rel_wrench(&k.geometry, &w1, &w2);
        let (t1, t2) = (k.arm_jacobians[0].transpose() * w1, k.arm_jacobians[1].transpose() * w2);
        let e = (0..14).map(|i| (tau[i] - if i < 7 { t1[i] } else { t2[i - 7] }).abs()).fold(0.0, f64::max);
        worst.1 = worst.1.max(e / (1.0 + tau.amax()));
    }
    println!("§E.3 power equality: {:.2e}; J_eᵀF_e = [J₁ᵀw₁; J₂ᵀw₂]: {:.2e}", worst.0, worst.1);
    assert!(worst.0 < 1e-12 && worst.1 < 1e-12, "{worst:?}");
}

#[test]
fn task_error_rates_are_minus_the_velocities() {
    let rig = rig();
    let mut rng = Rng::new(13);
    let mut worst = 0.0f64;
    for _ in 0..20 {
        let q = random_q(&rig, &mut rng);
        let qd: [f64; 14] = uniform_vec(&mut rng, 1.0);
        let nominal: AbsRel = geometry(&rig, &q).coords;
        let h = 1e-5;
        let (em, ep) = (
            task_error(&nominal, &geometry(&rig, &along(&q, &qd, -h))),
            task_error(&nominal, &geometry(&rig, &along(&q, &qd, h))),
        );
        let rate = (ep - em) / (2.0 * h);
        let v = PairKinematics::new(&rig, &q, &qd, &I).velocity;
        worst = worst.max((rate + v).amax() / (1.0 + v.amax()));
    }
    println!("§E.6 ė vs −v at zero error: {worst:.2e}");
    assert!(worst < 1e-8, "{worst}");
}

#[test]
fn the_uncorrected_relative_orientation_error_has_the_wrong_rate() {
    // Without R_hᵀ the relative orientation error's rate is −R_h ω_r, not −ω_r (§E.6): the check above
    // is sensitive to the frame.
    let rig = rig();
    let q = random_q(&rig, &mut Rng::new(3));
    let qd = [0.2, -0.1, 0.3, 0.1, -0.2, 0.4, 0.3, -0.1, 0.2, 0.1, -0.3, 0.2, 0.1, -0.4];
    let g = geometry(&rig, &q);
    let h = 1e-5;
    let naive = |s: f64| rotation_vector_between(&g.coords.q_r, &geometry(&rig, &along(&q, &qd, s)).coords.q_r);
    let rate = (naive(h) - naive(-h)) / (2.0 * h);
    let w_r = PairKinematics::new(&rig, &q, &qd, &I).velocity.fixed_rows::<3>(9).into_owned();
    println!(
        "relative angle {:.3} rad: |naive rate + ω_r| = {:.3e}, |naive rate + R_h ω_r| = {:.3e}",
        g.coords.relative_angle(),
        (rate + w_r).norm(),
        (rate + g.r_h * w_r).norm()
    );
    assert!((rate + g.r_h * w_r).norm() < 1e-8 && (rate + w_r).norm() > 1e-2 * w_r.norm());
}
