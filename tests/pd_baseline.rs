//! PdBaseline semantics through the packaged FMU: direct feed-through, parameters, two instances,
//! saturation warnings, invalid values, fmi2Reset.
//!
//! Needs `target/fmu/PdBaseline.fmu` (`cargo xtask fmus`).

mod common;
use common::*;
use importer::ffi::*;

#[test]
fn outputs_are_direct_feed_through_in_initialization_and_step_mode() {
    let fmu = pd();
    let pd = Pd::new(&fmu);
    let (kp, kd, tmax) = (starts(&fmu, "kp"), starts(&fmu, "kd"), starts(&fmu, "tau_max"));
    let inst = instantiate(&fmu, "ft");
    assert_ok(inst.setup_experiment(None, 0.0, None), &inst, "setupExperiment");
    assert_ok(inst.enter_initialization_mode(), &inst, "enterInit");
    // Start values: all inputs 0 -> tau 0.
    assert_close(&read_tau(&inst, &pd), &[0.0; N], "tau from start values");
    for k in [3, 50] {
        let u = PdInputs::sample(k, 2e-3);
        assert_ok(set_inputs(&inst, &pd, &u), &inst, "setReal in init");
        assert_close(&read_tau(&inst, &pd), &pd_law(&kp, &kd, &tmax, &u), "tau after setReal in initialization mode");
    }
    assert_ok(inst.exit_initialization_mode(), &inst, "exitInit");
    for k in 0..20 {
        let u = PdInputs::sample(100 + k, 2e-3);
        assert_ok(set_inputs(&inst, &pd, &u), &inst, "setReal in step mode");
        // Before the step: the new inputs are already seen by the outputs.
        assert_close(&read_tau(&inst, &pd), &pd_law(&kp, &kd, &tmax, &u), "tau after setReal, before doStep");
        assert_ok_or_warning(inst.do_step(k as f64 * 0.01, 0.01), &inst, "doStep");
        assert_close(&read_tau(&inst, &pd), &pd_law(&kp, &kd, &tmax, &u), "tau after doStep");
    }
}

#[test]
fn parameters_take_effect() {
    let fmu = pd();
    let pd = Pd::new(&fmu);
    let kp: [f64; N] = [10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0];
    let kd: [f64; N] = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0];
    let tmax: [f64; N] = [100.0; N];
    let inst = instantiate(&fmu, "params");
    assert_ok(inst.set_real(&pd.kp, &kp), &inst, "setReal(kp) instantiated");
    assert_ok(inst.set_real(&pd.kd, &kd), &inst, "setReal(kd) instantiated");
    assert_ok(inst.set_real(&pd.tau_max, &tmax), &inst, "setReal(tau_max) instantiated");
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    let mut got = [0.0; N];
    assert_ok(inst.get_real(&pd.kp, &mut got), &inst, "getReal(kp)");
    assert_eq!(got, kp);
    let u = PdInputs::sample(7, 0.01);
    assert_ok(set_inputs(&inst, &pd, &u), &inst, "setReal");
    assert_ok_or_warning(inst.do_step(0.0, 1e-3), &inst, "doStep");
    assert_close(&read_tau(&inst, &pd), &pd_law(&kp, &kd, &tmax, &u), "tau with custom gains");
    // Tunable: change kp in step mode.
    let kp2 = [5.0; N];
    assert_ok(inst.set_real(&pd.kp, &kp2), &inst, "setReal(kp) in step mode");
    assert_close(&read_tau(&inst, &pd), &pd_law(&kp2, &kd, &tmax, &u), "tau after changing kp in step mode");
}

#[test]
fn inputs_set_while_instantiated_are_accepted() {
    // fmpy sets inputs with start values before fmi2EnterInitializationMode.
    let fmu = pd();
    let pd = Pd::new(&fmu);
    let inst = instantiate(&fmu, "fmpy-style");
    let u = PdInputs::sample(1, 1e-3);
    assert_ok(set_inputs(&inst, &pd, &u), &inst, "setReal(inputs) in Instantiated");
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    let (kp, kd, tmax) = (starts(&fmu, "kp"), starts(&fmu, "kd"), starts(&fmu, "tau_max"));
    assert_close(&read_tau(&inst, &pd), &pd_law(&kp, &kd, &tmax, &u), "tau from inputs set while instantiated");
}

