//! Life cycle: version, instantiation, experiment set-up, initialization, termination, reset,
//! debug logging.

use super::{call, free_instance, instance, register_instance, slice};
use crate::instance::Instance;
use crate::log;
use crate::logger::{Category, Logger};
use crate::model_info::{tables, ModelInfo};
use crate::models::{factory, Instantiation};
use crate::state::{self, State};
use crate::types::*;
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `file:///a/b%20c` → `/a/b c` (RFC 8089; also `file://localhost/a` and the `file:/a` form some
/// tools write).
pub fn resource_dir_from_uri(uri: &str) -> Result<PathBuf, String> {
    let url = url::Url::parse(uri).map_err(|e| format!("fmuResourceLocation \"{uri}\" is not a URI ({e})"))?;
    if url.scheme() != "file" {
        return Err(format!("fmuResourceLocation \"{uri}\" is not a file: URI"));
    }
    // `file:relative` would parse as /relative: a relative path cannot name the resources.
    if !uri.get("file:".len()..).is_some_and(|rest| rest.starts_with('/')) {
        return Err(format!("fmuResourceLocation \"{uri}\" is not an absolute file: URI"));
    }
    // url keeps a malformed %-escape as it is; taking it literally would name another folder.
    let path = url.path();
    if let Some(i) = path.bytes().enumerate().position(|(i, b)| {
        b == b'%' && !path.get(i + 1..i + 3).is_some_and(|h| h.bytes().all(|c| c.is_ascii_hexdigit()))
    }) {
        return Err(format!("fmuResourceLocation \"{uri}\" has a malformed %-escape at byte {i} of its path"));
    }
    url.to_file_path().map_err(|()| {
        format!(
            "fmuResourceLocation \"{uri}\" is not an absolute file: URI of this machine (host: {:?})",
            url.host_str()
        )
    })
}

/// # Safety
/// A non-null `p` points to a NUL-terminated string that lives for `'a`.
unsafe fn text<'a>(p: fmi2String) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        // SAFETY: non-null and NUL-terminated (this function's contract).
        unsafe { CStr::from_ptr(p) }.to_str().ok()
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `functions` is NULL or points to the importer's callback struct (fmi2Instantiate's
        // contract); the strings below are NULL or NUL-terminated (same).
        let Some(functions) = (unsafe { functions.as_ref() }) else {
            return std::ptr::null_mut(); // no logger to report to
        };
        if functions.logger.is_none() {
            return std::ptr::null_mut(); // FMI 2.0 §2.1.5: the logger is mandatory, and without it no error could be reported
        }
        // SAFETY: see above.
        let name = unsafe { text(instanceName) }.unwrap_or("");
        // A logger for messages about a failed instantiation (all categories of any model).
        let report = Logger::new(
            functions.logger,
            functions.componentEnvironment,
            CString::new(name).unwrap_or_default(),
            true,
            &[],
        );
        let fail = |message: String| {
            log!(report, Category::Error, "fmi2Instantiate: {message}");
            std::ptr::null_mut()
        };
        if instanceName.is_null() || name.is_empty() {
            return fail("instanceName must be a non-empty string".into());
        }
        if fmuType != fmi2CoSimulation {
            return fail(format!(
                "fmuType = {fmuType} ({}) is not supported: this FMU implements Co-Simulation only",
                if fmuType == fmi2ModelExchange { "fmi2ModelExchange" } else { "unknown" }
            ));
        }
        // SAFETY: see above.
        let Some(guid) = (unsafe { text(fmuGUID) }) else {
            return fail("fmuGUID is NULL".into());
        };
        let Some(info) = ModelInfo::by_guid(guid) else {
            let known: Vec<String> = tables::MODELS.iter().map(|m| format!("{} {}", m.identifier, m.guid)).collect();
            return fail(format!("unknown fmuGUID \"{guid}\"; this library holds: {}", known.join(", ")));
        };
        // SAFETY: see above.
        let resource_dir = match unsafe { text(fmuResourceLocation) } {
            None | Some("") => {
                return fail(format!(
                    "fmuResourceLocation is missing; {} needs the URI of its resources/ folder",
                    info.identifier
                ))
            }
            Some(uri) => match resource_dir_from_uri(uri) {
                Ok(dir) => dir,
                Err(e) => return fail(e),
            },
        };
        let Some(factory) = factory(info) else {
            return fail(format!("{} has no adapter in this library", info.identifier));
        };
        let logger = Logger::new(
            functions.logger,
            functions.componentEnvironment,
            CString::new(name).unwrap_or_default(),
            loggingOn != fmi2False,
            info.log_categories,
        );
        let start = match crate::start_values::read(info, &resource_dir) {
            Ok(s) => s,
            Err(e) => return fail(format!("{}: {e}", info.identifier)),
        };
        let model = match (factory.create)(&Instantiation { resource_dir }) {
            Ok(m) => m,
            Err(e) => return fail(format!("{}: {e}", info.identifier)),
        };
        let inst = Box::new(Instance::with_start(info, logger, model, start));
        log!(inst.logger, Category::Events, "fmi2Instantiate: {} ({}) instantiated", info.identifier, info.guid);
        register_instance(inst).unwrap_or_else(fail)
    }));
    result.unwrap_or(std::ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: no other call on this instance runs during fmi2FreeInstance (FMI 2.0).
        // A pointer that is not live (NULL, foreign, freed before) is left alone: there is nothing
        // to free and no logger to report to.
        let Some(inst) = (unsafe { instance(c) }) else { return };
        if !state::FREE_INSTANCE.contains(inst.state) && inst.state != State::Fatal {
            log!(inst.logger, Category::Error, "fmi2FreeInstance: not allowed in state {}", inst.state.name());
            return;
        }
        // Freed even after fmi2Fatal: nothing else can be done with it, and leaking helps no one.
        // SAFETY: `inst` is not used after this point; no other call runs on the instance.
        unsafe { free_instance(c) };
    }));
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY (this and every `call` below): no other call on this instance runs at the same time.
    unsafe {
        call(c, "fmi2SetDebugLogging", state::SET_DEBUG_LOGGING, |inst| {
            // SAFETY: `categories` holds nCategories strings (fmi2SetDebugLogging's contract).
            let ptrs = slice(categories, nCategories, "categories")?;
            let mut names: [&str; 16] = [""; 16];
            if ptrs.len() > names.len() {
                return Err(format!("{} categories given; at most {} are declared", ptrs.len(), names.len()));
            }
            for (k, &p) in ptrs.iter().enumerate() {
                // SAFETY: each category is NULL or NUL-terminated (same contract).
                names[k] = text(p).ok_or_else(|| format!("categories[{k}] is NULL or not UTF-8"))?;
            }
            inst.logger.set_debug_logging(loggingOn != fmi2False, &names[..ptrs.len()])?;
            Ok(fmi2OK)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    // SAFETY: see fmi2SetDebugLogging.
    unsafe {
        call(c, "fmi2SetupExperiment", state::SETUP_EXPERIMENT, |inst| {
            if toleranceDefined != fmi2False && !(tolerance.is_finite() && tolerance > 0.0) {
                return Err(format!("tolerance = {tolerance} must be finite and > 0"));
            }
            inst.setup_experiment(startTime, (stopTimeDefined != fmi2False).then_some(stopTime))?;
            log!(inst.logger, Category::Events, "fmi2SetupExperiment: start {startTime}, stop {:?}", inst.stop_time);
            Ok(fmi2OK)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: see fmi2SetDebugLogging.
    unsafe {
        call(c, "fmi2EnterInitializationMode", state::ENTER_INITIALIZATION_MODE, |inst| {
            inst.enter_initialization()?;
            log!(inst.logger, Category::Events, "fmi2EnterInitializationMode: t = {}", inst.time);
            Ok(fmi2OK)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: see fmi2SetDebugLogging.
    unsafe {
        call(c, "fmi2ExitInitializationMode", state::EXIT_INITIALIZATION_MODE, |inst| {
            let status = inst.exit_initialization()?;
            log!(inst.logger, Category::Events, "fmi2ExitInitializationMode: stepping from t = {}", inst.time);
            Ok(status)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    // SAFETY: see fmi2SetDebugLogging.
    unsafe {
        call(c, "fmi2Terminate", state::TERMINATE, |inst| {
            inst.state = State::Terminated;
            log!(inst.logger, Category::Events, "fmi2Terminate: at t = {}", inst.time);
            Ok(fmi2OK)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    // SAFETY: see fmi2SetDebugLogging.
    unsafe {
        call(c, "fmi2Reset", state::RESET, |inst| {
            inst.reset();
            log!(inst.logger, Category::Events, "fmi2Reset: every variable back at its start value, t = 0");
            Ok(fmi2OK)
        })
    }
}
