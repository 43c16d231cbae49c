//! Co-Simulation functions: stepping, status queries, and the capabilities this FMU declares
//! false (input/output derivatives, directional derivatives, asynchronous steps).

use super::{call, non_null};
use crate::log;
use crate::logger::Category;
use crate::state;
use crate::types::*;

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: no other call on this instance runs at the same time (the importer's contract).
    unsafe {
        call(c, "fmi2DoStep", state::DO_STEP, |inst| inst.do_step(currentCommunicationPoint, communicationStepSize))
    }
}

/// Never allowed: fmi2DoStep is synchronous, so no step is ever in progress.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // SAFETY: no other call on this instance runs at the same time (the importer's contract).
    unsafe { call(c, "fmi2CancelStep", state::CANCEL_STEP, |_| Ok(fmi2OK)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: no other call on this instance runs at the same time (the importer's contract).
    unsafe {
        call(c, "fmi2SetRealInputDerivatives", state::SET_REAL_INPUT_DERIVATIVES, |_| {
            Err("not supported: canInterpolateInputs is false".into())
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: no other call on this instance runs at the same time (the importer's contract).
    unsafe {
        call(c, "fmi2GetRealOutputDerivatives", state::GET_REAL_OUTPUT_DERIVATIVES, |_| {
            Err("not supported: maxOutputDerivativeOrder is 0".into())
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: no other call on this instance runs at the same time (the importer's contract).
    unsafe {
        call(c, "fmi2GetDirectionalDerivative", state::DIRECTIONAL_DERIVATIVE, |_| {
            Err("not supported: providesDirectionalDerivative is false".into())
        })
    }
}

/// A status this FMU cannot give is answered with fmi2Discard (FMI 2.0 §4.2.3).
macro_rules! discard {
    ($inst:expr, $func:literal, $what:expr) => {{
        log!($inst.logger, Category::Discard, concat!($func, ": {}"), $what);
        Ok(fmi2Discard)
    }};
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    // SAFETY: no other call on this instance runs at the same time (the importer's contract).
    unsafe {
        call(c, "fmi2GetStatus", state::GET_STATUS, |inst| {
            // SAFETY: value is NULL or points to a writable status (the contract of fmi2Get*Status).
            non_null(value, "value")?;
            discard!(
                inst,
                "fmi2GetStatus",
                format_args!("status kind {s} is not available: fmi2DoStep is synchronous and never pending")
            )
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    // SAFETY: no other call on this instance runs at the same time (the importer's contract).
    unsafe {
        call(c, "fmi2GetRealStatus", state::GET_STATUS, |inst| {
            // SAFETY: value is NULL or points to a writable status (the contract of fmi2Get*Status).
            let value = non_null(value, "value")?;
            if s == fmi2LastSuccessfulTime {
                *value = inst.last_successful_time;
                Ok(fmi2OK)
            } else {
                discard!(
                    inst,
                    "fmi2GetRealStatus",
                    format_args!(
                        "status kind {s} is not a Real status; use fmi2LastSuccessfulTime ({fmi2LastSuccessfulTime})"
                    )
                )
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: no other call on this instance runs at the same time (the importer's contract).
    unsafe {
        call(c, "fmi2GetIntegerStatus", state::GET_STATUS, |inst| {
            // SAFETY: value is NULL or points to a writable status (the contract of fmi2Get*Status).
            non_null(value, "value")?;
            discard!(inst, "fmi2GetIntegerStatus", format_args!("status kind {s}: FMI 2.0 defines no Integer status"))
        })
    }
}

/// fmi2Terminated: this FMU never asks the master to end the simulation.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: no other call on this instance runs at the same time (the importer's contract).
    unsafe {
        call(c, "fmi2GetBooleanStatus", state::GET_STATUS, |inst| {
            // SAFETY: value is NULL or points to a writable status (the contract of fmi2Get*Status).
            let value = non_null(value, "value")?;
            if s == fmi2Terminated {
                *value = fmi2False;
                Ok(fmi2OK)
            } else {
                discard!(
                    inst,
                    "fmi2GetBooleanStatus",
                    format_args!("status kind {s} is not a Boolean status; use fmi2Terminated ({fmi2Terminated})")
                )
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: no other call on this instance runs at the same time (the importer's contract).
    unsafe {
        call(c, "fmi2GetStringStatus", state::GET_STATUS, |inst| {
            // SAFETY: value is NULL or points to a writable status (the contract of fmi2Get*Status).
            non_null(value, "value")?;
            discard!(
                inst,
                "fmi2GetStringStatus",
                format_args!("status kind {s} is not available: no asynchronous step is ever pending")
            )
        })
    }
}
