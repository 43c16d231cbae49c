//! The generic instance engine: time, values, the standard's rules for setting and getting
//! variables, stepping, reset. It knows nothing of the C ABI (see `export/`) nor of any robot.

use crate::logger::Logger;
use crate::model_info::{Causality, Initial, ModelInfo, VarInfo, VarType, Variability};
use crate::models::Model;
use crate::state::State;
use crate::types::*;
use crate::values::Values;
use std::ffi::CString;

/// Relative tolerance for comparing communication points and stop times: importers accumulate
/// time (fmpy sends h = 0.10000000000000003), so exact equality would reject valid calls.
pub const TIME_TOLERANCE: f64 = 1e-9;

pub type CallResult = Result<fmi2Status, String>;

pub struct Instance {
    pub state: State,
    pub info: &'static ModelInfo,
    pub logger: Logger,
    pub values: Values,
    /// What fmi2Reset restores: the modelDescription's start values, with the FMU's overrides
    /// (`start_values.rs`).
    pub start: Values,
    /// The values the model last took in (fmi2EnterInitializationMode, fmi2ExitInitializationMode,
    /// the last successful fmi2DoStep): what its internal state was built from. `values` may differ
    /// by settings not applied yet (a parameter the model will check at the next of those calls), so
    /// an FMU state carries both and the model restores from these (fmu_state.rs).
    pub applied: Values,
    pub model: Box<dyn Model>,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub last_successful_time: f64,
    /// Outputs must be re-evaluated before they are read (an input, a parameter or the state changed).
    pub dirty: bool,
}

/// Only finite times can be the same: with an infinite one the relative tolerance is infinite too.
fn same_time(a: f64, b: f64) -> bool {
    a.is_finite() && b.is_finite() && (a - b).abs() <= TIME_TOLERANCE * a.abs().max(b.abs()).max(1.0)
}

impl Instance {
    #[cfg(test)]
    pub fn new(info: &'static ModelInfo, logger: Logger, model: Box<dyn Model>) -> Self {
        Self::with_start(info, logger, model, Values::from_start(info))
    }

    /// An instance whose variables start at `start` (and return to it at fmi2Reset).
    pub fn with_start(info: &'static ModelInfo, logger: Logger, model: Box<dyn Model>, start: Values) -> Self {
        Instance {
            state: State::Instantiated,
            info,
            logger,
            values: start.clone(),
            applied: start.clone(),
            start,
            model,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            last_successful_time: 0.0,
            dirty: true,
        }
    }

