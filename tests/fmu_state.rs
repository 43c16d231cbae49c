//! FMU state: get/set/free, serialize/deserialize, bit-identical continuation, corrupt data.
//!
//! Needs `target/fmu/PdBaseline.fmu` (`cargo xtask fmus`).

mod common;
use common::*;
use importer::ffi::*;
use importer::Instance;
use std::ptr::null_mut;

const STEPS: usize = 200;
const H: f64 = 1e-3;

/// Run `n` steps from step index `k0` (time k0*H) and return the bits of every output and of time.
fn run(inst: &Instance, pd: &Pd, k0: usize, n: usize) -> Vec<u64> {
    let mut out = Vec::with_capacity(n * (N + 1));
    for k in k0..k0 + n {
        // Inputs large enough to saturate some joints now and then (saturation episodes are state).
        let u = PdInputs::sample(k, 0.05);
        assert_ok_or_warning(set_inputs(inst, pd, &u), inst, "setReal");
        assert_ok_or_warning(inst.do_step(k as f64 * H, H), inst, &format!("doStep at step {k}"));
        out.extend(read_tau(inst, pd).map(f64::to_bits));
        let mut t = 0.0;
        assert_ok(inst.get_real_status(fmi2LastSuccessfulTime, &mut t), inst, "time");
        out.push(t.to_bits());
    }
    out
}

fn warm(fmu: &importer::Fmu, name: &str) -> (Instance, Pd) {
    let pd = Pd::new(fmu);
    let inst = instantiate(fmu, name);
    assert_ok(inst.set_real(&pd.kp[..2], &[123.0, 456.0]), &inst, "kp");
    assert_ok(inst.set_real(&pd.tau_max, &[3.0; N]), &inst, "tau_max");
    assert_ok(inst.initialize(0.0, None), &inst, "init");
    run(&inst, &pd, 0, 50);
    (inst, pd)
}

#[test]
fn get_set_state_gives_bit_identical_continuation() {
    let fmu = pd();
    let (inst, pd) = warm(&fmu, "s");
    let mut st: fmi2FMUstate = null_mut();
    assert_ok(inst.get_fmu_state(&mut st), &inst, "fmi2GetFMUstate");
    assert!(!st.is_null());
    let first = run(&inst, &pd, 50, STEPS);
    assert_ok(inst.set_fmu_state(st), &inst, "fmi2SetFMUstate");
    let second = run(&inst, &pd, 50, STEPS);
    assert_eq!(first, second, "continuation after fmi2SetFMUstate differs");
    // Parameters are part of the state: change kp, restore, same continuation.
    assert_ok(inst.set_fmu_state(st), &inst, "fmi2SetFMUstate");
    assert_ok(inst.set_real(&pd.kp[..1], &[1.0]), &inst, "kp");
    assert_ok(inst.set_fmu_state(st), &inst, "fmi2SetFMUstate");
    assert_eq!(first, run(&inst, &pd, 50, STEPS), "kp not restored by fmi2SetFMUstate");
    assert_ok(inst.free_fmu_state(&mut st), &inst, "fmi2FreeFMUstate");
    assert!(st.is_null(), "fmi2FreeFMUstate must set the pointer to NULL");
    // Freeing a NULL state is a no-op.
    assert_ok(inst.free_fmu_state(&mut st), &inst, "fmi2FreeFMUstate(NULL)");
}

#[test]
fn get_fmu_state_reuses_the_given_object() {
    let fmu = pd();
    let (inst, pd) = warm(&fmu, "reuse");
    let mut st: fmi2FMUstate = null_mut();
    assert_ok(inst.get_fmu_state(&mut st), &inst, "first fmi2GetFMUstate");
    let first_ptr = st;
    run(&inst, &pd, 50, 30);
    assert_ok(inst.get_fmu_state(&mut st), &inst, "fmi2GetFMUstate with an existing state");
    assert_eq!(st, first_ptr, "fmi2GetFMUstate must overwrite the state object it is given");
    // It now holds the later state.
    let a = run(&inst, &pd, 80, 40);
    assert_ok(inst.set_fmu_state(st), &inst, "set");
    assert_eq!(a, run(&inst, &pd, 80, 40));
    assert_ok(inst.free_fmu_state(&mut st), &inst, "free");
}

