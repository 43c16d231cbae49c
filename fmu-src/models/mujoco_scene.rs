//! One MuJoCo simulation of a MujocoPlant FMU (docs/methods.md §I.7): the scene compiled with the
//! parameters applied, the ids the scene conventions name (README "MujocoPlant"), stepping and reading
//! the outputs. `A` arms of `N` joints each; a rig's names carry the arm's prefix (`arm1.`, `arm2.`).
//! `Scene::step` neither allocates nor does I/O; errors are built only when MuJoCo reports one.

use mujoco_rt::{abi, Data, Model, MuJoCo, Warnings};
use std::path::Path;
use std::sync::Arc;

/// A rigid payload in body `<prefix>payload` (mass, COM in the body frame, principal moments).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Payload {
    pub mass: f64,
    pub com: [f64; 3],
    pub inertia: [f64; 3],
}

/// What the parameters ask of the scene; a new `Setup` rebuilds the simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct Setup<const A: usize> {
    pub scene: String,
    pub timestep: f64,
    pub mass_scale: f64,
    pub payloads: [Payload; A],
    pub push_body: String,
}

/// A push scheduled by parameters (docs/methods.md §I.7): `wrench · w(t)`, w a raised-cosine ramp of `ramp` s up from `t0`
/// and down to `t0 + duration` (rectangular for ramp = 0), so a scenario needs no signal source.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Schedule {
    pub t0: f64,
    pub duration: f64,
    pub ramp: f64,
    pub wrench: [f64; 6],
}

impl Schedule {
    pub fn weight(&self, t: f64) -> f64 {
        let (start, end) = (self.t0, self.t0 + self.duration);
        if self.duration <= 0.0 || t < start || t > end {
            return 0.0;
        }
        if self.ramp <= 0.0 {
            return 1.0;
        }
        let x = ((t - start) / self.ramp).min((end - t) / self.ramp).clamp(0.0, 1.0);
        0.5 * (1.0 - (std::f64::consts::PI * x).cos())
    }
}

/// The MuJoCo ids of one arm.
struct Arm<const N: usize> {
    qpos: [usize; N],
    dof: [usize; N],
    /// `ctrl` index of each joint's motor.
    ctrl: [usize; N],
    flange: usize,
    ft: usize,
    force: usize,
    torque: usize,
}

pub struct Scene<const N: usize, const A: usize> {
    pub setup: Setup<A>,
    model: Model,
    data: Data,
    arms: [Arm<N>; A],
    push_body: usize,
    /// mj_step1 has run at the current state (the outputs need its kinematics; the next step reuses it).
    stage1: bool,
}

/// One arm's outputs at the current state.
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
        format!("scene = \"{scene}\" has no sensor '{name}' (a <{what}> sensor on the tool's ft site; README: MujocoPlant scenes)")
    })?;
    if m.sensor_type()[id] != ty || m.sensor_objid()[id] as usize != ft {
        return Err(format!("scene = \"{scene}\": sensor '{name}' must be a <{what}> sensor on the tool's ft site"));
    }
    Ok(m.sensor_adr()[id] as usize)
}

/// Whether body `b` is `ancestor` or below it.
fn under(m: &Model, mut b: usize, ancestor: usize) -> bool {
    loop {
        if b == ancestor {
            return true;
        }
        if b == 0 {
            return false;
        }
        b = m.body_parent()[b] as usize;
    }
}

/// Arm `k`'s ids: actuators k·N .. (k+1)·N are plain torque motors (one control, no dynamics, gain
/// and gear 1, no bias) on hinge joints of one chain, base to tip, that carries `<prefix>flange`; its
/// sites, sensors and bodies carry `prefix`. Returns the bodies that carry its joints too.
fn arm<const N: usize>(m: &Model, k: usize, prefix: &str, scene: &str) -> Result<(Arm<N>, [usize; N]), String> {
    let flange = site(m, &format!("{prefix}flange"), scene)?;
    let flange_body = m.site_bodyid()[flange] as usize;
    let mut qpos = [0; N];
    let mut dof = [0; N];
    let mut ctrl = [0; N];
    let mut bodies = [0; N];
    for i in 0..N {
        let a = k * N + i;
        let refuse = |why: &str| {
            Err(format!(
                "scene = \"{scene}\": actuator {a} ({prefix}tau[{}]) {why} (actuators {}..{} are arm {}'s joint torque motors, base to tip)",
                i + 1,
                k * N,
                k * N + N - 1,
                k + 1
            ))
        };
        let joint = m.actuator_trnid()[2 * a] as usize;
        if m.actuator_trntype()[a] != abi::TRN_JOINT || m.jnt_type()[joint] != abi::JNT_HINGE {
            return refuse("must drive a hinge joint directly");
        }
        let plain = m.actuator_ctrlnum()[a] == 1
            && m.actuator_dyntype()[a] == abi::DYN_NONE
            && m.actuator_gaintype()[a] == abi::GAIN_FIXED
            && m.actuator_gainprm()[abi::NGAIN * a] == 1.0
            && m.actuator_biastype()[a] == abi::BIAS_NONE
            && m.actuator_gear()[6 * m.actuator_outadr()[a] as usize] == 1.0;
        if !plain {
            return refuse("must be a <motor> with gear 1 (tau is the joint torque)");
        }
        let body = m.jnt_bodyid()[joint] as usize;
        if !under(m, flange_body, body) || (i > 0 && (body == bodies[i - 1] || !under(m, body, bodies[i - 1]))) {
            return refuse(&format!("must drive the next joint of the chain that carries site '{prefix}flange'"));
        }
        qpos[i] = m.jnt_qposadr()[joint] as usize;
        dof[i] = m.jnt_dofadr()[joint] as usize;
        ctrl[i] = m.actuator_ctrladr()[a] as usize;
        bodies[i] = body;
    }
    let ft = site(m, &format!("{prefix}ft"), scene)?;
    let force = sensor(m, &format!("{prefix}flange_force"), abi::SENS_FORCE, ft, scene)?;
    let torque = sensor(m, &format!("{prefix}flange_torque"), abi::SENS_TORQUE, ft, scene)?;
    Ok((Arm { qpos, dof, ctrl, flange, ft, force, torque }, bodies))
}

