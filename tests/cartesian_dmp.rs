//! CartesianDmp through the packaged FMU: its outputs equal the library's rollout of the same model,
//! the trajectory does not depend on the communication step (internal RK4), FMU-state round trips
//! continue bit-identically, reset restarts the motion, a bad model file is refused, nu < 0
//! retraces the path continuously (docs/methods.md §D.1).

mod common;

use common::*;
use controllers::dmp::canonical::Speed;
use controllers::dmp::skill::{Skill, SkillModel};
use importer::ffi::*;
use importer::{Fmu, Instance};

const OUTPUTS: [&str; 20] = [
    "p[1]", "p[2]", "p[3]", "v[1]", "v[2]", "v[3]", "a[1]", "a[2]", "a[3]", "quat[1]", "quat[2]", "quat[3]", "quat[4]",
    "omega[1]", "omega[2]", "omega[3]", "K[1]", "K[4]", "K[6]", "phase",
];

fn outputs(fmu: &Fmu, inst: &Instance) -> Vec<f64> {
    let vrs: Vec<u32> = OUTPUTS.iter().map(|n| fmu.md.vr(n).unwrap()).collect();
    let mut v = vec![0.0; vrs.len()];
    assert_ok_or_warning(inst.get_real(&vrs, &mut v), inst, "get outputs");
    v
}

fn library_outputs(skill: &Skill) -> Vec<f64> {
    let (p, o) = (skill.active_position().unwrap(), skill.active_orientation().unwrap());
    let q = o.q();
    let (k, _, _) = skill.stiffness().unwrap();
    let mut v: Vec<f64> = p.y().iter().chain(p.yd()).chain(p.ydd()).copied().collect();
    v.extend([q.w, q.x, q.y, q.z]);
    v.extend(o.omega().iter());
    v.extend([k[0], k[3], k[5], skill.phase()]);
    v
}

/// The model packed in the FMU, read back out of the archive.
fn packed_model(fmu: &Fmu) -> SkillModel {
    let text = String::from_utf8(fmu_file(fmu, "resources/model.json").expect("resources/model.json")).unwrap();
    SkillModel::from_json(&text, "resources/model.json").unwrap()
}

fn started(fmu: &Fmu, name: &str) -> Instance {
    let inst = fmu.instantiate(name).unwrap_or_else(|e| panic!("{e}"));
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    inst
}

