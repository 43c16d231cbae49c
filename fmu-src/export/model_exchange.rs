//! The Model-Exchange functions of fmi2Functions.h: exported because importers bind every symbol
//! of the header, and refused because these FMUs are Co-Simulation only.

use super::call;
use crate::state;
use crate::types::*;

macro_rules! model_exchange_only {
    ($name:ident ( $($arg:ident : $ty:ty),* )) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: fmi2Component $(, $arg: $ty)*) -> fmi2Status {
            $(let _ = $arg;)*
            // SAFETY: refused before the instance is touched; no other call runs on it (FMI 2.0).
            unsafe { call(c, stringify!($name), state::NEVER, |_| Ok(fmi2OK)) }
        }
    };
}

model_exchange_only!(fmi2EnterEventMode());
model_exchange_only!(fmi2NewDiscreteStates(eventInfo: *mut fmi2EventInfo));
model_exchange_only!(fmi2EnterContinuousTimeMode());
model_exchange_only!(fmi2CompletedIntegratorStep(
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean
));
model_exchange_only!(fmi2SetTime(time: fmi2Real));
model_exchange_only!(fmi2SetContinuousStates(x: *const fmi2Real, nx: usize));
model_exchange_only!(fmi2GetDerivatives(derivatives: *mut fmi2Real, nx: usize));
model_exchange_only!(fmi2GetEventIndicators(eventIndicators: *mut fmi2Real, ni: usize));
model_exchange_only!(fmi2GetContinuousStates(x: *mut fmi2Real, nx: usize));
model_exchange_only!(fmi2GetNominalsOfContinuousStates(x_nominal: *mut fmi2Real, nx: usize));
