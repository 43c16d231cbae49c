//! FMU state: `fmi2GetFMUstate`/`fmi2SetFMUstate` and their serialized form share one versioned,
//! checked byte format, so the in-memory snapshot and the serialized one can never disagree.
//!
//! Layout (little endian):
//! `"SKFMUST\0"` · format version u32 · GUID (u32 length + bytes) · state u32 · time, start time f64 ·
//! stop-time flag u8 + f64 · last successful time f64 · dirty u8 · Reals (u32 n + n·f64) ·
//! Integers (u32 n + n·i32) · Booleans (u32 n + n·u8) · Strings (u32 n + n·(u32 len + bytes)) ·
//! model state (u32 len + bytes) · FNV-1a 64 of everything before it.

use crate::bytes::{fnv1a, Reader, Writer};
use crate::instance::Instance;
use crate::state::State;
use std::ffi::CString;

const MAGIC: &[u8; 8] = b"SKFMUST\0";
const VERSION: u32 = 1;
/// Marks snapshot objects handed out as `fmi2FMUstate`.
pub const SNAPSHOT_MAGIC: u64 = 0x534e_4150_5348_4f54; // "SNAPSHOT"

/// What an `fmi2FMUstate` points to.
pub struct Snapshot {
    pub magic: u64,
    pub bytes: Vec<u8>,
}

/// Writes the instance's complete state into `out` (cleared first; its capacity is reused).
pub fn save(inst: &Instance, out: &mut Vec<u8>) {
    out.clear();
    let mut w = Writer(out);
    w.0.extend_from_slice(MAGIC);
    w.u32(VERSION);
    w.bytes(inst.info.guid.as_bytes());
    w.u32(inst.state as u32);
    w.f64(inst.time);
    w.f64(inst.start_time);
    w.bool(inst.stop_time.is_some());
    w.f64(inst.stop_time.unwrap_or(0.0));
    w.f64(inst.last_successful_time);
    w.bool(inst.dirty);
    let v = &inst.values;
    w.u32(v.real.len() as u32);
    v.real.iter().for_each(|&x| w.f64(x));
    w.u32(v.integer.len() as u32);
    v.integer.iter().for_each(|&x| w.i32(x));
    w.u32(v.boolean.len() as u32);
    v.boolean.iter().for_each(|&x| w.bool(x));
    w.u32(v.string.len() as u32);
    v.string.iter().for_each(|s| w.bytes(s.as_bytes()));
    let mut model = Vec::new();
    inst.model.save(&mut model);
    w.bytes(&model);
    let sum = fnv1a(w.0);
    w.u64(sum);
}

/// Checks `data` fully against this instance's model and, only if all of it is valid, applies it.
pub fn restore(inst: &mut Instance, data: &[u8]) -> Result<(), String> {
    let decoded = decode(inst, data)?;
    // Rebuild parameter-derived data first on a copy of the values, so a failure changes nothing.
    let mut values = inst.values.clone();
    values.real.copy_from_slice(&decoded.real);
    values.integer.copy_from_slice(&decoded.integer);
    values.boolean.copy_from_slice(&decoded.boolean);
    values.string = decoded.string;
    inst.model.restored(&values, &inst.logger)?;
    inst.model.load(decoded.model)?;
    inst.state = decoded.state;
    inst.time = decoded.time;
    inst.start_time = decoded.start_time;
    inst.stop_time = decoded.stop_time;
    inst.last_successful_time = decoded.last_successful_time;
    inst.dirty = decoded.dirty;
    inst.values = values;
    Ok(())
}

/// Checks that `data` is a state of this instance's model, without applying it.
pub fn validate(inst: &Instance, data: &[u8]) -> Result<(), String> {
    decode(inst, data).map(|_| ())
}

struct Decoded<'a> {
    state: State,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    last_successful_time: f64,
    dirty: bool,
    real: Vec<f64>,
    integer: Vec<i32>,
    boolean: Vec<bool>,
    string: Vec<CString>,
    model: &'a [u8],
}

fn decode<'a>(inst: &Instance, data: &'a [u8]) -> Result<Decoded<'a>, String> {
    if data.len() < MAGIC.len() + 4 + 8 || &data[..MAGIC.len()] != MAGIC {
        return Err("not a skillfmu FMU state (bad magic)".into());
    }
    let (body, sum) = data.split_at(data.len() - 8);
    if fnv1a(body) != u64::from_le_bytes(sum.try_into().unwrap()) {
        return Err("FMU state is corrupt or truncated (checksum mismatch)".into());
    }
    let mut r = Reader::new(&body[MAGIC.len()..]);
    let version = r.u32()?;
    if version != VERSION {
        return Err(format!("FMU state format version {version} is not supported (this FMU writes version {VERSION})"));
    }
    let guid = r.bytes()?;
    if guid != inst.info.guid.as_bytes() {
        return Err(format!(
            "FMU state belongs to model GUID {} but this instance is {} ({})",
            String::from_utf8_lossy(guid),
            inst.info.identifier,
            inst.info.guid
        ));
    }
    let state_bits = r.u32()?;
    let state =
        State::from_u32(state_bits).ok_or_else(|| format!("invalid instance state {state_bits} in FMU state"))?;
    let time = r.f64()?;
    let start_time = r.f64()?;
    let has_stop = r.bool()?;
    let stop = r.f64()?;
    let last_successful_time = r.f64()?;
    let dirty = r.bool()?;
    let counts = inst.info.counts;
    let count = |r: &mut Reader, expected: usize, what: &str| -> Result<usize, String> {
        let n = r.u32()? as usize;
        if n != expected {
            return Err(format!("FMU state has {n} {what} values, the model has {expected}"));
        }
        Ok(n)
    };
    let n = count(&mut r, counts[0], "Real")?;
    let real = (0..n).map(|_| r.f64()).collect::<Result<Vec<_>, _>>()?;
    let n = count(&mut r, counts[1], "Integer")?;
    let integer = (0..n).map(|_| r.i32()).collect::<Result<Vec<_>, _>>()?;
    let n = count(&mut r, counts[2], "Boolean")?;
    let boolean = (0..n).map(|_| r.bool()).collect::<Result<Vec<_>, _>>()?;
    let n = count(&mut r, counts[3], "String")?;
    let string = (0..n)
        .map(|_| CString::new(r.bytes()?).map_err(|_| "a String value in the FMU state contains NUL".to_string()))
        .collect::<Result<Vec<_>, _>>()?;
    let model = r.bytes()?;
    if !r.is_at_end() {
        return Err(format!("FMU state has trailing bytes after offset {}", r.position()));
    }
    Ok(Decoded {
        state,
        time,
        start_time,
        stop_time: has_stop.then_some(stop),
        last_successful_time,
        dirty,
        real,
        integer,
        boolean,
        string,
        model,
    })
}
