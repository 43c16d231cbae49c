//! `CartesianDmp`: a learned skill (controllers::dmp::skill) streamed from an FMU — position,
//! orientation and stiffness on one canonical system (docs/methods.md §A–§C, §G), integrated
//! internally with RK4 steps of at most `dt_internal`, so the trajectory does not depend on the
//! host's communication step.
//!
//! `nu` < 0 runs the skill's reversed DMPs (docs/methods.md §D.1): the motion retraces its path
//! continuously towards the start; `phase` stays the forward phase and `done` is false while
//! running backwards. A version-1 skill (no reversed DMPs) runs the forward dynamics backward in
//! time instead (a warning is logged when it is loaded).

use super::resource_model::ResourceModel;
use super::{Instantiation, Model};
use crate::fmu_state::{decode, encode};
use crate::log;
use crate::logger::{Category, Logger};
use crate::model_info::tables::cartesian_dmp as var;
use crate::types::*;
use crate::values::Values;
use controllers::dmp::canonical::Speed;
use controllers::dmp::skill::{Skill, SkillModel, SkillState};
use std::path::Path;

/// A loaded skill and its run-time state right after loading (fmi2Reset goes back to it).
struct Loaded {
    skill: Skill,
    initial: SkillState,
}

pub struct CartesianDmp {
    model: ResourceModel<Loaded>,
}

pub fn create(inst: &Instantiation) -> Result<Box<dyn Model>, String> {
    Ok(Box::new(CartesianDmp { model: ResourceModel::new(inst) }))
}

/// Phase below which the motion counts as finished once it has settled (x(τ) = 0.01, §A.2).
const DONE_PHASE: f64 = 0.01;
/// Speeds below which the motion counts as settled [m/s, rad/s].
const SETTLED: f64 = 1e-3;

/// The skill of a model file (the resource loader's parse step).
fn open(text: &str, path: &Path, log: &Logger) -> Result<Loaded, String> {
    let model = SkillModel::from_json(text, &path.display().to_string())?;
    if model.position.is_none() || model.orientation.is_none() {
        return Err(format!("{}: a CartesianDmp needs a skill with position and orientation", path.display()));
    }
    let skill = Skill::new(model)?;
    log!(log, Category::Events, "loaded skill {} (tau = {} s)", path.display(), skill.learned_tau());
    if !skill.reversible() {
        log!(
            log,
            Category::Warning,
            "{}: the skill has no reversed DMPs (a version-1 model file): nu < 0 runs the forward dynamics backward in time, \
             which is unstable for long; re-learn it with this version of skillfmu to retrace the path (docs/methods.md §D.1)",
            path.display()
        );
    }
    Ok(Loaded { initial: skill.state(), skill })
}

impl CartesianDmp {
    fn load(&mut self, v: &Values, log: &Logger) -> Result<(), String> {
        self.model.load(&v.string[var::MODEL], |text, path| open(text, path, log))
    }

    fn skill(&mut self) -> Result<&mut Skill, String> {
        self.model.get_mut().map(|l| &mut l.skill).ok_or_else(|| "no skill loaded".to_string())
    }

    /// Goal and start overrides, τ scaling and the internal step, from the current inputs.
    fn apply_inputs(&mut self, v: &Values) -> Result<(), String> {
        let dt_internal = v.real[var::DT_INTERNAL];
        let tau_scale = v.real[var::TAU_SCALE];
        let skill = self.skill()?;
        skill.canonical_mut().max_step = dt_internal;
        skill.canonical_mut().tau = skill.learned_tau() * tau_scale; // §A.6 temporal scaling
        if v.boolean[var::START_OVERRIDE] && !skill.position.as_ref().is_some_and(|p| p.started()) {
            let p = v.reals(&var::START_P);
            skill.position.as_mut().unwrap().set_start(&p).map_err(|e| format!("start.p: {e}"))?;
            skill.orientation.as_mut().unwrap().set_start(super::unit_quat(v, &var::START_QUAT, "start.quat")?)?;
        }
        if v.boolean[var::GOAL_OVERRIDE] {
            skill.position.as_mut().unwrap().set_goal(&v.reals(&var::GOAL_P)).map_err(|e| format!("goal.p: {e}"))?;
            skill.orientation.as_mut().unwrap().set_goal(super::unit_quat(v, &var::GOAL_QUAT, "goal.quat")?)?;
            if let Some((dmp, enc)) = skill.stiffness.as_mut() {
                let k = v.reals(&var::GOAL_K);
                let mut y = [0.0; 6];
                for i in 0..6 {
                    y[i] = enc.encode(k[i]).map_err(|e| format!("goal.K[{}] = {}: {e}", i + 1, k[i]))?;
                }
                dmp.set_goal(&y)?;
            }
        }
        Ok(())
    }
}

