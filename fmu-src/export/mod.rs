//! The thin C ABI layer: every `fmi2*` function of `fmi2Functions.h` (FMI 2.0.5).
//!
//! Each export runs inside [`call`], which (1) refuses a null or foreign instance pointer,
//! (2) checks the standard's mask of states allowed for the function and logs the call and the
//! state when it is violated, (3) turns an `Err(message)` into `fmi2Error` with the message
//! logged, (4) moves the instance to the Error state whenever the call returns `fmi2Error`, as the
//! standard prescribes, and (5) catches any panic: the instance becomes Fatal, the panic is
//! logged, and `fmi2Fatal` is returned — a panic never unwinds into the importer.
#![allow(clippy::missing_safety_doc, non_snake_case)]

mod common;
mod cosim;
mod fmu_state;
mod model_exchange;
mod values;

pub use common::*;
pub use cosim::*;
pub use fmu_state::*;
pub use model_exchange::*;
pub use values::*;

use crate::instance::{CallResult, Instance, INSTANCE_MAGIC};
use crate::log;
use crate::logger::Category;
use crate::state::{Mask, State};
use crate::types::*;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The instance behind `c`, if `c` points to a live one.
unsafe fn instance<'a>(c: fmi2Component) -> Option<&'a mut Instance> {
    if c.is_null() || !(c as usize).is_multiple_of(std::mem::align_of::<Instance>()) {
        return None;
    }
    let inst = &mut *(c as *mut Instance);
    (inst.magic == INSTANCE_MAGIC).then_some(inst)
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> &str {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("(no message)")
}

/// Runs `f` on the instance behind `c` under the rules above.
pub(crate) unsafe fn call(
    c: fmi2Component,
    function: &'static str,
    allowed: Mask,
    f: impl FnOnce(&mut Instance) -> CallResult,
) -> fmi2Status {
    let result = catch_unwind(AssertUnwindSafe(|| {
        let Some(inst) = instance(c) else {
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
            Ok(status) => status,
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
            if let Some(inst) = instance(c) {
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
unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(format!("argument {what} is NULL but {n} elements were announced"))
    } else {
        Ok(std::slice::from_raw_parts(ptr, n))
    }
}

unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(format!("argument {what} is NULL but {n} elements were announced"))
    } else {
        Ok(std::slice::from_raw_parts_mut(ptr, n))
    }
}

unsafe fn non_null<'a, T>(ptr: *mut T, what: &str) -> Result<&'a mut T, String> {
    ptr.as_mut().ok_or_else(|| format!("argument {what} is NULL"))
}

#[cfg(test)]
mod tests;
