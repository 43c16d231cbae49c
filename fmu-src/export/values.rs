//! fmi2Get*/fmi2Set* for Real, Integer, Boolean and String variables.

use super::{call, slice, slice_mut};
use crate::instance::Instance;
use crate::model_info::VarType;
use crate::state;
use crate::types::*;
use std::ffi::{CStr, CString};

/// fmi2Get* of one type: refreshes the outputs, then copies the values named by `vr` into `value`.
///
/// # Safety
/// As for [`call`]; `vr` and `value` are NULL or hold `nvr` elements (the contract of fmi2Get*).
unsafe fn get<T>(
    c: fmi2Component,
    function: &'static str,
    ty: VarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    read: impl Fn(&Instance, usize) -> T,
) -> fmi2Status {
    // SAFETY: no other call on this instance runs at the same time, and vr and value hold nvr
    // elements (this function's contract), as `call`, `slice` and `slice_mut` require.
    unsafe {
        call(c, function, state::GET_VALUES, |inst| {
            let vrs = slice(vr, nvr, "vr")?;
            let out = slice_mut(value, nvr, "value")?;
            let status = inst.refresh_outputs();
            for (k, &r) in vrs.iter().enumerate() {
                out[k] = read(inst, inst.slot(ty, r)?);
            }
            Ok(status)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: fmi2GetReal's contract is `get`'s.
    unsafe { get(c, "fmi2GetReal", VarType::Real, vr, nvr, value, |inst, s| inst.values.real[s]) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: fmi2GetInteger's contract is `get`'s.
    unsafe { get(c, "fmi2GetInteger", VarType::Integer, vr, nvr, value, |inst, s| inst.values.integer[s]) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: fmi2GetBoolean's contract is `get`'s.
    unsafe {
        get(c, "fmi2GetBoolean", VarType::Boolean, vr, nvr, value, |inst, s| inst.values.boolean[s] as fmi2Boolean)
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
    // SAFETY: fmi2GetString's contract is `get`'s.
    unsafe { get(c, "fmi2GetString", VarType::String, vr, nvr, value, |inst, s| inst.values.string[s].as_ptr()) }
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
