//! Runs one [`Case`] against the C API and checks every status against the standard's model
//! (standard.rs) and the README's promises: statuses are the standard's, forbidden calls are
//! refused, invalid arguments are refused, valid ones accepted, Real outputs finite after every
//! fmi2OK/fmi2Warning step, fmi2LastSuccessfulTime right, FMU states and their serialized form
//! restore what they captured and corrupt or foreign ones are refused.

use super::calls::*;
use super::fmus::{settable, Model};
use super::standard::{allowed, next, Func, St};
use importer::ffi::*;
use importer::md::VarType;
use importer::LogBuffer;
use std::ffi::{c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Arc;

mod states;
mod values;

/// What the test knows of an instance: the standard's state and the clock.
#[derive(Clone, Copy, Debug)]
struct Known {
    st: St,
    time: f64,
    stop: Option<f64>,
    last_ok: f64,
}

const FRESH: Known = Known { st: St::Instantiated, time: 0.0, stop: None, last_ok: 0.0 };

struct Inst {
    c: fmi2Component,
    k: Known,
    /// Instantiated with a resource folder that does not exist: what loads resources may fail.
    degraded: bool,
    log: Arc<LogBuffer>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

/// A live FMU state: its address and what it captured.
struct Snap {
    ptr: usize,
    k: Known,
}

/// Statistics of a run (how deep the sequences got).
#[derive(Default, Debug, Clone, Copy)]
pub struct Stats {
    pub calls: u64,
    pub steps_ok: u64,
    pub restores_ok: u64,
    pub refused: u64,
}

pub struct Driver<'a> {
    m: &'a Model,
    other: &'a Model,
    slots: [Option<Inst>; 2],
    freed: Vec<usize>,
    snaps: Vec<Snap>,
    freed_snaps: Vec<usize>,
    saved: Vec<(Vec<u8>, Known)>,
    /// An instance of the other model with one FMU state and its serialized form.
    other_inst: Option<(Inst, fmi2FMUstate, Vec<u8>)>,
    /// Memory the test owns, passed where an instance or FMU state is expected.
    foreign: Box<[u64; 64]>,
    pub stats: Stats,
    /// Print every call and its status (SKILLFMU_FUZZ_VERBOSE).
    verbose: bool,
}

type R = Result<(), String>;

fn status_ok(s: fmi2Status) -> bool {
    (fmi2OK..=fmi2Pending).contains(&s)
}

/// The known names the String variables take (robots, rigs, files, bodies of the models).
const KNOWN_TEXT: [&str; 12] =
    ["", "none", "wam", "lwr4", "ur5e", "panda", "rig_lwr2", "scene.xml", "model.json", "tool", "plane", "../x"];

fn instantiate_raw(m: &Model, a: &InstantiateArgs) -> Option<Inst> {
    let log = Arc::new(LogBuffer::new());
    let callbacks = Box::new(fmi2CallbackFunctions {
        logger: if a.null_logger { None } else { Some(importer::log::importer_logger) },
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: Arc::as_ptr(&log) as *mut c_void,
    });
    let guid = m.md.guid().to_string();
    let guid = match &a.guid {
        Guid::Valid => Some(guid),
        Guid::Altered(k) => {
            let mut b = guid.into_bytes();
            let i = *k as usize % b.len();
            b[i] = if b[i] == b'0' { b'1' } else { b'0' };
            Some(String::from_utf8(b).unwrap())
        }
        Guid::Empty => Some(String::new()),
        Guid::Garbage => Some("not a GUID".into()),
        Guid::Null => None,
    };
    let path = m.root.join("resources");
    let p = path.display().to_string();
    let uri = match a.uri {
        Uri::Valid => Some(m.uri()),
        Uri::Localhost => Some(m.uri().replacen("file://", "file://localhost", 1)),
        Uri::SingleSlash => Some(m.uri().replacen("file://", "file:", 1)),
        Uri::Missing => Some(format!("file://{p}/no-such-folder")),
        Uri::Relative => Some("file:resources".into()),
        Uri::Http => Some("http://example.invalid/resources".into()),
        Uri::BadEscape => Some(format!("file://{p}%zz")),
        Uri::Empty => Some(String::new()),
        Uri::Null => None,
    };
    let cs = |s: &Option<String>| s.as_ref().map(|s| CString::new(s.as_str()).unwrap());
    let (name, guid, uri) = (cs(&a.name), cs(&guid), cs(&uri));
    let p = |c: &Option<CString>| c.as_ref().map_or(null(), |c| c.as_ptr());
    // SAFETY: valid or NULL strings and callbacks, as the argument kinds of fmi2Instantiate allow.
    let c = unsafe {
        (m.lib.api.fmi2Instantiate)(
            p(&name),
            a.fmu_type,
            p(&guid),
            p(&uri),
            if a.null_functions { null() } else { &*callbacks },
            0,
            a.logging_on as fmi2Boolean,
        )
    };
    (!c.is_null()).then_some(Inst { c, k: FRESH, degraded: matches!(a.uri, Uri::Missing), log, _callbacks: callbacks })
}

/// A valid instantiation (slot 0 at the start of a case, the other model's instance).
pub fn valid_args(slot: u8) -> InstantiateArgs {
    InstantiateArgs {
        slot,
        name: Some("fuzz".into()),
        guid: Guid::Valid,
        uri: Uri::Valid,
        fmu_type: fmi2CoSimulation,
        logging_on: true,
        null_logger: false,
        null_functions: false,
    }
}

/// The statuses allowed for a size query or serialization of the state `r` names: a live one of
/// this model is served, anything else refused — except another model's live state, which the
/// in-process library (one registry for all models) may serve: its bytes are refused on
/// deserialization by their GUID.
fn state_outcome(r: &StateRef, live: Option<usize>) -> &'static [fmi2Status] {
    match (r, live) {
        (_, Some(_)) => &[fmi2OK],
        (StateRef::OtherModel, None) => &[fmi2OK, fmi2Error],
        _ => &[fmi2Error],
    }
}

