//! Panic containment through the C ABI: a model that panics must turn into fmi2Fatal with a log
//! message, leave the instance Fatal (every later call refused, none crashing), and be freeable.
//! (The packaged FMUs contain no panicking model, so this is tested here with a test-only model.)

use super::*;
use crate::logger::Logger;
use crate::model_info::tables::pd_baseline;
use crate::models::Model;
use crate::values::Values;
use std::ffi::{c_char, CStr, CString};
use std::sync::Mutex;

static LOG: Mutex<Vec<(fmi2Status, String)>> = Mutex::new(Vec::new());
/// Held by the tests that free instances: no other test of this module may allocate an instance at
/// a freed address while a test checks that the address is refused.
static SERIAL: Mutex<()> = Mutex::new(());

// The logger is declared variadic; the runtime passes no varargs (the message is the format, with
// every % doubled), so a non-variadic receiver of the fixed arguments is called correctly.
extern "C" fn record(
    _: fmi2ComponentEnvironment,
    _: fmi2String,
    status: fmi2Status,
    _: fmi2String,
    message: *const c_char,
) {
    let text = unsafe { CStr::from_ptr(message) }.to_string_lossy().into_owned();
    LOG.lock().unwrap().push((status, text));
}

struct Panics;
impl Model for Panics {
    fn evaluate(&mut self, _: &mut Values, _: &Logger) -> fmi2Status {
        fmi2OK
    }
    fn do_step(&mut self, _: &mut Values, _: f64, _: f64, _: &Logger) -> Result<fmi2Status, String> {
        panic!("injected fault")
    }
    fn reset(&mut self) {}
    fn save_state(&self, _: &mut Vec<u8>) {}
    fn restore_state(&mut self, _: &Values, _: &[u8], _: &Logger) -> Result<(), String> {
        Ok(())
    }
}

#[test]
fn a_panic_becomes_fmi2fatal_and_the_instance_refuses_everything_after() {
    let _serial = SERIAL.lock().unwrap();
    let callback: fmi2CallbackLogger = unsafe { std::mem::transmute(record as *const ()) };
    let logger =
        Logger::new(callback, std::ptr::null_mut(), CString::new("p").unwrap(), true, pd_baseline::INFO.log_categories);
    let inst = Box::new(crate::instance::Instance::new(&pd_baseline::INFO, logger, Box::new(Panics)));
    let c = register_instance(inst).unwrap();
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        let hook = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {})); // keep the expected panic out of the test output
        let status = fmi2DoStep(c, 0.0, 0.001, 1);
        std::panic::set_hook(hook);
        assert_eq!(status, fmi2Fatal);
        {
            let log = LOG.lock().unwrap();
            let fatal = log.iter().find(|(s, _)| *s == fmi2Fatal).expect("a fatal message is logged");
            assert!(fatal.1.contains("fmi2DoStep") && fatal.1.contains("injected fault"), "{}", fatal.1);
        }
        let vr = [pd_baseline::VARIABLES[0].vr];
        let mut x = [0.0];
        assert_eq!(fmi2GetReal(c, vr.as_ptr(), 1, x.as_mut_ptr()), fmi2Error);
        assert_eq!(fmi2DoStep(c, 0.0, 0.001, 1), fmi2Error);
        assert_eq!(fmi2Reset(c), fmi2Error);
        assert_eq!(fmi2Terminate(c), fmi2Error);
        assert!(LOG
            .lock()
            .unwrap()
            .iter()
            .any(|(_, m)| m.contains("not allowed after the instance returned fmi2Fatal")));
        fmi2FreeInstance(c);
    }
}

#[test]
fn null_and_foreign_pointers_are_refused_without_crashing() {
    unsafe {
        assert_eq!(fmi2DoStep(std::ptr::null_mut(), 0.0, 0.1, 1), fmi2Error);
        let mut not_an_instance = [0u64; 64];
        assert_eq!(fmi2Terminate(not_an_instance.as_mut_ptr() as fmi2Component), fmi2Error);
        fmi2FreeInstance(std::ptr::null_mut());
        let functions = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        assert!(fmi2Instantiate(
            std::ptr::null(),
            fmi2CoSimulation,
            std::ptr::null(),
            std::ptr::null(),
            &functions,
            0,
            0
        )
        .is_null());
        assert!(fmi2Instantiate(
            c"x".as_ptr(),
            fmi2CoSimulation,
            c"x".as_ptr(),
            c"file:///tmp".as_ptr(),
            std::ptr::null(),
            0,
            0
        )
        .is_null());
    }
}

#[test]
fn resource_uris_are_decoded() {
    use super::common::resource_dir_from_uri;
    assert_eq!(resource_dir_from_uri("file:///a/b%20c/res").unwrap(), std::path::PathBuf::from("/a/b c/res"));
    assert_eq!(resource_dir_from_uri("file:/a/b").unwrap(), std::path::PathBuf::from("/a/b"));
    assert_eq!(resource_dir_from_uri("file://localhost/a").unwrap(), std::path::PathBuf::from("/a"));
    assert!(resource_dir_from_uri("http://x/a").is_err());
    assert!(resource_dir_from_uri("file:///a%zz").is_err());
    assert!(resource_dir_from_uri("file://relative").is_err());
    assert!(resource_dir_from_uri("file:relative").is_err());
}

fn logged(needle: &str) -> bool {
    LOG.lock().unwrap().iter().any(|(s, m)| *s == fmi2Error && m.contains(needle))
}

/// Freed instances and FMU states, double frees and foreign FMU states are refused by the registry
/// of live objects, without the pointer being dereferenced.
#[test]
fn freed_and_foreign_pointers_are_refused() {
    let _serial = SERIAL.lock().unwrap();
    let callback: fmi2CallbackLogger = unsafe { std::mem::transmute(record as *const ()) };
    let functions = fmi2CallbackFunctions {
        logger: callback,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let guid = CString::new(pd_baseline::INFO.guid).unwrap();
    unsafe {
        let c =
            fmi2Instantiate(c"r".as_ptr(), fmi2CoSimulation, guid.as_ptr(), c"file:///tmp".as_ptr(), &functions, 0, 0);
        assert!(!c.is_null());
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut s), fmi2OK);
        let stale = s;
        assert_eq!(fmi2FreeFMUstate(c, &mut s), fmi2OK);
        assert!(s.is_null());
        assert_eq!(fmi2SetFMUstate(c, stale), fmi2Error, "a freed FMU state");
        let mut again = stale;
        assert_eq!(fmi2FreeFMUstate(c, &mut again), fmi2Error, "an FMU state freed twice");
        let mut foreign = [0u64; 8];
        assert_eq!(fmi2SetFMUstate(c, foreign.as_mut_ptr() as fmi2FMUstate), fmi2Error, "a foreign FMU state");
        assert!(logged("FMUstate was not created by this FMU (or was already freed)"));
        assert_eq!(fmi2Reset(c), fmi2OK, "the instance itself stays usable");
        fmi2FreeInstance(c);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2Error, "use after free");
        assert_eq!(fmi2DoStep(c, 0.0, 0.001, 1), fmi2Error, "use after free");
        fmi2FreeInstance(c); // a double free: refused without touching the memory
        assert_eq!(fmi2Terminate(c), fmi2Error);
    }
}
