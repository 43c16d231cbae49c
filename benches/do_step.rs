//! Criterion benchmarks of PdBaseline through the FMI 2.0 C API:
//! * `set+step+get`: `fmi2SetReal` (35 inputs) + `fmi2DoStep` + `fmi2GetReal` (7 outputs);
//! * `doStep`: `fmi2DoStep` alone; `setReal(35)` and `getReal(7)` alone;
//!
//! each for the in-process rlib (`skillfmu::fmi2*` via the importer's function table) and for the
//! packaged FMU (`target/fmu/PdBaseline.fmu`, dlopen'ed; skipped with a note when it is missing —
//! run `cargo xtask fmus`).
//!
//! `cargo bench --bench do_step`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use importer::ffi::fmi2Error;
use importer::{Fmu, Instance};
use std::path::{Path, PathBuf};

struct Bench {
    inst: Instance,
    inputs: Vec<u32>,
    outputs: Vec<u32>,
    t: f64,
}

const H: f64 = 1e-3;

impl Bench {
    fn new(fmu: &Fmu) -> Bench {
        let mut cfg = fmu.config("bench");
        cfg.record_log = false;
        // The workspace root stands in for the unzipped resources/: its robots/ folder is what the
        // FMU packs as resources/robots/, so the nominal WAM model (gravity compensation) runs too.
        cfg.resource_location = Some(format!("file://{}", env!("CARGO_MANIFEST_DIR")));
        let inst = fmu.instantiate_with(&cfg).unwrap_or_else(|e| panic!("{e}"));
        let vr = |n: String| fmu.md.vr(&n).unwrap();
        let inputs = ["q", "qd", "q_ref", "qd_ref", "tau_ff"]
            .iter()
            .flat_map(|g| (1..=7).map(move |j| format!("{g}[{j}]")))
            .map(vr)
            .collect();
        let outputs = (1..=7).map(|j| vr(format!("tau[{j}]"))).collect();
        assert!(inst.initialize(0.0, None) < fmi2Error);
        Bench { inst, inputs, outputs, t: 0.0 }
    }

    #[inline]
    fn step(&mut self) {
        let s = self.inst.do_step(self.t, H);
        debug_assert!(s < fmi2Error);
        black_box(s);
        self.t += H;
    }

    #[inline]
    fn cycle(&mut self, u: &mut [f64; 35], y: &mut [f64; 7]) {
        // A small, changing tracking error (no saturation).
        let e = 1e-3 * (self.t * 5.0).sin();
        for (i, x) in u.iter_mut().enumerate() {
            *x = if i < 7 { e * (i + 1) as f64 } else { 0.0 };
        }
        black_box(self.inst.set_real(&self.inputs, black_box(&u[..])));
        self.step();
        black_box(self.inst.get_real(&self.outputs, &mut y[..]));
        black_box(&y);
    }
}

fn run(c: &mut Criterion, label: &str, fmu: &Fmu) {
    let mut group = c.benchmark_group(format!("PdBaseline/{label}"));
    let mut b = Bench::new(fmu);
    let (mut u, mut y) = ([0.0; 35], [0.0; 7]);
    group.bench_function("set+step+get", |bch| bch.iter(|| b.cycle(&mut u, &mut y)));
    let mut b = Bench::new(fmu);
    group.bench_function("doStep", |bch| bch.iter(|| b.step()));
    // The two halves of the cycle, to see where its time goes.
    let b = Bench::new(fmu);
    let u = [1e-3; 35];
    group.bench_function("setReal(35)", |bch| bch.iter(|| black_box(b.inst.set_real(&b.inputs, black_box(&u[..])))));
    let mut y = [0.0; 7];
    group
        .bench_function("getReal(7)", |bch| bch.iter(|| black_box(b.inst.get_real(&b.outputs, black_box(&mut y[..])))));
    group.finish();
}

fn in_process(c: &mut Criterion) {
    let api = unsafe { importer::Fmi2Api::from_lookup(importer::in_process_lookup!(skillfmu)) }.unwrap();
    let md = Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription/PdBaseline.xml");
    let fmu = Fmu::in_process(api, &md).unwrap();
    run(c, "rlib", &fmu);
}

fn packaged(c: &mut Criterion) {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("target"));
    let p = target.join("fmu/PdBaseline.fmu");
    if !p.is_file() {
        eprintln!("skipping the packaged-FMU benchmarks: {} is missing (run `cargo xtask fmus`)", p.display());
        return;
    }
    let fmu = Fmu::load(&p).unwrap();
    run(c, "fmu", &fmu);
}

criterion_group!(benches, in_process, packaged);
criterion_main!(benches);