/// Where a call goes: a live instance (slot), or a pointer that is none (refused without effect).
enum To {
    Slot(usize),
    Invalid(fmi2Component),
}

impl<'a> Driver<'a> {
    pub fn new(m: &'a Model, other: &'a Model, start: u8) -> Result<Self, String> {
        let mut d = Driver {
            m,
            other,
            slots: [None, None],
            freed: Vec::new(),
            snaps: Vec::new(),
            freed_snaps: Vec::new(),
            saved: Vec::new(),
            other_inst: None,
            foreign: Box::new([0x5a5a_5a5a_5a5a_5a5a; 64]),
            stats: Stats::default(),
            verbose: std::env::var_os("SKILLFMU_FUZZ_VERBOSE").is_some(),
        };
        d.slots[0] = Some(instantiate_raw(m, &valid_args(0)).ok_or("the valid fmi2Instantiate of slot 0 failed")?);
        let s0 = Target::Slot(0);
        if start % 3 >= 1 {
            d.one(&Call::SetupExperiment(s0.clone(), None, 0.0, None))?;
            d.simple(&s0, Func::EnterInitializationMode, &[fmi2OK, fmi2Warning])?;
        }
        if start % 3 == 2 {
            d.simple(&s0, Func::ExitInitializationMode, &[fmi2OK, fmi2Warning])?;
        }
        Ok(d)
    }

    fn api(&self) -> &importer::Fmi2Api {
        &self.m.lib.api
    }

    fn to(&self, t: &Target) -> Option<To> {
        let live = |p: usize| self.slots.iter().position(|s| s.as_ref().is_some_and(|i| i.c as usize == p));
        match t {
            Target::Slot(k) => {
                let k = *k as usize % 2;
                self.slots[k].as_ref().map(|_| To::Slot(k))
            }
            Target::Freed(k) => {
                if self.freed.is_empty() {
                    return None;
                }
                let p = self.freed[*k as usize % self.freed.len()];
                if self.other_inst.as_ref().is_some_and(|o| o.0.c as usize == p) {
                    return None; // now the other model's instance
                }
                // The allocator may hand a freed address to a new instance: then it is that one.
                Some(live(p).map_or(To::Invalid(p as fmi2Component), To::Slot))
            }
            Target::Foreign => Some(To::Invalid(self.foreign.as_ptr() as fmi2Component)),
            Target::Null => Some(To::Invalid(null_mut())),
        }
    }

