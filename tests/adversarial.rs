//! What an adversarial run found (issue 14, item 6), one test per finding, through the packaged FMUs
//! (`cargo xtask fmus`): a step beyond the internal-step budget, the bimanual phase leaving its
//! range, file parameters naming devices, FIFOs and huge files, robot and rig parameters of the wrong
//! kind, forged FMU states with a recomputed checksum, finite but extreme inputs.

mod common;

use common::*;
use importer::ffi::*;
use importer::{Fmu, Instance};
use model_description::{Causality, VarType};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Every Real output's name and value reference.
fn real_outputs(fmu: &Fmu) -> Vec<(String, u32)> {
    let vars = fmu.md.variables.iter();
    vars.filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
        .map(|v| (v.name.clone(), v.value_reference))
        .collect()
}

/// The message of the last fmi2Error the instance logged.
fn last_error(inst: &Instance) -> String {
    let errors = inst.log().find(Some(fmi2Error), &[]);
    errors.last().unwrap_or_else(|| panic!("no error logged; log:\n{}", inst.log().dump())).message.clone()
}

/// Steps `n` times by 1 ms, calling `each(k)` before step k. Every step that ends with fmi2OK or
/// fmi2Warning must leave every Real output finite; the first refused step ends the run and is
/// returned with its message.
fn run_checked(fmu: &Fmu, inst: &Instance, n: usize, each: &dyn Fn(usize)) -> Option<(usize, String)> {
    let outs = real_outputs(fmu);
    let vrs: Vec<u32> = outs.iter().map(|o| o.1).collect();
    let mut v = vec![0.0; vrs.len()];
    for k in 0..n {
        each(k);
        let s = inst.do_step(k as f64 * 1e-3, 1e-3);
        if s == fmi2Error {
            return Some((k, last_error(inst)));
        }
        assert_ok_or_warning(s, inst, &format!("step {k}"));
        assert_ok_or_warning(inst.get_real(&vrs, &mut v), inst, "outputs");
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            panic!("step {k} returned {} with output {} = {}", importer::status_name(s), outs[i].0, v[i]);
        }
    }
    None
}

