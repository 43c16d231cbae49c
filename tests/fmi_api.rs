//! The FMI 2.0 C API of the packaged PdBaseline FMU, through the importer (dlopen): life cycle,
//! the standard's state machine, argument checks, instantiation failures, logging control and
//! the unsupported capabilities.
//!
//! Needs `target/fmu/PdBaseline.fmu` (`cargo xtask fmus`).

mod common;
use common::*;
use importer::ffi::*;
use importer::{Instance, Variability};
use std::ptr::{null, null_mut};

#[test]
fn exports_every_function_of_the_header() {
    let fmu = pd();
    // Fmu::load already failed if a common or Co-Simulation function were missing.
    assert!(
        fmu.api.missing_model_exchange.is_empty(),
        "fmpy binds every function of fmi2Functions.h; missing Model Exchange exports: {:?}",
        fmu.api.missing_model_exchange
    );
    assert_eq!(fmu.api.version(), "2.0");
    assert_eq!(fmu.api.types_platform(), "default");
}

#[test]
fn full_life_cycle() {
    let fmu = pd();
    let pd_vr = Pd::new(&fmu);
    let (kp, kd, tmax) = (starts(&fmu, "kp"), starts(&fmu, "kd"), starts(&fmu, "tau_max"));
    let inst = instantiate(&fmu, "life");
    assert_ok(inst.setup_experiment(Some(1e-6), 0.0, Some(1.0)), &inst, "fmi2SetupExperiment");
    assert_ok(inst.enter_initialization_mode(), &inst, "fmi2EnterInitializationMode");
    let u0 = PdInputs::sample(0, 1e-3);
    assert_ok(set_inputs(&inst, &pd_vr, &u0), &inst, "fmi2SetReal in initialization mode");
    assert_close(&read_tau(&inst, &pd_vr), &pd_law(&kp, &kd, &tmax, &u0), "tau in initialization mode");
    assert_ok(inst.exit_initialization_mode(), &inst, "fmi2ExitInitializationMode");
    let h = 1e-3;
    for k in 0..1000 {
        let u = PdInputs::sample(k, 1e-3);
        assert_ok(set_inputs(&inst, &pd_vr, &u), &inst, "fmi2SetReal");
        assert_ok_or_warning(inst.do_step(k as f64 * h, h), &inst, "fmi2DoStep");
        assert_close(&read_tau(&inst, &pd_vr), &pd_law(&kp, &kd, &tmax, &u), &format!("tau after step {k}"));
    }
    let mut t = 0.0;
    assert_ok(inst.get_real_status(fmi2LastSuccessfulTime, &mut t), &inst, "fmi2GetRealStatus");
    assert!((t - 1.0).abs() < 1e-9, "last successful time {t}");
    assert_ok(inst.terminate(), &inst, "fmi2Terminate");
    // Getters remain allowed after termination.
    let _ = read_tau(&inst, &pd_vr);
    assert_ok(inst.reset(), &inst, "fmi2Reset after terminate");
    assert_ok(inst.initialize(0.0, None), &inst, "re-initialise after reset");
    assert_ok_or_warning(inst.do_step(0.0, h), &inst, "fmi2DoStep after reset");
    inst.free();
}

// ---------------------------------------------------------------------------------------------
// Illegal call orders: each returns fmi2Error, logs the call and the state, does not crash.

fn fresh(name: &str) -> (importer::Fmu, Instance) {
    let fmu = pd();
    let inst = instantiate(&fmu, name);
    (fmu, inst)
}

fn in_init(name: &str) -> (importer::Fmu, Instance) {
    let (fmu, inst) = fresh(name);
    assert_ok(inst.setup_experiment(None, 0.0, None), &inst, "fmi2SetupExperiment");
    assert_ok(inst.enter_initialization_mode(), &inst, "fmi2EnterInitializationMode");
    (fmu, inst)
}

fn in_step_mode(name: &str) -> (importer::Fmu, Instance) {
    let fmu = pd();
    let inst = ready(&fmu, name);
    (fmu, inst)
}

#[test]
fn do_step_before_initialization() {
    let (_f, inst) = fresh("a");
    assert_refused(inst.do_step(0.0, 1e-3), &inst, "doStep in Instantiated", &["fmi2DoStep", "instantiated"]);
}