    fn comp(&self, to: &To) -> fmi2Component {
        match to {
            To::Slot(k) => self.slots[*k].as_ref().unwrap().c,
            To::Invalid(c) => *c,
        }
    }

    fn log_tail(&self, to: &To) -> String {
        match to {
            To::Slot(k) => {
                let recs = self.slots[*k].as_ref().unwrap().log.records();
                let n = recs.len().saturating_sub(4);
                recs[n..].iter().map(|r| format!("    {r}\n")).collect()
            }
            To::Invalid(_) => String::new(),
        }
    }

    /// Checks `status` of call `what` of kind `f` on `to` against the allowed statuses `ok` (for a
    /// call the standard allows there), and moves the known state on. `restored`: the state an
    /// fmi2SetFMUstate brings back.
    fn check(&mut self, to: &To, f: Func, what: &str, s: fmi2Status, ok: &[fmi2Status], restored: Option<Known>) -> R {
        self.stats.calls += 1;
        if self.verbose {
            eprintln!("  {what} -> {s} (known {:?})", self.state_of(to).map(|k| k.st));
        }
        if !status_ok(s) {
            return Err(format!("{what} returned {s}, not an fmi2Status"));
        }
        if s == fmi2Fatal {
            return Err(format!("{what} returned fmi2Fatal (a panic inside the FMU); log:\n{}", self.log_tail(to)));
        }
        let k = match to {
            To::Invalid(_) => {
                if s != fmi2Error {
                    return Err(format!("{what} on a pointer that is no live instance returned {s}, not fmi2Error"));
                }
                self.stats.refused += 1;
                return Ok(());
            }
            To::Slot(k) => *k,
        };
        let known = self.slots[k].as_ref().unwrap().k;
        let legal = allowed(f, known.st);
        let want: &[fmi2Status] = if legal { ok } else { &[fmi2Error] };
        if !want.contains(&s) {
            return Err(format!(
                "{what} in state {:?} ({}) returned {} instead of one of {:?}; log:\n{}",
                known.st,
                if legal { "allowed by the standard" } else { "forbidden by the standard" },
                importer::status_name(s),
                want.iter().map(|&w| importer::status_name(w)).collect::<Vec<_>>(),
                self.log_tail(to)
            ));
        }
        if s == fmi2Error {
            self.stats.refused += 1;
        }
        let inst = self.slots[k].as_mut().unwrap();
        match restored {
            Some(r) if s <= fmi2Warning => inst.k = r,
            _ => inst.k.st = next(f, known.st, s, None),
        }
        Ok(())
    }

    fn state_of(&self, to: &To) -> Option<Known> {
        match to {
            To::Slot(k) => Some(self.slots[*k].as_ref().unwrap().k),
            To::Invalid(_) => None,
        }
    }

    /// Whether `f` is allowed on `to` now (false for an invalid pointer).
    fn legal(&self, to: &To, f: Func) -> bool {
        self.state_of(to).is_some_and(|k| allowed(f, k.st))
    }

    /// The value reference `v` names for a call of type `ty`; `st`: the state of a setter's target.
    fn vr(&self, ty: VarType, v: &Vr, st: Option<St>) -> u32 {
        let list = &self.m.by_type[super::fmus::type_index(ty)];
        if let (Vr::Settable(k), Some(st)) = (v, st) {
            let ok: Vec<u32> = list.iter().filter(|v| settable(v, st)).map(|v| v.value_reference).collect();
            if !ok.is_empty() {
                return ok[*k as usize % ok.len()];
            }
        }
        match v {
            Vr::Settable(k) | Vr::Var(k) if !list.is_empty() => list[*k as usize % list.len()].value_reference,
            // No variable of this type: a value reference that names none.
            Vr::Settable(_) | Vr::Var(_) => u32::MAX,
            Vr::Any(k) => self.m.md.variables[*k as usize % self.m.md.variables.len()].value_reference,
            Vr::Raw(r) => *r,
        }
    }

    pub fn run(&mut self, calls: &[Call]) -> R {
        for (i, c) in calls.iter().enumerate() {
            if self.verbose {
                eprintln!("{i}: {c:?}");
            }
            self.one(c).map_err(|e| format!("call {i} ({c:?}): {e}"))?;
        }
        Ok(())
    }

