//! One MuJoCo simulation of a MujocoPlant FMU: the scene compiled with the parameters applied, the
//! ids the scene conventions name (README "MujocoPlant"), stepping and reading the outputs.
//! `Scene::step` neither allocates nor does I/O; errors are built only when MuJoCo reports one.

use mujoco_rt::{abi, Data, Model, MuJoCo, Warnings};
use std::path::Path;
use std::sync::Arc;

/// What the parameters ask of the scene; a new `Setup` rebuilds the simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct Setup {
    pub scene: String,
    pub timestep: f64,
    pub mass_scale: f64,
    pub payload_mass: f64,
    pub payload_com: [f64; 3],
    pub payload_inertia: [f64; 3],
    pub push_body: String,
}

pub struct Scene<const N: usize> {
    pub setup: Setup,
    model: Model,
    data: Data,
    qpos: [usize; N],
    dof: [usize; N],
    flange: usize,
    ft: usize,
    force: usize,
    torque: usize,
    push_body: usize,
    /// mj_step1 has run at the current state (the outputs need its kinematics; the next step reuses it).
    stage1: bool,
}

/// The outputs at the current state.
pub struct Outputs<const N: usize> {
    pub q: [f64; N],
    pub qd: [f64; N],
    pub p: [f64; 3],
    pub quat: [f64; 4],
    pub v: [f64; 3],
    pub omega: [f64; 3],
}

fn site(m: &Model, name: &str, scene: &str) -> Result<usize, String> {
    m.id(abi::OBJ_SITE, name)
        .ok_or_else(|| format!("scene = \"{scene}\" has no site '{name}' (README: MujocoPlant scenes)"))
}

/// The sensor `name` of type `ty` on site `ft`: its address in sensordata.
fn sensor(m: &Model, name: &str, ty: i32, ft: usize, scene: &str) -> Result<usize, String> {
    let what = if ty == abi::SENS_FORCE { "force" } else { "torque" };
    let id = m.id(abi::OBJ_SENSOR, name).ok_or_else(|| {
        format!(
            "scene = \"{scene}\" has no sensor '{name}' (a <{what} site=\"ft\"/> sensor; README: MujocoPlant scenes)"
        )
    })?;
    if m.sensor_type()[id] != ty || m.sensor_objid()[id] as usize != ft {
        return Err(format!("scene = \"{scene}\": sensor '{name}' must be a <{what}> sensor on site 'ft'"));
    }
    Ok(m.sensor_adr()[id] as usize)
}

impl<const N: usize> Scene<N> {
    /// Compiles `resource_dir/setup.scene` and applies the parameters (timestep, link mass scale,
    /// payload), refusing scenes that break the conventions with the name of what is missing.
    pub fn build(lib: &Arc<MuJoCo>, resource_dir: &Path, setup: &Setup) -> Result<Self, String> {
        let s = &setup.scene;
        if s.is_empty() || Path::new(s).is_absolute() || s.split(['/', '\\']).any(|c| c == "..") {
            return Err(format!("scene = \"{s}\" refused: a path inside the FMU's resources/ (e.g. scene.xml)"));
        }
        let mut model = Model::load(lib.clone(), &resource_dir.join(s)).map_err(|e| format!("scene = \"{s}\": {e}"))?;
        if model.nu() < N {
            return Err(format!("scene = \"{s}\" has {} actuators; this FMU drives {N} arm joints", model.nu()));
        }
        let mut qpos = [0; N];
        let mut dof = [0; N];
        let mut bodies = [0; N];
        for i in 0..N {
            let joint = model.actuator_trnid()[2 * i] as usize;
            if model.actuator_trntype()[i] != abi::TRN_JOINT || model.jnt_type()[joint] != abi::JNT_HINGE {
                return Err(format!(
                    "scene = \"{s}\": actuator {} (tau[{}]) must drive a hinge joint directly (the first {N} actuators are the arm's motors, in joint order)",
                    i,
                    i + 1
                ));
            }
            qpos[i] = model.jnt_qposadr()[joint] as usize;
            dof[i] = model.jnt_dofadr()[joint] as usize;
            bodies[i] = model.jnt_bodyid()[joint] as usize;
        }
        let flange = site(&model, "flange", s)?;
        let ft = site(&model, "ft", s)?;
        let force = sensor(&model, "flange_force", abi::SENS_FORCE, ft, s)?;
        let torque = sensor(&model, "flange_torque", abi::SENS_TORQUE, ft, s)?;
        let push_body = model
            .body(&setup.push_body)
            .ok_or_else(|| format!("push_body = \"{}\": scene = \"{s}\" has no body of that name", setup.push_body))?;
        model.set_timestep(setup.timestep);
        for &b in &bodies {
            model.body_mass_mut()[b] *= setup.mass_scale;
            for k in 0..3 {
                model.body_inertia_mut()[3 * b + k] *= setup.mass_scale;
            }
        }
        if setup.payload_mass > 0.0 || setup.payload_inertia.iter().any(|&x| x > 0.0) {
            let b = model.body("payload").ok_or_else(|| {
                format!("payload.mass = {}: scene = \"{s}\" has no body 'payload' to carry it", setup.payload_mass)
            })?;
            model.body_mass_mut()[b] = setup.payload_mass;
            model.body_ipos_mut()[3 * b..3 * b + 3].copy_from_slice(&setup.payload_com);
            model.body_inertia_mut()[3 * b..3 * b + 3].copy_from_slice(&setup.payload_inertia);
        }
        let mut data = Data::new(&model).map_err(|e| e.to_string())?;
        model.set_const(&mut data);
        Ok(Scene { setup: setup.clone(), model, data, qpos, dof, flange, ft, force, torque, push_body, stage1: false })
    }

