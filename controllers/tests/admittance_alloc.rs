//! `AdmittanceFtc::step` and `save` allocate nothing (docs/methods.md §F; no allocation in per-step
//! paths). Own binary, own counting global allocator (the unit-test binary's counter in
//! robot/diff_ik/tests.rs is private to that module).

use controllers::admittance::{AdmittanceFtc, AdmittanceFtcParams, CartesianInput};
use controllers::robot::Arm;

// The counting allocator shared by every no-allocation test (alloc-counter/).
#[global_allocator]
static GLOBAL: alloc_counter::Counting = alloc_counter::Counting;
use alloc_counter::count as count_allocs;

#[test]
fn step_and_save_do_not_allocate() {
    let arm: Arm<7> = Arm::from_json(include_str!("../../robots/wam.json"), "wam").unwrap();
    let q0 = [0.2, 0.6, -0.1, 1.6, -0.3, 0.6, 0.2];
    let mut ctl = AdmittanceFtc::new(&arm, AdmittanceFtcParams::new(1e-3, q0)).unwrap();
    let pose = arm.tool_pose(&q0);
    let quat = nalgebra::UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(pose.r));
    let mut buf = vec![0.0; ctl.state_len()];
    let (mut q, mut qd) = (q0, [0.0; 7]);
    let (n, _) = count_allocs(|| {
        for k in 0..3000 {
            let t = k as f64 * 1e-3;
            // a moving reference (places RBF nodes) and a push (moves the admittance)
            let x = CartesianInput {
                p_ref: [pose.p.x + 0.05 * (0.6 * t).sin(), pose.p.y, pose.p.z],
                v_ref: [0.03 * (0.6 * t).cos(), 0.0, 0.0],
                a_ref: [0.0; 3],
                quat_ref: [quat.w, quat.i, quat.j, quat.k],
                omega_ref: [0.0; 3],
                omegadot_ref: [0.0; 3],
                k_ref: [500.0, 500.0, 500.0, 50.0, 50.0, 50.0],
                f_ext: if k > 1000 { [5.0, 0.0, 0.0] } else { [0.0; 3] },
                m_ext: [0.0; 3],
                q,
                qd,
            };
            let o = ctl.step(t, &x).unwrap();
            // crude plant stand-in: follow the joint command
            q = o.joint.q;
            qd = o.joint.qd;
            // error path too
            let mut bad = x;
            bad.q[0] = f64::NAN;
            assert!(ctl.step(t, &bad).is_err());
            ctl.save(&mut buf).unwrap();
        }
    });
    assert!(ctl.ftc().network().count() > 1, "the run must place nodes");
    assert_eq!(n, 0, "AdmittanceFtc::step / save allocated {n} times");
}