    fn one(&mut self, call: &Call) -> R {
        // The other model's instance first: the allocator may give it the address of an instance
        // this case freed, which a Target::Freed must then not name.
        let other = |r: &StateRef| matches!(r, StateRef::OtherModel);
        if match call {
            Call::GetFmuState(_, r)
            | Call::SetFmuState(_, r)
            | Call::FreeFmuState(_, r)
            | Call::SerializedSize(_, r)
            | Call::Serialize(_, r, _) => other(r),
            Call::DeSerialize(_, b, r) => other(r) || matches!(b, Bytes::OtherModel),
            _ => false,
        } {
            self.other_state()?;
        }
        match call {
            Call::Instantiate(a) => self.instantiate(a),
            Call::FreeInstance(t) => {
                let Some(to) = self.to(t) else { return Ok(()) };
                let c = self.comp(&to);
                // SAFETY: any pointer: the FMU must refuse what is not a live instance of it.
                unsafe { (self.api().fmi2FreeInstance)(c) };
                if let To::Slot(k) = to {
                    if allowed(Func::FreeInstance, self.slots[k].as_ref().unwrap().k.st) {
                        self.slots[k] = None;
                        self.freed.push(c as usize);
                    }
                }
                Ok(())
            }
            Call::SetDebugLogging(t, on, cats) => {
                let Some(to) = self.to(t) else { return Ok(()) };
                let names: Vec<CString> = cats
                    .iter()
                    .map(|c| {
                        let cats = &self.m.md.log_categories;
                        let n = match c {
                            Some(k) if !cats.is_empty() => cats[*k as usize % cats.len()].0.as_str(),
                            _ => "noSuchCategory",
                        };
                        CString::new(n).unwrap()
                    })
                    .collect();
                let valid = cats.iter().all(|c| c.is_some()) || self.m.md.log_categories.is_empty() && cats.is_empty();
                let ptrs: Vec<fmi2String> = names.iter().map(|c| c.as_ptr()).collect();
                let c = self.comp(&to);
                // SAFETY: ptrs holds ptrs.len() NUL-terminated strings.
                let s = unsafe { (self.api().fmi2SetDebugLogging)(c, *on as i32, ptrs.len(), ptrs.as_ptr()) };
                let ok = if valid { fmi2OK } else { fmi2Error };
                self.check(&to, Func::SetDebugLogging, "fmi2SetDebugLogging", s, &[ok], None)
            }
            Call::SetupExperiment(t, tol, start, stop) => {
                let Some(to) = self.to(t) else { return Ok(()) };
                let valid = tol.is_none_or(|x| x.is_finite() && x > 0.0)
                    && start.is_finite()
                    && stop.is_none_or(|x| x.is_finite() && x >= *start);
                let c = self.comp(&to);
                // SAFETY: plain values.
                let s = unsafe {
                    (self.api().fmi2SetupExperiment)(
                        c,
                        tol.is_some() as i32,
                        tol.unwrap_or(0.0),
                        *start,
                        stop.is_some() as i32,
                        stop.unwrap_or(0.0),
                    )
                };
                let legal = self.legal(&to, Func::SetupExperiment);
                self.check(
                    &to,
                    Func::SetupExperiment,
                    "fmi2SetupExperiment",
                    s,
                    &[if valid { fmi2OK } else { fmi2Error }],
                    None,
                )?;
                if legal && s == fmi2OK {
                    if let To::Slot(k) = to {
                        let i = self.slots[k].as_mut().unwrap();
                        i.k.time = *start;
                        i.k.last_ok = *start;
                        i.k.stop = *stop;
                    }
                }
                Ok(())
            }
            Call::EnterInit(t) => self.simple(t, Func::EnterInitializationMode, &[fmi2OK, fmi2Warning, fmi2Error]),
            Call::ExitInit(t) => self.simple(t, Func::ExitInitializationMode, &[fmi2OK, fmi2Warning, fmi2Error]),
            Call::Terminate(t) => self.simple(t, Func::Terminate, &[fmi2OK]),
            Call::Reset(t) => {
                let Some(to) = self.to(t) else { return Ok(()) };
                let legal = self.legal(&to, Func::Reset);
                self.simple(t, Func::Reset, &[fmi2OK])?;
                if let (true, To::Slot(k)) = (legal, to) {
                    self.slots[k].as_mut().unwrap().k = FRESH;
                }
                Ok(())
            }
            Call::GetReal(t, v, n) => self.get(t, VarType::Real, v, *n),
            Call::GetInteger(t, v, n) => self.get(t, VarType::Integer, v, *n),
            Call::GetBoolean(t, v, n) => self.get(t, VarType::Boolean, v, *n),
            Call::GetString(t, v, n) => self.get(t, VarType::String, v, *n),
            Call::SetReal(t, pairs, n) => self.set_numbers(t, VarType::Real, pairs, *n),
            Call::SetInteger(t, pairs, n) => self.set_numbers(t, VarType::Integer, pairs, *n),
            Call::SetBoolean(t, pairs, n) => self.set_boolean(t, pairs, *n),
            Call::SetString(t, pairs, n) => self.set_string(t, pairs, *n),
            Call::DoStep(t, time, step, nsp) => self.do_step(t, time, step, *nsp),
            Call::CancelStep(t) => self.simple(t, Func::CancelStep, &[fmi2OK]),
            Call::GetStatus(t, which, kind, null_value) => self.get_status(t, *which, *kind, *null_value),
            Call::GetFmuState(t, r) => self.get_fmu_state(t, r),
            Call::SetFmuState(t, r) => self.set_fmu_state(t, r),
            Call::FreeFmuState(t, r) => self.free_fmu_state(t, r),
            Call::SerializedSize(t, r) => {
                let Some(to) = self.to(t) else { return Ok(()) };
                let Some((p, live)) = self.state_ptr(r, false) else { return Ok(()) };
                let mut size = 0usize;
                // SAFETY: any FMU-state pointer (the FMU checks it); `size` is writable.
                let s = unsafe { (self.api().fmi2SerializedFMUstateSize)(self.comp(&to), p, &mut size) };
                self.check(&to, Func::FmuState, "fmi2SerializedFMUstateSize", s, state_outcome(r, live), None)
            }
            Call::Serialize(t, r, delta) => self.serialize(t, r, *delta),
            Call::DeSerialize(t, b, r) => self.deserialize(t, b, r),
            Call::Derivatives(t, k) => {
                let Some(to) = self.to(t) else { return Ok(()) };
                let c = self.comp(&to);
                let (vr, order, mut x) = ([0u32], [1i32], [0.0f64]);
                // SAFETY: arrays of one element; the capability flags are false, so each is refused.
                let (s, f, what) = unsafe {
                    match k % 3 {
                        0 => (
                            (self.api().fmi2GetDirectionalDerivative)(
                                c,
                                vr.as_ptr(),
                                1,
                                vr.as_ptr(),
                                1,
                                x.as_ptr(),
                                x.as_mut_ptr(),
                            ),
                            Func::GetDirectionalDerivative,
                            "fmi2GetDirectionalDerivative",
                        ),
                        1 => (
                            (self.api().fmi2SetRealInputDerivatives)(c, vr.as_ptr(), 1, order.as_ptr(), x.as_ptr()),
                            Func::SetRealInputDerivatives,
                            "fmi2SetRealInputDerivatives",
                        ),
                        _ => (
                            (self.api().fmi2GetRealOutputDerivatives)(
                                c,
                                vr.as_ptr(),
                                1,
                                order.as_ptr(),
                                x.as_mut_ptr(),
                            ),
                            Func::GetRealOutputDerivatives,
                            "fmi2GetRealOutputDerivatives",
                        ),
                    }
                };
                // providesDirectionalDerivative, canInterpolateInputs false, maxOutputDerivativeOrder 0.
                self.check(&to, f, what, s, &[fmi2Error], None)
            }
            Call::ModelExchange(t, k) => {
                let Some(to) = self.to(t) else { return Ok(()) };
                let k = *k as usize % super::model_exchange::NAMES.len();
                let name = super::model_exchange::NAMES[k];
                let f = self.m.lib.symbol(name);
                if f.is_null() {
                    return Err(format!("{name} is not exported"));
                }
                // SAFETY: `f` is that function of the library.
                let s = unsafe { super::model_exchange::call(k, f, self.comp(&to)) };
                self.check(&to, Func::ModelExchange, name, s, &[fmi2Error], None)
            }
        }
    }

