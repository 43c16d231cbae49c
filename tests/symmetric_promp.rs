//! SymmetricProMp through the packaged FMU (importer, C API): arm 1 equals the library's ProMP
//! mean (docs/methods.md §H.1) to 1e-12, arm 2 its reflection (§H.2) with consistent velocities; the
//! surface inputs move arm 2; a seeded sample is reproducible and equals the library's sample;
//! `duration` scales time; bad model files and bad surfaces are refused with fmi2Error naming the
//! variable and the value; FMU-state round trips continue bit-identically (sampled weights included).

mod common;

use common::*;
use controllers::numerics::Rng;
use controllers::promp::files::{SymmetricProMpFile, SYMMETRIC_FORMAT};
use controllers::promp::{EigenSampler, Motion, Surface};
use importer::ffi::*;
use importer::{Fmu, Instance};
use nalgebra::Vector3;

const H: f64 = 1e-3;

fn names() -> Vec<String> {
    let mut n = Vec::new();
    for arm in ["arm1", "arm2"] {
        for key in ["p", "v", "a"] {
            n.extend((1..=3).map(|i| format!("{arm}.{key}[{i}]")));
        }
    }
    n.push("phase".into());
    n
}

/// arm1.p, v, a, arm2.p, v, a, phase.
fn outputs(fmu: &Fmu, inst: &Instance) -> Vec<f64> {
    let vrs: Vec<u32> = names().iter().map(|n| fmu.md.vr(n).unwrap()).collect();
    let mut v = vec![0.0; vrs.len()];
    assert_ok(inst.get_real(&vrs, &mut v), inst, "get outputs");
    v
}

fn v3(o: &[f64], k: usize) -> Vector3<f64> {
    Vector3::new(o[3 * k], o[3 * k + 1], o[3 * k + 2])
}

fn model(fmu: &Fmu) -> SymmetricProMpFile {
    let text = String::from_utf8(fmu_file(fmu, "resources/model.json").expect("resources/model.json packed")).unwrap();
    SymmetricProMpFile::from_json(&text, "model.json").unwrap()
}

fn started(fmu: &Fmu, name: &str) -> Instance {
    let inst = fmu.instantiate(name).unwrap_or_else(|e| panic!("{e}"));
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    inst
}

#[test]
fn arm1_is_the_promp_mean_and_arm2_its_reflection() {
    let fmu = load("SymmetricProMp");
    let m = model(&fmu);
    let inst = started(&fmu, "mean");
    let steps = (m.duration / H).round() as usize + 200;
    let (mut worst_p1, mut worst_p2, mut worst_v2, mut worst_fd) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut history: Vec<Vec<f64>> = Vec::new();
    for k in 0..steps {
        let o = outputs(&fmu, &inst);
        let s = o[18];
        assert!((s - (k as f64 * H / m.duration).min(1.0)).abs() < 1e-12, "phase {s} at step {k}");
        let mean = m.promp.mean_at(s).unwrap();
        worst_p1 = worst_p1.max((v3(&o, 0) - mean).abs().max());
        worst_p2 = worst_p2.max((v3(&o, 3) - m.surface.reflect_point(&mean).unwrap()).abs().max());
        let j = m.surface.jacobian(&mean).unwrap();
        worst_v2 = worst_v2.max((v3(&o, 4) - j * v3(&o, 1)).abs().max());
        history.push(o);
        if k >= 2 && s < 1.0 {
            // Velocity output against the central difference of the position outputs.
            let fd = (v3(&history[k], 0) - v3(&history[k - 2], 0)) / (2.0 * H);
            worst_fd = worst_fd.max((fd - v3(&history[k - 1], 1)).abs().max());
        }
        assert_ok(inst.do_step(k as f64 * H, H), &inst, "step");
    }
    let mut done = [false];
    assert_ok(inst.get_boolean(&[fmu.md.vr("done").unwrap()], &mut done), &inst, "done");
    let last = history.last().unwrap();
    eprintln!(
        "mean run ({steps} steps, duration {} s): |arm1.p - mean| {worst_p1:.1e} m, |arm2.p - reflection| {worst_p2:.1e} m, \
         |arm2.v - J arm1.v| {worst_v2:.1e} m/s, |arm1.v - FD| {worst_fd:.1e} m/s",
        m.duration
    );
    assert!(worst_p1 < 1e-12 && worst_p2 < 1e-12 && worst_v2 < 1e-12, "{worst_p1} {worst_p2} {worst_v2}");
    assert!(worst_fd < 1e-5, "{worst_fd}");
    assert!(done[0] && last[18] == 1.0 && v3(last, 1).norm() == 0.0, "done with arm 1 at rest");
    // The example is plane-symmetric about y = 0 (examples/demos/make_symmetric_reach.py).
    let Surface::Plane { n, d } = m.surface else { panic!("example surface {:?}", m.surface) };
    assert!(n[1] > 0.9999 && d.abs() < 1e-3, "{n:?} {d}");
}

