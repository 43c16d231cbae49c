//! `BimanualDmp`: absolute and relative speed-scaled DMPs on one phase and one ν
//! (controllers::dmp::bimanual, docs/methods.md §D.1, §E.1–E.2), streaming both arms and the abs/rel
//! coordinates; ν < 0 retraces the path with the reversed DMPs (§D.1). The input `nu` reaches the DMP
//! through the first-order filter of time constant `nu_filter` (§D.1, `SpeedInput`), so a change of
//! `nu` between steps appears as ν̇ in the streamed accelerations, bounded at a jump.

use super::resource_model::ResourceModel;
use super::{Instantiation, Model};
use crate::fmu_state::{decode, encode};
use crate::log;
use crate::logger::{Category, Logger};
use crate::model_info::tables::bimanual_dmp as var;
use crate::types::*;
use crate::values::Values;
use controllers::dmp::bimanual::{ArmReference, BimanualDmp as Dmp, BimanualState, Twist};
use controllers::dmp::bimanual_file::BimanualFile;
use controllers::dmp::speed_scaled::SpeedInput;
use controllers::math::quaternion::Quat;
use nalgebra::Vector3;
use std::path::Path;

/// A loaded bimanual skill, its learned τ and its run-time state right after loading (fmi2Reset).
struct Loaded {
    dmp: Dmp,
    learned_tau: f64,
    initial: BimanualState,
}

pub struct BimanualDmp {
    model: ResourceModel<Loaded>,
    /// Whether the near-180° warning of the relative rotation is active (logged once per episode).
    near_pi: bool,
    /// `done` latches once reached (the least-squares forcing term drifts by ~0.5 mm after τ,
    /// which would otherwise make it flicker); running backwards clears it.
    done: bool,
    /// The filtered speed input ν_ext (§D.1); starts at the input `nu` at initialization.
    input: SpeedInput,
}

pub fn create(inst: &Instantiation) -> Result<Box<dyn Model>, String> {
    Ok(Box::new(BimanualDmp {
        model: ResourceModel::new(inst),
        near_pi: false,
        done: false,
        input: SpeedInput::new(1.0),
    }))
}

const SETTLED: f64 = 1e-3;

fn set3(v: &mut Values, slots: &[usize; 3], x: &Vector3<f64>) {
    v.set_reals(slots, &[x.x, x.y, x.z]);
}

fn set_quat(v: &mut Values, slots: &[usize; 4], q: &Quat) {
    v.set_reals(slots, &[q.w, q.x, q.y, q.z]);
}

/// The output slots of one pose stream (arm1, arm2, abs, rel).
struct Stream {
    p: [usize; 3],
    quat: [usize; 4],
    v: [usize; 3],
    omega: [usize; 3],
    a: [usize; 3],
    omegadot: [usize; 3],
}

const STREAMS: [Stream; 4] = [
    Stream {
        p: var::ARM1_P,
        quat: var::ARM1_QUAT,
        v: var::ARM1_V,
        omega: var::ARM1_OMEGA,
        a: var::ARM1_A,
        omegadot: var::ARM1_OMEGADOT,
    },
    Stream {
        p: var::ARM2_P,
        quat: var::ARM2_QUAT,
        v: var::ARM2_V,
        omega: var::ARM2_OMEGA,
        a: var::ARM2_A,
        omegadot: var::ARM2_OMEGADOT,
    },
    Stream {
        p: var::ABS_P,
        quat: var::ABS_QUAT,
        v: var::ABS_V,
        omega: var::ABS_OMEGA,
        a: var::ABS_A,
        omegadot: var::ABS_OMEGADOT,
    },
    Stream {
        p: var::REL_P,
        quat: var::REL_QUAT,
        v: var::REL_V,
        omega: var::REL_OMEGA,
        a: var::REL_A,
        omegadot: var::REL_OMEGADOT,
    },
];

fn write(v: &mut Values, s: &Stream, p: &Vector3<f64>, q: &Quat, vel: &Twist, acc: &Twist) {
    set3(v, &s.p, p);
    set_quat(v, &s.quat, q);
    set3(v, &s.v, &vel.linear);
    set3(v, &s.omega, &vel.angular);
    set3(v, &s.a, &acc.linear);
    set3(v, &s.omegadot, &acc.angular);
}

/// The bimanual skill of a model file (the resource loader's parse step).
fn open(text: &str, path: &Path, log: &Logger) -> Result<Loaded, String> {
    let (_, dmp) = BimanualFile::from_json(text, &path.display().to_string())?;
    let learned_tau = dmp.phase().tau();
    log!(log, Category::Events, "loaded bimanual skill {} (tau = {} s)", path.display(), learned_tau);
    Ok(Loaded { initial: dmp.state(), learned_tau, dmp })
}

/// What the FMU state holds besides the values: the DMPs' state, `near_pi`, `done`, the speed filter.
type Saved = (BimanualState, bool, bool, SpeedInput);

impl BimanualDmp {
    fn load(&mut self, v: &Values, log: &Logger) -> Result<(), String> {
        self.model.load(&v.string[var::MODEL], |text, path| open(text, path, log))
    }