    fn simple(&mut self, t: &Target, f: Func, ok: &[fmi2Status]) -> R {
        let Some(to) = self.to(t) else { return Ok(()) };
        let c = self.comp(&to);
        let api = self.api();
        // SAFETY: any component pointer: the FMU must refuse one that is not live.
        let (s, what) = unsafe {
            match f {
                Func::EnterInitializationMode => ((api.fmi2EnterInitializationMode)(c), "fmi2EnterInitializationMode"),
                Func::ExitInitializationMode => ((api.fmi2ExitInitializationMode)(c), "fmi2ExitInitializationMode"),
                Func::Terminate => ((api.fmi2Terminate)(c), "fmi2Terminate"),
                Func::Reset => ((api.fmi2Reset)(c), "fmi2Reset"),
                Func::CancelStep => ((api.fmi2CancelStep)(c), "fmi2CancelStep"),
                _ => unreachable!(),
            }
        };
        self.check(&to, f, what, s, ok, None)
    }

    fn instantiate(&mut self, a: &InstantiateArgs) -> R {
        let k = a.slot as usize % 2;
        if let Some(old) = self.slots[k].take() {
            if !allowed(Func::FreeInstance, old.k.st) {
                self.slots[k] = Some(old);
                return Ok(());
            }
            // SAFETY: a live instance in a state that allows freeing it.
            unsafe { (self.api().fmi2FreeInstance)(old.c) };
            self.freed.push(old.c as usize);
        }
        let inst = instantiate_raw(self.m, a);
        let valid = a.name.as_deref().is_some_and(|n| !n.is_empty())
            && a.fmu_type == fmi2CoSimulation
            && matches!(a.guid, Guid::Valid)
            && !a.null_logger
            && !a.null_functions;
        let uri_valid = match a.uri {
            Uri::Valid | Uri::Localhost | Uri::SingleSlash => Some(true),
            // A folder that does not exist: refused by a model that reads its resources.
            Uri::Missing => None,
            _ => Some(false),
        };
        self.stats.calls += 1;
        match (inst.is_some(), valid && uri_valid != Some(false), valid && uri_valid == Some(true)) {
            (true, false, _) => {
                let i = inst.unwrap();
                // SAFETY: just instantiated.
                unsafe { (self.api().fmi2FreeInstance)(i.c) };
                Err(format!("fmi2Instantiate accepted invalid arguments {a:?}"))
            }
            (false, _, true) => Err(format!("fmi2Instantiate refused valid arguments {a:?}")),
            (true, true, _) => {
                self.slots[k] = inst;
                Ok(())
            }
            (false, _, false) => Ok(()),
        }
    }

