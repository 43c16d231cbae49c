//! One `BimanualImpedance::step` (§E.2 Jacobians, §E.3 wrenches, §E.4 estimator, §E.5 adaptation from
//! a 20-RBF profile, §E.6 law with two Cholesky factorisations) on rig_lwr2, in contact.

use controllers::bimanual_impedance::jacobians::PairKinematics;
use controllers::bimanual_impedance::{
    BimanualImpedance, BimanualImpedanceParams, Nominal, PhaseProfile, StepInput, StiffnessProfile,
};
use controllers::dmp::basis::RbfBasis;
use controllers::robot::Rig;
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let robot = |name: &str| match name {
        "lwr4" => Ok(include_str!("../../robots/lwr4.json").to_string()),
        _ => Err(format!("no robot {name}")),
    };
    let rig = Rig::from_json(include_str!("../../robots/rig_lwr2.json"), "rig_lwr2", robot).unwrap();
    let q = [0.3, 0.9, 0.2, -1.3, 0.2, 0.7, 0.1, -0.3, 0.9, -0.2, -1.3, -0.2, 0.7, -0.1];
    let pose =
        PairKinematics::new(&rig, &q, &[0.0; 14], &controllers::math::quaternion::Quat::IDENTITY).geometry.coords;
    let mut ctl = BimanualImpedance::new(rig, BimanualImpedanceParams::default()).unwrap();
    let basis = RbfBasis::new(20, 3.0, 1.0).unwrap();
    let weights = (0..12).map(|d| (0..20).map(|j| 50.0 * ((d + j) % 7) as f64).collect()).collect();
    ctl.set_profile(Some(StiffnessProfile { sigma: PhaseProfile { basis, weights }, wrench: None })).unwrap();
    let mut nominal = Nominal::hold(pose);
    nominal.pose.p_a.x += 0.01;
    let u = StepInput {
        q,
        qd: [0.1; 14],
        wrench: [[8.0, 0.0, 1.0, 0.0, 0.2, 0.0], [6.0, 0.5, 0.0, 0.1, 0.0, 0.0]],
        nominal,
        desired_wrench: [0.0; 12],
        w_a: [1.0; 6],
        phase: 0.5,
        adapt: true,
        estimate: true,
        dt: 1e-3,
    };
    c.bench_function("bimanual_impedance/rig_lwr2/step", |b| {
        b.iter(|| ctl.step(black_box(&u)).map(|o| o.law.tau[0]).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
