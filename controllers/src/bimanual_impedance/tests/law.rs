//! §E.6 law: gravity hold, task acceleration = v̇*, null space, singular poses, bad inputs, no heap.

use super::{nominal_of, rig, uniform_vec, work_offset, Rng, Q_WORK};
use crate::bimanual_impedance::error::BimanualError;
use crate::bimanual_impedance::jacobians::PairKinematics;
use crate::bimanual_impedance::profile::{PhaseProfile, StiffnessProfile};
use crate::bimanual_impedance::{
    AdaptationParams, BimanualImpedance, BimanualImpedanceParams, ImpedanceLaw, LawInput, LawParams, Nominal, StepInput,
};
use crate::dmp::basis::RbfBasis;
use crate::robot::Rig;
use nalgebra::SVector;

fn law(lambda: f64, k_n: f64, k0: f64) -> ImpedanceLaw {
    let rig = rig();
    let off = work_offset(&rig);
    ImpedanceLaw::new(rig, LawParams { lambda, k_n, joint_limit_gain: k0, ..LawParams::default() }, off).unwrap()
}

fn input(nominal: Nominal, q: [f64; 14], qd: [f64; 14]) -> LawInput {
    let (k, d) = AdaptationParams::default().nominal();
    LawInput { q, qd, wrench: [[0.0; 6]; 2], nominal, desired_wrench: [0.0; 12], w_a: [1.0; 6], k, d }
}

/// θ̈ of the plant `H θ̈ + h = ρ + [J₁ᵀw₁; J₂ᵀw₂]` (the rig's own dynamics).
fn plant(rig: &Rig, q: &[f64; 14], qd: &[f64; 14], tau: &[f64; 14], wrench: &[[f64; 6]; 2]) -> SVector<f64, 14> {
    let h = rig.rnea(q, qd, &[0.0; 14]);
    let j = rig.jacobian(q);
    let w = SVector::<f64, 12>::from_fn(|i, _| wrench[i / 6][i % 6]);
    let rhs = SVector::<f64, 14>::from_fn(|i, _| tau[i] - h[i]) + j.transpose() * w;
    rig.mass_matrix(q).cholesky().unwrap().solve(&rhs)
}

#[test]
fn holding_the_actual_pose_at_rest_gives_gravity_exactly() {
    let l = law(1e-3, 5.0, 0.0);
    let nominal = Nominal::hold(PairKinematics::new(l.rig(), &Q_WORK, &[0.0; 14], &l.offset()).geometry.coords);
    let out = l.compute(&input(nominal, Q_WORK, [0.0; 14])).unwrap();
    let g = l.rig().gravity_torque(&Q_WORK);
    let worst = (0..14).map(|i| (out.tau[i] - g[i]).abs()).fold(0.0, f64::max);
    println!(
        "§E.6 free space, no error, at rest: |ρ − h|∞ = {worst:.2e} N·m (|h|∞ = {:.1})",
        g.iter().fold(0.0f64, |m, v| m.max(v.abs()))
    );
    assert!(worst < 1e-9, "{worst}");
}

/// A random state near Q_WORK with a tracking error, nominal rates, wrenches and weights.
fn random_case(l: &ImpedanceLaw, rng: &mut Rng) -> LawInput {
    let q: [f64; 14] = std::array::from_fn(|i| Q_WORK[i] + 0.1 * rng.symmetric());
    let qn: [f64; 14] = std::array::from_fn(|i| q[i] + 0.02 * rng.symmetric());
    let nominal = nominal_of(l.rig(), &l.offset(), &qn, &uniform_vec(rng, 0.5), &uniform_vec(rng, 1.0));
    let mut u = input(nominal, q, uniform_vec(rng, 0.5));
    u.wrench = [uniform_vec(rng, 10.0), uniform_vec(rng, 10.0)];
    u.desired_wrench = uniform_vec(rng, 5.0);
    u.w_a = std::array::from_fn(|_| 0.75 + 0.25 * rng.symmetric());
    u
}