#[test]
fn serialize_round_trip_gives_bit_identical_continuation() {
    let fmu = pd();
    let (inst0, pd) = warm(&fmu, "ser");
    let mut st: fmi2FMUstate = null_mut();
    assert_ok(inst0.get_fmu_state(&mut st), &inst0, "get");
    let bytes = inst0
        .serialize(st)
        .unwrap_or_else(|s| panic!("serialize: {}\n{}", importer::status_name(s), inst0.log().dump()));
    assert!(!bytes.is_empty());
    // A buffer of the wrong size is refused.
    let mut small = vec![0u8; bytes.len() - 1];
    assert_refused(
        inst0.serialize_fmu_state(st, &mut small),
        &inst0,
        "fmi2SerializeFMUstate into a short buffer",
        &["fmi2SerializeFMUstate"],
    );
    assert_ok(inst0.free_fmu_state(&mut st), &inst0, "free in Error");
    let (inst, pd2) = warm(&fmu, "ser");
    let first = run(&inst, &pd2, 50, STEPS);
    // Deserialize into the same instance ...
    let mut st2: fmi2FMUstate = null_mut();
    assert_ok(inst.deserialize_fmu_state(&bytes, &mut st2), &inst, "fmi2DeSerializeFMUstate");
    assert_ok(inst.set_fmu_state(st2), &inst, "set deserialized");
    assert_eq!(first, run(&inst, &pd2, 50, STEPS), "continuation after deserialize differs");
    // ... and into a fresh instance that never ran.
    let other = ready(&fmu, "other");
    let mut st3: fmi2FMUstate = null_mut();
    assert_ok(other.deserialize_fmu_state(&bytes, &mut st3), &other, "deserialize in another instance");
    assert_ok(other.set_fmu_state(st3), &other, "set in another instance");
    assert_eq!(first, run(&other, &pd, 50, STEPS), "continuation in another instance differs");
    // Serializing the deserialized state gives the same bytes (no pointers, deterministic).
    assert_eq!(other.serialize(st3).unwrap(), bytes);
    // Deserialize reuses an existing state object too.
    let before = st3;
    assert_ok(other.deserialize_fmu_state(&bytes, &mut st3), &other, "deserialize into an existing state");
    assert_eq!(st3, before, "fmi2DeSerializeFMUstate should reuse the state object it is given");
    for (i, s) in [(&inst, &mut st2), (&other, &mut st3)] {
        assert_ok(i.free_fmu_state(s), i, "free");
    }
}

#[test]
fn serialized_state_from_another_library_copy_is_accepted() {
    // Same model, separately loaded library (a second unzip): the format holds no pointers.
    let a = pd();
    let b = pd();
    let (ia, pa) = warm(&a, "a");
    let mut st: fmi2FMUstate = null_mut();
    assert_ok(ia.get_fmu_state(&mut st), &ia, "get");
    let bytes = ia.serialize(st).unwrap();
    let expect = run(&ia, &pa, 50, 50);
    let ib = ready(&b, "b");
    let mut sb: fmi2FMUstate = null_mut();
    assert_ok(ib.deserialize_fmu_state(&bytes, &mut sb), &ib, "deserialize");
    assert_ok(ib.set_fmu_state(sb), &ib, "set");
    assert_eq!(expect, run(&ib, &Pd::new(&b), 50, 50));
}

fn refused_bytes(bytes: &[u8], what: &str) {
    let fmu = pd();
    let inst = ready(&fmu, "corrupt");
    let pd = Pd::new(&fmu);
    let before = read_tau(&inst, &pd);
    let mut st: fmi2FMUstate = null_mut();
    let s = inst.deserialize_fmu_state(bytes, &mut st);
    assert_refused(s, &inst, what, &["fmi2DeSerializeFMUstate"]);
    assert!(st.is_null(), "{what}: a state object was returned");
    assert_eq!(before, read_tau(&inst, &pd), "{what}: outputs changed");
}

fn good_bytes() -> Vec<u8> {
    let fmu = pd();
    let (inst, _) = warm(&fmu, "g");
    let mut st: fmi2FMUstate = null_mut();
    assert_ok(inst.get_fmu_state(&mut st), &inst, "get");
    inst.serialize(st).unwrap()
}

#[test]
fn corrupt_serialized_state_is_refused() {
    let good = good_bytes();
    // Bad magic.
    let mut b = good.clone();
    b[0] ^= 0xff;
    refused_bytes(&b, "bad magic");
    // Truncated, at several lengths.
    for n in [0, 1, 4, good.len() / 2, good.len() - 1] {
        refused_bytes(&good[..n], &format!("truncated to {n} bytes"));
    }
    // Trailing garbage.
    let mut b = good.clone();
    b.push(0);
    refused_bytes(&b, "one extra byte");
    // A flipped byte in the payload (the format should carry a checksum).
    let mut b = good.clone();
    let k = good.len() - 9;
    b[k] ^= 0x01;
    refused_bytes(&b, "payload byte flipped");
    // Garbage of the right length.
    let b: Vec<u8> = (0..good.len()).map(|i| (i * 31 + 7) as u8).collect();
    refused_bytes(&b, "garbage");
}

