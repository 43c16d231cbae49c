//! The thin C ABI layer: every `fmi2*` function of `fmi2Functions.h` (FMI 2.0.5).
//!
//! Each export runs inside [`call`], which (1) refuses a pointer that is not a live instance of
//! this library (null, foreign, or already freed: see [`registry`]) without dereferencing it,
//! (2) checks the standard's mask of states allowed for the function and logs the call and the
//! state when it is violated, (3) turns an `Err(message)` into `fmi2Error` with the message
//! logged, (4) moves the instance to the Error state whenever the call returns `fmi2Error`, as the
//! standard prescribes, and (5) catches any panic: the instance becomes Fatal, the panic is
//! logged, and `fmi2Fatal` is returned — a panic never unwinds into the importer.
//!
//! Every export is `unsafe extern "C"`: its caller (the importer) must keep the contract of
//! `fmi2Functions.h` — array arguments point to as many elements as announced, strings are
//! NUL-terminated, and no two calls on one instance run at the same time. Inside, each unsafe
//! operation says which part of that contract (or which check of ours) makes it sound.
#![allow(clippy::missing_safety_doc, non_snake_case)]
#![deny(unsafe_op_in_unsafe_fn)]

mod common;
mod cosim;
mod fmu_state;
mod model_exchange;
mod registry;
mod values;

pub use common::*;
pub use cosim::*;
pub use fmu_state::*;
pub use model_exchange::*;
pub use values::*;

use crate::instance::{CallResult, Instance};
use crate::log;
use crate::logger::Category;
use crate::state::{Mask, State};
use crate::types::*;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Hands `inst` to the importer as an `fmi2Component` (recorded as live until fmi2FreeInstance).
pub(crate) fn register_instance(inst: Box<Instance>) -> Result<fmi2Component, String> {
    let c = Box::into_raw(inst);
    if let Err(e) = registry::INSTANCES.insert(c as usize) {
        // SAFETY: `c` came from Box::into_raw just above and was never handed out.
        drop(unsafe { Box::from_raw(c) });
        return Err(e);
    }
    Ok(c as fmi2Component)
}

/// The instance behind `c`, if `c` is a live instance of this library (looked up by address, not
/// dereferenced otherwise).
///
/// # Safety
/// No other reference to that instance may be alive: FMI 2.0 forbids concurrent calls on one
/// instance, and each export holds the reference only for its own duration.
unsafe fn instance<'a>(c: fmi2Component) -> Option<&'a mut Instance> {
    if !registry::INSTANCES.contains(c as usize) {
        return None;
    }
    // SAFETY: the registry holds exactly the addresses of the `Box<Instance>`es made by
    // `register_instance` and not yet freed, so `c` points to a live, aligned Instance; exclusivity
    // is the caller's contract above.
    Some(unsafe { &mut *(c as *mut Instance) })
}

/// fmi2FreeInstance: forgets `c` and drops the instance. False if `c` is not live.
///
/// # Safety
/// As for [`instance`]: no reference to the instance is alive.
unsafe fn free_instance(c: fmi2Component) -> bool {
    if !registry::INSTANCES.remove(c as usize) {
        return false;
    }
    // SAFETY: `c` was live (just removed from the registry), so it is the Box<Instance> made by
    // `register_instance`; no reference to it is alive (the caller's contract), and it can no longer
    // be looked up, so it is dropped exactly once.
    drop(unsafe { Box::from_raw(c as *mut Instance) });
    true
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> &str {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("(no message)")
}

/// Runs `f` on the instance behind `c` under the rules above.
///
/// # Safety
/// No other call on the same instance runs at the same time (FMI 2.0 §2.1.2 / the importer's
/// contract); `c` itself may be any value.
pub(crate) unsafe fn call(
    c: fmi2Component,
    function: &'static str,
    allowed: Mask,
    f: impl FnOnce(&mut Instance) -> CallResult,
) -> fmi2Status {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: no other call on this instance runs (this function's contract).
        let Some(inst) = (unsafe { instance(c) }) else {
            return fmi2Error; // nothing to log to: the pointer is not an instance of this library
        };
        if inst.state == State::Fatal {
            log!(inst.logger, Category::Error, "{function}: not allowed after the instance returned fmi2Fatal");
            return fmi2Error;
        }
        if !allowed.contains(inst.state) {
            log!(inst.logger, Category::Error, "{function}: not allowed in state {}", inst.state.name());
            inst.state = State::Error;
            return fmi2Error;
        }
        match f(inst) {
            // A status the model returned (an output evaluation that failed) moves the state as a
            // refusal does: fmi2Error leaves the instance in Error, fmi2Fatal in Fatal.
            Ok(status) => {
                if status == fmi2Fatal {
                    inst.state = State::Fatal;
                } else if status == fmi2Error {
                    inst.state = State::Error;
                }
                status
            }
            Err(message) => {
                log!(inst.logger, Category::Error, "{function}: {message}");
                if inst.state != State::Fatal {
                    inst.state = State::Error;
                }
                fmi2Error
            }
        }
    }));
    match result {
        Ok(status) => status,
        Err(payload) => {
            // SAFETY: as above; the reference of the panicked closure is gone.
            if let Some(inst) = unsafe { instance(c) } {
                inst.state = State::Fatal;
                let text = panic_text(&*payload);
                log!(
                    inst.logger,
                    Category::Fatal,
                    "{function}: internal error, the instance is unusable (panic: {text})"
                );
            }
            fmi2Fatal
        }
    }
}

/// A slice from a C array; `n > 0` with a null pointer is an error naming the argument.
///
/// # Safety
/// A non-null `ptr` points to `n` initialized elements that nothing mutates during `'a`.
unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(format!("argument {what} is NULL but {n} elements were announced"))
    } else {
        // SAFETY: non-null and pointing to `n` elements (this function's contract).
        Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// # Safety
/// A non-null `ptr` points to `n` writable elements that nothing else accesses during `'a`.
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(format!("argument {what} is NULL but {n} elements were announced"))
    } else {
        // SAFETY: non-null and pointing to `n` exclusive elements (this function's contract).
        Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

/// # Safety
/// A non-null `ptr` points to a writable `T` that nothing else accesses during `'a`.
unsafe fn non_null<'a, T>(ptr: *mut T, what: &str) -> Result<&'a mut T, String> {
    // SAFETY: null is checked by as_mut; otherwise valid and exclusive (this function's contract).
    unsafe { ptr.as_mut() }.ok_or_else(|| format!("argument {what} is NULL"))
}

#[cfg(test)]
mod tests;