/// The task acceleration of the plant under ρ, by central differences of the abs/rel velocities.
fn task_acceleration(l: &ImpedanceLaw, u: &LawInput, tau: &[f64; 14]) -> SVector<f64, 12> {
    let qdd = plant(l.rig(), &u.q, &u.qd, tau, &u.wrench);
    let h = 1e-5;
    let v = |s: f64| {
        let q: [f64; 14] = std::array::from_fn(|i| u.q[i] + s * u.qd[i] + 0.5 * s * s * qdd[i]);
        let qd: [f64; 14] = std::array::from_fn(|i| u.qd[i] + s * qdd[i]);
        PairKinematics::new(l.rig(), &q, &qd, &l.offset()).velocity
    };
    (v(h) - v(-h)) / (2.0 * h)
}

#[test]
fn the_plant_realises_the_commanded_task_acceleration() {
    let mut rng = Rng::new(19);
    for (lambda, tol) in [(1e-9, 1e-6), (1e-3, 0.05)] {
        let l = law(lambda, 5.0, 0.5);
        let mut worst = 0.0f64;
        for _ in 0..20 {
            let u = random_case(&l, &mut rng);
            let out = l.compute(&u).unwrap();
            let a = task_acceleration(&l, &u, &out.tau);
            let w = |i: usize| if i < 6 { u.w_a[i] } else { 1.0 };
            let err = (0..12).map(|i| w(i) * (a[i] - out.accel_command[i])).fold(0.0f64, |m, e| m.max(e.abs()));
            let scale = out.accel_command.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            worst = worst.max(err / scale);
        }
        println!("§E.6 λ = {lambda:.0e}: max |W(J_e θ̈ + J̇_e θ̇ − v̇*)| / |v̇*| = {worst:.2e}");
        assert!(worst < tol, "λ = {lambda}: {worst}");
    }
}

#[test]
fn the_null_space_term_produces_no_task_acceleration() {
    let mut rng = Rng::new(29);
    let (with, without) = (law(1e-9, 5.0, 0.5), law(1e-9, 0.0, 0.0));
    let mut worst = 0.0f64;
    for _ in 0..20 {
        let u = random_case(&with, &mut rng);
        let (a, b) = (with.compute(&u).unwrap(), without.compute(&u).unwrap());
        let dtau = SVector::<f64, 14>::from_fn(|i, _| a.tau[i] - b.tau[i]);
        let qdd = with.rig().mass_matrix(&u.q).cholesky().unwrap().solve(&dtau);
        let mut j = PairKinematics::new(with.rig(), &u.q, &u.qd, &with.offset()).jacobian;
        for i in 0..6 {
            j.row_mut(i).scale_mut(u.w_a[i]);
        }
        worst = worst.max((j * qdd).amax() / qdd.amax());
        assert!(dtau.amax() > 1e-3, "the null-space term is active");
    }
    println!("§E.6 null space: max |J_e H⁻¹ Δρ|∞ / |H⁻¹ Δρ|∞ = {worst:.2e}");
    assert!(worst < 1e-6, "{worst}");
}

