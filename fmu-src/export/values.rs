//! fmi2Get*/fmi2Set* for Real, Integer, Boolean and String variables.

use super::{call, slice, slice_mut};
use crate::model_info::VarType;
use crate::state;
use crate::types::*;
use std::ffi::{CStr, CString};

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: no other call on this instance runs at the same time (the importer's contract).
    unsafe {
        call(c, "fmi2GetReal", state::GET_VALUES, |inst| {
            // SAFETY: vr and value hold nvr elements (the contract of fmi2Get*).
            let vrs = slice(vr, nvr, "vr")?;
            let out = slice_mut(value, nvr, "value")?;
            let status = inst.refresh_outputs();
            for (k, &r) in vrs.iter().enumerate() {
                out[k] = inst.values.real[inst.slot(VarType::Real, r)?];
            }
            Ok(status)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: no other call on this instance runs at the same time (the importer's contract).
    unsafe {
        call(c, "fmi2GetInteger", state::GET_VALUES, |inst| {
            // SAFETY: vr and value hold nvr elements (the contract of fmi2Get*).
            let vrs = slice(vr, nvr, "vr")?;
            let out = slice_mut(value, nvr, "value")?;
            let status = inst.refresh_outputs();
            for (k, &r) in vrs.iter().enumerate() {
                out[k] = inst.values.integer[inst.slot(VarType::Integer, r)?];
            }
            Ok(status)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: no other call on this instance runs at the same time (the importer's contract).
    unsafe {
        call(c, "fmi2GetBoolean", state::GET_VALUES, |inst| {
            // SAFETY: vr and value hold nvr elements (the contract of fmi2Get*).
            let vrs = slice(vr, nvr, "vr")?;
            let out = slice_mut(value, nvr, "value")?;
            let status = inst.refresh_outputs();
            for (k, &r) in vrs.iter().enumerate() {
                out[k] = inst.values.boolean[inst.slot(VarType::Boolean, r)?] as fmi2Boolean;
            }
            Ok(status)
        })
    }
}

/// The returned pointers stay valid until the variable is set again or the instance is freed.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: no other call on this instance runs at the same time (the importer's contract).
    unsafe {
        call(c, "fmi2GetString", state::GET_VALUES, |inst| {
            // SAFETY: vr and value hold nvr elements (the contract of fmi2Get*).
            let vrs = slice(vr, nvr, "vr")?;
            let out = slice_mut(value, nvr, "value")?;
            let status = inst.refresh_outputs();
            for (k, &r) in vrs.iter().enumerate() {
                out[k] = inst.values.string[inst.slot(VarType::String, r)?].as_ptr();
            }
            Ok(status)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: no other call on this instance runs at the same time; vr and value hold nvr elements
    // (the contract of fmi2SetReal).
    unsafe {
        call(c, "fmi2SetReal", state::SET_REAL, |inst| {
            inst.set_real(slice(vr, nvr, "vr")?, slice(value, nvr, "value")?)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: as in fmi2SetReal.
    unsafe {
        call(c, "fmi2SetInteger", state::SET_OTHER, |inst| {
            inst.set_integer(slice(vr, nvr, "vr")?, slice(value, nvr, "value")?)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: as in fmi2SetReal.
    unsafe {
        call(c, "fmi2SetBoolean", state::SET_OTHER, |inst| {
            inst.set_boolean(slice(vr, nvr, "vr")?, slice(value, nvr, "value")?)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: as in fmi2SetReal.
    unsafe {
        call(c, "fmi2SetString", state::SET_OTHER, |inst| {
            // SAFETY: vr and value hold nvr elements (the contract of fmi2SetString).
            let vrs = slice(vr, nvr, "vr")?;
            let ptrs = slice(value, nvr, "value")?;
            let mut strings = Vec::with_capacity(nvr);
            for (k, &p) in ptrs.iter().enumerate() {
                if p.is_null() {
                    return Err(format!("value[{k}] (value reference {}) is NULL", vrs[k]));
                }
                // SAFETY: non-null, and each value is a NUL-terminated string (same contract).
                strings.push(CString::from(CStr::from_ptr(p)));
            }
            inst.set_string(vrs, &strings)
        })
    }
}
