//! One `AdmittanceFtc::step` (admittance + IK QP + finite-time law + RBF network of 64 nodes,
//! 7-DOF) on the WAM and the LWR-4, network filled to its capacity first.

use controllers::admittance::{AdmittanceFtc, AdmittanceFtcParams, CartesianInput};
use controllers::robot::Arm;
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let robots = [
        ("wam", include_str!("../../robots/wam.json"), [0.2, 0.6, -0.1, 1.6, -0.3, 0.6, 0.2]),
        ("lwr4", include_str!("../../robots/lwr4.json"), [0.2, 0.6, -0.1, -1.4, 0.2, 0.8, 0.1]),
    ];
    for (name, json, q0) in robots {
        let arm: Arm<7> = Arm::from_json(json, name).unwrap();
        let mut p = AdmittanceFtcParams::new(1e-3, q0);
        p.ftc.rbf.spacing = 0.05; // fill all 64 nodes quickly: worst-case network cost
        let mut ctl = AdmittanceFtc::new(&arm, p).unwrap();
        let pose = arm.tool_pose(&q0);
        let quat = nalgebra::UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(pose.r));
        let mut x = CartesianInput {
            p_ref: [pose.p.x, pose.p.y, pose.p.z],
            v_ref: [0.02, 0.0, 0.01],
            a_ref: [0.0; 3],
            quat_ref: [quat.w, quat.i, quat.j, quat.k],
            omega_ref: [0.0; 3],
            omegadot_ref: [0.0; 3],
            k_ref: [500.0, 500.0, 500.0, 50.0, 50.0, 50.0],
            f_ext: [2.0, 0.0, 0.0],
            m_ext: [0.0; 3],
            q: q0,
            qd: [0.0; 7],
        };
        let mut k = 0usize;
        while ctl.ftc().network().count() < p.ftc.rbf.capacity && k < 20000 {
            let t = k as f64 * 1e-3;
            x.p_ref[0] = pose.p.x + 0.05 * (t).sin();
            let o = ctl.step(t, &x).unwrap();
            x.q = o.joint.q;
            x.qd = o.joint.qd;
            k += 1;
        }
        let mut t = k as f64 * 1e-3;
        c.bench_function(&format!("admittance_ftc/{name}/step"), |b| {
            b.iter(|| {
                t += 1e-3;
                ctl.step(black_box(t), black_box(&x)).map(|o| o.ftc.tau[0]).unwrap()
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
