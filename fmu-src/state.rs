//! The Co-Simulation instance state machine of FMI 2.0 (§4.2.4) and, per function, the set of
//! states in which the standard allows the call (transcribed from the standard's state table, as
//! the Reference-FMUs do).

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum State {
    Instantiated = 1 << 1,
    InitializationMode = 1 << 2,
    StepComplete = 1 << 5,
    StepInProgress = 1 << 6,
    StepFailed = 1 << 7,
    StepCanceled = 1 << 8,
    Terminated = 1 << 9,
    Error = 1 << 10,
    Fatal = 1 << 11,
}

impl State {
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "StepComplete",
            State::StepInProgress => "StepInProgress",
            State::StepFailed => "StepFailed",
            State::StepCanceled => "StepCanceled",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
        }
    }

    pub fn from_u32(v: u32) -> Option<State> {
        use State::*;
        [
            Instantiated,
            InitializationMode,
            StepComplete,
            StepInProgress,
            StepFailed,
            StepCanceled,
            Terminated,
            Error,
            Fatal,
        ]
        .into_iter()
        .find(|s| *s as u32 == v)
    }
}

/// A set of states.
#[derive(Clone, Copy)]
pub struct Mask(u32);

impl Mask {
    pub const fn contains(self, s: State) -> bool {
        self.0 & s as u32 != 0
    }
}

const fn m(states: &[State]) -> Mask {
    let mut bits = 0;
    let mut i = 0;
    while i < states.len() {
        bits |= states[i] as u32;
        i += 1;
    }
    Mask(bits)
}

use State::*;
pub const SET_DEBUG_LOGGING: Mask =
    m(&[Instantiated, InitializationMode, StepComplete, StepInProgress, StepFailed, StepCanceled, Terminated, Error]);
pub const FREE_INSTANCE: Mask =
    m(&[Instantiated, InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, Error]);
pub const SETUP_EXPERIMENT: Mask = m(&[Instantiated]);
pub const ENTER_INITIALIZATION_MODE: Mask = m(&[Instantiated]);
pub const EXIT_INITIALIZATION_MODE: Mask = m(&[InitializationMode]);
pub const TERMINATE: Mask = m(&[StepComplete, StepFailed]);
pub const RESET: Mask = FREE_INSTANCE;
pub const GET_VALUES: Mask = m(&[InitializationMode, StepComplete, StepFailed, StepCanceled, Terminated, Error]);
pub const SET_REAL: Mask = m(&[Instantiated, InitializationMode, StepComplete]);
pub const SET_OTHER: Mask = m(&[Instantiated, InitializationMode, StepComplete]);
pub const FMU_STATE: Mask = FREE_INSTANCE;
pub const DIRECTIONAL_DERIVATIVE: Mask = GET_VALUES;
pub const SET_REAL_INPUT_DERIVATIVES: Mask = m(&[Instantiated, InitializationMode, StepComplete]);
pub const GET_REAL_OUTPUT_DERIVATIVES: Mask = m(&[StepComplete, StepFailed, StepCanceled, Terminated, Error]);
pub const DO_STEP: Mask = m(&[StepComplete]);
pub const CANCEL_STEP: Mask = m(&[StepInProgress]);
pub const GET_STATUS: Mask = m(&[StepComplete, StepInProgress, StepFailed, Terminated]);
/// Model-Exchange functions: never allowed (this library exports Co-Simulation FMUs only).
pub const NEVER: Mask = m(&[]);