    /// The scene's initial state with the arm at (q0, qd0), everything computed there.
    pub fn start(&mut self, q0: &[f64; N], qd0: &[f64; N], tau: &[f64; N], push: &[f64; 6]) {
        self.data.reset(&self.model);
        for i in 0..N {
            self.data.qpos_mut()[self.qpos[i]] = q0[i];
            self.data.qvel_mut()[self.dof[i]] = qd0[i];
        }
        self.set_inputs(tau, push);
        self.data.forward(&self.model);
        self.stage1 = true;
    }

    fn set_inputs(&mut self, tau: &[f64; N], push: &[f64; 6]) {
        self.data.ctrl_mut()[..N].copy_from_slice(tau);
        let b = self.push_body;
        self.data.xfrc_applied_mut()[6 * b..6 * b + 6].copy_from_slice(push);
    }

    /// `n` physics steps with the inputs held; `sample` sees the measured wrench of each step (at the
    /// state it started from). Stops at the first step in which MuJoCo reports a diverging state.
    pub fn step(
        &mut self,
        n: usize,
        tau: &[f64; N],
        push: &[f64; 6],
        mut sample: impl FnMut(&[f64; 6]),
    ) -> Result<(), String> {
        self.set_inputs(tau, push);
        let before = self.data.warnings();
        for _ in 0..n {
            if !self.stage1 {
                self.data.step1(&self.model);
            }
            self.data.step2(&self.model);
            self.stage1 = false;
            let w = self.data.warnings();
            if w != before {
                return Err(self.diverged(before, w));
            }
            sample(&self.wrench());
        }
        self.data.step1(&self.model);
        self.stage1 = true;
        Ok(())
    }

    #[cold]
    fn diverged(&self, before: Warnings, now: Warnings) -> String {
        let text = mujoco_rt::take_log_message();
        format!(
            "MuJoCo: the simulation diverged at t = {:.6} s ({}; bad qpos/qvel/qacc/ctrl counts {:?} -> {:?}); \
             MuJoCo reset its state. Restore an earlier FMU state, lower the gains or the timestep",
            self.data.time(),
            if text.is_empty() { "no message" } else { &text },
            [before.bad_qpos, before.bad_qvel, before.bad_qacc, before.bad_ctrl],
            [now.bad_qpos, now.bad_qvel, now.bad_qacc, now.bad_ctrl],
        )
    }

    /// The wrench the environment applies to the tool, world axes, about site `ft` (force, torque):
    /// MuJoCo's force/torque sensors give the tool's reaction on its parent in the site frame.
    pub fn wrench(&self) -> [f64; 6] {
        let s = self.data.sensordata();
        let r = &self.data.site_xmat()[9 * self.ft..9 * self.ft + 9];
        let mut w = [0.0; 6];
        for i in 0..3 {
            for k in 0..3 {
                w[i] -= r[3 * i + k] * s[self.force + k];
                w[3 + i] -= r[3 * i + k] * s[self.torque + k];
            }
        }
        w
    }

    pub fn outputs(&self) -> Outputs<N> {
        let d = &self.data;
        let vel = d.site_velocity(&self.model, self.flange);
        let f = self.flange;
        Outputs {
            q: std::array::from_fn(|i| d.qpos()[self.qpos[i]]),
            qd: std::array::from_fn(|i| d.qvel()[self.dof[i]]),
            p: [d.site_xpos()[3 * f], d.site_xpos()[3 * f + 1], d.site_xpos()[3 * f + 2]],
            quat: d.mat_to_quat(&d.site_xmat()[9 * f..9 * f + 9]),
            v: [vel[3], vel[4], vel[5]],
            omega: [vel[0], vel[1], vel[2]],
        }
    }

    pub fn timestep(&self) -> f64 {
        self.model.timestep()
    }

    pub fn state_size(&self) -> usize {
        self.data.state_size(&self.model)
    }
    pub fn save(&self, out: &mut [f64]) {
        self.data.get_state(&self.model, out)
    }
    /// Restores a state of [`Scene::save`] (of a scene built from the same setup).
    pub fn restore(&mut self, state: &[f64]) {
        self.data.set_state(&self.model, state);
        self.data.step1(&self.model);
        self.stage1 = true;
    }
}
