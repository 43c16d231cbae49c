//! fmi2GetFMUstate … fmi2DeSerializeFMUstate. An `fmi2FMUstate` is a boxed [`Snapshot`] holding
//! the serialized form, so one format serves memory snapshots and serialization alike. Handed-out
//! snapshots are recorded in [`FMU_STATES`]; any other pointer (foreign, or already freed) is
//! refused without being dereferenced.

use super::registry::FMU_STATES;
use super::{call, non_null, slice, slice_mut};
use crate::fmu_state::{restore, save, validate, Snapshot};
use crate::state;
use crate::types::*;

/// The snapshot behind `s`, if it is a live one of this library.
///
/// # Safety
/// No other reference to that snapshot is alive (FMU-state calls on one instance never overlap).
unsafe fn snapshot<'a>(s: fmi2FMUstate) -> Result<&'a mut Snapshot, String> {
    if s.is_null() {
        return Err("argument FMUstate is NULL".into());
    }
    if !FMU_STATES.contains(s as usize) {
        return Err("FMUstate was not created by this FMU (or was already freed)".into());
    }
    // SAFETY: the registry holds exactly the Box<Snapshot> addresses made by `new_snapshot` and not
    // yet freed; exclusivity is this function's contract.
    Ok(unsafe { &mut *(s as *mut Snapshot) })
}

/// An empty snapshot, recorded as live.
fn new_snapshot() -> Result<fmi2FMUstate, String> {
    let s = Box::into_raw(Box::new(Snapshot { bytes: Vec::new() }));
    if let Err(e) = FMU_STATES.insert(s as usize) {
        // SAFETY: `s` came from Box::into_raw just above and was never handed out.
        drop(unsafe { Box::from_raw(s) });
        return Err(e);
    }
    Ok(s as fmi2FMUstate)
}

/// Stores into `*FMUstate`, reusing the object when the importer passes one back (FMI 2.0 §2.1.8).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY (every `call` of this file): no other call on this instance runs at the same time, and
    // `FMUstate` (with the size/serializedState arguments) is NULL or valid as fmi2Functions.h says.
    unsafe {
        call(c, "fmi2GetFMUstate", state::FMU_STATE, |inst| {
            // SAFETY: see above.
            let slot = non_null(FMUstate, "FMUstate")?;
            if slot.is_null() {
                *slot = new_snapshot()?;
            }
            // SAFETY: see above.
            save(inst, &mut snapshot(*slot)?.bytes);
            Ok(fmi2OK)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    // SAFETY: see fmi2GetFMUstate.
    unsafe {
        call(c, "fmi2SetFMUstate", state::FMU_STATE, |inst| {
            // SAFETY: see fmi2GetFMUstate.
            let snap = snapshot(FMUstate)?;
            restore(inst, &snap.bytes)?;
            Ok(fmi2OK)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: see fmi2GetFMUstate.
    unsafe {
        call(c, "fmi2FreeFMUstate", state::FMU_STATE, |_| {
            // SAFETY: see fmi2GetFMUstate.
            let slot = non_null(FMUstate, "FMUstate")?;
            if slot.is_null() {
                return Ok(fmi2OK);
            }
            if !FMU_STATES.remove(*slot as usize) {
                return Err("FMUstate was not created by this FMU (or was already freed)".into());
            }
            // SAFETY: it was live (just removed from the registry), so it is a Box<Snapshot> of
            // `new_snapshot`, dropped exactly once since it can no longer be looked up.
            drop(Box::from_raw(*slot as *mut Snapshot));
            *slot = std::ptr::null_mut();
            Ok(fmi2OK)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: see fmi2GetFMUstate.
    unsafe {
        call(c, "fmi2SerializedFMUstateSize", state::FMU_STATE, |_| {
            // SAFETY: see fmi2GetFMUstate.
            *non_null(size, "size")? = snapshot(FMUstate)?.bytes.len();
            Ok(fmi2OK)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: see fmi2GetFMUstate.
    unsafe {
        call(c, "fmi2SerializeFMUstate", state::FMU_STATE, |_| {
            // SAFETY: see fmi2GetFMUstate.
            let bytes = &snapshot(FMUstate)?.bytes;
            if size < bytes.len() {
                return Err(format!("size = {size} is smaller than fmi2SerializedFMUstateSize = {}", bytes.len()));
            }
            // SAFETY: serializedState holds `size` ≥ bytes.len() writable bytes (the contract).
            let out = slice_mut(serializedState as *mut u8, bytes.len(), "serializedState")?;
            out.copy_from_slice(bytes);
            Ok(fmi2OK)
        })
    }
}

/// Checks the bytes completely (format, version, model, sizes, checksum) before accepting them.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: see fmi2GetFMUstate.
    unsafe {
        call(c, "fmi2DeSerializeFMUstate", state::FMU_STATE, |inst| {
            // SAFETY: see fmi2GetFMUstate; serializedState holds `size` bytes (the contract).
            let slot = non_null(FMUstate, "FMUstate")?;
            let data = slice(serializedState as *const u8, size, "serializedState")?;
            validate(inst, data).map_err(|e| format!("serialized state refused: {e}"))?;
            if slot.is_null() {
                *slot = new_snapshot()?;
            }
            // SAFETY: see fmi2GetFMUstate.
            let snap = snapshot(*slot)?;
            snap.bytes.clear();
            snap.bytes.extend_from_slice(data);
            Ok(fmi2OK)
        })
    }
}