#[test]
fn serialized_state_of_another_model_is_refused() {
    // Only one model exists so far: forge "another model" by altering the model's GUID or
    // identifier where the format stores it.
    let good = good_bytes();
    let fmu = pd();
    let mut forged = None;
    for needle in [fmu.md.guid().as_bytes(), fmu.md.model_identifier().as_bytes()] {
        if let Some(p) = good.windows(needle.len()).position(|w| w == needle) {
            let mut b = good.clone();
            b[p + needle.len() / 2] ^= 0x01;
            forged = Some(b);
            break;
        }
    }
    match forged {
        Some(b) => refused_bytes(&b, "state of another model"),
        None => {
            // The model is identified some other way (e.g. a hash); a flipped header byte after the
            // magic must still be refused.
            let mut b = good.clone();
            for i in 4..12.min(b.len()) {
                b[i] ^= 0x55;
            }
            refused_bytes(&b, "state with a foreign header");
        }
    }
}

#[test]
fn fmu_state_calls_are_allowed_in_the_error_state() {
    let fmu = pd();
    let (inst, pd) = warm(&fmu, "err");
    let mut st: fmi2FMUstate = null_mut();
    assert_ok(inst.get_fmu_state(&mut st), &inst, "get");
    let expect = run(&inst, &pd, 50, 20);
    assert_eq!(inst.do_step(99.0, H), fmi2Error);
    // Per the standard's table fmi2SetFMUstate is allowed in Error; restoring the state must
    // make the instance usable again or be refused cleanly. Either way, no crash.
    let s = inst.set_fmu_state(st);
    assert!(s == fmi2OK || s == fmi2Error, "fmi2SetFMUstate in Error returned {}", importer::status_name(s));
    if s == fmi2OK {
        assert_eq!(expect, run(&inst, &pd, 50, 20), "continuation after restoring from the Error state");
    }
    assert_ok(inst.free_fmu_state(&mut st), &inst, "free in Error");
}

/// FMI 2.0 lets fmi2SetFMUstate run on an instance that has only been instantiated: a skill FMU then
/// loads the skill its restored `model` parameter names, and its outputs and their continuation are
/// those of the instance the state came from, bit for bit.
#[test]
fn skill_fmus_restore_into_an_instance_that_was_only_instantiated() {
    for id in ["CartesianDmp", "BimanualDmp", "SymmetricProMp"] {
        let fmu = load(id);
        let outputs: Vec<u32> = fmu
            .md
            .variables
            .iter()
            .filter(|v| v.causality == importer::Causality::Output && v.ty == importer::md::VarType::Real)
            .map(|v| v.value_reference)
            .collect();
        let h = 0.01;
        let trace = |inst: &Instance, k0: usize, n: usize| -> Vec<u64> {
            let mut out = vec![0.0; outputs.len()];
            let mut bits = Vec::new();
            for k in k0..k0 + n {
                assert_ok(inst.get_real(&outputs, &mut out), inst, &format!("{id}: outputs before step {k}"));
                bits.extend(out.iter().map(|x| x.to_bits()));
                assert_ok(inst.do_step(k as f64 * h, h), inst, &format!("{id}: step {k}"));
            }
            bits
        };
        let a = ready(&fmu, "source");
        trace(&a, 0, 40);
        let mut st: fmi2FMUstate = null_mut();
        assert_ok(a.get_fmu_state(&mut st), &a, "get");
        let bytes = a.serialize(st).unwrap();
        let expect = trace(&a, 40, 30);

        let b = instantiate(&fmu, "fresh");
        let mut sb: fmi2FMUstate = null_mut();
        assert_ok(b.deserialize_fmu_state(&bytes, &mut sb), &b, &format!("{id}: deserialize"));
        assert_ok(b.set_fmu_state(sb), &b, &format!("{id}: fmi2SetFMUstate on an instantiated-only instance"));
        assert_eq!(trace(&b, 40, 30), expect, "{id}: outputs after the restore differ from the source's");
        for (i, s) in [(&a, &mut st), (&b, &mut sb)] {
            assert_ok(i.free_fmu_state(s), i, "free");
        }
    }
}

/// Where the model checks a setting: at the next step (a tunable), at initialization (a fixed
/// parameter).
#[derive(Clone, Copy)]
enum Due {
    Step,
    Initialize,
    ExitInitialization,
}

