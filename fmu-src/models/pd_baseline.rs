//! `PdBaseline`: joint PD + gravity compensation from the nominal robot model + feed-forward, with
//! torque saturation (`controllers::pd`, `controllers::robot`).

use super::{Instantiation, Model};
use crate::fmu_state::{decode, encode};
use crate::logger::{Category, Logger};
use crate::model_info::tables::pd_baseline as var;
use crate::types::*;
use crate::values::Values;
use controllers::pd::{pd_torque, Saturation};
use controllers::robot::{Arm, Frame};
use std::path::PathBuf;

const N: usize = 7;

pub struct PdBaseline {
    saturation: Saturation<N>,
    robots_dir: PathBuf,
    /// The nominal model for G₀(q) and the `robot` / `base_rpy` values it was built from;
    /// `None` for `robot = "none"`.
    nominal: Option<Arm<N>>,
    loaded_for: Option<(String, [f64; 3])>,
}

pub fn create(inst: &Instantiation) -> Result<Box<dyn Model>, String> {
    Ok(Box::new(PdBaseline {
        saturation: Saturation::default(),
        robots_dir: inst.resource_dir.join("robots"),
        nominal: None,
        loaded_for: None,
    }))
}

impl PdBaseline {
    /// Builds the nominal model named by `robot` (resources/robots/<robot>.json), mounted at
    /// `base_rpy`, unless it is already the one in use.
    fn load_nominal(&mut self, v: &Values) -> Result<(), String> {
        let name = v.string[var::ROBOT].to_str().map_err(|_| "robot is not UTF-8".to_string())?.to_string();
        let rpy = v.reals(&var::BASE_RPY);
        let key = (name.clone(), rpy);
        if self.loaded_for.as_ref() == Some(&key) {
            return Ok(());
        }
        self.nominal = if name == "none" {
            None
        } else {
            let mut arm: Arm<N> = super::robot_file::read(&self.robots_dir, &name, ", or \"none\"")?;
            arm.base = Frame::from_xyz_rpy([0.0; 3], rpy); // only the orientation matters for G₀
            Some(arm)
        };
        self.loaded_for = Some(key);
        Ok(())
    }
}

impl Model for PdBaseline {
    fn enter_initialization(&mut self, v: &mut Values, _: &Logger) -> Result<(), String> {
        self.load_nominal(v)
    }

    /// `robot` and `base_rpy` may still change in initialization mode.
    fn initialize(&mut self, v: &mut Values, _: &Logger) -> Result<(), String> {
        self.load_nominal(v)
    }

    fn evaluate(&mut self, v: &mut Values, log: &Logger) -> fmi2Status {
        let q = v.reals(&var::Q);
        let mut feed_forward = v.reals(&var::TAU_FF);
        if let Some(arm) = &self.nominal {
            let g = arm.gravity_torque(&q);
            for i in 0..N {
                feed_forward[i] += g[i];
            }
        }
        let mut tau = pd_torque(
            &v.reals(&var::KP),
            &v.reals(&var::KD),
            &q,
            &v.reals(&var::QD),
            &v.reals(&var::Q_REF),
            &v.reals(&var::QD_REF),
            &feed_forward,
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

    fn outputs_depend_on_state(&self) -> bool {
        false // τ is a static function of the inputs at the communication point
    }

    fn reset(&mut self) {
        self.saturation = Saturation::default();
    }

    /// The saturation episode flags.
    fn save_state(&self, out: &mut Vec<u8>) {
        encode(&self.saturation.active, out);
    }

    fn restore_state(&mut self, v: &Values, data: &[u8], _: &Logger) -> Result<(), String> {
        let active: [bool; N] = decode(data, "PdBaseline state")?;
        self.load_nominal(v)?;
        self.saturation.active = active;
        Ok(())
    }
}