#[test]
fn do_step_in_initialization_mode() {
    let (_f, inst) = in_init("a");
    assert_refused(inst.do_step(0.0, 1e-3), &inst, "doStep in InitializationMode", &["fmi2DoStep", "initialization"]);
}

#[test]
fn exit_initialization_without_enter() {
    let (_f, inst) = fresh("a");
    assert_refused(
        inst.exit_initialization_mode(),
        &inst,
        "exitInit in Instantiated",
        &["fmi2ExitInitializationMode", "instantiated"],
    );
}

#[test]
fn exit_initialization_twice() {
    let (_f, inst) = in_step_mode("a");
    assert_refused(
        inst.exit_initialization_mode(),
        &inst,
        "exitInit in step mode",
        &["fmi2ExitInitializationMode", "step"],
    );
}

#[test]
fn enter_initialization_twice() {
    let (_f, inst) = in_init("a");
    assert_refused(
        inst.enter_initialization_mode(),
        &inst,
        "enterInit in InitializationMode",
        &["fmi2EnterInitializationMode", "initialization"],
    );
}

#[test]
fn re_entering_initialization_after_exit() {
    let (_f, inst) = in_step_mode("a");
    assert_refused(
        inst.enter_initialization_mode(),
        &inst,
        "enterInit in step mode",
        &["fmi2EnterInitializationMode", "step"],
    );
}

#[test]
fn setup_experiment_in_initialization_mode() {
    let (_f, inst) = in_init("a");
    assert_refused(
        inst.setup_experiment(None, 0.0, None),
        &inst,
        "setupExperiment in InitializationMode",
        &["fmi2SetupExperiment", "initialization"],
    );
}

#[test]
fn setup_experiment_after_initialization() {
    let (_f, inst) = in_step_mode("a");
    assert_refused(
        inst.setup_experiment(None, 0.0, None),
        &inst,
        "setupExperiment in step mode",
        &["fmi2SetupExperiment", "step"],
    );
}

#[test]
fn setup_experiment_with_stop_before_start() {
    let (_f, inst) = fresh("a");
    assert_refused(
        inst.setup_experiment(None, 1.0, Some(0.5)),
        &inst,
        "setupExperiment(start 1, stop 0.5)",
        &["fmi2SetupExperiment"],
    );
}

#[test]
fn terminate_from_instantiated() {
    let (_f, inst) = fresh("a");
    assert_refused(inst.terminate(), &inst, "terminate in Instantiated", &["fmi2Terminate", "instantiated"]);
}

#[test]
fn terminate_from_initialization_mode() {
    let (_f, inst) = in_init("a");
    assert_refused(inst.terminate(), &inst, "terminate in InitializationMode", &["fmi2Terminate", "initialization"]);
}

#[test]
fn terminate_after_an_error() {
    let (_f, inst) = in_step_mode("a");
    assert_eq!(inst.do_step(5.0, 1e-3), fmi2Error, "doStep at a wrong communication point");
    inst.log().clear();
    assert_refused(inst.terminate(), &inst, "terminate in Error", &["fmi2Terminate", "error"]);
}

#[test]
fn terminate_twice_and_step_after_terminate() {
    let (_f, inst) = in_step_mode("a");
    assert_ok(inst.terminate(), &inst, "fmi2Terminate");
    assert_refused(inst.do_step(0.0, 1e-3), &inst, "doStep in Terminated", &["fmi2DoStep", "terminated"]);
    let (_f, inst) = in_step_mode("b");
    assert_ok(inst.terminate(), &inst, "fmi2Terminate");
    assert_refused(inst.terminate(), &inst, "terminate in Terminated", &["fmi2Terminate", "terminated"]);
}

#[test]
fn set_input_after_terminate() {
    let (f, inst) = in_step_mode("a");
    let pd = Pd::new(&f);
    assert_ok(inst.terminate(), &inst, "fmi2Terminate");
    assert_refused(inst.set_real(&pd.q[..1], &[0.1]), &inst, "setReal in Terminated", &["fmi2SetReal", "terminated"]);
}

#[test]
fn get_real_in_instantiated() {
    let (f, inst) = fresh("a");
    let pd = Pd::new(&f);
    let mut v = [0.0];
    assert_refused(
        inst.get_real(&pd.tau[..1], &mut v),
        &inst,
        "getReal in Instantiated",
        &["fmi2GetReal", "instantiated"],
    );
}

