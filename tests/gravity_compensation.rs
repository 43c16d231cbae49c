//! PdBaseline's gravity compensation through the packaged FMU: the nominal model is chosen by the
//! String parameter `robot` from the descriptions packed in resources/robots/, mounted by
//! `base_rpy`. (That G₀ equals the plant's gravity is checked against MuJoCo in
//! tests/python/test_pd_baseline.py; here: selection, errors, and FMU-state behaviour.)

mod common;

use common::*;
use importer::ffi::*;
use importer::Instance;

/// An instance with zero gains and huge limits, so that τ = G₀(q) + τ_ff.
fn gravity_only(fmu: &importer::Fmu, name: &str, robot: &str, rpy: [f64; 3]) -> Instance {
    let pd = Pd::new(fmu);
    let inst = fmu.instantiate(name).unwrap_or_else(|e| panic!("{e}"));
    let vr = |n: &str| fmu.md.variable(n).unwrap().value_reference;
    assert_ok(inst.set_string(&[vr("robot")], &[robot]), &inst, "robot");
    assert_ok(inst.set_real(&pd.kp, &[0.0; N]), &inst, "kp");
    assert_ok(inst.set_real(&pd.kd, &[0.0; N]), &inst, "kd");
    assert_ok(inst.set_real(&pd.tau_max, &[1e6; N]), &inst, "tau_max");
    let rpy_vr = [vr("base_rpy[1]"), vr("base_rpy[2]"), vr("base_rpy[3]")];
    assert_ok(inst.set_real(&rpy_vr, &rpy), &inst, "base_rpy");
    inst
}

fn tau_at(inst: &Instance, pd: &Pd, q: [f64; N]) -> [f64; N] {
    assert_ok(inst.set_real(&pd.q, &q), inst, "q");
    read_tau(inst, pd)
}

const Q: [f64; N] = [0.3, -0.8, 0.2, 1.4, -0.5, 0.7, 0.1];

#[test]
fn each_packed_robot_gives_its_own_gravity_torque() {
    let fmu = pd();
    let pd = Pd::new(&fmu);
    let wam = gravity_only(&fmu, "wam", "wam", [0.0; 3]);
    let lwr = gravity_only(&fmu, "lwr", "lwr4", [0.0; 3]);
    let none = gravity_only(&fmu, "none", "none", [0.0; 3]);
    for i in [&wam, &lwr, &none] {
        assert_ok(i.initialize(0.0, None), i, "initialize");
    }
    let (tw, tl, tn) = (tau_at(&wam, &pd, Q), tau_at(&lwr, &pd, Q), tau_at(&none, &pd, Q));
    assert_eq!(tn, [0.0; N], "robot = none: no gravity compensation");
    assert!(tw[1].abs() > 1.0 && tl[1].abs() > 1.0, "the shoulders carry the arms: {tw:?} {tl:?}");
    assert!((0..N).any(|i| (tw[i] - tl[i]).abs() > 0.1), "different arms, different torques");
}

#[test]
fn the_mount_orientation_turns_gravity() {
    let fmu = pd();
    let pd = Pd::new(&fmu);
    let upright = gravity_only(&fmu, "up", "wam", [0.0; 3]);
    // Upside down (roll π): gravity points along the base's +z, so G₀ flips sign.
    let hanging = gravity_only(&fmu, "down", "wam", [std::f64::consts::PI, 0.0, 0.0]);
    for i in [&upright, &hanging] {
        assert_ok(i.initialize(0.0, None), i, "initialize");
    }
    let (a, b) = (tau_at(&upright, &pd, Q), tau_at(&hanging, &pd, Q));
    for i in 0..N {
        assert!((a[i] + b[i]).abs() < 1e-12 * (1.0 + a[i].abs()), "joint {}: {} vs {}", i + 1, a[i], b[i]);
    }
}

#[test]
fn an_unknown_robot_is_refused_naming_what_is_available() {
    let fmu = pd();
    let inst = gravity_only(&fmu, "bad", "puma560", [0.0; 3]);
    assert_ok(inst.setup_experiment(None, 0.0, None), &inst, "setup");
    let s = inst.enter_initialization_mode();
    assert_refused(s, &inst, "enter init with robot = puma560", &["puma560", "lwr4", "wam", "none"]);
}

#[test]
fn the_robot_may_still_change_in_initialization_mode() {
    let fmu = pd();
    let pd = Pd::new(&fmu);
    let inst = gravity_only(&fmu, "switch", "wam", [0.0; 3]);
    let reference = gravity_only(&fmu, "ref", "lwr4", [0.0; 3]);
    for i in [&inst, &reference] {
        assert_ok(i.setup_experiment(None, 0.0, None), i, "setup");
        assert_ok(i.enter_initialization_mode(), i, "enter");
    }
    let robot = fmu.md.variable("robot").unwrap().value_reference;
    assert_ok(inst.set_string(&[robot], &["lwr4"]), &inst, "robot = lwr4 in initialization mode");
    for i in [&inst, &reference] {
        assert_ok(i.exit_initialization_mode(), i, "exit");
    }
    assert_eq!(tau_at(&inst, &pd, Q).map(f64::to_bits), tau_at(&reference, &pd, Q).map(f64::to_bits));
}

#[test]
fn restoring_a_state_of_another_robot_switches_the_nominal_model() {
    let fmu = pd();
    let pd = Pd::new(&fmu);
    let wam = gravity_only(&fmu, "wam", "wam", [0.0; 3]);
    let lwr = gravity_only(&fmu, "lwr", "lwr4", [0.0; 3]);
    for i in [&wam, &lwr] {
        assert_ok(i.initialize(0.0, None), i, "initialize");
        assert_ok(i.set_real(&pd.q, &Q), i, "q");
    }
    let lwr_tau = read_tau(&lwr, &pd);
    let bytes = {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        assert_ok(lwr.get_fmu_state(&mut s), &lwr, "get");
        let b = lwr.serialize(s).unwrap();
        assert_ok(lwr.free_fmu_state(&mut s), &lwr, "free");
        b
    };
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    assert_ok(wam.deserialize_fmu_state(&bytes, &mut s), &wam, "deserialize");
    assert_ok(wam.set_fmu_state(s), &wam, "set the LWR's state on the WAM instance");
    assert_ok(wam.free_fmu_state(&mut s), &wam, "free");
    assert_eq!(
        read_tau(&wam, &pd).map(f64::to_bits),
        lwr_tau.map(f64::to_bits),
        "the restored instance computes the LWR's G₀"
    );
}
