//! The robot model on the 7-DOF arms (docs/methods.md §I): FK, Jacobian, RNEA, CRBA, gravity, and the
//! WAM's analytic IK. States are fixed, representative configurations; Pinocchio's numbers for the
//! same arms come from validation/skillfmu_validation/bench_pinocchio.py. `wam_urdf` is the WAM restated
//! in the URDF form (`robot::forms::dh_to_urdf`): the same arm, so its times are the cost of the form.

use controllers::robot::forms::dh_to_urdf;
use controllers::robot::wam_ik::WamIk;
use controllers::robot::{Arm, ArmDescription};
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let wam = include_str!("../../robots/wam.json");
    let wam_urdf =
        serde_json::to_string(&dh_to_urdf(&ArmDescription::from_json(wam, "wam").unwrap()).unwrap()).unwrap();
    let robots = [
        ("wam", wam, [0.2, 0.6, -0.1, 1.6, -0.3, 0.6, 0.2]),
        ("wam_urdf", wam_urdf.as_str(), [0.2, 0.6, -0.1, 1.6, -0.3, 0.6, 0.2]),
        ("lwr4", include_str!("../../robots/lwr4.json"), [0.2, 0.6, -0.1, -1.4, 0.2, 0.8, 0.1]),
    ];
    let (qd, qdd) = ([0.3, -0.2, 0.1, 0.4, -0.5, 0.2, 0.1], [1.0, -0.5, 0.3, 0.2, -1.0, 0.5, 0.7]);
    for (name, json, q) in robots {
        let arm: Arm<7> = Arm::from_json(json, name).unwrap();
        c.bench_function(&format!("robot/{name}/fk_tool"), |b| b.iter(|| arm.tool_pose(black_box(&q))));
        c.bench_function(&format!("robot/{name}/jacobian"), |b| b.iter(|| arm.tool_jacobian(black_box(&q))));
        c.bench_function(&format!("robot/{name}/jdot_qdot"), |b| {
            b.iter(|| arm.tool_jdot_qdot(black_box(&q), black_box(&qd)))
        });
        c.bench_function(&format!("robot/{name}/rnea"), |b| {
            b.iter(|| arm.rnea(black_box(&q), black_box(&qd), black_box(&qdd), true))
        });
        c.bench_function(&format!("robot/{name}/crba"), |b| b.iter(|| arm.mass_matrix(black_box(&q))));
        c.bench_function(&format!("robot/{name}/gravity"), |b| b.iter(|| arm.gravity_torque(black_box(&q))));
        if name == "wam" {
            let ik = WamIk::new(&arm).unwrap();
            let target = arm.tool_pose(&q);
            let previous = q.map(|x| x + 0.02);
            c.bench_function("robot/wam/analytic_ik", |b| {
                b.iter(|| ik.solve(black_box(&target), black_box(&previous)).unwrap())
            });
            // 64 poses spread over the joint ranges (both elbows often in limits), each from a
            // previous configuration 0.02 rad away: the time per iteration is 64 solves.
            let poses: Vec<_> = (0..64)
                .map(|k| {
                    let q: [f64; 7] = std::array::from_fn(|i| {
                        let l = &arm.links[i];
                        let t = 0.5 + 0.45 * ((k * 7 + i) as f64 * 1.618).sin();
                        l.lower + (l.upper - l.lower) * t
                    });
                    (arm.tool_pose(&q), q.map(|x| x + 0.02))
                })
                .collect();
            c.bench_function("robot/wam/wam_ik_64_poses", |b| {
                b.iter(|| {
                    for (target, previous) in &poses {
                        black_box(ik.solve(black_box(target), black_box(previous)).unwrap());
                    }
                })
            });
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