#[test]
fn set_real_of_an_output() {
    for state in ["instantiated", "init", "step"] {
        let (f, inst) = match state {
            "instantiated" => fresh("a"),
            "init" => in_init("a"),
            _ => in_step_mode("a"),
        };
        let pd = Pd::new(&f);
        assert_refused(
            inst.set_real(&pd.tau[..1], &[1.0]),
            &inst,
            &format!("setReal(tau[1]) in {state}"),
            &["fmi2SetReal", "tau[1]"],
        );
    }
}

#[test]
fn set_of_fixed_or_constant_variables_after_initialization() {
    // Data-driven over every fixed parameter and constant (PdBaseline: robot, base_rpy).
    let fmu = pd();
    let md = fmu.md.clone();
    for v in md.variables.iter().filter(|v| matches!(v.variability, Variability::Fixed | Variability::Constant)) {
        let inst = ready(&fmu, "fixed");
        let s = if v.ty == importer::VarType::String {
            inst.set_string(&[v.value_reference], &["wam"])
        } else {
            inst.set_by_name(&v.name, v.start_f64().unwrap_or(0.0)).unwrap()
        };
        assert_refused(s, &inst, &format!("set {} ({:?}) in step mode", v.name, v.variability), &[&v.name]);
    }
    // Tunable parameters may be changed in step mode (Co-Simulation, FMI 2.0 §4.2.4).
    let pd = Pd::new(&fmu);
    let inst = ready(&fmu, "tunable");
    assert_ok(inst.set_real(&pd.kp[..1], &[100.0]), &inst, "setReal(kp[1]) in step mode");
}

#[test]
fn wrong_type_access() {
    let (f, inst) = in_step_mode("a");
    let pd = Pd::new(&f);
    let mut i = [0i32];
    assert_refused(inst.get_integer(&pd.tau[..1], &mut i), &inst, "getInteger on a Real", &["fmi2GetInteger"]);
    let (f, inst) = in_step_mode("b");
    let mut b = [false];
    assert_refused(inst.get_boolean(&Pd::new(&f).tau[..1], &mut b), &inst, "getBoolean on a Real", &["fmi2GetBoolean"]);
    let (f, inst) = in_step_mode("c");
    let (s, _) = inst.get_string(&Pd::new(&f).tau[..1]);
    assert_refused(s, &inst, "getString on a Real", &["fmi2GetString"]);
    let (f, inst) = in_step_mode("d");
    assert_refused(inst.set_integer(&Pd::new(&f).q[..1], &[1]), &inst, "setInteger on a Real", &["fmi2SetInteger"]);
    let (f, inst) = in_step_mode("e");
    assert_refused(inst.set_boolean(&Pd::new(&f).q[..1], &[true]), &inst, "setBoolean on a Real", &["fmi2SetBoolean"]);
    let (f, inst) = in_step_mode("f");
    assert_refused(inst.set_string(&Pd::new(&f).q[..1], &["x"]), &inst, "setString on a Real", &["fmi2SetString"]);
}

#[test]
fn unknown_value_reference() {
    let (_f, inst) = in_step_mode("a");
    let mut v = [0.0];
    assert_refused(inst.get_real(&[9999], &mut v), &inst, "getReal(9999)", &["fmi2GetReal", "9999"]);
    let (_f, inst) = in_step_mode("b");
    assert_refused(inst.set_real(&[9999], &[0.0]), &inst, "setReal(9999)", &["fmi2SetReal", "9999"]);
}

