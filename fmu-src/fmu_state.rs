//! FMU state: `fmi2GetFMUstate`/`fmi2SetFMUstate` and their serialized form share one versioned,
//! checked byte format, so the in-memory snapshot and the serialized one can never disagree.
//!
//! Layout: `"SKFMUST\0"` · format version (u32, little endian) · body · FNV-1a 64 (little endian)
//! of everything before it. The body is [`Envelope`] in postcard, and the model part inside it is
//! the adapter's own state in the same encoding ([`encode`] / [`decode`], the one encoding of every
//! adapter): serde-derived, an f64 as its 8 IEEE bytes (a restore is bit-exact, NaN included),
//! lengths as varints (the size is that of the state, no field names or decimal text). Encoding
//! allocates only in fmi2GetFMUstate; nothing of it runs in fmi2DoStep.

use crate::instance::Instance;
use crate::state::State;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::ffi::CString;

const MAGIC: &[u8; 8] = b"SKFMUST\0";
/// 1: hand-laid binary with per-adapter formats (JSON in some); 2: postcard throughout.
const VERSION: u32 = 2;

/// What an `fmi2FMUstate` points to.
pub struct Snapshot {
    pub bytes: Vec<u8>,
}

/// Appends `x` to `out` in the FMU-state encoding.
pub fn encode<T: Serialize>(x: &T, out: &mut Vec<u8>) {
    let buf = std::mem::take(out);
    // Serializing into a Vec fails only for types serde cannot describe (none here).
    *out = postcard::to_extend(x, buf).expect("FMU-state types serialize");
}

/// Reads what [`encode`] wrote; `what` names the part in messages. Trailing bytes are refused.
pub fn decode<'a, T: Deserialize<'a>>(data: &'a [u8], what: &str) -> Result<T, String> {
    let (x, rest) = postcard::take_from_bytes(data).map_err(|e| format!("{what}: {e}"))?;
    if !rest.is_empty() {
        return Err(format!("{what}: {} trailing bytes", rest.len()));
    }
    Ok(x)
}

/// The instance's part of the state (borrowed when saving, owned when restoring).
#[derive(Serialize, Deserialize)]
struct Envelope<'a> {
    guid: Cow<'a, str>,
    state: u32,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    last_successful_time: f64,
    dirty: bool,
    real: Cow<'a, [f64]>,
    integer: Cow<'a, [i32]>,
    boolean: Cow<'a, [bool]>,
    string: Vec<Cow<'a, [u8]>>,
    model: Cow<'a, [u8]>,
}

/// Writes the instance's complete state into `out` (cleared first; its capacity is reused).
pub fn save(inst: &Instance, out: &mut Vec<u8>) {
    let mut model = Vec::new();
    inst.model.save_state(&mut model);
    let v = &inst.values;
    let envelope = Envelope {
        guid: Cow::Borrowed(inst.info.guid),
        state: inst.state as u32,
        time: inst.time,
        start_time: inst.start_time,
        stop_time: inst.stop_time,
        last_successful_time: inst.last_successful_time,
        dirty: inst.dirty,
        real: Cow::Borrowed(&v.real),
        integer: Cow::Borrowed(&v.integer),
        boolean: Cow::Borrowed(&v.boolean),
        string: v.string.iter().map(|s| Cow::Borrowed(s.as_bytes())).collect(),
        model: Cow::Borrowed(&model),
    };
    out.clear();
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    encode(&envelope, out);
    let sum = fnv1a(out);
    out.extend_from_slice(&sum.to_le_bytes());
}

/// Checks `data` fully against this instance's model and, only if all of it is valid, applies it.
pub fn restore(inst: &mut Instance, data: &[u8]) -> Result<(), String> {
    let (e, state, string) = decode_checked(inst, data)?;
    // The adapter rebuilds what the restored values name on a copy of them, so a failure changes nothing.
    let mut values = inst.values.clone();
    values.real.copy_from_slice(&e.real);
    values.integer.copy_from_slice(&e.integer);
    values.boolean.copy_from_slice(&e.boolean);
    values.string = string;
    inst.model.restore_state(&values, &e.model, &inst.logger)?;
    inst.state = state;
    inst.time = e.time;
    inst.start_time = e.start_time;
    inst.stop_time = e.stop_time;
    inst.last_successful_time = e.last_successful_time;
    inst.dirty = e.dirty;
    inst.values = values;
    Ok(())
}

/// Checks that `data` is a state of this instance's model, without applying it.
pub fn validate(inst: &Instance, data: &[u8]) -> Result<(), String> {
    decode_checked(inst, data).map(|_| ())
}

fn decode_checked<'a>(inst: &Instance, data: &'a [u8]) -> Result<(Envelope<'a>, State, Vec<CString>), String> {
    if data.len() < MAGIC.len() + 4 + 8 || &data[..MAGIC.len()] != MAGIC {
        return Err("not a skillfmu FMU state (bad magic)".into());
    }
    let (body, sum) = data.split_at(data.len() - 8);
    if fnv1a(body) != u64::from_le_bytes(sum.try_into().unwrap()) {
        return Err("FMU state is corrupt or truncated (checksum mismatch)".into());
    }
    let (version, body) = body[MAGIC.len()..].split_at(4);
    let version = u32::from_le_bytes(version.try_into().unwrap());
    if version != VERSION {
        return Err(format!("FMU state format version {version} is not supported (this FMU writes version {VERSION})"));
    }
    let e: Envelope = decode(body, "FMU state")?;
    if e.guid != inst.info.guid {
        return Err(format!(
            "FMU state belongs to model GUID {} but this instance is {} ({})",
            e.guid, inst.info.identifier, inst.info.guid
        ));
    }
    let state = State::from_u32(e.state).ok_or_else(|| format!("invalid instance state {} in FMU state", e.state))?;
    let counts = inst.info.counts;
    let lengths = [e.real.len(), e.integer.len(), e.boolean.len(), e.string.len()];
    for (k, what) in ["Real", "Integer", "Boolean", "String"].iter().enumerate() {
        if lengths[k] != counts[k] {
            return Err(format!("FMU state has {} {what} values, the model has {}", lengths[k], counts[k]));
        }
    }
    let string = e
        .string
        .iter()
        .map(|s| CString::new(&s[..]).map_err(|_| "a String value in the FMU state contains NUL".to_string()))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((e, state, string))
}

/// FNV-1a, 64 bit: detects corrupted or truncated serialized states.
fn fnv1a(data: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for &b in data {
        h ^= b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}
