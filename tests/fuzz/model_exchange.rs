//! The Model-Exchange functions of fmi2Functions.h (not in the importer's Co-Simulation table):
//! found by name and called with harmless arguments; a Co-Simulation FMU must refuse every one.

use importer::ffi::*;
use std::ffi::c_void;

/// In the order of the importer's list (the index [`call`] takes).
pub use importer::ffi::MODEL_EXCHANGE_FUNCTIONS as NAMES;

/// The rlib's export of that name (each assigned to the importer's transcription of its type).
pub fn in_process(name: &str) -> *const c_void {
    match name {
        "fmi2EnterEventMode" => skillfmu::fmi2EnterEventMode as fmi2EnterEventModeTYPE as *const c_void,
        // The event-info struct is a nominal type of each crate: only the address is taken.
        "fmi2NewDiscreteStates" => skillfmu::fmi2NewDiscreteStates as *const c_void,
        "fmi2EnterContinuousTimeMode" => {
            skillfmu::fmi2EnterContinuousTimeMode as fmi2EnterContinuousTimeModeTYPE as *const c_void
        }
        "fmi2CompletedIntegratorStep" => {
            skillfmu::fmi2CompletedIntegratorStep as fmi2CompletedIntegratorStepTYPE as *const c_void
        }
        "fmi2SetTime" => skillfmu::fmi2SetTime as fmi2SetTimeTYPE as *const c_void,
        "fmi2SetContinuousStates" => skillfmu::fmi2SetContinuousStates as fmi2SetContinuousStatesTYPE as *const c_void,
        "fmi2GetDerivatives" => skillfmu::fmi2GetDerivatives as fmi2GetDerivativesTYPE as *const c_void,
        "fmi2GetEventIndicators" => skillfmu::fmi2GetEventIndicators as fmi2GetEventIndicatorsTYPE as *const c_void,
        "fmi2GetContinuousStates" => skillfmu::fmi2GetContinuousStates as fmi2GetContinuousStatesTYPE as *const c_void,
        "fmi2GetNominalsOfContinuousStates" => {
            skillfmu::fmi2GetNominalsOfContinuousStates as fmi2GetNominalsOfContinuousStatesTYPE as *const c_void
        }
        _ => std::ptr::null(),
    }
}

/// Calls Model-Exchange function `k` (of [`NAMES`]) found at `f` on `c`.
///
/// # Safety
/// `f` is that function of an FMI 2.0 library.
pub unsafe fn call(k: usize, f: *const c_void, c: fmi2Component) -> fmi2Status {
    let mut x = [0.0f64; 4];
    let mut info = fmi2EventInfo::default();
    let (mut a, mut b) = (0, 0);
    // SAFETY: `f` has the type of NAMES[k] (this function's contract); the arrays hold 4 elements.
    unsafe {
        match k {
            0 => std::mem::transmute::<*const c_void, fmi2EnterEventModeTYPE>(f)(c),
            1 => std::mem::transmute::<*const c_void, fmi2NewDiscreteStatesTYPE>(f)(c, &mut info),
            2 => std::mem::transmute::<*const c_void, fmi2EnterContinuousTimeModeTYPE>(f)(c),
            3 => std::mem::transmute::<*const c_void, fmi2CompletedIntegratorStepTYPE>(f)(c, 0, &mut a, &mut b),
            4 => std::mem::transmute::<*const c_void, fmi2SetTimeTYPE>(f)(c, 0.5),
            5 => std::mem::transmute::<*const c_void, fmi2SetContinuousStatesTYPE>(f)(c, x.as_ptr(), 4),
            6 => std::mem::transmute::<*const c_void, fmi2GetDerivativesTYPE>(f)(c, x.as_mut_ptr(), 4),
            7 => std::mem::transmute::<*const c_void, fmi2GetEventIndicatorsTYPE>(f)(c, x.as_mut_ptr(), 4),
            8 => std::mem::transmute::<*const c_void, fmi2GetContinuousStatesTYPE>(f)(c, x.as_mut_ptr(), 4),
            _ => std::mem::transmute::<*const c_void, fmi2GetNominalsOfContinuousStatesTYPE>(f)(c, x.as_mut_ptr(), 4),
        }
    }
}