#[test]
fn two_instances_side_by_side() {
    let fmu = pd();
    let pd = Pd::new(&fmu);
    let (kd, tmax) = (starts(&fmu, "kd"), starts(&fmu, "tau_max"));
    let ka = [100.0; N];
    let kb = [7.0; N];
    let a = instantiate(&fmu, "A");
    let b = instantiate(&fmu, "B");
    assert_ok(a.set_real(&pd.kp, &ka), &a, "kp A");
    assert_ok(b.set_real(&pd.kp, &kb), &b, "kp B");
    assert_ok(a.initialize(0.0, None), &a, "init A");
    assert_ok(b.initialize(0.0, None), &b, "init B");
    for k in 0..200 {
        let u = PdInputs::sample(k, 1e-3);
        assert_ok(set_inputs(&a, &pd, &u), &a, "set A");
        assert_ok(set_inputs(&b, &pd, &u), &b, "set B");
        assert_ok_or_warning(a.do_step(k as f64 * 1e-3, 1e-3), &a, "step A");
        assert_ok_or_warning(b.do_step(k as f64 * 1e-3, 1e-3), &b, "step B");
        let (ta, tb) = (read_tau(&a, &pd), read_tau(&b, &pd));
        assert_close(&ta, &pd_law(&ka, &kd, &tmax, &u), "tau A");
        assert_close(&tb, &pd_law(&kb, &kd, &tmax, &u), "tau B");
        if k > 0 {
            assert_ne!(ta, tb);
        }
    }
    // Messages go to the right instance's logger.
    assert_eq!(a.do_step(1.0, 1e-3), fmi2Error);
    assert!(b.log().find(Some(fmi2Error), &[]).is_empty(), "B got A's error:\n{}", b.log().dump());
    assert!(a.log().records().iter().all(|r| r.instance == "A"));
    // B keeps working after A failed and is freed.
    a.free();
    assert_ok_or_warning(b.do_step(0.2, 1e-3), &b, "step B after A freed");
}

#[test]
fn instances_on_several_threads() {
    let fmu = std::sync::Arc::new(pd());
    let handles: Vec<_> = (0..4)
        .map(|n| {
            let fmu = fmu.clone();
            std::thread::spawn(move || {
                let pd = Pd::new(&fmu);
                let inst = instantiate(&fmu, &format!("T{n}"));
                let kp = [10.0 * (n + 1) as f64; N];
                assert_ok(inst.set_real(&pd.kp, &kp), &inst, "kp");
                assert_ok(inst.initialize(0.0, None), &inst, "init");
                let (kd, tmax) = (starts(&fmu, "kd"), starts(&fmu, "tau_max"));
                for k in 0..2000 {
                    let u = PdInputs::sample(k, 1e-3);
                    assert_ok(set_inputs(&inst, &pd, &u), &inst, "set");
                    assert_ok_or_warning(inst.do_step(k as f64 * 1e-3, 1e-3), &inst, "step");
                    assert_close(&read_tau(&inst, &pd), &pd_law(&kp, &kd, &tmax, &u), "tau");
                }
            })
        })
        .collect();
    for h in handles {
        h.join().unwrap();
    }
}

#[test]
fn saturation_warns_once_per_episode_per_joint() {
    let fmu = pd();
    let pd = Pd::new(&fmu);
    let (kp, kd) = (starts(&fmu, "kp"), starts(&fmu, "kd"));
    let mut tmax = starts(&fmu, "tau_max");
    tmax[0] = 5.0;
    tmax[2] = 2.0;
    let inst = instantiate(&fmu, "sat");
    assert_ok(inst.set_real(&pd.tau_max, &tmax), &inst, "tau_max");
    assert_ok(inst.initialize(0.0, None), &inst, "init");
    inst.log().clear();
    // Joint 1: error 0.1 rad (900 * 0.1 = 90 N.m > 5) during rows 10..20 and 40..55 (positive and
    // negative); joint 3: during 30..35 once. All other joints in range.
    for k in 0..80usize {
        let mut u = PdInputs { q: [0.0; N], qd: [0.0; N], q_ref: [0.0; N], qd_ref: [0.0; N], tau_ff: [0.0; N] };
        if (10..20).contains(&k) {
            u.q_ref[0] = 0.1;
        }
        if (40..55).contains(&k) {
            u.q_ref[0] = -0.1;
        }
        if (30..35).contains(&k) {
            u.q_ref[2] = 0.05; // 600 * 0.05 = 30 > 2
        }
        u.q_ref[1] = 1e-3; // 2.5 N.m, below 42
        let s = set_inputs(&inst, &pd, &u);
        assert_ok_or_warning(s, &inst, "setReal");
        assert_ok_or_warning(inst.do_step(k as f64 * 1e-3, 1e-3), &inst, "doStep");
        let tau = read_tau(&inst, &pd);
        assert_close(&tau, &pd_law(&kp, &kd, &tmax, &u), &format!("tau at row {k}"));
    }
    let warnings: Vec<_> = inst.log().records().into_iter().filter(|r| r.status == fmi2Warning).collect();
    let dump = inst.log().dump();
    let mentions = |w: &importer::LogRecord, j: usize| {
        let m = w.message.to_lowercase();
        m.contains(&format!("tau[{j}]")) || m.contains(&format!("joint {j}")) || m.contains(&format!("tau_max[{j}]"))
    };
    let j1 = warnings.iter().filter(|w| mentions(w, 1)).count();
    let j3 = warnings.iter().filter(|w| mentions(w, 3)).count();
    assert_eq!(j1, 2, "joint 1 saturated in two episodes; warnings:\n{dump}");
    assert_eq!(j3, 1, "joint 3 saturated in one episode; warnings:\n{dump}");
    assert_eq!(warnings.len(), 3, "exactly three saturation warnings expected:\n{dump}");
    for w in &warnings {
        assert!(fmu.md.has_log_category(&w.category), "undeclared category {}", w.category);
    }
}