impl Model for CartesianDmp {
    fn enter_initialization(&mut self, v: &mut Values, log: &Logger) -> Result<(), String> {
        self.load(v, log)
    }

    fn initialize(&mut self, v: &mut Values, log: &Logger) -> Result<(), String> {
        self.load(v, log)?;
        self.apply_inputs(v)?;
        self.skill()?.refresh(Speed::constant(v.real[var::NU]));
        Ok(())
    }

    fn evaluate(&mut self, v: &mut Values, _: &Logger) -> fmi2Status {
        let Some(Loaded { skill, .. }) = self.model.get() else {
            return fmi2OK; // before initialization: outputs keep their start values
        };
        // The running DMPs (the reversed ones while nu < 0).
        let (p, o) = (skill.active_position().unwrap(), skill.active_orientation().unwrap());
        let y: [f64; 3] = std::array::from_fn(|i| p.y()[i]);
        let yd: [f64; 3] = std::array::from_fn(|i| p.yd()[i]);
        let ydd: [f64; 3] = std::array::from_fn(|i| p.ydd()[i]);
        v.set_reals(&var::P, &y);
        v.set_reals(&var::V, &yd);
        v.set_reals(&var::A, &ydd);
        let q = o.q();
        v.set_reals(&var::QUAT, &[q.w, q.x, q.y, q.z]);
        let (w, wd) = (o.omega(), o.omega_dot());
        v.set_reals(&var::OMEGA, &[w.x, w.y, w.z]);
        v.set_reals(&var::OMEGADOT, &[wd.x, wd.y, wd.z]);
        // Without a stiffness part the stiffness is constant: the goal stiffness input.
        let k = skill.stiffness().map_or_else(|| v.reals(&var::GOAL_K), |(k, _, _)| k);
        v.set_reals(&var::K, &k);
        v.real[var::PHASE] = skill.phase();
        let speed = yd.iter().map(|x| x * x).sum::<f64>().sqrt().max(w.norm());
        v.boolean[var::DONE] = !skill.reversed() && skill.phase() <= DONE_PHASE && speed < SETTLED;
        fmi2OK
    }

    fn do_step(&mut self, v: &mut Values, _t: f64, h: f64, _: &Logger) -> Result<fmi2Status, String> {
        // A step beyond the budget is refused before anything changes (it would run for seconds).
        super::internal_steps(h, v.real[var::DT_INTERNAL], "dt_internal")?;
        self.apply_inputs(v)?;
        // ν is held over the communication step (zero-order hold, ν̇ = 0; docs/methods.md §D.1).
        self.skill()?.step(h, Speed::constant(v.real[var::NU]));
        Ok(fmi2OK)
    }

    fn reset(&mut self) {
        if let Some(l) = self.model.get_mut() {
            let _ = l.skill.set_state(&l.initial);
        }
    }

    /// The skill's run-time state, `None` before a skill was loaded.
    fn save_state(&self, out: &mut Vec<u8>) {
        encode(&self.model.get().map(|l| l.skill.state()), out);
    }

    fn restore_state(&mut self, v: &Values, data: &[u8], log: &Logger) -> Result<(), String> {
        match decode::<Option<SkillState>>(data, "CartesianDmp state")? {
            None => {
                self.reset();
                Ok(())
            }
            Some(s) => self.model.load_and(
                &v.string[var::MODEL],
                |t, p| open(t, p, log),
                |l| l.skill.set_state(&s).map_err(|e| e.to_string()),
            ),
        }
    }
}