    fn do_step(&mut self, t: &Target, time: &Time, step: &Step, nsp: bool) -> R {
        let Some(to) = self.to(t) else { return Ok(()) };
        let known = self.state_of(&to).unwrap_or(FRESH);
        let tc = match time {
            Time::Current => known.time,
            Time::Off(d) => known.time + d,
        };
        let h = match step {
            Step::Nominal(k) => *k as f64 * self.m.h,
            Step::Raw(h) => *h,
        };
        let end = tc + h;
        // A step may end at the stop time up to the importers' accumulated rounding (gray band).
        let past_stop = known.stop.map(|s| (end > s + 1e-6 * s.abs().max(1.0), end > s));
        let invalid = tc != known.time || !(h.is_finite() && h > 0.0) || past_stop.is_some_and(|p| p.0);
        let gray = past_stop.is_some_and(|p| p.1) && !invalid;
        // SAFETY: plain values.
        let s = unsafe { (self.api().fmi2DoStep)(self.comp(&to), tc, h, nsp as i32) };
        let legal = self.legal(&to, Func::DoStep);
        let ok: &[fmi2Status] = if invalid { &[fmi2Error] } else { &[fmi2OK, fmi2Warning, fmi2Discard, fmi2Error] };
        let what = format!("fmi2DoStep(t = {tc:e}, h = {h:e}) at FMU time {:e}", known.time);
        self.check(&to, Func::DoStep, &what, s, ok, None)?;
        let _ = gray;
        if let (true, To::Slot(k)) = (legal && s <= fmi2Warning, &to) {
            self.stats.steps_ok += 1;
            let i = self.slots[*k].as_mut().unwrap();
            i.k.time = end;
            i.k.last_ok = end;
            let c = i.c;
            let outs = &self.m.real_outputs;
            let mut y = vec![0.0; outs.len()];
            // SAFETY: arrays of outs.len() elements.
            let g = unsafe { (self.m.lib.api.fmi2GetReal)(c, outs.as_ptr(), outs.len(), y.as_mut_ptr()) };
            if g > fmi2Warning {
                return Err(format!("{what} returned {s}, then fmi2GetReal(outputs) returned {g}"));
            }
            if let Some(j) = y.iter().position(|x| !x.is_finite()) {
                let name = &self.m.var(VarType::Real, outs[j]).unwrap().name;
                return Err(format!("{what} returned {s} with output {name} = {}", y[j]));
            }
        }
        Ok(())
    }

