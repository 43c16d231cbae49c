//! The robot model's per-step functions allocate nothing in either joint form (docs/methods.md §I.4,
//! §I.5): FK, Jacobian, J̇q̇, RNEA, CRBA, C q̇, G and the differential-IK QP step, on the WAM stated in DH
//! and restated in the URDF form; nor does the WAM's analytic IK (§I.2).

use controllers::robot::diff_ik::{DiffIk, DiffIkSettings};
use controllers::robot::forms::dh_to_urdf;
use controllers::robot::wam_ik::WamIk;
use controllers::robot::{Arm, ArmDescription};
use nalgebra::Vector6;

#[global_allocator]
static GLOBAL: alloc_counter::Counting = alloc_counter::Counting;
use alloc_counter::count as count_allocs;

#[test]
fn model_and_ik_steps_do_not_allocate_in_either_form() {
    let dh = ArmDescription::from_json(include_str!("../../robots/wam.json"), "wam").unwrap();
    for desc in [dh.clone(), dh_to_urdf(&dh).unwrap()] {
        let arm: Arm<7> = Arm::from_description(&desc).unwrap();
        let q0 = [0.2, 0.6, -0.1, 1.6, -0.3, 0.6, 0.2];
        let mut ik = DiffIk::new(&arm, DiffIkSettings::new(1e-3, q0)).unwrap();
        let twist = Vector6::new(0.05, -0.02, 0.01, 0.0, 0.1, 0.0);
        let mut q = q0;
        let mut sink = 0.0;
        let (n, _) = count_allocs(|| {
            for k in 0..500 {
                let qd = [0.1 * (k as f64 * 0.01).sin(); 7];
                sink += arm.tool_pose(&q).p.x + arm.tool_jacobian(&q)[(0, 0)] + arm.tool_jdot_qdot(&q, &qd)[0];
                sink += arm.rnea(&q, &qd, &qd, true)[0] + arm.mass_matrix(&q)[(0, 0)];
                sink += arm.coriolis_torque(&q, &qd)[0] + arm.gravity_torque(&q)[0];
                let qd_cmd = ik.step(&q, &twist, [true; 6]).unwrap();
                q = std::array::from_fn(|i| q[i] + 1e-3 * qd_cmd[i]);
            }
        });
        assert!(sink.is_finite());
        assert_eq!(n, 0, "{:?}: {n} allocations", desc.kinematics);
    }
}

#[test]
fn the_analytic_ik_does_not_allocate() {
    let arm: Arm<7> = Arm::from_json(include_str!("../../robots/wam.json"), "wam").unwrap();
    let ik = WamIk::new(&arm).unwrap();
    let mut q = [0.2, 0.6, -0.1, 1.6, -0.3, 0.6, 0.2];
    let (n, solved) = count_allocs(|| {
        let mut solved = 0;
        for k in 0..200 {
            let mut target = arm.tool_pose(&q);
            target.p.z += 1e-3 * (k as f64 * 0.1).sin();
            if let Ok(next) = ik.solve(&target, &q) {
                q = next;
                solved += 1;
            }
        }
        solved
    });
    assert_eq!(solved, 200);
    assert_eq!(n, 0, "{n} allocations in 200 solves");
}