    fn loaded(&mut self) -> Result<&mut Loaded, String> {
        self.model.get_mut().ok_or_else(|| "no bimanual skill loaded".to_string())
    }

    fn apply_inputs(&mut self, v: &Values) -> Result<(), String> {
        let (dt, scale) = (v.real[var::DT_INTERNAL], v.real[var::TAU_SCALE]);
        let Loaded { dmp, learned_tau, .. } = self.loaded()?;
        let tau = *learned_tau * scale;
        dmp.phase_mut().max_step = dt;
        dmp.phase_mut().set_tau(tau)?;
        if v.boolean[var::GOAL_OVERRIDE] {
            let pa = Vector3::from(v.reals(&var::GOAL_ABS_P));
            let pr = Vector3::from(v.reals(&var::GOAL_REL_P));
            let qa = super::unit_quat(v, &var::GOAL_ABS_QUAT, "goal.abs.quat")?;
            let qr = super::unit_quat(v, &var::GOAL_REL_QUAT, "goal.rel.quat")?;
            dmp.absolute_mut().set_goal(&pa, qa).map_err(|e| format!("goal.abs: {e}"))?;
            dmp.relative_mut().set_goal(&pr, qr).map_err(|e| format!("goal.rel: {e}"))?;
        }
        Ok(())
    }
}

impl Model for BimanualDmp {
    fn enter_initialization(&mut self, v: &mut Values, log: &Logger) -> Result<(), String> {
        self.load(v, log)
    }

    fn initialize(&mut self, v: &mut Values, log: &Logger) -> Result<(), String> {
        self.load(v, log)?;
        self.input = SpeedInput::new(v.real[var::NU]);
        self.apply_inputs(v)
    }

    fn evaluate(&mut self, v: &mut Values, log: &Logger) -> fmi2Status {
        let Some(Loaded { dmp, .. }) = self.model.get() else { return fmi2OK };
        let arms: &[ArmReference; 2] = dmp.arms();
        for (k, arm) in arms.iter().enumerate() {
            write(v, &STREAMS[k], &arm.pose.p, &arm.pose.q, &arm.velocity, &arm.acceleration);
        }
        let (c, rates, accel) = dmp.coordinates();
        write(v, &STREAMS[2], &c.p_a, &c.q_a, &rates.abs, &accel.abs);
        write(v, &STREAMS[3], &c.p_r, &c.q_r, &rates.rel, &accel.rel);
        let phase = dmp.phase();
        v.real[var::PHASE] = phase.bounded_phase();
        let speed = arms.iter().map(|a| a.velocity.linear.norm().max(a.velocity.angular.norm())).fold(0.0, f64::max);
        self.done = !phase.reversed() && (self.done || (phase.done() && speed < SETTLED));
        v.boolean[var::DONE] = self.done;
        let near = dmp.near_pi();
        let mut status = fmi2OK;
        if near && !self.near_pi {
            status = fmi2Warning;
            let theta = 2.0 * c.q_r.w.abs().min(1.0).acos().to_degrees();
            log!(
                log,
                Category::Warning,
                "the relative rotation is {theta:.1} deg, near 180 deg where the absolute orientation is ill-defined (docs/methods.md E.1)"
            );
        }
        self.near_pi = near;
        status
    }

    fn do_step(&mut self, v: &mut Values, _t: f64, h: f64, _: &Logger) -> Result<fmi2Status, String> {
        // A step beyond the budget is refused before anything changes (it would run for seconds).
        super::internal_steps(h, v.real[var::DT_INTERNAL], "dt_internal")?;
        self.apply_inputs(v)?;
        let (u, t_c) = (v.real[var::NU], v.real[var::NU_FILTER]);
        let mut input = self.input;
        self.loaded()?.dmp.step_input(h, u, t_c, &mut input);
        self.input = input;
        Ok(fmi2OK)
    }

    fn reset(&mut self) {
        if let Some(l) = self.model.get_mut() {
            // The initial state was taken from this DMP: its dimensions match, set_state cannot fail.
            let _ = l.dmp.set_state(&l.initial);
        }
        self.near_pi = false;
        self.done = false;
        self.input = SpeedInput::new(1.0);
    }

    /// `None` before a skill was loaded.
    fn save_state(&self, out: &mut Vec<u8>) {
        let saved: Option<Saved> = self.model.get().map(|l| (l.dmp.state(), self.near_pi, self.done, self.input));
        encode(&saved, out);
    }

    fn restore_state(&mut self, v: &Values, data: &[u8], log: &Logger) -> Result<(), String> {
        match decode::<Option<Saved>>(data, "BimanualDmp state")? {
            None => self.reset(),
            Some((s, near, done, input)) => {
                if !input.nu.is_finite() {
                    return Err(format!("BimanualDmp state: the filtered speed input {:?} is not finite", input.nu));
                }
                let restore = |l: &mut Loaded| l.dmp.set_state(&s).map_err(|e| e.to_string());
                self.model.load_and(&v.string[var::MODEL], |t, p| open(t, p, log), restore)?;
                self.near_pi = near;
                self.done = done;
                self.input = input;
            }
        }
        Ok(())
    }
}