    fn variable(&self, ty: VarType, vr: u32) -> Result<&'static VarInfo, String> {
        self.info.lookup(ty, vr).ok_or_else(|| match self.info.lookup_any(vr) {
            Some(v) => format!("value reference {vr} is '{}', a {:?} variable, not a {ty:?}", v.name, v.ty),
            None => format!("unknown value reference {vr} (no {ty:?} variable of {} has it)", self.info.identifier),
        })
    }

    /// Whether the standard lets `var` be set in the current state (FMI 2.0 §4.2.4, conditions of
    /// the fmi2Set* rows). Inputs are also accepted in *instantiated*: fmpy sets inputs that have
    /// start values there, and the value simply replaces the start value.
    fn check_settable(&self, var: &VarInfo) -> Result<(), String> {
        let reason = match self.state {
            _ if var.variability == Variability::Constant => Some("it is a constant"),
            State::Instantiated => {
                let ok =
                    var.causality == Causality::Input || matches!(var.initial, Some(Initial::Exact | Initial::Approx));
                (!ok).then_some("only variables with initial exact/approx and inputs can be set before initialization")
            }
            State::InitializationMode => {
                let ok = var.causality == Causality::Input || var.initial == Some(Initial::Exact);
                (!ok).then_some("only variables with initial exact and inputs can be set in initialization mode")
            }
            State::StepComplete => {
                let ok = var.causality == Causality::Input
                    || (var.causality == Causality::Parameter && var.variability == Variability::Tunable);
                (!ok).then_some("only inputs and tunable parameters can be set after initialization")
            }
            _ => Some("no variable can be set in this state"),
        };
        match reason {
            None => Ok(()),
            Some(r) => Err(format!(
                "cannot set '{}' ({:?} {:?}) in state {}: {r}",
                var.name,
                var.causality,
                var.variability,
                self.state.name()
            )),
        }
    }

    /// What fmi2SetReal/fmi2SetInteger accept: finite and within the variable's `min`/`max`
    /// (also the rule for values restored from an FMU state, fmu_state.rs).
    pub(crate) fn check_range(var: &VarInfo, x: f64) -> Result<(), String> {
        if !x.is_finite() {
            return Err(format!(
                "'{}' = {x:?} refused: the value must be finite; the variable keeps its last valid value",
                var.name
            ));
        }
        if x < var.min || x > var.max {
            return Err(format!(
                "'{}' = {x:?} refused: outside its range [{}, {}]; the variable keeps its last valid value",
                var.name, var.min, var.max
            ));
        }
        Ok(())
    }

    /// Sets Real variables; all values are checked before any is stored, so a refused call
    /// changes nothing.
    pub fn set_real(&mut self, vrs: &[u32], xs: &[f64]) -> CallResult {
        for (&vr, &x) in vrs.iter().zip(xs) {
            let var = self.variable(VarType::Real, vr)?;
            self.check_settable(var)?;
            Self::check_range(var, x)?;
        }
        for (&vr, &x) in vrs.iter().zip(xs) {
            let slot = self.variable(VarType::Real, vr)?.slot;
            self.values.real[slot] = x;
        }
        self.dirty = true;
        Ok(fmi2OK)
    }

    pub fn set_integer(&mut self, vrs: &[u32], xs: &[i32]) -> CallResult {
        for (&vr, &x) in vrs.iter().zip(xs) {
            let var = self.variable(VarType::Integer, vr)?;
            self.check_settable(var)?;
            Self::check_range(var, x as f64)?;
        }
        for (&vr, &x) in vrs.iter().zip(xs) {
            let slot = self.variable(VarType::Integer, vr)?.slot;
            self.values.integer[slot] = x;
        }
        self.dirty = true;
        Ok(fmi2OK)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], xs: &[i32]) -> CallResult {
        for &vr in vrs {
            let var = self.variable(VarType::Boolean, vr)?;
            self.check_settable(var)?;
        }
        for (&vr, &x) in vrs.iter().zip(xs) {
            let slot = self.variable(VarType::Boolean, vr)?.slot;
            self.values.boolean[slot] = x != fmi2False;
        }
        self.dirty = true;
        Ok(fmi2OK)
    }

    pub fn set_string(&mut self, vrs: &[u32], xs: &[CString]) -> CallResult {
        for &vr in vrs {
            let var = self.variable(VarType::String, vr)?;
            self.check_settable(var)?;
        }
        for (&vr, x) in vrs.iter().zip(xs) {
            let slot = self.variable(VarType::String, vr)?.slot;
            self.values.string[slot] = x.clone();
        }
        self.dirty = true;
        Ok(fmi2OK)
    }

    /// Re-evaluates the outputs if something they depend on changed (only where the model is
    /// live: initialization and step modes).
    pub fn refresh_outputs(&mut self) -> fmi2Status {
        if self.dirty && matches!(self.state, State::InitializationMode | State::StepComplete) {
            self.dirty = false;
            return self.model.evaluate(&mut self.values, &self.logger);
        }
        fmi2OK
    }

    /// Resolves value references of type `ty` to slots (for the getters).
    pub fn slot(&self, ty: VarType, vr: u32) -> Result<usize, String> {
        Ok(self.variable(ty, vr)?.slot)
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> CallResult {
        if !start.is_finite() {
            return Err(format!("startTime = {start} must be finite"));
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return Err(format!("stopTime = {stop} must be finite and not before startTime = {start}"));
            }
        }
        self.start_time = start;
        self.model.start_time(start);
        self.time = start;
        self.last_successful_time = start;
        self.stop_time = stop;
        Ok(fmi2OK)
    }

    pub fn enter_initialization(&mut self) -> CallResult {
        self.model.enter_initialization(&mut self.values, &self.logger)?;
        self.applied.clone_from(&self.values);
        self.state = State::InitializationMode;
        self.dirty = true;
        Ok(fmi2OK)
    }

    pub fn exit_initialization(&mut self) -> CallResult {
        self.model.initialize(&mut self.values, &self.logger)?;
        self.applied.clone_from(&self.values);
        self.state = State::StepComplete;
        self.dirty = true;
        Ok(self.refresh_outputs())
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> CallResult {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("fmi2DoStep: communicationStepSize = {h} must be finite and > 0"));
        }
        if !same_time(t, self.time) {
            return Err(format!(
                "fmi2DoStep: currentCommunicationPoint = {t} differs from the FMU's time {} (relative tolerance {TIME_TOLERANCE})",
                self.time
            ));
        }
        if let Some(stop) = self.stop_time {
            if t + h > stop && !same_time(t + h, stop) {
                return Err(format!(
                    "fmi2DoStep: step to {} would pass the stopTime {stop} set by fmi2SetupExperiment",
                    t + h
                ));
            }
        }
        let mut status = self.refresh_outputs();
        status = worst(status, self.model.do_step(&mut self.values, t, h, &self.logger)?);
        // Adopt the importer's clock so that accumulated rounding never builds up on our side.
        self.time = t + h;
        self.last_successful_time = self.time;
        self.dirty |= self.model.outputs_depend_on_state();
        status = worst(status, self.refresh_outputs());
        self.check_outputs_finite(t + h)?;
        // Strings are fixed parameters (no String input or tunable exists, a build-time rule of
        // model-description), so the numbers are all a step can have taken in: copied, not allocated.
        self.applied.real.copy_from_slice(&self.values.real);
        self.applied.integer.copy_from_slice(&self.values.integer);
        self.applied.boolean.copy_from_slice(&self.values.boolean);
        Ok(status)
    }

    /// No step ends with fmi2OK and a non-finite output (an extreme but finite input can overflow
    /// a model): the first one is named and the step is an error. A scan of the Real outputs, no
    /// allocation unless one is found.
    fn check_outputs_finite(&self, t: f64) -> Result<(), String> {
        for var in self.info.variables {
            if var.causality == Causality::Output && var.ty == VarType::Real {
                let x = self.values.real[var.slot];
                if !x.is_finite() {
                    return Err(format!(
                        "output '{}' = {x} at t = {t} is not finite (an input or parameter out of the model's working range); the step is refused",
                        var.name
                    ));
                }
            }
        }
        Ok(())
    }

    /// fmi2Reset: back to *instantiated* with every variable at its start value.
    pub fn reset(&mut self) {
        self.values.clone_from(&self.start);
        self.applied.clone_from(&self.start);
        self.model.reset();
        self.state = State::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.last_successful_time = 0.0;
        self.dirty = true;
    }
}