#[test]
fn the_surface_inputs_move_arm_2() {
    let fmu = load("SymmetricProMp");
    let m = model(&fmu);
    let inst = fmu.instantiate("surface").unwrap_or_else(|e| panic!("{e}"));
    let vr = |n: &str| fmu.md.vr(n).unwrap();
    let set = |names: &[&str], x: &[f64]| {
        assert_ok(inst.set_real(&names.iter().map(|n| vr(n)).collect::<Vec<_>>(), x), &inst, "surface")
    };
    assert_ok(inst.set_boolean(&[vr("surface_override")], &[true]), &inst, "override");
    set(&["surface.n[1]", "surface.n[2]", "surface.n[3]", "surface.d"], &[0.0, 1.0, 0.0, -0.05]);
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    let check = |surface: &Surface, what: &str| {
        let o = outputs(&fmu, &inst);
        let mean = m.promp.mean_at(o[18]).unwrap();
        let want = surface.reflect_motion(&Motion { p: mean, v: v3(&o, 1), a: v3(&o, 2) }).unwrap();
        let err =
            [(v3(&o, 3) - want.p).abs().max(), (v3(&o, 4) - want.v).abs().max(), (v3(&o, 5) - want.a).abs().max()];
        eprintln!("{what}: arm 2 vs the library's reflection: p {:.1e}, v {:.1e}, a {:.1e}", err[0], err[1], err[2]);
        assert!(err[0] < 1e-12 && err[1] < 1e-10 && err[2] < 1e-8, "{what}: {err:?}");
        v3(&o, 3)
    };
    let p_y005 = check(&Surface::plane(Vector3::y(), -0.05).unwrap(), "plane y = 0.05");
    let mut t = 0.0;
    let mut step = |n: usize| {
        for _ in 0..n {
            assert_ok(inst.do_step(t, H), &inst, "step");
            t += H;
        }
    };
    // A non-unit normal is normalised together with d: (0.2, 2, 0)·x + 0.1 = 0.
    set(&["surface.n[1]", "surface.n[2]", "surface.n[3]", "surface.d"], &[0.2, 2.0, 0.0, 0.1]);
    step(1);
    let tilted =
        check(&Surface::plane(Vector3::new(0.2, 2.0, 0.0), 0.1).unwrap(), "non-unit normal (0.2, 2, 0), d = 0.1");
    assert!((tilted - p_y005).norm() > 0.05, "arm 2 must move with the plane");
    step(500);
    assert_ok(inst.set_integer(&[vr("surface_kind")], &[2]), &inst, "sphere");
    set(&["surface.c[1]", "surface.c[2]", "surface.c[3]", "surface.r"], &[0.5, 0.0, 0.4, 0.3]);
    step(1);
    check(&Surface::sphere(Vector3::new(0.5, 0.0, 0.4), 0.3).unwrap(), "sphere c = (0.5, 0, 0.4), R = 0.3");
    step(500);
    assert_ok(inst.set_integer(&[vr("surface_kind")], &[3]), &inst, "cylinder");
    set(&["surface.c[1]", "surface.c[2]", "surface.r"], &[0.5, -0.1, 0.3]);
    step(1);
    check(&Surface::cylinder([0.5, -0.1], 0.3).unwrap(), "cylinder c = (0.5, -0.1), R = 0.3");
    // Back to the model file's surface.
    assert_ok(inst.set_boolean(&[vr("surface_override")], &[false]), &inst, "override off");
    step(1);
    check(&m.surface, "model file's plane");
}