impl<const N: usize, const A: usize> Scene<N, A> {
    /// Compiles `resource_dir/setup.scene` and applies the parameters (timestep, link mass scale,
    /// payloads), refusing scenes that break the conventions with the name of what is missing.
    pub fn build(
        lib: &Arc<MuJoCo>,
        resource_dir: &Path,
        setup: &Setup<A>,
        prefixes: &[&str; A],
    ) -> Result<Self, String> {
        let s = &setup.scene;
        if s.is_empty() || Path::new(s).is_absolute() || s.split(['/', '\\']).any(|c| c == "..") {
            return Err(format!("scene = \"{s}\" refused: a path inside the FMU's resources/ (e.g. scene.xml)"));
        }
        let file = resource_dir.join(s);
        // MuJoCo reads the scene (and its includes and meshes) itself: the scene file is checked here.
        super::param_file::check("scene", s, &file)?;
        let mut model = Model::load(lib.clone(), &file).map_err(|e| format!("scene = \"{s}\": {e}"))?;
        if model.nactuator() < N * A {
            return Err(format!(
                "scene = \"{s}\" has {} actuators; this FMU drives {A} x {N} arm joints",
                model.nactuator()
            ));
        }
        if model.integrator() == abi::INT_RK4 {
            // mj_step1 + mj_step2 integrate RK4 scenes with Euler (MuJoCo's documented limit).
            return Err(format!("scene = \"{s}\": integrator RK4 cannot be stepped in the plant's split; use implicitfast (or Euler, implicit)"));
        }
        let mut arms = Vec::with_capacity(A);
        let mut scaled = vec![false; model.nbody()];
        for (k, prefix) in prefixes.iter().enumerate() {
            let (ids, bodies) = arm::<N>(&model, k, prefix, s)?;
            for &b in &bodies {
                if std::mem::replace(&mut scaled[b], true) {
                    continue; // two joints on one body: scaled once
                }
                model.body_mass_mut()[b] *= setup.mass_scale;
                for j in 0..3 {
                    model.body_inertia_mut()[3 * b + j] *= setup.mass_scale;
                }
            }
            let p = setup.payloads[k];
            if p.mass > 0.0 || p.inertia.iter().any(|&x| x > 0.0) {
                let name = format!("{prefix}payload");
                let b = model.body(&name).ok_or_else(|| {
                    format!("{prefix}payload.mass = {}: scene = \"{s}\" has no body '{name}' to carry it", p.mass)
                })?;
                model.body_mass_mut()[b] = p.mass;
                model.body_ipos_mut()[3 * b..3 * b + 3].copy_from_slice(&p.com);
                model.body_inertia_mut()[3 * b..3 * b + 3].copy_from_slice(&p.inertia);
            }
            arms.push(ids);
        }
        let push_body = model
            .body(&setup.push_body)
            .ok_or_else(|| format!("push_body = \"{}\": scene = \"{s}\" has no body of that name", setup.push_body))?;
        model.set_timestep(setup.timestep);
        let mut data = Data::new(&model).map_err(|e| e.to_string())?;
        model.set_const(&mut data);
        let arms: [Arm<N>; A] = arms.try_into().unwrap_or_else(|_| unreachable!("one entry per prefix"));
        Ok(Scene { setup: setup.clone(), model, data, arms, push_body, stage1: false })
    }

    /// The scene's initial state with arm k at (q0[k], qd0[k]), everything computed there.
    pub fn start(&mut self, q0: &[[f64; N]; A], qd0: &[[f64; N]; A], tau: &[[f64; N]; A], push: &[f64; 6]) {
        self.data.reset(&self.model);
        self.data.clear_warnings();
        for (k, arm) in self.arms.iter().enumerate() {
            for i in 0..N {
                self.data.qpos_mut()[arm.qpos[i]] = q0[k][i];
                self.data.qvel_mut()[arm.dof[i]] = qd0[k][i];
            }
        }
        self.set_torques(tau);
        self.set_push(push);
        self.data.forward(&self.model);
        self.stage1 = true;
    }

