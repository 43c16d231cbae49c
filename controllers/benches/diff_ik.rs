//! One differential-IK step (docs/methods.md §F.2) on the 7-DOF arms: the allocation-free active-set
//! QP (`DiffIk::step`), the DLS path, and the clarabel reference (fresh solve and re-solve after a
//! data update) for comparison.

use controllers::robot::diff_ik::{ClarabelBoxQp, DiffIk, DiffIkSettings};
use controllers::robot::Arm;
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::Vector6;

fn bench(c: &mut Criterion) {
    let robots = [
        ("wam", include_str!("../../robots/wam.json"), [0.2, 0.6, -0.1, 1.6, -0.3, 0.6, 0.2]),
        ("lwr4", include_str!("../../robots/lwr4.json"), [0.2, 0.6, -0.1, -1.4, 0.2, 0.8, 0.1]),
    ];
    for (name, json, q) in robots {
        let arm: Arm<7> = Arm::from_json(json, name).unwrap();
        let mut ik = DiffIk::new(&arm, DiffIkSettings::new(1e-3, q)).unwrap();
        let all = [true; 6];
        let small = Vector6::new(0.05, -0.02, 0.03, 0.1, 0.0, -0.1);
        // large enough that several velocity bounds become active
        let large = Vector6::new(1.5, 1.0, -1.0, 3.0, 0.0, 0.0);
        c.bench_function(&format!("diff_ik/{name}/step_qp_free"), |b| {
            b.iter(|| ik.step(black_box(&q), black_box(&small), all).unwrap())
        });
        c.bench_function(&format!("diff_ik/{name}/step_qp_active"), |b| {
            b.iter(|| ik.step(black_box(&q), black_box(&large), all).unwrap())
        });
        c.bench_function(&format!("diff_ik/{name}/step_dls"), |b| {
            b.iter(|| ik.step_dls(black_box(&q), black_box(&small), all, true).unwrap())
        });
        c.bench_function(&format!("diff_ik/{name}/clarabel_fresh"), |b| {
            b.iter(|| ik.step_clarabel(black_box(&q), black_box(&large), all).unwrap())
        });
        let qp = ik.qp(&q, &large, all).unwrap();
        let mut cl = ClarabelBoxQp::new(&qp).unwrap();
        c.bench_function(&format!("diff_ik/{name}/clarabel_update_resolve"), |b| {
            b.iter(|| {
                cl.update(black_box(&qp)).unwrap();
                cl.solve().unwrap()
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