#[test]
fn null_pointers_are_errors_not_segfaults() {
    let (f, inst) = in_step_mode("a");
    let api = inst.api();
    let pd = Pd::new(&f);
    let c = inst.raw();
    let x = [0.0f64; 1];
    unsafe {
        // nvr = 0 with null arrays: nothing to do, allowed.
        assert_ok((api.fmi2GetReal)(c, null(), 0, null_mut()), &inst, "getReal(nvr = 0, nulls)");
        assert_ok((api.fmi2SetReal)(c, null(), 0, null()), &inst, "setReal(nvr = 0, nulls)");
    }
    type Call<'a> = Box<dyn Fn(&Instance) -> fmi2Status + 'a>;
    let checks: Vec<(&str, Call)> = vec![
        (
            "fmi2GetReal",
            Box::new(|i: &Instance| unsafe { (i.api().fmi2GetReal)(i.raw(), null(), 1, x.as_ptr() as *mut f64) }),
        ),
        (
            "fmi2GetReal",
            Box::new(|i: &Instance| unsafe { (i.api().fmi2GetReal)(i.raw(), pd.tau.as_ptr(), 1, null_mut()) }),
        ),
        ("fmi2SetReal", Box::new(|i: &Instance| unsafe { (i.api().fmi2SetReal)(i.raw(), null(), 1, x.as_ptr()) })),
        ("fmi2SetReal", Box::new(|i: &Instance| unsafe { (i.api().fmi2SetReal)(i.raw(), pd.q.as_ptr(), 1, null()) })),
        (
            "fmi2GetInteger",
            Box::new(|i: &Instance| unsafe { (i.api().fmi2GetInteger)(i.raw(), null(), 1, null_mut()) }),
        ),
        ("fmi2SetBoolean", Box::new(|i: &Instance| unsafe { (i.api().fmi2SetBoolean)(i.raw(), null(), 1, null()) })),
        ("fmi2GetString", Box::new(|i: &Instance| unsafe { (i.api().fmi2GetString)(i.raw(), null(), 1, null_mut()) })),
        ("fmi2SetString", Box::new(|i: &Instance| unsafe { (i.api().fmi2SetString)(i.raw(), null(), 1, null()) })),
        ("fmi2GetFMUstate", Box::new(|i: &Instance| unsafe { (i.api().fmi2GetFMUstate)(i.raw(), null_mut()) })),
        (
            "fmi2SerializedFMUstateSize",
            Box::new(|i: &Instance| unsafe { (i.api().fmi2SerializedFMUstateSize)(i.raw(), null_mut(), null_mut()) }),
        ),
        (
            "fmi2DeSerializeFMUstate",
            Box::new(|i: &Instance| unsafe { (i.api().fmi2DeSerializeFMUstate)(i.raw(), null(), 4, null_mut()) }),
        ),
        (
            "fmi2GetRealStatus",
            Box::new(|i: &Instance| unsafe {
                (i.api().fmi2GetRealStatus)(i.raw(), fmi2LastSuccessfulTime, null_mut())
            }),
        ),
        (
            "fmi2SetDebugLogging",
            Box::new(|i: &Instance| unsafe { (i.api().fmi2SetDebugLogging)(i.raw(), fmi2True, 2, null()) }),
        ),
    ];
    drop(inst);
    for (k, (name, call)) in checks.iter().enumerate() {
        let inst = ready(&f, &format!("null{k}"));
        let s = call(&inst);
        assert_refused(s, &inst, &format!("{name} with a null pointer (case {k})"), &[name]);
    }
    // A null component: nothing to log to, but an error and no crash.
    let api = &f.api;
    unsafe {
        assert_eq!((api.fmi2DoStep)(null_mut(), 0.0, 1e-3, fmi2True), fmi2Error);
        let mut y = [0.0f64; 1];
        assert_eq!((api.fmi2GetReal)(null_mut(), pd.tau.as_ptr(), 1, y.as_mut_ptr()), fmi2Error);
        assert_eq!((api.fmi2Terminate)(null_mut()), fmi2Error);
        assert_eq!((api.fmi2Reset)(null_mut()), fmi2Error);
        (api.fmi2FreeInstance)(null_mut());
    }
}

#[test]
fn do_step_at_a_wrong_communication_point() {
    let (_f, inst) = in_step_mode("a");
    assert_ok_or_warning(inst.do_step(0.0, 0.1), &inst, "first step");
    assert_refused(inst.do_step(0.3, 0.1), &inst, "doStep(0.3) at time 0.1", &["fmi2DoStep"]);
    let (_f, inst) = in_step_mode("b");
    assert_refused(inst.do_step(-0.1, 0.1), &inst, "doStep(-0.1) at time 0", &["fmi2DoStep"]);
}

#[test]
fn non_positive_or_non_finite_step_size() {
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let (_f, inst) = in_step_mode("a");
        assert_refused(inst.do_step(0.0, h), &inst, &format!("doStep(0, {h})"), &["fmi2DoStep"]);
    }
    let (_f, inst) = in_step_mode("b");
    assert_refused(inst.do_step(f64::NAN, 1e-3), &inst, "doStep(NaN, 1e-3)", &["fmi2DoStep"]);
}