#[test]
fn singular_poses_give_bounded_torques_and_bad_inputs_errors() {
    let l = law(1e-3, 5.0, 0.5);
    let mut worst = 0.0f64;
    for eps in [0.0, 1e-6, 1e-3] {
        // Both arms stretched out (q = 0: joints 1, 3, 5, 7 aligned), 5 cm / 0.1 rad off the nominal.
        let q = [eps; 14];
        let mut nominal = Nominal::hold(PairKinematics::new(l.rig(), &q, &[0.0; 14], &l.offset()).geometry.coords);
        nominal.pose.p_a.x += 0.05;
        nominal.pose.p_r.y -= 0.05;
        nominal.pose.q_a = crate::math::quaternion::Quat::from_axis_angle(&nalgebra::Vector3::new(1.0, 1.0, 0.0), 0.1)
            * nominal.pose.q_a;
        let out = l.compute(&input(nominal, q, [0.1; 14])).unwrap();
        assert!(out.tau.iter().all(|t| t.is_finite()));
        worst = worst.max(out.tau.iter().fold(0.0, |m, t| m.max(t.abs())));
    }
    println!("§E.6 stretched (singular) arms, 5 cm + 0.1 rad error: max |ρ| = {worst:.1} N·m (λ = 1e-3)");
    // (|ρ| scales with K/M_d: 1173 N·m measured with the default M_d = 2 kg, 0.05 kg·m²)
    assert!(worst < 2500.0, "{worst}");
    let nominal = Nominal::hold(PairKinematics::new(l.rig(), &Q_WORK, &[0.0; 14], &l.offset()).geometry.coords);
    let good = input(nominal, Q_WORK, [0.0; 14]);
    let mut bad = good;
    bad.q[3] = f64::NAN;
    assert!(matches!(l.compute(&bad), Err(BimanualError::NotFinite { name: "q", index: 3, .. })));
    let mut bad = good;
    bad.wrench[1][4] = f64::INFINITY;
    assert!(matches!(
        l.compute(&bad),
        Err(BimanualError::NotFinite { name: "arm2 wrench", index: 4, value: f64::INFINITY })
    ));
    let mut bad = good;
    bad.nominal.pose.q_r.w = 2.0;
    assert!(matches!(l.compute(&bad), Err(BimanualError::NotUnitQuaternion { name: "nominal q_r", .. })));
    let mut bad = good;
    bad.k[7] = -1.0;
    assert!(matches!(l.compute(&bad), Err(BimanualError::Negative { name: "K", index: 7, value: -1.0 })));
    let mut bad = good;
    bad.nominal.acceleration.rel.angular.z = f64::NAN;
    assert!(matches!(l.compute(&bad), Err(BimanualError::NotFinite { name: "nominal rel acceleration", .. })));
    assert!(matches!(
        ImpedanceLaw::new(rig(), LawParams { lambda: 0.0, ..LawParams::default() }, l.offset()),
        Err(BimanualError::Param { name: "λ (lambda)", value: 0.0, .. })
    ));
}

fn flat_profile(sigma: [f64; 12]) -> StiffnessProfile {
    let basis = RbfBasis::new(8, 3.0, 1.0).unwrap();
    StiffnessProfile {
        sigma: PhaseProfile { basis, weights: sigma.iter().map(|s| vec![*s; 8]).collect() },
        wrench: None,
    }
}

#[test]
fn the_controller_step_adapts_and_does_not_allocate() {
    let rig = rig();
    let params = BimanualImpedanceParams { tool_offset: work_offset(&rig), ..BimanualImpedanceParams::default() };
    let mut c = BimanualImpedance::new(rig, params).unwrap();
    let mut sigma = [0.0; 12];
    sigma[2] = 600.0;
    sigma[7] = 5000.0;
    c.set_profile(Some(flat_profile(sigma))).unwrap();
    let mut rng = Rng::new(41);
    let u = random_case(c.law(), &mut rng);
    let mut s = StepInput {
        q: u.q,
        qd: u.qd,
        wrench: u.wrench,
        nominal: u.nominal,
        desired_wrench: u.desired_wrench,
        w_a: u.w_a,
        phase: 0.5,
        adapt: true,
        estimate: true,
        dt: 1e-3,
    };
    s.wrench[0][0] = 20.0; // in contact (‖F_a‖ > 5 N)
                           // The crate's test binary installs the counting allocator (robot/diff_ik/tests.rs): it counts.
    assert!(alloc_counter::count(|| std::hint::black_box(vec![1u8; 8])).0 >= 1);
    let (n, out) = alloc_counter::count(|| c.step(&s));
    let out = out.unwrap();
    assert_eq!(n, 0, "BimanualImpedance::step allocated {n} times");
    let (n, _) = alloc_counter::count(|| c.step(&s).unwrap());
    assert_eq!(n, 0);
    assert!((out.k[2] - 400.0).abs() < 1e-9 && out.k[7] == 100.0 && out.k[0] == 1000.0, "{:?}", out.k);
    assert!((out.d[2] - 2.0 * (400.0f64 * 2.0).sqrt()).abs() < 1e-9);
    assert!(out.contact[0]);
    s.adapt = false;
    assert_eq!(c.step(&s).unwrap().k[2], 1000.0);
    c.set_profile(None).unwrap();
    s.adapt = true;
    assert!(matches!(c.step(&s), Err(BimanualError::NoProfile)));
    let bad =
        BimanualImpedanceParams { adaptation: AdaptationParams { xi: -1.0, ..AdaptationParams::default() }, ..params };
    assert!(matches!(
        BimanualImpedance::new(c.law().rig().clone(), bad),
        Err(BimanualError::DampingRatio { value: -1.0 })
    ));
}