    fn get_status(&mut self, t: &Target, which: u8, kind: i32, null_value: bool) -> R {
        let Some(to) = self.to(t) else { return Ok(()) };
        let c = self.comp(&to);
        let api = self.api();
        let (mut st, mut real, mut int, mut b, mut text) = (-1, f64::NAN, -1, -1, null());
        // SAFETY: a writable value of the right type, or NULL (which the FMU must refuse).
        let (s, what) = unsafe {
            macro_rules! p {
                ($x:expr) => {
                    if null_value {
                        null_mut()
                    } else {
                        &mut $x
                    }
                };
            }
            match which % 5 {
                0 => ((api.fmi2GetStatus)(c, kind, p!(st)), "fmi2GetStatus"),
                1 => ((api.fmi2GetRealStatus)(c, kind, p!(real)), "fmi2GetRealStatus"),
                2 => ((api.fmi2GetIntegerStatus)(c, kind, p!(int)), "fmi2GetIntegerStatus"),
                3 => ((api.fmi2GetBooleanStatus)(c, kind, p!(b)), "fmi2GetBooleanStatus"),
                _ => ((api.fmi2GetStringStatus)(c, kind, p!(text)), "fmi2GetStringStatus"),
            }
        };
        let legal = self.legal(&to, Func::GetStatus);
        let known = self.state_of(&to);
        let ok: &[fmi2Status] = if null_value {
            &[fmi2Error]
        } else if (0..=3).contains(&kind) {
            &[fmi2OK, fmi2Discard]
        } else {
            &[fmi2Discard, fmi2Error]
        };
        let what = format!("{what}(kind {kind})");
        self.check(&to, Func::GetStatus, &what, s, ok, None)?;
        if legal && s == fmi2OK {
            let known = known.unwrap();
            match which % 5 {
                1 if kind == fmi2LastSuccessfulTime && real != known.last_ok => {
                    return Err(format!("{what} = {real:e}, the last successful step ended at {:e}", known.last_ok));
                }
                1 if kind != fmi2LastSuccessfulTime => {
                    return Err(format!("{what} returned fmi2OK: no such Real status"))
                }
                3 if b != fmi2True && b != fmi2False => return Err(format!("{what} gave {b}")),
                0 if !status_ok(st) => return Err(format!("{what} gave {st}")),
                _ => {}
            }
        }
        Ok(())
    }
}

impl Drop for Driver<'_> {
    /// Frees what the case left: FMU states through any instance that may, then the instances.
    fn drop(&mut self) {
        let api = &self.m.lib.api;
        let mut helper = instantiate_raw(self.m, &valid_args(0));
        for s in self.snaps.drain(..) {
            if let Some(h) = &helper {
                let mut p = s.ptr as fmi2FMUstate;
                // SAFETY: a live state of this library, a live instance in Instantiated.
                unsafe { (api.fmi2FreeFMUstate)(h.c, &mut p) };
            }
        }
        for i in self.slots.iter_mut().filter_map(Option::take).chain(helper.take()) {
            // SAFETY: live instances (freed even after an error: FreeInstance is allowed there).
            unsafe { (api.fmi2FreeInstance)(i.c) };
        }
        if let Some((i, mut st, _)) = self.other_inst.take() {
            let api = &self.other.lib.api;
            // SAFETY: the other model's live instance and state.
            unsafe {
                (api.fmi2FreeFMUstate)(i.c, &mut st);
                (api.fmi2FreeInstance)(i.c);
            }
        }
    }
}