#[test]
fn communication_points_compared_with_a_relative_tolerance() {
    // fmpy computes t_k = k * h and sends h = 0.10000000000000003 (fmpy's rounding); the FMU accumulates its own time.
    let (_f, inst) = in_step_mode("a");
    let h = 0.10000000000000003;
    for k in 0..100 {
        let t = k as f64 * 0.1;
        assert_ok_or_warning(inst.do_step(t, h), &inst, &format!("doStep({t}, {h})"));
    }
    let mut t = 0.0;
    assert_ok(inst.get_real_status(fmi2LastSuccessfulTime, &mut t), &inst, "fmi2GetRealStatus");
    assert!((t - 10.0).abs() < 1e-9, "last successful time {t}");
    // Accumulated time (t += h) as another master would send it.
    let (_f, inst) = in_step_mode("b");
    let mut t = 0.0;
    for _ in 0..1000 {
        assert_ok_or_warning(inst.do_step(t, 0.001), &inst, "doStep(accumulated t, 0.001)");
        t += 0.001;
    }
}

#[test]
fn stepping_past_the_stop_time() {
    let fmu = pd();
    let inst = instantiate(&fmu, "stop");
    assert_ok(inst.initialize(0.0, Some(1.0)), &inst, "initialize with stopTime 1");
    for k in 0..10 {
        // Ends at 1.0 up to rounding: within the relative tolerance.
        assert_ok_or_warning(inst.do_step(k as f64 * 0.1, 0.1), &inst, &format!("step {k}"));
    }
    assert_refused(inst.do_step(1.0, 0.1), &inst, "doStep beyond stopTime", &["fmi2DoStep"]);
}

#[test]
fn last_successful_time() {
    let (_f, inst) = in_step_mode("a");
    let mut t = -1.0;
    assert_ok(inst.get_real_status(fmi2LastSuccessfulTime, &mut t), &inst, "before any step");
    assert_eq!(t, 0.0);
    for k in 0..3 {
        assert_ok_or_warning(inst.do_step(k as f64 * 0.25, 0.25), &inst, "step");
    }
    assert_ok(inst.get_real_status(fmi2LastSuccessfulTime, &mut t), &inst, "after 3 steps");
    assert!((t - 0.75).abs() < 1e-12, "{t}");
    // fmi2GetRealStatus is not allowed in Instantiated.
    let (_f, fresh) = fresh("b");
    assert_refused(
        fresh.get_real_status(fmi2LastSuccessfulTime, &mut t),
        &fresh,
        "fmi2GetRealStatus in Instantiated",
        &["fmi2GetRealStatus"],
    );
}

#[test]
fn cancel_step_without_a_pending_step_is_an_error() {
    let (_f, inst) = in_step_mode("a");
    assert_refused(inst.cancel_step(), &inst, "fmi2CancelStep in StepComplete", &["fmi2CancelStep"]);
}

#[test]
fn unsupported_derivatives_answer_error_with_a_message() {
    let (f, inst) = in_step_mode("a");
    let pd = Pd::new(&f);
    let mut dv = [0.0];
    assert!(!f.md.flag("providesDirectionalDerivative"));
    assert_refused(
        inst.get_directional_derivative(&pd.tau[..1], &pd.q[..1], &[1.0], &mut dv),
        &inst,
        "fmi2GetDirectionalDerivative",
        &["fmi2GetDirectionalDerivative"],
    );
    let (f, inst) = in_step_mode("b");
    let pd = Pd::new(&f);
    assert_refused(
        inst.set_real_input_derivatives(&pd.q[..1], &[1], &[1.0]),
        &inst,
        "fmi2SetRealInputDerivatives",
        &["fmi2SetRealInputDerivatives"],
    );
    let (f, inst) = in_step_mode("c");
    let pd = Pd::new(&f);
    assert_refused(
        inst.get_real_output_derivatives(&pd.tau[..1], &[1], &mut dv),
        &inst,
        "fmi2GetRealOutputDerivatives",
        &["fmi2GetRealOutputDerivatives"],
    );
}

#[test]
fn model_exchange_functions_refused() {
    let (f, inst) = in_step_mode("a");
    if !f.api.missing_model_exchange.is_empty() {
        return; // reported by exports_every_function_of_the_header
    }
    // Resolve one Model Exchange function directly and check it refuses politely.
    let p = f.api.symbol("fmi2SetTime").expect("fmi2SetTime");
    let set_time: fmi2SetTimeTYPE = unsafe { std::mem::transmute(p) };
    let s = unsafe { set_time(inst.raw(), 0.5) };
    assert_refused(s, &inst, "fmi2SetTime on a Co-Simulation instance", &["fmi2SetTime"]);
}