/// A setting the model checks only later is part of the state: the state restores, into the same
/// instance and into a fresh one, and the setting is refused where the saved instance refuses it (the
/// model restores from the values it had taken in; fmu-src/fmu_state.rs). Found by the fuzzer
/// (tests/fuzz/found.rs, a_state_with_accepted_parameters_is_restored).
#[test]
fn a_pending_setting_is_restored_and_refused_where_it_was_due() {
    let h = 1e-3; // the DefaultExperiment stepSize of these three FMUs
    let cases: [(&str, &str, Option<f64>, Due, &[&str]); 3] = [
        ("BimanualImpedance", "lambda", Some(0.0), Due::Step, &["lambda = 0 refused", "must be > 0"]),
        ("PdBaseline6", "robot", None, Due::Initialize, &["robot", "wam"]),
        ("MujocoPlant", "scene", None, Due::ExitInitialization, &["scene"]),
    ];
    for (id, name, real, due, needles) in cases {
        let fmu = load(id);
        let vr = fmu.md.variable(name).unwrap().value_reference;
        let a = instantiate(&fmu, "saved");
        match due {
            Due::Step => assert_ok(a.initialize(0.0, None), &a, "initialize"),
            Due::Initialize => {}
            Due::ExitInitialization => {
                assert_ok(a.setup_experiment(None, 0.0, None), &a, "setup");
                assert_ok(a.enter_initialization_mode(), &a, "enter initialization");
            }
        }
        let set = match real {
            Some(x) => a.set_real(&[vr], &[x]),
            None => a.set_string(&[vr], &[if id == "PdBaseline6" { "wam" } else { "" }]),
        };
        assert_ok(set, &a, &format!("{id}: set {name} (accepted: the model checks it later)"));
        let mut st: fmi2FMUstate = null_mut();
        assert_ok(a.get_fmu_state(&mut st), &a, "get");
        let bytes = a.serialize(st).unwrap();
        assert_ok(a.set_fmu_state(st), &a, &format!("{id}: restore a state with {name} pending"));
        let b = fmu.instantiate("fresh").unwrap_or_else(|e| panic!("{e}"));
        let mut sb: fmi2FMUstate = null_mut();
        assert_ok(b.deserialize_fmu_state(&bytes, &mut sb), &b, &format!("{id}: deserialize"));
        assert_ok(b.set_fmu_state(sb), &b, &format!("{id}: restore into a fresh instance"));
        for (inst, s) in [(&a, &mut st), (&b, &mut sb)] {
            let status = match due {
                Due::Step => inst.do_step(0.0, h),
                Due::Initialize => inst.initialize(0.0, None),
                Due::ExitInitialization => inst.exit_initialization_mode(),
            };
            let rec = assert_refused(status, inst, &format!("{id}: the call {name} is due at"), needles);
            eprintln!("{id} ({}): {}", inst.name(), rec.message);
            assert_ok(inst.free_fmu_state(s), inst, "free");
        }
        a.free();
        b.free();
    }
}

#[test]
fn a_freed_fmu_state_is_refused() {
    let fmu = pd();
    let (inst, _) = warm(&fmu, "freed");
    let mut st: fmi2FMUstate = null_mut();
    assert_ok(inst.get_fmu_state(&mut st), &inst, "get");
    let stale = st;
    assert_ok(inst.free_fmu_state(&mut st), &inst, "free");
    assert_refused(inst.set_fmu_state(stale), &inst, "fmi2SetFMUstate of a freed state", &["already freed"]);
    let mut again = stale;
    assert_refused(inst.free_fmu_state(&mut again), &inst, "second fmi2FreeFMUstate", &["already freed"]);
    let mut size = 0;
    assert_refused(
        inst.serialized_fmu_state_size(stale, &mut size),
        &inst,
        "size of a freed state",
        &["already freed"],
    );
}

/// A state written by an older format (version 1, checksum intact) is refused, saying why.
#[test]
fn a_state_of_an_older_format_version_is_refused() {
    let mut b = good_bytes();
    b[8..12].copy_from_slice(&1u32.to_le_bytes());
    let n = b.len() - 8;
    let sum = b[..n].iter().fold(0xcbf29ce484222325u64, |h, &x| (h ^ x as u64).wrapping_mul(0x100000001b3));
    b[n..].copy_from_slice(&sum.to_le_bytes());
    let fmu = pd();
    let inst = ready(&fmu, "old");
    let mut st: fmi2FMUstate = null_mut();
    let s = inst.deserialize_fmu_state(&b, &mut st);
    assert_refused(s, &inst, "format version 1", &["format version 1 is not supported"]);
}
