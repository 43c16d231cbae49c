//! AdmittanceFtc `fmi2SetReal + fmi2DoStep + fmi2GetReal` at 1 kHz through the C API (in-process):
//! admittance, IK QP, finite-time control law and all RBF nodes, on the WAM tracking the §F.10-style
//! circle around its default flange pose (issue 5's target: median ≤ 50 µs).

use criterion::{criterion_group, criterion_main, Criterion};
use importer::ffi::*;

fn bench(c: &mut Criterion) {
    let api = unsafe { importer::Fmi2Api::from_lookup(importer::in_process_lookup!(skillfmu)) }.unwrap();
    let md = concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription/AdmittanceFtc.xml");
    let fmu = importer::Fmu::in_process(api, std::path::Path::new(md)).unwrap();
    let mut cfg = fmu.config("bench-ftc");
    cfg.record_log = false;
    // The workspace root stands in for the unzipped resources/ (robots/wam.json).
    cfg.resource_location = Some(format!("file://{}", env!("CARGO_MANIFEST_DIR")));
    let inst = fmu.instantiate_with(&cfg).unwrap();
    assert_eq!(inst.initialize(0.0, None), fmi2OK);
    let vr = |n: String| fmu.md.vr(&n).unwrap();
    let group = |g: &str, n: usize| -> Vec<u32> { (1..=n).map(|j| vr(format!("{g}[{j}]"))).collect() };
    let start = |n: String| fmu.md.variable(&n).unwrap().start_f64().unwrap();
    let p0: Vec<f64> = (1..=3).map(|i| start(format!("p_ref[{i}]"))).collect();
    let inputs: Vec<u32> = [group("p_ref", 3), group("v_ref", 3), group("q", 7), group("qd", 7)].concat();
    let outputs: Vec<u32> = [group("tau", 7), group("q_cmd", 7), group("qd_cmd", 7)].concat();
    let mut u = [0.0f64; 20];
    let mut out = [0.0f64; 21];
    for i in 0..7 {
        out[7 + i] = start(format!("q[{}]", i + 1));
    }
    let mut k = 0u64;
    c.bench_function("AdmittanceFtc/wam/set+step+get_1ms", |b| {
        b.iter(|| {
            let t = k as f64 * 1e-3;
            let w = 2.0 * std::f64::consts::PI / 10.0;
            let (s, co) = (w * t).sin_cos();
            u[..3].copy_from_slice(&[p0[0] + 0.05 * s, p0[1] + 0.05 * (co - 1.0), p0[2] + 0.05 * s]);
            u[3..6].copy_from_slice(&[0.05 * w * co, -0.05 * w * s, 0.05 * w * co]);
            // The arm follows the joint command (a perfect plant): the controller sees small errors.
            u[6..13].copy_from_slice(&out[7..14]);
            u[13..20].copy_from_slice(&out[14..21]);
            assert_eq!(inst.set_real(&inputs, &u), fmi2OK);
            let status = inst.do_step(t, 1e-3);
            assert!(status <= fmi2Warning);
            assert!(inst.get_real(&outputs, &mut out) <= fmi2Warning);
            k += 1;
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