// ---------------------------------------------------------------------------------------------
// Instantiation.

fn refused_instantiation(cfg: importer::InstanceConfig, what: &str, needles: &[&str]) {
    let fmu = pd();
    match fmu.instantiate_with(&cfg) {
        Ok(_) => panic!("{what}: fmi2Instantiate returned an instance"),
        Err(e) => {
            if cfg.null_logger || cfg.null_callbacks {
                return; // nothing to log to
            }
            let found = e.log.find(Some(fmi2Error), needles);
            assert!(
                !found.is_empty(),
                "{what}: refused, but no error message contains {needles:?}; log:\n{}",
                e.log.dump()
            );
        }
    }
}

#[test]
fn instantiate_with_an_unknown_guid() {
    let fmu = pd();
    let mut cfg = fmu.config("g");
    cfg.guid = Some("{00000000-0000-0000-0000-000000000000}".into());
    refused_instantiation(cfg, "unknown GUID", &["{00000000-0000-0000-0000-000000000000}"]);
    let mut cfg = fmu.config("g");
    cfg.guid = None;
    refused_instantiation(cfg, "null GUID", &["guid"]);
}

#[test]
fn instantiate_as_model_exchange() {
    let fmu = pd();
    let mut cfg = fmu.config("me");
    cfg.fmu_type = fmi2ModelExchange;
    refused_instantiation(cfg, "fmuType = fmi2ModelExchange", &["modelexchange"]);
}

#[test]
fn instantiate_without_a_resource_location() {
    let fmu = pd();
    let mut cfg = fmu.config("r");
    cfg.resource_location = None;
    refused_instantiation(cfg, "null resource location", &["resource"]);
    let mut cfg = fmu.config("r");
    cfg.resource_location = Some(String::new());
    refused_instantiation(cfg, "empty resource location", &["resource"]);
}

#[test]
fn instantiate_without_callbacks_or_logger() {
    let fmu = pd();
    let mut cfg = fmu.config("cb");
    cfg.null_callbacks = true;
    refused_instantiation(cfg, "null callback functions", &[]);
    // A null logger: refused, or accepted and then silent — never a crash.
    let mut cfg = fmu.config("cb");
    cfg.null_logger = true;
    if let Ok(inst) = fmu.instantiate_with(&cfg) {
        assert_eq!(inst.do_step(0.0, 1e-3), fmi2Error, "an error with nowhere to log it");
        assert_eq!(inst.initialize(0.0, None), fmi2Error);
        assert_eq!(inst.reset(), fmi2OK);
    }
}

