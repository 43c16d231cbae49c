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
use crate::model_info::{Causality, VarType};
use crate::state::{State, FMU_STATE};
use crate::values::Values;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::ffi::CString;

const MAGIC: &[u8; 8] = b"SKFMUST\0";
/// 1: hand-laid binary with per-adapter formats (JSON in some); 2: postcard throughout; 3: with the
/// values the model last took in (`Instance::applied`).
const VERSION: u32 = 3;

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
    values: Vals<'a>,
    model: Cow<'a, [u8]>,
    /// What the model's part was built from; `values` may hold settings it has not taken in yet.
    applied: Vals<'a>,
}

/// One set of variable values.
#[derive(Serialize, Deserialize)]
struct Vals<'a> {
    real: Cow<'a, [f64]>,
    integer: Cow<'a, [i32]>,
    boolean: Cow<'a, [bool]>,
    string: Vec<Cow<'a, [u8]>>,
}

impl<'a> Vals<'a> {
    fn of(v: &'a Values) -> Self {
        Vals {
            real: Cow::Borrowed(&v.real),
            integer: Cow::Borrowed(&v.integer),
            boolean: Cow::Borrowed(&v.boolean),
            string: v.string.iter().map(|s| Cow::Borrowed(s.as_bytes())).collect(),
        }
    }

    /// As instance values of the shape of `like`, strings checked for NUL.
    fn to_values(&self, like: &Values) -> Result<Values, String> {
        let mut out = like.clone();
        out.real.copy_from_slice(&self.real);
        out.integer.copy_from_slice(&self.integer);
        out.boolean.copy_from_slice(&self.boolean);
        out.string = self
            .string
            .iter()
            .map(|s| CString::new(&s[..]).map_err(|_| "a String value in the FMU state contains NUL".to_string()))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(out)
    }
}

/// Writes the instance's complete state into `out` (cleared first; its capacity is reused).
pub fn save(inst: &Instance, out: &mut Vec<u8>) {
    let mut model = Vec::new();
    inst.model.save_state(&mut model);
    let envelope = Envelope {
        guid: Cow::Borrowed(inst.info.guid),
        state: inst.state as u32,
        time: inst.time,
        start_time: inst.start_time,
        stop_time: inst.stop_time,
        last_successful_time: inst.last_successful_time,
        dirty: inst.dirty,
        values: Vals::of(&inst.values),
        model: Cow::Borrowed(&model),
        applied: Vals::of(&inst.applied),
    };
    out.clear();
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    encode(&envelope, out);
    let sum = fnv1a(out);
    out.extend_from_slice(&sum.to_le_bytes());
}

/// Checks `data` fully against this instance's model and, only if all of it is valid, applies it.
/// The model rebuilds from the values it had taken in, not from settings still pending then: those
/// are checked when the saved instance would have checked them (its next initialization call or
/// step), so a state is restorable whenever it could be taken.
pub fn restore(inst: &mut Instance, data: &[u8]) -> Result<(), String> {
    let (e, state, values, applied) = decode_checked(inst, data)?;
    // The adapter rebuilds what the applied values name before anything is replaced, so a failure
    // changes nothing.
    inst.model.restore_state(&applied, &e.model, &inst.logger)?;
    if state == State::Instantiated {
        // An instantiated instance's model is fresh or reset (fmi2Reset), told at most the start time
        // (fmi2SetupExperiment): the model part of a run (an edited state) must not survive, and for a
        // saved state this is what the model already is.
        inst.model.reset();
        inst.model.start_time(e.start_time);
    }
    inst.state = state;
    inst.time = e.time;
    inst.start_time = e.start_time;
    inst.stop_time = e.stop_time;
    inst.last_successful_time = e.last_successful_time;
    inst.dirty = e.dirty;
    inst.values = values;
    inst.applied = applied;
    Ok(())
}

/// Checks that `data` is a state of this instance's model, without applying it.
pub fn validate(inst: &Instance, data: &[u8]) -> Result<(), String> {
    decode_checked(inst, data).map(|_| ())
}

