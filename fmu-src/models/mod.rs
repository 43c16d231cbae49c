//! The models of this library: one adapter per FMU, mapping value slots onto a controller of
//! `controllers/`. Adapters know their variables only through the generated slot constants.

mod admittance_ftc;
mod bimanual_dmp;
mod bimanual_impedance;
mod cartesian_dmp;
mod joint_quintic;
mod mujoco_plant;
mod mujoco_scene;
mod param_file;
mod pd_baseline;
mod resource_model;
mod robot_file;
mod symmetric_promp;

use crate::logger::Logger;
use crate::model_info::{tables, ModelInfo};
use crate::types::fmi2Status;
use crate::values::Values;
use std::path::PathBuf;

/// What an adapter may use when it is created.
pub struct Instantiation {
    /// The FMU's `resources/` directory (from `fmuResourceLocation`); models with data files
    /// (robot descriptions, learned skills) load them from here.
    pub resource_dir: PathBuf,
}

/// One FMU's behaviour. The runtime owns the state machine, the values, time and FMU state; the
/// adapter owns the math and its internal state. Nothing here may allocate, lock or do I/O in
/// `evaluate` or `do_step`.
pub trait Model: Send {
    /// `fmi2SetupExperiment`: the start time (models whose outputs are a function of time need it).
    fn start_time(&mut self, _t0: f64) {}
    /// `fmi2EnterInitializationMode`: the parameters set so far are final unless changed in
    /// initialization mode; load what they name (resource files) here, outside the step loop.
    fn enter_initialization(&mut self, _values: &mut Values, _log: &Logger) -> Result<(), String> {
        Ok(())
    }
    /// `fmi2ExitInitializationMode`: validate parameters (messages name variable and value) and
    /// prepare the run. The outputs are evaluated right after.
    fn initialize(&mut self, _values: &mut Values, _log: &Logger) -> Result<(), String> {
        Ok(())
    }
    /// Computes the outputs from the inputs, parameters and internal state (called whenever an
    /// output is read after an input or the state changed). Returns `fmi2OK` or `fmi2Warning`.
    fn evaluate(&mut self, values: &mut Values, log: &Logger) -> fmi2Status;
    /// Advances the internal state from `t` to `t + h` with the inputs held at their values at `t`.
    fn do_step(&mut self, values: &mut Values, t: f64, h: f64, log: &Logger) -> Result<fmi2Status, String>;
    /// Whether the outputs depend on internal state that `do_step` advances. A model whose outputs
    /// are a function of inputs and parameters alone (a static law) returns false, and its outputs
    /// are then not re-evaluated after a step whose inputs did not change.
    fn outputs_depend_on_state(&self) -> bool {
        true
    }
    /// Back to the state right after instantiation (fmi2Reset).
    fn reset(&mut self);
    /// fmi2GetFMUstate: appends the internal state (everything not in `Values`) to `out`, with
    /// [`crate::fmu_state::encode`] (the one encoding of every adapter).
    fn save_state(&self, out: &mut Vec<u8>);
    /// fmi2SetFMUstate: `values` are the restored values as the model last took them in (at
    /// fmi2EnterInitializationMode, fmi2ExitInitializationMode or the last successful step: what its
    /// state was built from; a setting made after that is checked by the next of those calls) and
    /// `data` what `save_state` wrote, in this instance or another one of the same model. The
    /// instance may have been only instantiated:
    /// load or rebuild what the values name (resource files, a nominal model) before applying the
    /// state. Refuses malformed data without changing anything.
    fn restore_state(&mut self, values: &Values, data: &[u8], log: &Logger) -> Result<(), String>;
}

/// A quaternion input (w, x, y, z) of the variables `slots`: refused, naming `name` and the value, unless its
/// norm is within (0.5, 1.5); normalised (importers round-trip unit quaternions through text).
pub(crate) fn unit_quat(v: &Values, slots: &[usize; 4], name: &str) -> Result<controllers::math::Quat, String> {
    let a = v.reals(slots);
    let q = controllers::math::Quat::from_array(a);
    let n = q.norm();
    if !(n > 0.5 && n < 1.5) {
        return Err(format!("{name} = {a:?} is not a unit quaternion (norm {n})"));
    }
    Ok(q.normalized())
}