fn nan_inf_case(value: f64, var: usize) {
    let fmu = pd();
    let pd = Pd::new(&fmu);
    let inst = ready(&fmu, "nan");
    let u = PdInputs::sample(5, 1e-3);
    assert_ok(set_inputs(&inst, &pd, &u), &inst, "valid inputs");
    assert_ok_or_warning(inst.do_step(0.0, 1e-3), &inst, "doStep");
    let before = read_tau(&inst, &pd);
    let name = fmu.md.variable_by_vr(importer::VarType::Real, pd.inputs[var]).unwrap().name.clone();
    let s = inst.set_real(&pd.inputs[var..var + 1], &[value]);
    let text = if value.is_nan() { "nan".to_string() } else { format!("{value}").to_lowercase() };
    let rec = assert_refused(s, &inst, &format!("setReal({name} = {value})"), &[&name]);
    let m = rec.message.to_lowercase();
    assert!(
        m.contains(&text) || (value.is_infinite() && m.contains("inf")),
        "the message does not show the value {value}: {}",
        rec.message
    );
    // The output keeps its last valid value.
    let after = read_tau(&inst, &pd);
    assert_eq!(before.map(f64::to_bits), after.map(f64::to_bits), "tau changed after a refused {value}");
    assert!(after.iter().all(|t| t.is_finite()));
}

#[test]
fn nan_input_refused() {
    nan_inf_case(f64::NAN, 0);
}

#[test]
fn inf_inputs_refused() {
    nan_inf_case(f64::INFINITY, 8); // qd[2]
    nan_inf_case(f64::NEG_INFINITY, 34); // tau_ff[7]
}

#[test]
fn nan_in_a_batch_changes_nothing() {
    let fmu = pd();
    let pd = Pd::new(&fmu);
    let inst = ready(&fmu, "batch");
    let before = read_tau(&inst, &pd);
    let mut v = PdInputs::sample(9, 0.01).flat();
    v[20] = f64::NAN; // q_ref[7]
    assert_refused(inst.set_real(&pd.inputs, &v), &inst, "setReal batch with NaN", &["q_ref[7]"]);
    assert_eq!(before.map(f64::to_bits), read_tau(&inst, &pd).map(f64::to_bits));
}

#[test]
fn nan_parameter_refused() {
    let fmu = pd();
    let pd = Pd::new(&fmu);
    let inst = instantiate(&fmu, "p");
    assert_refused(inst.set_real(&pd.kd[..1], &[f64::NAN]), &inst, "setReal(kd[1] = NaN)", &["kd[1]"]);
}

#[test]
fn out_of_range_parameters_refused() {
    let fmu = pd();
    let pd = Pd::new(&fmu);
    for (vr, name, value) in [(pd.kp[0], "kp[1]", -1.0), (pd.kd[3], "kd[4]", -0.5), (pd.tau_max[6], "tau_max[7]", -2.0)]
    {
        let v = fmu.md.variable(name).unwrap();
        assert_eq!(v.min, Some(0.0), "{name} should declare min=\"0\" in the modelDescription");
        // Instantiated ...
        let inst = instantiate(&fmu, "range");
        let rec = assert_refused(inst.set_real(&[vr], &[value]), &inst, &format!("setReal({name} = {value})"), &[name]);
        assert!(rec.message.contains(&format!("{value}")), "the message does not show the value: {}", rec.message);
        // ... and in step mode.
        let inst = ready(&fmu, "range");
        assert_refused(
            inst.set_real(&[vr], &[value]),
            &inst,
            &format!("setReal({name} = {value}) in step mode"),
            &[name],
        );
    }
}