#[test]
fn outputs_equal_the_library_rollout() {
    let fmu = load("CartesianDmp");
    let mut skill = Skill::new(packed_model(&fmu)).unwrap();
    skill.refresh(Speed::NOMINAL);
    let inst = started(&fmu, "lib");
    let h = 1e-3;
    let mut worst = 0.0f64;
    for k in 0..2500 {
        let (a, b) = (outputs(&fmu, &inst), library_outputs(&skill));
        for (x, y) in a.iter().zip(&b) {
            worst = worst.max((x - y).abs() / (1.0 + y.abs()));
        }
        assert_ok(inst.do_step(k as f64 * h, h), &inst, "step");
        skill.step(h, Speed::NOMINAL);
    }
    eprintln!("FMU vs library: worst relative difference {worst:e}");
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn the_trajectory_does_not_depend_on_the_communication_step() {
    let fmu = load("CartesianDmp");
    let (fine, coarse) = (started(&fmu, "1ms"), started(&fmu, "10ms"));
    let mut worst = 0.0f64;
    for k in 0..250 {
        for j in 0..10 {
            assert_ok(fine.do_step((10 * k + j) as f64 * 1e-3, 1e-3), &fine, "1 ms step");
        }
        assert_ok(coarse.do_step(k as f64 * 1e-2, 1e-2), &coarse, "10 ms step");
        for (x, y) in outputs(&fmu, &fine).iter().zip(outputs(&fmu, &coarse)) {
            worst = worst.max((x - y).abs());
        }
    }
    eprintln!("1 ms vs 10 ms communication steps: worst difference {worst:e}");
    assert!(worst < 1e-6, "{worst}");
}

#[test]
fn fmu_state_round_trip_continues_bit_identically_and_reset_restarts() {
    let fmu = load("CartesianDmp");
    let inst = started(&fmu, "state");
    for k in 0..700 {
        assert_ok(inst.do_step(k as f64 * 1e-3, 1e-3), &inst, "step");
    }
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    assert_ok(inst.get_fmu_state(&mut s), &inst, "get state");
    let bytes = inst.serialize(s).unwrap();
    let run = |inst: &Instance| -> Vec<u64> {
        (700..1400)
            .flat_map(|k| {
                assert_ok(inst.do_step(k as f64 * 1e-3, 1e-3), inst, "step");
                outputs(&fmu, inst).into_iter().map(f64::to_bits).collect::<Vec<_>>()
            })
            .collect()
    };
    let first = run(&inst);
    assert_ok(inst.set_fmu_state(s), &inst, "set state");
    assert_eq!(run(&inst), first, "continuation after fmi2SetFMUstate");
    let other = started(&fmu, "other");
    let mut s2: fmi2FMUstate = std::ptr::null_mut();
    assert_ok(other.deserialize_fmu_state(&bytes, &mut s2), &other, "deserialize");
    assert_ok(other.set_fmu_state(s2), &other, "set deserialized state");
    assert_eq!(run(&other), first, "continuation in another instance");
    assert_ok(inst.free_fmu_state(&mut s), &inst, "free");
    assert_ok(other.free_fmu_state(&mut s2), &other, "free");

    let fresh = outputs(&fmu, &started(&fmu, "fresh"));
    assert_ok(inst.reset(), &inst, "reset");
    assert_ok(inst.initialize(0.0, None), &inst, "re-initialize");
    assert_eq!(
        outputs(&fmu, &inst).iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        fresh.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
}

#[test]
fn speed_zero_stands_still() {
    let fmu = load("CartesianDmp");
    let inst = started(&fmu, "still");
    for k in 0..300 {
        assert_ok(inst.do_step(k as f64 * 1e-3, 1e-3), &inst, "step");
    }
    let before = outputs(&fmu, &inst);
    assert_ok(inst.set_real(&[fmu.md.vr("nu").unwrap()], &[0.0]), &inst, "nu = 0");
    for k in 300..600 {
        assert_ok(inst.do_step(k as f64 * 1e-3, 1e-3), &inst, "step");
    }
    let after = outputs(&fmu, &inst);
    for (i, n) in OUTPUTS.iter().enumerate() {
        if n.starts_with('p') || n.starts_with('q') || n.starts_with("phase") || n.starts_with('K') {
            assert_eq!(before[i], after[i], "{n} moved at nu = 0");
        }
    }
}

#[test]
fn a_bad_model_file_is_refused_naming_it() {
    let fmu = load("CartesianDmp");
    let dir = std::env::temp_dir().join(format!("cdmp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.json");
    std::fs::write(&bad, "{\"format\": \"skillfmu-skill\", \"version\": 99}").unwrap();
    let inst = fmu.instantiate("bad").unwrap_or_else(|e| panic!("{e}"));
    let model = fmu.md.variable("model").unwrap().value_reference;
    assert_ok(inst.set_string(&[model], &[bad.to_str().unwrap()]), &inst, "model");
    assert_ok(inst.setup_experiment(None, 0.0, None), &inst, "setup");
    let s = inst.enter_initialization_mode();
    assert_refused(s, &inst, "enter init with a bad model", &["bad.json", "version 99"]);
    std::fs::remove_dir_all(dir).unwrap();
}

/// nu = −1 mid-run (the example skill learned by `cargo xtask fmus` from reach_and_tilt.csv has
/// reversed DMPs): the FMU retraces its forward path continuously back to the start, `phase` is the
/// forward phase and `done` stays false; the outputs equal the library's skill driven the same way.
#[test]
fn nu_below_zero_retraces_the_path_towards_the_start() {
    let fmu = load("CartesianDmp");
    let model = packed_model(&fmu);
    assert!(model.reverse.is_some(), "the packed example skill has no reversed DMPs");
    let mut skill = Skill::new(model).unwrap();
    assert!(skill.reversible());
    skill.refresh(Speed::NOMINAL);
    let inst = started(&fmu, "reverse");
    let nu = fmu.md.vr("nu").unwrap();
    let done = fmu.md.vr("done").unwrap();
    let h = 1e-3;
    let n = (skill.learned_tau() / h).round() as usize;
    let ks = 2 * n / 5; // switch after 40 % of the motion
    let mut fwd = vec![outputs(&fmu, &inst)];
    let mut worst_lib = 0.0f64;
    let mut rev = Vec::new();
    for k in 0..3 * ks {
        let v = if k < ks { 1.0 } else { -1.0 };
        assert_ok(inst.set_real(&[nu], &[v]), &inst, "nu");
        assert_ok(inst.do_step(k as f64 * h, h), &inst, "step");
        skill.step(h, Speed::constant(v));
        let o = outputs(&fmu, &inst);
        for (x, y) in o.iter().zip(library_outputs(&skill)) {
            worst_lib = worst_lib.max((x - y).abs() / (1.0 + y.abs()));
        }
        if k < ks {
            fwd.push(o);
        } else {
            let mut d = [false];
            assert_ok(inst.get_boolean(&[done], &mut d), &inst, "done");
            assert!(!d[0], "done while running backwards");
            rev.push(o);
        }
    }
    // Reversed sample m (after m + 1 steps back) has the forward phase of forward sample ks − m − 1.
    let (mut ep, mut eq, mut ex, mut jump) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for m in 0..ks {
        let (a, b) = (&rev[m], &fwd[ks - m - 1]);
        ep = ep.max((0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt());
        let dot: f64 = (9..13).map(|i| a[i] * b[i]).sum();
        eq = eq.max(2.0 * dot.abs().min(1.0).acos());
        ex = ex.max((a[19] - b[19]).abs() / b[19]);
    }
    // Continuity at the switch: the position moves by one step's worth, the velocity reverses.
    let (before, after) = (&fwd[ks], &rev[0]);
    let step_dp = (0..3).map(|i| (fwd[ks][i] - fwd[ks - 1][i]).powi(2)).sum::<f64>().sqrt();
    let dp = (0..3).map(|i| (after[i] - before[i]).powi(2)).sum::<f64>().sqrt();
    let dv_rev = (3..6).map(|i| (after[i] + before[i]).powi(2)).sum::<f64>().sqrt();
    let step_dv = (3..6).map(|i| (fwd[ks][i] - fwd[ks - 1][i]).powi(2)).sum::<f64>().sqrt();
    jump = jump.max(dp / step_dp);
    let start = &fwd[0];
    let end = rev.last().unwrap();
    let e_start = (0..3).map(|i| (end[i] - start[i]).powi(2)).sum::<f64>().sqrt();
    eprintln!(
        "FMU nu = −1 after 40 %: retrace error position {ep:.2e} m, orientation {eq:.2e} rad, phase {ex:.1e}; \
         switch |Δp| {dp:.2e} (one step {step_dp:.2e}), |v' + v| {dv_rev:.2e} (one step's Δv {step_dv:.2e}); \
         {e_start:.2e} m from the start; FMU vs library {worst_lib:.1e}"
    );
    assert!(worst_lib < 1e-9, "{worst_lib}");
    assert!(ep < 2e-3 && eq < 1e-2 && ex < 1e-12, "{ep} {eq} {ex}");
    assert!(jump < 1.5 && dv_rev < 2.0 * step_dv + 1e-9, "{dp} {step_dp} {dv_rev} {step_dv}");
    assert!(e_start < 2e-3, "{e_start}");
    assert!((end[19] - 1.0).abs() < 1e-12, "phase {}", end[19]);
}

/// A skill learned without stiffness streams the goal.K inputs, whose defaults are AdmittanceFtc's
/// K_ref defaults (500 N/m, 50 N·m/rad; modelDescription/AdmittanceFtc.xml) instead of a limp 1.
#[test]
fn a_skill_without_stiffness_streams_the_admittance_defaults() {
    use controllers::dmp::skill::{learn, LearnOptions, SkillDemo};
    use controllers::math::quaternion::Quat;
    let t: Vec<f64> = (0..=500).map(|k| k as f64 * 2e-3).collect();
    let position = t.iter().map(|&t| [0.5, 0.1 * (std::f64::consts::PI * t).sin(), 0.3 + 0.05 * t]).collect();
    let orientation = t.iter().map(|_| Quat::from_array([1.0, 0.0, 0.0, 0.0])).collect();
    let demo = SkillDemo { t, position: Some(position), orientation: Some(orientation), ..SkillDemo::default() };
    let model = learn(&[demo], &LearnOptions::default(), vec![]).unwrap();
    assert!(model.stiffness.is_none());
    let dir = std::env::temp_dir().join(format!("cdmp-k-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("no_stiffness.json");
    std::fs::write(&path, model.to_json()).unwrap();

    let fmu = load("CartesianDmp");
    let inst = fmu.instantiate("no-k").unwrap_or_else(|e| panic!("{e}"));
    let vr = fmu.md.variable("model").unwrap().value_reference;
    assert_ok(inst.set_string(&[vr], &[path.to_str().unwrap()]), &inst, "model");
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    for k in 0..100 {
        assert_ok(inst.do_step(k as f64 * 1e-3, 1e-3), &inst, "step");
    }
    let names = ["K[1]", "K[2]", "K[3]", "K[4]", "K[5]", "K[6]"];
    let vrs: Vec<u32> = names.iter().map(|n| fmu.md.vr(n).unwrap()).collect();
    let mut k = [0.0; 6];
    assert_ok(inst.get_real(&vrs, &mut k), &inst, "K");
    assert_eq!(k, [500.0, 500.0, 500.0, 50.0, 50.0, 50.0]);
    std::fs::remove_dir_all(dir).unwrap();
}
