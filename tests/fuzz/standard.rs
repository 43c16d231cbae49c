//! The FMI 2.0 Co-Simulation state machine, written from the standard (FMI 2.0.5 §4.2.4, the
//! table "calling sequence of Co-Simulation C functions"), independently of fmu-src/state.rs, so
//! that a wrong mask there is caught: which call the standard allows in which state, and the state
//! a call leaves the instance in given its status.

use serde::{Deserialize, Serialize};

/// The states of §4.2.4 an instance can be in (`start`/`end` is "no instance").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum St {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

/// The functions of the table (one row each; the fmi2Get*/fmi2Set* rows of one kind together).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Func {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetValue,
    SetValue,
    FmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    /// A Model-Exchange function called on a Co-Simulation instance: in no state of this table.
    ModelExchange,
}

/// Whether the standard allows `f` in state `s` (the x marks of the table, row by row).
pub fn allowed(f: Func, s: St) -> bool {
    use St::*;
    match f {
        Func::SetDebugLogging => !matches!(s, Fatal),
        Func::FreeInstance | Func::Reset | Func::FmuState => !matches!(s, StepInProgress | Fatal),
        Func::SetupExperiment | Func::EnterInitializationMode => s == Instantiated,
        Func::ExitInitializationMode => s == InitializationMode,
        Func::Terminate => matches!(s, StepComplete | StepFailed),
        Func::GetValue | Func::GetDirectionalDerivative => {
            matches!(s, InitializationMode | StepComplete | StepFailed | StepCanceled | Terminated | Error)
        }
        Func::SetValue | Func::SetRealInputDerivatives => matches!(s, Instantiated | InitializationMode | StepComplete),
        Func::GetRealOutputDerivatives => matches!(s, StepComplete | StepFailed | StepCanceled | Terminated | Error),
        Func::DoStep => s == StepComplete,
        Func::CancelStep => s == StepInProgress,
        Func::GetStatus => matches!(s, StepComplete | StepInProgress | StepFailed | Terminated),
        Func::ModelExchange => false,
    }
}

/// The state after `f` returned `status` in state `s` (a call the standard forbids is refused and,
/// as the README promises, leaves the instance in Error). `restored` is the state an
/// fmi2SetFMUstate brings back.
pub fn next(f: Func, s: St, status: i32, restored: Option<St>) -> St {
    use St::*;
    match status {
        4 => return Fatal,
        3 => return Error,
        _ => {}
    }
    match f {
        Func::EnterInitializationMode => InitializationMode,
        Func::ExitInitializationMode => StepComplete,
        Func::Terminate => Terminated,
        Func::Reset => Instantiated,
        Func::DoStep => match status {
            2 => StepFailed,
            5 => StepInProgress,
            _ => StepComplete,
        },
        Func::FmuState => restored.unwrap_or(s),
        _ => s,
    }
}

#[test]
fn recovery_from_error_is_only_reset_set_state_and_free() {
    let leaving = [
        Func::SetDebugLogging,
        Func::FreeInstance,
        Func::SetupExperiment,
        Func::EnterInitializationMode,
        Func::ExitInitializationMode,
        Func::Terminate,
        Func::Reset,
        Func::GetValue,
        Func::SetValue,
        Func::FmuState,
        Func::DoStep,
        Func::CancelStep,
        Func::GetStatus,
        Func::ModelExchange,
    ]
    .into_iter()
    .filter(|&f| allowed(f, St::Error) && next(f, St::Error, 0, Some(St::StepComplete)) != St::Error)
    .collect::<Vec<_>>();
    // FreeInstance ends the instance rather than moving it; the README names these three.
    assert_eq!(leaving, [Func::Reset, Func::FmuState]);
    assert!(allowed(Func::FreeInstance, St::Error));
}
