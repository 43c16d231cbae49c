//! CartesianDmp through the packaged FMU: its outputs equal the library's rollout of the same model,
//! the trajectory does not depend on the communication step (internal RK4), FMU-state round trips
//! continue bit-identically, reset restarts the motion, a bad model file is refused.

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
    let (p, o) = (skill.position.as_ref().unwrap(), skill.orientation.as_ref().unwrap());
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
    assert_eq!(outputs(&fmu, &inst).iter().map(|x| x.to_bits()).collect::<Vec<_>>(), fresh.iter().map(|x| x.to_bits()).collect::<Vec<_>>());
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
