//! `JointQuintic`: a joint reference source, the minimum-jerk quintic of `controllers::quintic`
//! (docs/methods.md §I.8), for scenarios whose controller tracks a joint motion (the WAM PD quintic).
//! The outputs are the reference at the current communication point: the start time at
//! initialization, t + h after fmi2DoStep(t, h).

use super::{Instantiation, Model};
use crate::logger::Logger;
use crate::model_info::tables::joint_quintic as var;
use crate::types::*;
use crate::values::Values;
use controllers::quintic::Quintic;

pub struct JointQuintic {
    start_time: f64,
    motion: Option<Quintic<7>>,
}

pub fn create(_: &Instantiation) -> Result<Box<dyn Model>, String> {
    Ok(Box::new(JointQuintic { start_time: 0.0, motion: None }))
}

impl JointQuintic {
    fn publish(&self, v: &mut Values, t: f64) {
        if let Some(m) = &self.motion {
            let r = m.at(t);
            v.set_reals(&var::Q_REF, &r.q);
            v.set_reals(&var::QD_REF, &r.qd);
            v.set_reals(&var::QDD_REF, &r.qdd);
        }
    }
}

impl Model for JointQuintic {
    fn start_time(&mut self, t0: f64) {
        self.start_time = t0;
    }

    /// The outputs are valid in Initialization Mode already: an importer's initial exchange (libcosim's)
    /// passes them to the controller before the first step.
    fn enter_initialization(&mut self, v: &mut Values, log: &Logger) -> Result<(), String> {
        self.initialize(v, log)
    }

    fn initialize(&mut self, v: &mut Values, _: &Logger) -> Result<(), String> {
        let m =
            Quintic::new(v.reals(&var::Q_START), v.reals(&var::Q_GOAL), v.real[var::T_START], v.real[var::DURATION])
                .map_err(|e| e.to_string())?;
        self.motion = Some(m);
        self.publish(v, self.start_time);
        Ok(())
    }

    /// Outputs are a function of time only, written by `initialize` and `do_step`.
    fn evaluate(&mut self, _: &mut Values, _: &Logger) -> fmi2Status {
        fmi2OK
    }

    fn do_step(&mut self, v: &mut Values, t: f64, h: f64, _: &Logger) -> Result<fmi2Status, String> {
        self.publish(v, t + h);
        Ok(fmi2OK)
    }

    fn reset(&mut self) {
        self.motion = None;
        self.start_time = 0.0;
    }

    /// Nothing beyond the values: the outputs there are the state, the motion follows the parameters.
    fn save_state(&self, out: &mut Vec<u8>) {
        crate::fmu_state::encode(&self.start_time, out);
    }

    fn restore_state(&mut self, v: &Values, data: &[u8], _: &Logger) -> Result<(), String> {
        let t0: f64 = crate::fmu_state::decode(data, "JointQuintic state")?;
        self.motion =
            Quintic::new(v.reals(&var::Q_START), v.reals(&var::Q_GOAL), v.real[var::T_START], v.real[var::DURATION])
                .ok();
        self.start_time = t0;
        Ok(())
    }
}