#[test]
fn instantiate_with_a_null_or_empty_name() {
    let fmu = pd();
    let cfg = fmu.config("x");
    let guid = std::ffi::CString::new(fmu.md.guid()).unwrap();
    let res = std::ffi::CString::new(fmu.resource_uri()).unwrap();
    let log = importer::LogBuffer::new();
    let cb = fmi2CallbackFunctions {
        logger: Some(importer::log::importer_logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: &log as *const _ as *mut _,
    };
    let c = unsafe { (fmu.api.fmi2Instantiate)(null(), fmi2CoSimulation, guid.as_ptr(), res.as_ptr(), &cb, 0, 1) };
    assert!(c.is_null(), "a null instance name must be refused; log:\n{}", log.dump());
    drop(cfg);
}

// ---------------------------------------------------------------------------------------------
// Logging control.

#[test]
fn set_debug_logging_categories() {
    let (_f, inst) = in_step_mode("a");
    assert_ok(inst.set_debug_logging(true, &["logEvents", "logStatusWarning"]), &inst, "declared categories");
    assert_ok(inst.set_debug_logging(false, &[]), &inst, "no categories, off");
    let (_f, inst) = in_step_mode("b");
    assert_refused(
        inst.set_debug_logging(true, &["logNoSuchCategory"]),
        &inst,
        "unknown category",
        &["logNoSuchCategory"],
    );
}

#[test]
fn debug_logging_with_no_categories_enables_all() {
    let fmu = pd();
    let pd = Pd::new(&fmu);
    let mut cfg = fmu.config("quiet");
    cfg.logging_on = false;
    let inst = fmu.instantiate_with(&cfg).unwrap();
    assert_ok(inst.set_real(&pd.tau_max[..1], &[1.0]), &inst, "tau_max[1]");
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    let mut k = 0;
    let mut episode = |q_ref: f64| {
        for _ in 0..5 {
            assert_ok_or_warning(inst.set_real(&pd.q_ref[..1], &[q_ref]), &inst, "q_ref[1]");
            assert_ok_or_warning(inst.do_step(k as f64 * 1e-3, 1e-3), &inst, "step");
            k += 1;
        }
    };
    episode(0.1); // 900 * 0.1 > 1: saturated
    episode(0.0);
    let n = inst.log().records().iter().filter(|r| r.status != fmi2Error).count();
    assert_eq!(n, 0, "logging off, yet messages arrived:\n{}", inst.log().dump());
    assert_ok(inst.set_debug_logging(true, &[]), &inst, "fmi2SetDebugLogging(on, no categories)");
    episode(0.1);
    let w = inst.log().records().iter().filter(|r| r.status == fmi2Warning).count();
    assert_eq!(w, 1, "all categories on: the saturation episode should log one warning:\n{}", inst.log().dump());
    // Switching everything off again silences it.
    episode(0.0);
    assert_ok(inst.set_debug_logging(false, &[]), &inst, "fmi2SetDebugLogging(off, no categories)");
    episode(0.1);
    let w2 = inst.log().records().iter().filter(|r| r.status == fmi2Warning).count();
    assert_eq!(w2, 1, "logging off again, yet a new warning arrived:\n{}", inst.log().dump());
    // Every category used is declared in the modelDescription.
    for r in inst.log().records() {
        assert!(fmu.md.has_log_category(&r.category), "undeclared category {}", r.category);
    }
}

#[test]
fn only_the_named_category_is_enabled() {
    let fmu = pd();
    let pd = Pd::new(&fmu);
    let mut cfg = fmu.config("cat");
    cfg.logging_on = false;
    let inst = fmu.instantiate_with(&cfg).unwrap();
    assert_ok(inst.set_real(&pd.tau_max[..1], &[1.0]), &inst, "tau_max[1]");
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    assert_ok(inst.set_debug_logging(true, &["logStatusWarning"]), &inst, "enable logStatusWarning");
    assert_ok_or_warning(inst.set_real(&pd.q_ref[..1], &[0.1]), &inst, "q_ref[1]");
    assert_ok_or_warning(inst.do_step(0.0, 1e-3), &inst, "step");
    let w = inst.log().records().iter().filter(|r| r.status == fmi2Warning).count();
    assert_eq!(w, 1, "{}", inst.log().dump());
}

#[test]
fn errors_are_logged_even_with_logging_off() {
    let fmu = pd();
    let mut cfg = fmu.config("quiet");
    cfg.logging_on = false;
    let inst = fmu.instantiate_with(&cfg).unwrap();
    assert_refused(inst.do_step(0.0, 1e-3), &inst, "doStep in Instantiated, logging off", &["fmi2DoStep"]);
}

#[test]
fn only_restricted_calls_after_an_error() {
    let (f, inst) = in_step_mode("a");
    let pd = Pd::new(&f);
    assert_eq!(inst.do_step(7.0, 1e-3), fmi2Error);
    // Getters are still allowed in the Error state ...
    let _ = read_tau(&inst, &pd);
    // ... setters and stepping are not.
    assert_eq!(inst.set_real(&pd.q[..1], &[0.0]), fmi2Error);
    assert_eq!(inst.do_step(0.0, 1e-3), fmi2Error);
    // fmi2Reset leaves the Error state.
    assert_ok(inst.reset(), &inst, "fmi2Reset in Error");
    assert_ok(inst.initialize(0.0, None), &inst, "initialize after reset");
    assert_ok_or_warning(inst.do_step(0.0, 1e-3), &inst, "step after reset");
}

#[test]
fn percent_signs_in_names_reach_the_log_verbatim() {
    let fmu = pd();
    let inst = fmu.instantiate("100%s%d%n").unwrap();
    assert_eq!(inst.do_step(0.0, 1e-3), fmi2Error);
    let r = inst.log().records();
    assert!(r.iter().all(|r| r.instance == "100%s%d%n"), "{}", inst.log().dump());
}