/// Most internal steps one fmi2DoStep takes, for the fixed-period models (AdmittanceFtc, MujocoPlant:
/// [`sub_steps`]) and the DMPs (RK4 steps of at most `dt_internal`: [`internal_steps`]). A step of
/// h = 1e5 s would otherwise run for minutes and cannot be cancelled: 100 000 is about 0.5 s of the
/// slowest model (AdmittanceFtc, MujocoPlant: 4-6 µs per period, benches/).
pub(crate) const MAX_SUB_STEPS: usize = 100_000;

/// The number of periods of `period` in a communication step `h`, if `h` is a whole multiple of it (to
/// 1e-6 of a period: importers accumulate time) and within [`MAX_SUB_STEPS`]; the message otherwise
/// names `what` the period is.
pub(crate) fn sub_steps(h: f64, period: f64, what: &str) -> Result<usize, String> {
    let n = (h / period).round();
    if !(n >= 1.0 && (n * period - h).abs() <= 1e-6 * period) {
        return Err(format!(
            "communicationStepSize = {h} s is not a whole multiple of {what} = {period} s (h / {what} = {}): step with a multiple of it",
            h / period
        ));
    }
    within_budget(h, n, period, what)
}

/// The number of internal steps of a model that cuts any communication step `h` into equal steps of at
/// most `max_step` (the DMPs: ceil(h / dt_internal), no partial last step; a whole multiple is not
/// cut once more by rounding, as in `SpeedScaledPhase::step`), refused beyond [`MAX_SUB_STEPS`] with a
/// message naming `what` the step limit is.
pub(crate) fn internal_steps(h: f64, max_step: f64, what: &str) -> Result<usize, String> {
    within_budget(h, (h / max_step * (1.0 - 1e-12)).ceil().max(1.0), max_step, what)
}

fn within_budget(h: f64, n: f64, period: f64, what: &str) -> Result<usize, String> {
    if n > MAX_SUB_STEPS as f64 {
        return Err(format!(
            "communicationStepSize = {h} s is {n} internal steps of {what} = {period} s; one fmi2DoStep takes at most {MAX_SUB_STEPS} (split it into steps of at most {} s)",
            MAX_SUB_STEPS as f64 * period
        ));
    }
    Ok(n as usize)
}

pub struct Factory {
    pub info: &'static ModelInfo,
    pub create: fn(&Instantiation) -> Result<Box<dyn Model>, String>,
}

/// Every model with an adapter. A test checks that every modelDescription has one.
pub static FACTORIES: &[Factory] = &[
    Factory { info: &tables::pd_baseline::INFO, create: pd_baseline::create },
    Factory { info: &tables::pd_baseline6::INFO, create: pd_baseline::create6 },
    Factory { info: &tables::cartesian_dmp::INFO, create: cartesian_dmp::create },
    Factory { info: &tables::admittance_ftc::INFO, create: admittance_ftc::create },
    Factory { info: &tables::admittance_ftc6::INFO, create: admittance_ftc::create6 },
    Factory { info: &tables::bimanual_dmp::INFO, create: bimanual_dmp::create },
    Factory { info: &tables::bimanual_impedance::INFO, create: bimanual_impedance::create },
    Factory { info: &tables::symmetric_pro_mp::INFO, create: symmetric_promp::create },
    Factory { info: &tables::joint_quintic::INFO, create: joint_quintic::create },
    Factory { info: &tables::mujoco_plant::INFO, create: mujoco_plant::create },
    Factory { info: &tables::mujoco_plant6::INFO, create: mujoco_plant::create6 },
    Factory { info: &tables::mujoco_plant_bimanual::INFO, create: mujoco_plant::create_bimanual },
];

pub fn factory(info: &ModelInfo) -> Option<&'static Factory> {
    FACTORIES.iter().find(|f| f.info.guid == info.guid)
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_model_description_has_an_adapter() {
        for m in super::tables::MODELS {
            assert!(super::factory(m).is_some(), "{} has no adapter in models/mod.rs", m.identifier);
        }
    }
}