#[test]
fn a_seeded_sample_is_reproducible_and_equals_the_library_sample() {
    let fmu = load("SymmetricProMp");
    let m = model(&fmu);
    let run = |seed: i32| -> Vec<u64> {
        let inst = fmu.instantiate(&format!("seed{seed}")).unwrap_or_else(|e| panic!("{e}"));
        assert_ok(inst.set_boolean(&[fmu.md.vr("sample").unwrap()], &[true]), &inst, "sample");
        assert_ok(inst.set_integer(&[fmu.md.vr("seed").unwrap()], &[seed]), &inst, "seed");
        assert_ok(inst.initialize(0.0, None), &inst, "initialize");
        let w = EigenSampler::new(m.promp.mean_weights(), m.promp.cov_weights())
            .unwrap()
            .sample(&mut Rng::new(seed as u64));
        let mut bits = Vec::new();
        let mut worst = 0.0f64;
        for k in 0..2000 {
            let o = outputs(&fmu, &inst);
            worst = worst.max((v3(&o, 0) - m.promp.position_of(&w, o[18]).unwrap()).abs().max());
            bits.extend(o.iter().map(|x| x.to_bits()));
            assert_ok(inst.do_step(k as f64 * H, H), &inst, "step");
        }
        assert!(worst < 1e-12, "seed {seed}: arm 1 differs from the library sample by {worst}");
        bits
    };
    let (a, b, c) = (run(7), run(7), run(8));
    assert_eq!(a, b, "same seed, same trajectory");
    assert_ne!(a, c, "another seed, another trajectory");
    let mean = started(&fmu, "mean-vs-sample");
    let o = outputs(&fmu, &mean);
    let first_sample: Vec<f64> = a[..3].iter().map(|&x| f64::from_bits(x)).collect();
    let gap = (Vector3::from_column_slice(&first_sample) - v3(&o, 0)).norm();
    eprintln!("seeded sample: reproducible bit for bit; start differs from the mean's by {gap:.2e} m");
    // Measured 2.12e-4 m (seed 7 on the shipped model); ±5 %: a sampler that collapsed towards the
    // mean or scaled the covariance fails (the draw itself is fixed by the seed).
    const MEASURED_GAP: f64 = 2.12e-4;
    assert!((gap - MEASURED_GAP).abs() < 0.05 * MEASURED_GAP, "gap {gap:e} m, measured {MEASURED_GAP:e} m");
}

#[test]
fn duration_scales_time() {
    let fmu = load("SymmetricProMp");
    let m = model(&fmu);
    let (normal, fast) = (started(&fmu, "normal"), fmu.instantiate("fast").unwrap_or_else(|e| panic!("{e}")));
    assert_ok(fast.set_real(&[fmu.md.vr("duration").unwrap()], &[0.5 * m.duration]), &fast, "duration");
    assert_ok(fast.initialize(0.0, None), &fast, "initialize");
    let half = (0.25 * m.duration / H).round() as usize;
    for k in 0..2 * half {
        assert_ok(normal.do_step(k as f64 * H, H), &normal, "normal");
    }
    for k in 0..half {
        assert_ok(fast.do_step(k as f64 * H, H), &fast, "fast");
    }
    let (a, b) = (outputs(&fmu, &normal), outputs(&fmu, &fast));
    assert!((a[18] - b[18]).abs() < 1e-12, "same phase {} {}", a[18], b[18]);
    assert!((v3(&a, 0) - v3(&b, 0)).norm() < 1e-12);
    assert!((2.0 * v3(&a, 1) - v3(&b, 1)).norm() < 1e-9 && (4.0 * v3(&a, 2) - v3(&b, 2)).norm() < 1e-7);
}