fn decode_checked<'a>(inst: &Instance, data: &'a [u8]) -> Result<(Envelope<'a>, State, Values, Values), String> {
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
    reachable(&e, state)?;
    let checked = |vals: &Vals, which: &str| {
        counts_match(inst, vals, which)?;
        in_range(inst, vals, state, which)?;
        vals.to_values(&inst.values)
    };
    let values = checked(&e.values, "")?;
    let applied = checked(&e.applied, " (as last applied)")?;
    Ok((e, state, values, applied))
}

fn counts_match(inst: &Instance, vals: &Vals, which: &str) -> Result<(), String> {
    let counts = inst.info.counts;
    let lengths = [vals.real.len(), vals.integer.len(), vals.boolean.len(), vals.string.len()];
    for (k, what) in ["Real", "Integer", "Boolean", "String"].iter().enumerate() {
        if lengths[k] != counts[k] {
            return Err(format!("FMU state has {} {what} values{which}, the model has {}", lengths[k], counts[k]));
        }
    }
    Ok(())
}

/// A checksum only shows that the bytes are those written; a state that was edited and re-summed must
/// still be one an instance can be in when fmi2GetFMUstate is allowed (the engine's invariants: the
/// clock of `instance.rs` — every update sets time and last_successful_time together, initialization
/// starts at the start time, an instantiated instance has unevaluated outputs).
fn reachable(e: &Envelope, state: State) -> Result<(), String> {
    let refuse = |what: String| Err(format!("FMU state refused: {what} (no instance can have been saved so)"));
    if !FMU_STATE.contains(state) {
        return refuse(format!("instance state {} is not one fmi2GetFMUstate is allowed in", state.name()));
    }
    let times = [("time", e.time), ("startTime", e.start_time), ("lastSuccessfulTime", e.last_successful_time)];
    if let Some((name, x)) = times.iter().chain(&e.stop_time.map(|x| ("stopTime", x))).find(|(_, x)| !x.is_finite()) {
        return refuse(format!("{name} = {x} is not finite"));
    }
    if e.last_successful_time != e.time {
        return refuse(format!("lastSuccessfulTime = {} differs from time = {}", e.last_successful_time, e.time));
    }
    let before_steps = matches!(state, State::Instantiated | State::InitializationMode);
    if before_steps && e.time != e.start_time {
        return refuse(format!(
            "time = {} in state {} differs from startTime = {}",
            e.time,
            state.name(),
            e.start_time
        ));
    }
    if e.time < e.start_time {
        return refuse(format!("time = {} is before startTime = {}", e.time, e.start_time));
    }
    if let Some(stop) = e.stop_time {
        if stop < e.start_time {
            return refuse(format!("stopTime = {stop} is before startTime = {}", e.start_time));
        }
    }
    if state == State::Instantiated && !e.dirty {
        return refuse("outputs marked evaluated in state Instantiated".to_string());
    }
    Ok(())
}

/// The values as fmi2SetReal/fmi2SetInteger would have stored them: inputs and parameters finite and
/// within `min`/`max`; Real outputs finite (every step that ends otherwise is refused, so only the
/// Error state can hold a non-finite output).
fn in_range(inst: &Instance, vals: &Vals, state: State, which: &str) -> Result<(), String> {
    for var in inst.info.variables {
        let x = match var.ty {
            VarType::Real => vals.real[var.slot],
            VarType::Integer => vals.integer[var.slot] as f64,
            _ => continue,
        };
        if matches!(var.causality, Causality::Input | Causality::Parameter) {
            Instance::check_range(var, x)
                .map_err(|e| format!("FMU state refused (the state was edited or is corrupt){which}: {e}"))?;
        } else if var.causality == Causality::Output && !x.is_finite() && state != State::Error {
            return Err(format!(
                "FMU state refused: output '{}'{which} = {x:?} is not finite (the state was edited or is corrupt)",
                var.name
            ));
        }
    }
    Ok(())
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