#[test]
fn reset_restores_start_values_and_time() {
    let fmu = pd();
    let pd = Pd::new(&fmu);
    let inst = instantiate(&fmu, "reset");
    assert_ok(inst.set_real(&pd.kp, &[1.0; N]), &inst, "kp");
    assert_ok(inst.initialize(0.0, None), &inst, "init");
    for k in 0..10 {
        assert_ok(set_inputs(&inst, &pd, &PdInputs::sample(k, 1e-2)), &inst, "set");
        assert_ok_or_warning(inst.do_step(k as f64 * 0.1, 0.1), &inst, "step");
    }
    assert_ok(inst.reset(), &inst, "fmi2Reset");
    // Back in Instantiated: getters not allowed yet; re-initialise and check start values.
    assert_ok(inst.initialize(0.0, None), &inst, "re-initialise");
    let starts_all = |base: &str| starts(&fmu, base);
    for (vrs, base) in [(&pd.kp, "kp"), (&pd.kd, "kd"), (&pd.tau_max, "tau_max")] {
        let mut v = [0.0; N];
        assert_ok(inst.get_real(vrs, &mut v), &inst, base);
        assert_eq!(v, starts_all(base), "{base} after reset");
    }
    let mut v = [1.0; 5 * N];
    assert_ok(inst.get_real(&pd.inputs, &mut v), &inst, "inputs");
    assert_eq!(v, [0.0; 5 * N], "inputs after reset");
    // robot is back at its start value "wam" too, so at q = 0 the output is the WAM's G₀(0):
    // its shoulder and elbow carry the links' weight, the others nothing.
    let robot = fmu.md.variable("robot").unwrap().value_reference;
    let (status, robot_value) = inst.get_string(&[robot]);
    assert_ok(status, &inst, "get robot");
    assert_eq!(robot_value, vec![Some("wam".to_string())], "robot after reset");
    let tau = read_tau(&inst, &pd);
    assert!(tau[1].abs() > 0.1 && tau[3].abs() > 0.1, "G₀(0) of the WAM: {tau:?}");
    for i in [0, 2, 4, 6] {
        assert!(tau[i].abs() < 1e-12, "joint {} carries no gravity torque at q = 0: {tau:?}", i + 1);
    }
    let mut t = -1.0;
    assert_ok(inst.get_real_status(fmi2LastSuccessfulTime, &mut t), &inst, "time");
    assert_eq!(t, 0.0, "time after reset");
    // Time restarts at 0: a step from 1.0 (the old time) is refused, from 0 accepted.
    assert_ok_or_warning(inst.do_step(0.0, 0.1), &inst, "step from 0 after reset");
    // Same outputs as a fresh instance with every start value (robot = "wam" included).
    let fresh = fmu.instantiate("fresh").unwrap_or_else(|e| panic!("{e}"));
    assert_ok(fresh.initialize(0.0, None), &fresh, "fresh init");
    let u = PdInputs::sample(3, 1e-2);
    assert_ok(set_inputs(&inst, &pd, &u), &inst, "set");
    assert_ok(set_inputs(&fresh, &pd, &u), &fresh, "set");
    assert_eq!(read_tau(&inst, &pd).map(f64::to_bits), read_tau(&fresh, &pd).map(f64::to_bits));
}

#[test]
fn reset_from_initialization_mode_and_a_new_start_time() {
    let fmu = pd();
    let inst = instantiate(&fmu, "r2");
    assert_ok(inst.setup_experiment(None, 0.0, None), &inst, "setup");
    assert_ok(inst.enter_initialization_mode(), &inst, "enter");
    assert_ok(inst.reset(), &inst, "reset in InitializationMode");
    assert_ok(inst.initialize(2.5, None), &inst, "initialize at 2.5");
    assert_ok_or_warning(inst.do_step(2.5, 0.5), &inst, "step from 2.5");
    let mut t = 0.0;
    assert_ok(inst.get_real_status(fmi2LastSuccessfulTime, &mut t), &inst, "time");
    assert!((t - 3.0).abs() < 1e-12, "{t}");
}

/// `robot` names a description in resources/robots/, never a path: "../robots/wam" points at the very
/// file "wam" names, and is refused all the same (as AdmittanceFtc refuses it), with the choices listed.
#[test]
fn a_robot_given_as_a_path_is_refused() {
    let fmu = pd();
    let inst = instantiate(&fmu, "robot-path");
    let robot = fmu.md.variable("robot").unwrap().value_reference;
    assert_ok(inst.set_string(&[robot], &["../robots/wam"]), &inst, "robot = ../robots/wam");
    assert_refused(
        inst.initialize(0.0, None),
        &inst,
        "initialize",
        &["../robots/wam", "not a robot name", "wam", "none"],
    );
}