fn temp_model(name: &str, text: &str) -> String {
    let p = std::env::temp_dir().join(format!("symprom-{}-{name}.json", std::process::id()));
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

/// Initialization with `model` (and optional settings) must fail with an error naming `needles`.
fn refused_at_init(fmu: &Fmu, name: &str, model: Option<&str>, setup: &dyn Fn(&Instance), needles: &[&str]) {
    let inst = fmu.instantiate(name).unwrap_or_else(|e| panic!("{e}"));
    if let Some(m) = model {
        assert_ok(inst.set_string(&[fmu.md.vr("model").unwrap()], &[m]), &inst, "model");
    }
    setup(&inst);
    let rec = assert_refused(inst.initialize(0.0, None), &inst, name, needles);
    eprintln!("{name}: {}", rec.message);
}

#[test]
fn bad_model_files_and_bad_surfaces_are_refused_naming_variable_and_value() {
    let fmu = load("SymmetricProMp");
    let m = model(&fmu);
    let vr = |n: &str| fmu.md.vr(n).unwrap();
    let none = |_: &Instance| {};
    refused_at_init(
        &fmu,
        "missing",
        Some("/nonexistent/model.json"),
        &none,
        &["model = \"/nonexistent/model.json\"", "cannot read"],
    );
    let wrong = temp_model("wrong", "{\"format\": \"skillfmu-promp\", \"version\": 1}");
    refused_at_init(
        &fmu,
        "wrong-format",
        Some(&wrong),
        &none,
        &["not a symmetric ProMP model", "skillfmu-promp", SYMMETRIC_FORMAT],
    );
    let broken = temp_model("broken", "{ \"format\": ");
    refused_at_init(&fmu, "not-json", Some(&broken), &none, &["not JSON"]);
    // A sphere the mean trajectory does not fit in (r ≥ 2R somewhere).
    let mut small = m.clone();
    small.surface = Surface::Sphere { c: [0.5, 0.0, 0.4], r: 0.02 };
    let small = temp_model("small-sphere", &small.to_json());
    refused_at_init(&fmu, "outside", Some(&small), &none, &["cannot be reflected", "radial distance", "R = 0.02"]);
    let mut neg = m.clone();
    neg.duration = -1.0;
    let neg = temp_model("neg-duration", &neg.to_json());
    refused_at_init(&fmu, "duration", Some(&neg), &none, &["duration = -1"]);

    let sphere_r = |r: f64| {
        move |i: &Instance| {
            assert_ok(i.set_boolean(&[vr("surface_override")], &[true]), i, "override");
            assert_ok(i.set_integer(&[vr("surface_kind")], &[2]), i, "sphere");
            assert_ok(i.set_real(&[vr("surface.r")], &[r]), i, "r");
        }
    };
    refused_at_init(&fmu, "r<0", None, &sphere_r(-0.1), &["surface.r = -0.1", "must be > 0"]);
    refused_at_init(&fmu, "r=0", None, &sphere_r(0.0), &["surface.r = 0", "must be > 0"]);
    let zero_normal = |i: &Instance| {
        assert_ok(i.set_boolean(&[vr("surface_override")], &[true]), i, "override");
        assert_ok(
            i.set_real(&[vr("surface.n[1]"), vr("surface.n[2]"), vr("surface.n[3]")], &[0.0, 0.0, 0.0]),
            i,
            "n = 0",
        );
    };
    refused_at_init(&fmu, "n=0", None, &zero_normal, &["surface.n = [0, 0, 0]", "non-zero"]);

    // In step mode: the runtime refuses surface_kind outside [1, 3]; the adapter a radius ≤ 0 and
    // arm 1 leaving the map's region, at the step that would use them.
    let inst = fmu.instantiate("running").unwrap_or_else(|e| panic!("{e}"));
    assert_ok(inst.set_boolean(&[vr("surface_override")], &[true]), &inst, "override");
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    assert_ok(inst.do_step(0.0, H), &inst, "step");
    assert_refused(inst.set_integer(&[vr("surface_kind")], &[4]), &inst, "kind 4", &["surface_kind", "= 4"]);
    assert_ok(inst.reset(), &inst, "reset");
    assert_ok(inst.set_boolean(&[vr("surface_override")], &[true]), &inst, "override");
    assert_ok(inst.set_integer(&[vr("surface_kind")], &[3]), &inst, "cylinder");
    assert_ok(
        inst.set_real(&[vr("surface.c[1]"), vr("surface.c[2]"), vr("surface.r")], &[0.5, -0.1, 0.3]),
        &inst,
        "cylinder",
    );
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    assert_ok(inst.do_step(0.0, H), &inst, "step");
    let before = outputs(&fmu, &inst);
    assert_ok(inst.set_real(&[vr("surface.r")], &[0.0]), &inst, "r = 0 is accepted as a value");
    let rec =
        assert_refused(inst.do_step(H, H), &inst, "step with r = 0", &["surface.r = 0", "cylinder radius must be > 0"]);
    eprintln!("step with r = 0: {}", rec.message);
    let inst2 = fmu.instantiate("leaves").unwrap_or_else(|e| panic!("{e}"));
    assert_ok(inst2.set_boolean(&[vr("surface_override")], &[true]), &inst2, "override");
    assert_ok(inst2.set_integer(&[vr("surface_kind")], &[2]), &inst2, "sphere");
    assert_ok(
        inst2.set_real(
            &[vr("surface.c[1]"), vr("surface.c[2]"), vr("surface.c[3]"), vr("surface.r")],
            &[0.5, 0.0, 0.4, 0.3],
        ),
        &inst2,
        "sphere",
    );
    assert_ok(inst2.initialize(0.0, None), &inst2, "initialize");
    assert_ok(inst2.set_real(&[vr("surface.r")], &[0.05]), &inst2, "R = 0.05");
    let rec = assert_refused(
        inst2.do_step(0.0, H),
        &inst2,
        "arm 1 beyond 2R",
        &["surface inputs", "surface.r = 0.05", "radial distance"],
    );
    eprintln!("arm 1 beyond 2R: {}", rec.message);
    assert!(before.iter().all(|x| x.is_finite()));
}

#[test]
fn fmu_state_round_trips_continue_bit_identically_with_the_sampled_weights() {
    let fmu = load("SymmetricProMp");
    let sampled = fmu.instantiate("sampled").unwrap_or_else(|e| panic!("{e}"));
    assert_ok(sampled.set_boolean(&[fmu.md.vr("sample").unwrap()], &[true]), &sampled, "sample");
    assert_ok(sampled.set_integer(&[fmu.md.vr("seed").unwrap()], &[3]), &sampled, "seed");
    assert_ok(sampled.initialize(0.0, None), &sampled, "initialize");
    for k in 0..1500 {
        assert_ok(sampled.do_step(k as f64 * H, H), &sampled, "step");
    }
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    assert_ok(sampled.get_fmu_state(&mut s), &sampled, "get state");
    let bytes = sampled.serialize(s).unwrap();
    let run = |i: &Instance| -> Vec<u64> {
        (1500..4500)
            .flat_map(|k| {
                assert_ok(i.do_step(k as f64 * H, H), i, "step");
                outputs(&fmu, i).into_iter().map(f64::to_bits).collect::<Vec<_>>()
            })
            .collect()
    };
    let first = run(&sampled);
    assert_ok(sampled.set_fmu_state(s), &sampled, "set state");
    assert_eq!(run(&sampled), first, "continuation after fmi2SetFMUstate");
    assert_ok(sampled.free_fmu_state(&mut s), &sampled, "free");
    // A fresh instance streaming the mean takes over the sampled run from the serialized state.
    let other = started(&fmu, "other");
    let mut t: fmi2FMUstate = std::ptr::null_mut();
    assert_ok(other.deserialize_fmu_state(&bytes, &mut t), &other, "deserialize");
    assert_ok(other.set_fmu_state(t), &other, "set deserialized state");
    assert_eq!(run(&other), first, "continuation in another instance after deserialization");
    assert_ok(other.free_fmu_state(&mut t), &other, "free");
}