fn started(fmu: &Fmu, name: &str) -> Instance {
    let inst = fmu.instantiate(name).unwrap_or_else(|e| panic!("{e}"));
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    inst
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("adversarial-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn mkfifo(path: &Path) {
    let ok = std::process::Command::new("mkfifo").arg(path).status().is_ok_and(|s| s.success());
    assert!(ok, "mkfifo {}", path.display());
}

/// A FIFO at `path` that a writer opens after 10 s: an FMU that opens it to read blocks until then and
/// reads an empty file (the test then fails on the message) instead of hanging the test forever.
fn fifo(path: &Path) {
    mkfifo(path);
    let p = path.to_path_buf();
    std::thread::spawn(move || {
        std::thread::sleep(std::time::Duration::from_secs(10));
        let _ = std::fs::OpenOptions::new().write(true).open(p);
    });
}

// --- a. fmi2DoStep has an internal-step budget -------------------------------------------------

/// CartesianDmp and BimanualDmp cut a communication step into RK4 steps of at most `dt_internal`
/// (1 ms): h = 1e5 s would be 1e8 of them (over 10 s measured before, uncancellable). One fmi2DoStep
/// takes at most 100 000 (models::MAX_SUB_STEPS); a longer one is refused up front.
#[test]
fn a_dmp_step_beyond_the_internal_step_budget_is_refused_at_once() {
    for id in ["CartesianDmp", "BimanualDmp"] {
        let fmu = load(id);
        let inst = started(&fmu, "budget");
        // The budget itself: 100 s = 100 000 steps of 1 ms.
        let t0 = Instant::now();
        assert_ok_or_warning(inst.do_step(0.0, 100.0), &inst, &format!("{id}: h = 100 s"));
        let full = t0.elapsed().as_secs_f64();
        let t0 = Instant::now();
        let s = inst.do_step(100.0, 1e5);
        let refused = t0.elapsed().as_secs_f64();
        let rec = assert_refused(s, &inst, id, &["communicationStepSize = 100000", "dt_internal = 0.001", "100000"]);
        eprintln!(
            "{id}: h = 100 s (the budget) took {full:.3} s; h = 1e5 s refused in {:.1} µs: {}",
            refused * 1e6,
            rec.message
        );
        // Measured 0.67 s (CartesianDmp) and 0.89 s (BimanualDmp) for the budget, 22 / 25 µs for a refusal.
        assert!(refused < 0.05, "{id}: the refusal took {refused} s");
        assert!(full < 10.0, "{id}: the budget took {full} s");
    }
}

/// The other models have no loop whose length grows with h (SymmetricProMp and JointQuintic are
/// closed-form in time, BimanualImpedance is one control step per fmi2DoStep, PdBaseline a static
/// law): a step of 1e5 s returns at once, whatever its status.
#[test]
fn a_huge_step_of_the_closed_form_models_returns_at_once() {
    for id in ["SymmetricProMp", "JointQuintic", "BimanualImpedance", "PdBaseline"] {
        let fmu = load(id);
        let inst = started(&fmu, "huge");
        let t0 = Instant::now();
        let s = inst.do_step(0.0, 1e5);
        let took = t0.elapsed().as_secs_f64();
        eprintln!("{id}: h = 1e5 s returned {} in {:.1} µs", importer::status_name(s), took * 1e6);
        // Measured 2.4 µs (SymmetricProMp), 1.7 µs (JointQuintic), 34 µs (BimanualImpedance), 2.4 µs (PdBaseline).
        assert!(took < 0.05, "{id}: {took} s");
    }
}

// --- b. the DMP phase stays in its range ---------------------------------------------------------

/// ν < 0 from the first step: the reversed DMPs run on past the start, where the forward phase
/// x_T / x_rev grows without bound (BimanualDmp streamed 4.6 at 1 s, 100 at 3 s; at ν = -100 it became
/// infinite and the speed profile NaN at 2.3 s). Both DMP FMUs hold `phase` at 1 there
/// (SpeedScaledPhase::bounded_phase) and every output stays finite. `nu` is set before initialization,
/// where BimanualDmp's `nu_filter` starts from it (set after, the filtered ν would first run forward
/// from the start value 1 for a few ms).
#[test]
fn the_phase_stays_within_0_and_1_when_nu_starts_below_zero() {
    for id in ["CartesianDmp", "BimanualDmp"] {
        for nu in [-1.0, -100.0] {
            let fmu = load(id);
            let inst = fmu.instantiate("reverse").unwrap_or_else(|e| panic!("{e}"));
            let (nu_vr, phase) = (fmu.md.vr("nu").unwrap(), fmu.md.vr("phase").unwrap());
            assert_ok(inst.set_real(&[nu_vr], &[nu]), &inst, "nu");
            assert_ok(inst.initialize(0.0, None), &inst, "initialize");
            let range = std::cell::Cell::new((1.0f64, 1.0f64));
            let each = |_: usize| {
                let mut x = [0.0];
                assert_ok(inst.get_real(&[phase], &mut x), &inst, "phase");
                let (lo, hi) = range.get();
                range.set((lo.min(x[0]), hi.max(x[0])));
            };
            // 3 s at 1 ms, every output finite after every step.
            assert_eq!(run_checked(&fmu, &inst, 3001, &each), None, "{id} nu = {nu}");
            let (lo, hi) = range.get();
            eprintln!("{id} nu = {nu}: phase within [{lo}, {hi}] over 3 s");
            assert_eq!((lo, hi), (1.0, 1.0), "{id} nu = {nu}: running on past the start the phase is 1");
        }
    }
}

// --- c. file parameters: a regular file below the size cap ---------------------------------------

/// Instantiates `id`, sets the String parameter `param` to `value` and expects initialization to be
/// refused with a message containing `needles` (within 5 s: a FIFO must not block).
fn refused_file(id: &str, param: &str, value: &str, needles: &[&str]) {
    let fmu = load(id);
    let inst = fmu.instantiate("file").unwrap_or_else(|e| panic!("{e}"));
    assert_ok(inst.set_string(&[fmu.md.vr(param).unwrap()], &[value]), &inst, param);
    let t0 = Instant::now();
    let s = inst.initialize(0.0, None);
    let took = t0.elapsed().as_secs_f64();
    let rec = assert_refused(s, &inst, &format!("{id}: {param} = {value}"), needles);
    eprintln!("{id}: {param} = {value} refused in {:.2} ms: {}", took * 1e3, rec.message);
    assert!(took < 5.0, "{took} s");
}

/// `model`, `sigma_profile`: a device (`/dev/zero` was read until memory ran out), a FIFO (blocked
/// fmi2EnterInitializationMode forever) or a directory is refused naming the parameter and the path.
#[test]
fn a_file_parameter_naming_a_device_fifo_or_directory_is_refused() {
    let dir = temp_dir("special");
    let pipe = dir.join("pipe.json");
    fifo(&pipe);
    let pipe = pipe.to_str().unwrap();
    let d = dir.to_str().unwrap();
    for (id, param) in [
        ("CartesianDmp", "model"),
        ("BimanualDmp", "model"),
        ("SymmetricProMp", "model"),
        ("BimanualImpedance", "sigma_profile"),
    ] {
        refused_file(id, param, "/dev/zero", &[&format!("{param} = \"/dev/zero\""), "not a regular file"]);
        refused_file(id, param, pipe, &[&format!("{param} = \"{pipe}\""), "not a regular file"]);
        refused_file(id, param, d, &[&format!("{param} = \"{d}\""), "directory"]);
    }
    // Release the FIFO's writer (opening a FIFO read-write never blocks on Linux).
    drop(std::fs::OpenOptions::new().read(true).write(true).open(pipe));
    std::fs::remove_dir_all(dir).unwrap();
}

/// A file above the cap (64 MiB, models/param_file.rs: 800 times the largest packed file) is refused
/// before it is read; a sparse file, so the test writes nothing.
#[test]
fn a_file_parameter_above_the_size_cap_is_refused() {
    let dir = temp_dir("big");
    let big = dir.join("big.json");
    std::fs::File::create(&big).unwrap().set_len((64 << 20) + 1).unwrap();
    let big = big.to_str().unwrap();
    for (id, param) in [("CartesianDmp", "model"), ("BimanualImpedance", "sigma_profile")] {
        refused_file(id, param, big, &[&format!("{param} = \"{big}\""), "67108865 bytes", "64 MiB"]);
    }
    std::fs::remove_dir_all(dir).unwrap();
}

/// A model file that is read but does not parse: the message names the parameter as well as the path
/// (CartesianDmp and BimanualDmp gave only the path).
#[test]
fn a_model_file_that_does_not_parse_is_refused_naming_the_parameter() {
    let dir = temp_dir("parse");
    let bad = dir.join("bad.json");
    std::fs::write(&bad, "{\"format\": \"skillfmu-skill\", \"version\": 99}").unwrap();
    let bad = bad.to_str().unwrap();
    for id in ["CartesianDmp", "BimanualDmp", "SymmetricProMp"] {
        refused_file(id, "model", bad, &[&format!("model = \"{bad}\" refused"), "bad.json"]);
    }
    std::fs::remove_dir_all(dir).unwrap();
}

/// Files the FMU looks up by name in its own resources/ follow the same rule: a FIFO as a robot
/// description (PdBaseline, AdmittanceFtc `robot`, BimanualImpedance `rig`) or as MujocoPlant's
/// `scene` is refused, and listing the robot descriptions does not block on it either.
#[test]
fn a_fifo_among_the_packed_resources_is_refused_by_name() {
    for (id, param, file, value) in [
        ("PdBaseline", "robot", "resources/robots/pipe.json", "pipe"),
        ("AdmittanceFtc", "robot", "resources/robots/pipe.json", "pipe"),
        ("BimanualImpedance", "rig", "resources/robots/pipe.json", "pipe"),
        ("MujocoPlant", "scene", "resources/pipe.xml", "pipe.xml"),
    ] {
        let fmu = load(id);
        let path = fmu.dir.as_ref().unwrap().path().join(file);
        fifo(&path);
        let inst = fmu.instantiate("fifo").unwrap_or_else(|e| panic!("{e}"));
        assert_ok(inst.set_string(&[fmu.md.vr(param).unwrap()], &[value]), &inst, param);
        let t0 = Instant::now();
        let s = inst.initialize(0.0, None);
        let took = t0.elapsed().as_secs_f64();
        let rec = assert_refused(s, &inst, id, &[&format!("{param} = \"{value}\""), "not a regular file"]);
        eprintln!("{id}: {param} = {value} (a FIFO) refused in {:.2} ms: {}", took * 1e3, rec.message);
        assert!(took < 5.0, "{took} s");
        drop(std::fs::OpenOptions::new().read(true).write(true).open(&path));
    }
}

// --- d. robot and rig parameters: names of their own kind ----------------------------------------

/// `robot` is a name (no '/', '\\', leading '.') of a `skillfmu-robot/1` file, `rig` of a
/// `skillfmu-rig/1` one, in every FMU: `robot = rig_lwr2` failed with "missing field 'dh_convention'"
/// and the bad-robot message listed the rigs; now each parameter is refused for a file of the other
/// kind, and offers only files of its own.
#[test]
fn robot_and_rig_parameters_take_only_names_of_their_own_kind() {
    for (id, param, value, needles, own) in [
        ("PdBaseline", "robot", "rig_lwr2", vec!["is a skillfmu-rig/1 file"], "wam"),
        ("AdmittanceFtc", "robot", "rig_lwr2", vec!["is a skillfmu-rig/1 file"], "wam"),
        ("BimanualImpedance", "rig", "lwr4", vec!["is a skillfmu-robot/1 file"], "rig_lwr2"),
        ("PdBaseline", "robot", "/any/dir/wam", vec!["not a robot name"], "wam"),
        ("AdmittanceFtc", "robot", "../robots/wam", vec!["not a robot name"], "wam"),
        ("BimanualImpedance", "rig", "../robots/rig_lwr2", vec!["not a rig name"], "rig_lwr2"),
    ] {
        let fmu = load(id);
        let inst = fmu.instantiate("kind").unwrap_or_else(|e| panic!("{e}"));
        assert_ok(inst.set_string(&[fmu.md.vr(param).unwrap()], &[value]), &inst, param);
        let mut needles = needles;
        let named = format!("{param} = \"{value}\" refused");
        needles.push(&named);
        let rec = assert_refused(inst.initialize(0.0, None), &inst, id, &needles);
        eprintln!("{id}: {}", rec.message);
        let offered = rec.message.split("this FMU has:").nth(1).unwrap_or_else(|| panic!("no list: {}", rec.message));
        let items: Vec<&str> =
            offered.split(',').map(str::trim).filter(|s| !s.is_empty() && !s.starts_with("or ")).collect();
        assert!(items.contains(&own), "{id} {param} offers {items:?}");
        assert!(items.iter().all(|i| i.starts_with("rig_") == (param == "rig")), "{id} {param} offers {items:?}");
    }
}

// --- e. forged FMU states ------------------------------------------------------------------------

/// The serialized form (fmu-src/fmu_state.rs): magic, version, the postcard envelope, FNV-1a 64. The
/// envelope's fields in order (postcard encodes a struct as the tuple of its fields): guid, instance
/// state, time, start time, stop time, last successful time, dirty, the values (Reals, Integers,
/// Booleans, Strings), the model's part, the values the model last took in.
type Vals = (Vec<f64>, Vec<i32>, Vec<bool>, Vec<Vec<u8>>);
type Envelope = (String, u32, f64, f64, Option<f64>, f64, bool, Vals, Vec<u8>, Vals);

fn fnv1a(data: &[u8]) -> u64 {
    data.iter().fold(0xcbf29ce484222325, |h, &b| (h ^ b as u64).wrapping_mul(0x100000001b3))
}

/// The state of `inst` serialized, with `edit` applied to its envelope and the checksum recomputed.
fn forged(inst: &Instance, edit: impl FnOnce(&mut Envelope)) -> Vec<u8> {
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_ok(inst.get_fmu_state(&mut st), inst, "get state");
    let bytes = inst.serialize(st).unwrap();
    assert_ok(inst.free_fmu_state(&mut st), inst, "free state");
    let body = &bytes[12..bytes.len() - 8];
    let mut e: Envelope = postcard::from_bytes(body).unwrap();
    // The untouched envelope encodes to the same bytes: the mirror above is the format.
    assert_eq!(postcard::to_allocvec(&e).unwrap(), body);
    edit(&mut e);
    let mut out = bytes[..12].to_vec();
    out.extend(postcard::to_allocvec(&e).unwrap());
    let sum = fnv1a(&out);
    out.extend(sum.to_le_bytes());
    out
}

/// fmi2DeSerializeFMUstate of `bytes` into a fresh instance is refused naming `needles`; the instance
/// is then still freed (the forged StepInProgress state made fmi2FreeInstance refuse and leak).
fn refused_state(fmu: &Fmu, bytes: &[u8], needles: &[&str]) {
    let inst = fmu.instantiate("forged").unwrap_or_else(|e| panic!("{e}"));
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    let rec = assert_refused(inst.deserialize_fmu_state(bytes, &mut st), &inst, "forged state", needles);
    eprintln!("{}", rec.message);
    let log = inst.log().clone();
    inst.free();
    assert!(log.find(Some(fmi2Error), &["fmi2FreeInstance"]).is_empty(), "{}", log.dump());
}

fn stepped_pd(fmu: &Fmu) -> Instance {
    let inst = ready(fmu, "pd");
    for k in 0..10 {
        assert_ok_or_warning(inst.do_step(k as f64 * 1e-3, 1e-3), &inst, "step");
    }
    inst
}

/// StepInProgress is no state fmi2GetFMUstate can be called in (and this library never has it).
#[test]
fn a_forged_state_in_step_in_progress_is_refused() {
    let fmu = pd();
    let inst = stepped_pd(&fmu);
    refused_state(&fmu, &forged(&inst, |e| e.1 = 1 << 6), &["StepInProgress", "fmi2GetFMUstate"]);
}

/// A stepped instance's state relabelled Instantiated: its time is past the start time, which no
/// instantiated instance has (fmi2SetupExperiment sets both, fmi2Reset both to 0).
#[test]
fn a_forged_instantiated_state_of_a_stepped_instance_is_refused() {
    let fmu = pd();
    let inst = stepped_pd(&fmu);
    refused_state(&fmu, &forged(&inst, |e| e.1 = 1 << 1), &["in state Instantiated differs from startTime = 0"]);
    // Also with the clock wound back: an instantiated instance's outputs are never marked evaluated.
    let back = forged(&inst, |e| {
        e.1 = 1 << 1;
        (e.2, e.5) = (0.0, 0.0);
    });
    refused_state(&fmu, &back, &["Instantiated", "evaluated"]);
}

/// The same with the clock wound back and the outputs marked unevaluated passes every check of the
/// envelope; the model part of the run in it does not survive: an instantiated instance's model is
/// fresh or reset, so the restored CartesianDmp starts its skill from the start, as a fresh one does.
#[test]
fn a_forged_instantiated_state_starts_the_model_afresh() {
    let fmu = load("CartesianDmp");
    let run = started(&fmu, "run");
    for k in 0..500 {
        assert_ok(run.do_step(k as f64 * 1e-3, 1e-3), &run, "step");
    }
    let bytes = forged(&run, |e| {
        (e.1, e.2, e.5, e.6) = (1 << 1, 0.0, 0.0, true);
    });
    let restored = fmu.instantiate("restored").unwrap();
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_ok(restored.deserialize_fmu_state(&bytes, &mut st), &restored, "deserialize");
    assert_ok(restored.set_fmu_state(st), &restored, "set");
    assert_ok(restored.initialize(0.0, None), &restored, "initialize");
    let fresh = started(&fmu, "fresh");
    let outs: Vec<u32> = real_outputs(&fmu).iter().map(|o| o.1).collect();
    let (mut a, mut b) = (vec![0.0; outs.len()], vec![0.0; outs.len()]);
    for k in 0..10 {
        assert_ok(restored.do_step(k as f64 * 1e-3, 1e-3), &restored, "restored");
        assert_ok(fresh.do_step(k as f64 * 1e-3, 1e-3), &fresh, "fresh");
        assert_ok(restored.get_real(&outs, &mut a), &restored, "outputs");
        assert_ok(fresh.get_real(&outs, &mut b), &fresh, "outputs");
        assert_eq!(
            a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            b.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
    }
}

/// Every Real NaN (an OK step then gave NaN outputs), an input beyond its range, a parameter below
/// its minimum: refused as fmi2SetReal refuses them, naming the variable.
#[test]
fn a_forged_state_with_values_fmi2_set_real_refuses_is_refused() {
    let fmu = pd();
    let inst = stepped_pd(&fmu);
    // The Real slots are the Real variables in the order of the modelDescription (build.rs).
    let slot = |name: &str| -> usize {
        let mut reals = fmu.md.variables.iter().filter(|v| v.ty == VarType::Real);
        reals.position(|v| v.name == name).unwrap()
    };
    refused_state(&fmu, &forged(&inst, |e| e.7 .0.iter_mut().for_each(|x| *x = f64::NAN)), &["= NaN", "finite"]);
    let (q1, kp1, tau1) = (slot("q[1]"), slot("kp[1]"), slot("tau[1]"));
    refused_state(&fmu, &forged(&inst, |e| e.7 .0[q1] = 1e308), &["'q[1]' = 1e308", "[-100, 100]"]);
    refused_state(&fmu, &forged(&inst, |e| e.7 .0[kp1] = -1.0), &["'kp[1]' = -1", "[0, "]);
    refused_state(&fmu, &forged(&inst, |e| e.7 .0[tau1] = f64::INFINITY), &["'tau[1]' = inf"]);
    // The values the model rebuilds from are checked alike.
    refused_state(&fmu, &forged(&inst, |e| e.9 .0[kp1] = f64::NAN), &["as last applied", "'kp[1]' = NaN"]);
    // The unedited state is accepted, so the refusals are the edits'.
    let good = forged(&inst, |_| {});
    let other = fmu.instantiate("good").unwrap();
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_ok(other.deserialize_fmu_state(&good, &mut st), &other, "the unedited state");
}

// --- f. finite but extreme inputs ----------------------------------------------------------------

/// `name` = `x` is refused by fmi2SetReal in step mode, naming the variable and its range.
fn refused_by_range(id: &str, name: &str, x: f64, range: &str) {
    let fmu = load(id);
    let inst = started(&fmu, "extreme");
    let s = inst.set_real(&[fmu.md.vr(name).unwrap()], &[x]);
    let rec = assert_refused(s, &inst, &format!("{id}: {name} = {x}"), &[&format!("'{name}' = {x:?}"), range]);
    eprintln!("{id}: {}", rec.message);
}

/// Positions are physical: within ±100 m of the base (every arm of robots/ reaches less than 1.5 m).
#[test]
fn cartesian_dmp_refuses_a_start_position_of_1e308_m() {
    refused_by_range("CartesianDmp", "start.p[2]", 1e308, "[-100, 100]");
}

#[test]
fn bimanual_dmp_refuses_a_goal_position_of_1e308_m() {
    refused_by_range("BimanualDmp", "goal.abs.p[3]", 1e308, "[-100, 100]");
}

#[test]
fn symmetric_promp_refuses_a_plane_offset_of_minus_1e308_m() {
    refused_by_range("SymmetricProMp", "surface.d", -1e308, "[-100, 100]");
}

/// Joint positions within ±100 rad (16 turns; every joint range in robots/ is within ±2π, ur5e.json).
#[test]
fn pd_baseline_refuses_a_joint_position_of_minus_1e308_rad() {
    refused_by_range("PdBaseline", "q[1]", -1e308, "[-100, 100]");
}

/// A gain has no physical maximum, so a huge one is accepted; the controller it drives overflows, and
/// the step where an output leaves the finite numbers is an fmi2Error naming that output: no fmi2OK
/// step has a non-finite output.
fn admittance_with(name: &str, joint: usize, x: f64) {
    let fmu = load("AdmittanceFtc");
    let inst = started(&fmu, "gain");
    assert_ok(inst.set_real(&[fmu.md.vr(name).unwrap()], &[x]), &inst, name);
    // A push on the tool makes the admittance move the reference, so every gain acts.
    let f = [fmu.md.vr("f_ext[1]").unwrap(), fmu.md.vr("f_ext[3]").unwrap()];
    let each = |k: usize| assert_ok(inst.set_real(&f, &[5.0, -3.0 + 1e-3 * k as f64]), &inst, "f_ext");
    let refused = run_checked(&fmu, &inst, 2000, &each);
    let (k, message) = refused.unwrap_or_else(|| panic!("{name} = {x}: 2000 steps with finite outputs"));
    eprintln!("{name} = {x}: step {k} refused: {message}");
    // Measured: step 1 refused, output W_norm[j] = inf of the parameter's joint j, in both cases.
    let output = format!("output 'W_norm[{joint}]' = inf");
    assert!(message.contains(&output) && message.contains("is not finite"), "{message}");
}

#[test]
fn admittance_ftc_with_an_adaptation_gain_of_1e308_never_steps_ok_to_non_finite_outputs() {
    admittance_with("Gamma_adapt[4]", 4, 1e308);
}

#[test]
fn admittance_ftc_with_k1_at_dbl_max_never_steps_ok_to_non_finite_outputs() {
    admittance_with("k1[7]", 7, f64::MAX);
}