    fn set_torques(&mut self, tau: &[[f64; N]; A]) {
        for (arm, t) in self.arms.iter().zip(tau) {
            for i in 0..N {
                self.data.ctrl_mut()[arm.ctrl[i]] = t[i];
            }
        }
    }

    fn set_push(&mut self, push: &[f64; 6]) {
        let b = self.push_body;
        self.data.xfrc_applied_mut()[6 * b..6 * b + 6].copy_from_slice(push);
    }

    /// `n` physics steps of `dt` from FMU time `t` with the torques and `push` held, plus the scheduled
    /// push at each step's start time; `sample` sees each arm's measured wrench of each step (at the
    /// state it started from). Stops at the first step in which MuJoCo reports a diverging state
    /// (any bad qpos/qvel/qacc/ctrl warning: MuJoCo then resets its state, so nothing is continued).
    pub fn step(
        &mut self,
        t: f64,
        n: usize,
        tau: &[[f64; N]; A],
        push: &[f64; 6],
        schedule: &Schedule,
        mut sample: impl FnMut(usize, &[f64; 6]),
    ) -> Result<(), String> {
        self.set_torques(tau);
        self.data.clear_warnings();
        mujoco_rt::clear_log_message();
        let dt = self.model.timestep();
        for j in 0..n {
            let w = schedule.weight(t + j as f64 * dt);
            self.set_push(&std::array::from_fn(|i| push[i] + w * schedule.wrench[i]));
            if !self.stage1 {
                self.data.step1(&self.model);
            }
            self.data.step2(&self.model);
            self.stage1 = false;
            self.check_diverged()?;
            for k in 0..A {
                sample(k, &self.wrench(k));
            }
        }
        self.data.step1(&self.model);
        self.stage1 = true;
        self.check_diverged()
    }

    fn check_diverged(&self) -> Result<(), String> {
        let w = self.data.warnings();
        if w == Warnings::default() {
            Ok(())
        } else {
            Err(self.diverged(w))
        }
    }

    #[cold]
    fn diverged(&self, w: Warnings) -> String {
        let text = mujoco_rt::take_log_message();
        format!(
            "MuJoCo: the simulation diverged ({}; bad qpos/qvel/qacc/ctrl warnings {:?}); MuJoCo reset its \
             state, so the step is refused. Restore an earlier FMU state, lower the gains or the timestep",
            if text.is_empty() { "no message" } else { &text },
            [w.bad_qpos, w.bad_qvel, w.bad_qacc, w.bad_ctrl],
        )
    }

    /// The wrench the environment applies to arm k's tool, world axes, about its ft site (§I.7; force,
    /// torque): MuJoCo's force/torque sensors give the tool's reaction on its parent in the site frame.
    pub fn wrench(&self, k: usize) -> [f64; 6] {
        let a = &self.arms[k];
        let s = self.data.sensordata();
        let r = &self.data.site_xmat()[9 * a.ft..9 * a.ft + 9];
        let mut w = [0.0; 6];
        for i in 0..3 {
            for j in 0..3 {
                w[i] -= r[3 * i + j] * s[a.force + j];
                w[3 + i] -= r[3 * i + j] * s[a.torque + j];
            }
        }
        w
    }

    pub fn outputs(&self, k: usize) -> Outputs<N> {
        let (d, a) = (&self.data, &self.arms[k]);
        let vel = d.site_velocity(&self.model, a.flange);
        let f = a.flange;
        Outputs {
            q: std::array::from_fn(|i| d.qpos()[a.qpos[i]]),
            qd: std::array::from_fn(|i| d.qvel()[a.dof[i]]),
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
        self.data.clear_warnings();
        self.data.step1(&self.model);
        self.stage1 = true;
    }
}

#[cfg(test)]
mod tests {
    use super::Schedule;

    #[test]
    fn the_scheduled_push_is_admittance_contacts_raised_cosine() {
        let s = Schedule { t0: 1.5, duration: 1.0, ramp: 0.2, wrench: [10.0, 0.0, 0.0, 0.0, 0.0, 0.0] };
        // w = 0.5 (1 - cos(pi x)), x = min((t - t0)/ramp, (t0 + len - t)/ramp) clipped to [0, 1]
        for (t, w) in [(1.4, 0.0), (1.5, 0.0), (1.6, 0.5), (1.7, 1.0), (2.0, 1.0), (2.4, 0.5), (2.5, 0.0), (2.6, 0.0)] {
            assert!((s.weight(t) - w).abs() < 1e-12, "w({t}) = {} (want {w})", s.weight(t));
        }
        let rect = Schedule { ramp: 0.0, ..s };
        assert_eq!((rect.weight(1.49), rect.weight(1.5), rect.weight(2.5), rect.weight(2.51)), (0.0, 1.0, 1.0, 0.0));
        assert_eq!(Schedule::default().weight(0.0), 0.0);
    }
}
