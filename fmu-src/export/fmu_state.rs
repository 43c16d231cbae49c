//! fmi2GetFMUstate … fmi2DeSerializeFMUstate. An `fmi2FMUstate` is a boxed [`Snapshot`] holding
//! the serialized form, so one format serves memory snapshots and serialization alike.

use super::{call, non_null, slice, slice_mut};
use crate::fmu_state::{restore, save, validate, Snapshot, SNAPSHOT_MAGIC};
use crate::state;
use crate::types::*;

unsafe fn snapshot<'a>(s: fmi2FMUstate) -> Result<&'a mut Snapshot, String> {
    if s.is_null() {
        return Err("argument FMUstate is NULL".into());
    }
    let snap = &mut *(s as *mut Snapshot);
    if snap.magic != SNAPSHOT_MAGIC {
        return Err("FMUstate was not created by this FMU (or was already freed)".into());
    }
    Ok(snap)
}

/// Stores into `*FMUstate`, reusing the object when the importer passes one back (FMI 2.0 §2.1.8).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    call(c, "fmi2GetFMUstate", state::FMU_STATE, |inst| {
        let slot = non_null(FMUstate, "FMUstate")?;
        if slot.is_null() {
            *slot = Box::into_raw(Box::new(Snapshot { magic: SNAPSHOT_MAGIC, bytes: Vec::new() })) as fmi2FMUstate;
        }
        save(inst, &mut snapshot(*slot)?.bytes);
        Ok(fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    call(c, "fmi2SetFMUstate", state::FMU_STATE, |inst| {
        let snap = snapshot(FMUstate)?;
        restore(inst, &snap.bytes)?;
        Ok(fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    call(c, "fmi2FreeFMUstate", state::FMU_STATE, |_| {
        let slot = non_null(FMUstate, "FMUstate")?;
        if slot.is_null() {
            return Ok(fmi2OK);
        }
        snapshot(*slot)?.magic = 0;
        drop(Box::from_raw(*slot as *mut Snapshot));
        *slot = std::ptr::null_mut();
        Ok(fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    call(c, "fmi2SerializedFMUstateSize", state::FMU_STATE, |_| {
        *non_null(size, "size")? = snapshot(FMUstate)?.bytes.len();
        Ok(fmi2OK)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    call(c, "fmi2SerializeFMUstate", state::FMU_STATE, |_| {
        let bytes = &snapshot(FMUstate)?.bytes;
        if size < bytes.len() {
            return Err(format!("size = {size} is smaller than fmi2SerializedFMUstateSize = {}", bytes.len()));
        }
        let out = slice_mut(serializedState as *mut u8, bytes.len(), "serializedState")?;
        out.copy_from_slice(bytes);
        Ok(fmi2OK)
    })
}

/// Checks the bytes completely (format, version, model, sizes, checksum) before accepting them.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    call(c, "fmi2DeSerializeFMUstate", state::FMU_STATE, |inst| {
        let slot = non_null(FMUstate, "FMUstate")?;
        let data = slice(serializedState as *const u8, size, "serializedState")?;
        validate(inst, data).map_err(|e| format!("serialized state refused: {e}"))?;
        if slot.is_null() {
            *slot = Box::into_raw(Box::new(Snapshot { magic: SNAPSHOT_MAGIC, bytes: Vec::new() })) as fmi2FMUstate;
        }
        let snap = snapshot(*slot)?;
        snap.bytes.clear();
        snap.bytes.extend_from_slice(data);
        Ok(fmi2OK)
    })
}
