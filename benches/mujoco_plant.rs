//! The MujocoPlant FMU's cost over bare MuJoCo: `fmi2DoStep(h = 1 ms)` of the packaged
//! `target/fmu/MujocoPlant.fmu` (the WAM scene, one physics sub-step; with set tau / get outputs) against
//! `mj_step` on the same scene through mujoco-rt and the same libmujoco (the FMU's own copy).
//! Also the 10-sub-step communication step (h = 10 ms) per physics step.
//!
//! `cargo bench --bench mujoco_plant` (needs `cargo xtask fmus`)

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use importer::ffi::{fmi2Error, fmi2OK};
use importer::Fmu;
use mujoco_rt::{Data, Model, MuJoCo};
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn plant(c: &mut Criterion) {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("target"));
    let p = target.join("fmu/MujocoPlant.fmu");
    if !p.is_file() {
        eprintln!("skipping: {} is missing (run `cargo xtask fmus`)", p.display());
        return;
    }
    let fmu = Fmu::load(&p).unwrap();
    let dir = fmu.dir.as_ref().unwrap().path().to_path_buf();
    let lib = std::fs::read_dir(dir.join("binaries/linux64"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .find(|p| p.file_name().unwrap().to_string_lossy().starts_with("libmujoco.so"))
        .unwrap();

    let mut g = c.benchmark_group("mujoco_plant");
    {
        let lib = Arc::new(MuJoCo::open(&lib).unwrap());
        let m = Model::load(lib, &dir.join("resources/scene.xml")).unwrap();
        let mut d = Data::new(&m).unwrap();
        d.qpos_mut()[..7].copy_from_slice(&[0.2, 0.6, -0.1, 1.6, -0.3, 0.6, 0.2]);
        g.bench_function("bare mj_step", |b| {
            b.iter(|| {
                d.ctrl_mut()[0] = black_box(0.1);
                d.step(&m);
            })
        });
    }
    let inst = fmu.instantiate_with(&fmu.config("bench")).unwrap();
    assert!(inst.initialize(0.0, None) < fmi2Error);
    let vr = |n: String| fmu.md.vr(&n).unwrap();
    let taus: Vec<u32> = (1..=7).map(|j| vr(format!("tau[{j}]"))).collect();
    let outs: Vec<u32> = ["q", "qd"].iter().flat_map(|g| (1..=7).map(move |j| format!("{g}[{j}]"))).map(vr).collect();
    let mut t = 0.0;
    g.bench_function("fmi2DoStep 1 ms (1 sub-step)", |b| {
        b.iter(|| {
            black_box(inst.do_step(t, 1e-3));
            t += 1e-3;
        })
    });
    let (u, mut y) = ([0.1; 7], [0.0; 14]);
    g.bench_function("setReal tau + fmi2DoStep 1 ms + getReal q, qd", |b| {
        b.iter(|| {
            black_box(inst.set_real(&taus, &u));
            black_box(inst.do_step(t, 1e-3));
            black_box(inst.get_real(&outs, &mut y));
            t += 1e-3;
        })
    });
    g.bench_function("fmi2DoStep 10 ms (10 sub-steps)", |b| {
        b.iter(|| {
            black_box(inst.do_step(t, 1e-2));
            t += 1e-2;
        })
    });
    g.finish();
    // A failed step would leave the instance in its Error state, where every later call returns at
    // once: the timings above would then be of nothing.
    assert_eq!(inst.do_step(t, 1e-3), fmi2OK, "the plant failed during the benchmark");
}

criterion_group!(benches, plant);
criterion_main!(benches);
