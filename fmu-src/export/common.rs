//! Life cycle: version, instantiation, experiment set-up, initialization, termination, reset,
//! debug logging.

use super::{call, instance, slice};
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

/// `file:///a/b%20c` → `/a/b c` (RFC 8089; also the `file:/a` form some tools write).
pub fn resource_dir_from_uri(uri: &str) -> Result<PathBuf, String> {
    let rest = uri
        .strip_prefix("file://")
        .map(|r| r.strip_prefix("localhost").unwrap_or(r))
        .or_else(|| uri.strip_prefix("file:"))
        .ok_or_else(|| format!("fmuResourceLocation \"{uri}\" is not a file: URI"))?;
    if !rest.starts_with('/') {
        return Err(format!("fmuResourceLocation \"{uri}\" is not an absolute file: URI"));
    }
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes.get(i + 1..i + 3).and_then(|h| std::str::from_utf8(h).ok());
            let byte = hex
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("fmuResourceLocation \"{uri}\" has a malformed %-escape at byte {i}"))?;
            out.push(byte);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    let path =
        String::from_utf8(out).map_err(|_| format!("fmuResourceLocation \"{uri}\" is not UTF-8 after decoding"))?;
    Ok(PathBuf::from(path))
}

unsafe fn text<'a>(p: fmi2String) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        CStr::from_ptr(p).to_str().ok()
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
        let Some(functions) = functions.as_ref() else {
            return std::ptr::null_mut(); // no logger to report to
        };
        if functions.logger.is_none() {
            return std::ptr::null_mut(); // FMI 2.0 §2.1.5: the logger is mandatory, and without it no error could be reported
        }
        let name = text(instanceName).unwrap_or("");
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
        let Some(guid) = text(fmuGUID) else {
            return fail("fmuGUID is NULL".into());
        };
        let Some(info) = ModelInfo::by_guid(guid) else {
            let known: Vec<String> = tables::MODELS.iter().map(|m| format!("{} {}", m.identifier, m.guid)).collect();
            return fail(format!("unknown fmuGUID \"{guid}\"; this library holds: {}", known.join(", ")));
        };
        let resource_dir = match text(fmuResourceLocation) {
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
        let model = match (factory.create)(&Instantiation { resource_dir }) {
            Ok(m) => m,
            Err(e) => return fail(format!("{}: {e}", info.identifier)),
        };
        let inst = Box::new(Instance::new(info, logger, model));
        log!(inst.logger, Category::Events, "fmi2Instantiate: {} ({}) instantiated", info.identifier, info.guid);
        Box::into_raw(inst) as fmi2Component
    }));
    result.unwrap_or(std::ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        if let Some(inst) = instance(c) {
            if !state::FREE_INSTANCE.contains(inst.state) && inst.state != State::Fatal {
                log!(inst.logger, Category::Error, "fmi2FreeInstance: not allowed in state {}", inst.state.name());
                return;
            }
            // Freed even after fmi2Fatal: nothing else can be done with it, and leaking helps no one.
            inst.magic = 0;
            drop(Box::from_raw(c as *mut Instance));
        }
    }));
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    call(c, "fmi2SetDebugLogging", state::SET_DEBUG_LOGGING, |inst| {
        let ptrs = slice(categories, nCategories, "categories")?;
        let mut names: [&str; 16] = [""; 16];
        if ptrs.len() > names.len() {
            return Err(format!("{} categories given; at most {} are declared", ptrs.len(), names.len()));
        }
        for (k, &p) in ptrs.iter().enumerate() {
            names[k] = text(p).ok_or_else(|| format!("categories[{k}] is NULL or not UTF-8"))?;
        }
        inst.logger.set_debug_logging(loggingOn != fmi2False, &names[..ptrs.len()])?;
        Ok(fmi2OK)
    })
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
    call(c, "fmi2SetupExperiment", state::SETUP_EXPERIMENT, |inst| {
        if toleranceDefined != fmi2False && !(tolerance.is_finite() && tolerance > 0.0) {
            return Err(format!("tolerance = {tolerance} must be finite and > 0"));
        }
        inst.setup_experiment(startTime, (stopTimeDefined != fmi2False).then_some(stopTime))?;
        log!(inst.logger, Category::Events, "fmi2SetupExperiment: start {startTime}, stop {:?}", inst.stop_time);
        Ok(fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2EnterInitializationMode", state::ENTER_INITIALIZATION_MODE, |inst| {
        inst.model.enter_initialization(&mut inst.values, &inst.logger)?;
        inst.state = State::InitializationMode;
        inst.dirty = true;
        log!(inst.logger, Category::Events, "fmi2EnterInitializationMode: t = {}", inst.time);
        Ok(fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2ExitInitializationMode", state::EXIT_INITIALIZATION_MODE, |inst| {
        let status = inst.exit_initialization()?;
        log!(inst.logger, Category::Events, "fmi2ExitInitializationMode: stepping from t = {}", inst.time);
        Ok(status)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2Terminate", state::TERMINATE, |inst| {
        inst.state = State::Terminated;
        log!(inst.logger, Category::Events, "fmi2Terminate: at t = {}", inst.time);
        Ok(fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2Reset", state::RESET, |inst| {
        inst.reset();
        log!(inst.logger, Category::Events, "fmi2Reset: every variable back at its start value, t = 0");
        Ok(fmi2OK)
    })
}
