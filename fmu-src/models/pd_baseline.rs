//! `PdBaseline`: joint PD + feed-forward with torque saturation (`controllers::pd`).

use super::{Instantiation, Model};
use crate::logger::{Category, Logger};
use crate::model_info::tables::pd_baseline as var;
use crate::types::*;
use crate::values::Values;
use controllers::pd::{pd_torque, Saturation};

const N: usize = 7;

pub struct PdBaseline {
    saturation: Saturation<N>,
}

pub fn create(_: &Instantiation) -> Result<Box<dyn Model>, String> {
    Ok(Box::new(PdBaseline { saturation: Saturation::default() }))
}

impl Model for PdBaseline {
    fn evaluate(&mut self, v: &mut Values, log: &Logger) -> fmi2Status {
        let mut tau = pd_torque(
            &v.reals(&var::KP),
            &v.reals(&var::KD),
            &v.reals(&var::Q),
            &v.reals(&var::QD),
            &v.reals(&var::Q_REF),
            &v.reals(&var::QD_REF),
            &v.reals(&var::TAU_FF),
        );
        let unsaturated = tau;
        let tau_max = v.reals(&var::TAU_MAX);
        let started = self.saturation.apply(&mut tau, &tau_max);
        v.set_reals(&var::TAU, &tau);
        let mut status = fmi2OK;
        for i in 0..N {
            if started[i] {
                status = fmi2Warning;
                crate::log!(
                    log,
                    Category::Warning,
                    "tau[{}] saturated: commanded {} N.m exceeds tau_max[{}] = {} N.m; output clamped (logged once per episode)",
                    i + 1,
                    unsaturated[i],
                    i + 1,
                    tau_max[i]
                );
            }
        }
        status
    }

    fn do_step(&mut self, _: &mut Values, _: f64, _: f64, _: &Logger) -> Result<fmi2Status, String> {
        Ok(fmi2OK) // no internal dynamics: the law is evaluated from the inputs at each read
    }

    fn reset(&mut self) {
        self.saturation = Saturation::default();
    }

    fn save(&self, out: &mut Vec<u8>) {
        out.extend(self.saturation.active.iter().map(|&a| a as u8));
    }

    fn load(&mut self, data: &[u8]) -> Result<(), String> {
        if data.len() != N || data.iter().any(|&b| b > 1) {
            return Err(format!("PdBaseline state must be {N} saturation flags (0/1), got {} bytes", data.len()));
        }
        for i in 0..N {
            self.saturation.active[i] = data[i] == 1;
        }
        Ok(())
    }
}
