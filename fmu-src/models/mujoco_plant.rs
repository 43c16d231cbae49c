//! `MujocoPlant` (one 7-joint arm), `MujocoPlant6` (one 6-joint arm) and `MujocoPlantBimanual` (a
//! rig of two 7-joint arms, names prefixed `arm1.`/`arm2.`): MuJoCo simulating the MJCF scene packed
//! in the FMU's resources (`mujoco_scene.rs`), driven by joint torques and external pushes. The
//! MuJoCo library is the one in the FMU's own `binaries/<platform>/`, opened at fmi2Instantiate of
//! these models only: no other model of this library touches it.

use super::mujoco_scene::{Payload, Scene, Schedule, Setup};
use super::{Instantiation, Model};
use crate::fmu_state::{decode, encode};
use crate::logger::{Category, Logger};
use crate::model_info::tables;
use crate::types::*;
use crate::values::Values;
use controllers::numerics::low_pass::LowPass;
use mujoco_rt::MuJoCo;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The slots of one arm's variables.
pub struct ArmSlots<const N: usize> {
    q0: [usize; N],
    qd0: [usize; N],
    payload_mass: usize,
    payload_com: [usize; 3],
    payload_inertia: [usize; 3],
    tau: [usize; N],
    q: [usize; N],
    qd: [usize; N],
    p: [usize; 3],
    quat: [usize; 4],
    v: [usize; 3],
    omega: [usize; 3],
    f_ext: [usize; 3],
    m_ext: [usize; 3],
}

pub struct Slots<const N: usize, const A: usize> {
    scene: usize,
    timestep: usize,
    mass_scale: usize,
    push_body: usize,
    f_ext_filter: usize,
    push_f: [usize; 3],
    push_m: [usize; 3],
    schedule: [usize; 3],
    schedule_f: [usize; 3],
    schedule_m: [usize; 3],
    arms: [ArmSlots<N>; A],
    /// The scene's name prefix of each arm.
    prefixes: [&'static str; A],
}

/// `ArmSlots` from one arm's generated constants (`Q0`, … or `ARM1_Q0`, …).
macro_rules! arm {
    ($m:ident, $q0:ident, $qd0:ident, $pm:ident, $pc:ident, $pi:ident, $tau:ident, $q:ident, $qd:ident, $p:ident, $quat:ident, $v:ident, $om:ident, $f:ident, $mm:ident) => {
        ArmSlots {
            q0: tables::$m::$q0,
            qd0: tables::$m::$qd0,
            payload_mass: tables::$m::$pm,
            payload_com: tables::$m::$pc,
            payload_inertia: tables::$m::$pi,
            tau: tables::$m::$tau,
            q: tables::$m::$q,
            qd: tables::$m::$qd,
            p: tables::$m::$p,
            quat: tables::$m::$quat,
            v: tables::$m::$v,
            omega: tables::$m::$om,
            f_ext: tables::$m::$f,
            m_ext: tables::$m::$mm,
        }
    };
}

macro_rules! slots {
    ($m:ident, $arms:expr, $prefixes:expr) => {
        Slots {
            scene: tables::$m::SCENE,
            timestep: tables::$m::TIMESTEP,
            mass_scale: tables::$m::MASS_SCALE,
            push_body: tables::$m::PUSH_BODY,
            f_ext_filter: tables::$m::F_EXT_FILTER,
            push_f: tables::$m::PUSH_F,
            push_m: tables::$m::PUSH_M,
            schedule: [
                tables::$m::PUSH_SCHEDULE_T0,
                tables::$m::PUSH_SCHEDULE_DURATION,
                tables::$m::PUSH_SCHEDULE_RAMP,
            ],
            schedule_f: tables::$m::PUSH_SCHEDULE_F,
            schedule_m: tables::$m::PUSH_SCHEDULE_M,
            arms: $arms,
            prefixes: $prefixes,
        }
    };
}

/// A one-arm build's slots (its constants carry no prefix).
macro_rules! one_arm {
    ($m:ident) => {
        slots!(
            $m,
            [arm!(
                $m,
                Q0,
                QD0,
                PAYLOAD_MASS,
                PAYLOAD_COM,
                PAYLOAD_INERTIA,
                TAU,
                Q,
                QD,
                P,
                QUAT,
                V,
                OMEGA,
                F_EXT,
                M_EXT
            )],
            [""]
        )
    };
}

static SLOTS7: Slots<7, 1> = one_arm!(mujoco_plant);
static SLOTS6: Slots<6, 1> = one_arm!(mujoco_plant6);
static SLOTS_RIG: Slots<7, 2> = slots!(
    mujoco_plant_bimanual,
    [
        arm!(
            mujoco_plant_bimanual,
            ARM1_Q0,
            ARM1_QD0,
            ARM1_PAYLOAD_MASS,
            ARM1_PAYLOAD_COM,
            ARM1_PAYLOAD_INERTIA,
            ARM1_TAU,
            ARM1_Q,
            ARM1_QD,
            ARM1_P,
            ARM1_QUAT,
            ARM1_V,
            ARM1_OMEGA,
            ARM1_F_EXT,
            ARM1_M_EXT
        ),
        arm!(
            mujoco_plant_bimanual,
            ARM2_Q0,
            ARM2_QD0,
            ARM2_PAYLOAD_MASS,
            ARM2_PAYLOAD_COM,
            ARM2_PAYLOAD_INERTIA,
            ARM2_TAU,
            ARM2_Q,
            ARM2_QD,
            ARM2_P,
            ARM2_QUAT,
            ARM2_V,
            ARM2_OMEGA,
            ARM2_F_EXT,
            ARM2_M_EXT
        ),
    ],
    ["arm1.", "arm2."]
);

pub struct MujocoPlant<const N: usize, const A: usize> {
    var: &'static Slots<N, A>,
    lib: Arc<MuJoCo>,
    resource_dir: PathBuf,
    scene: Option<Scene<N, A>>,
    /// Each arm's filtered wrench (force, torque), f_ext_filter's low-pass (docs/methods.md §I.7).
    filtered: [LowPass<6>; A],
    /// In Initialization Mode: the outputs follow the start parameters.
    initializing: bool,
}

/// The FMI 2.0 platform folder of this build (§2.4: binaries/<platform>/).
#[cfg(all(target_os = "linux", target_pointer_width = "64"))]
const PLATFORM: &str = "linux64";
#[cfg(all(target_os = "macos", target_pointer_width = "64"))]
const PLATFORM: &str = "darwin64";
#[cfg(all(target_os = "windows", target_pointer_width = "64"))]
const PLATFORM: &str = "win64";

/// The MuJoCo library shipped next to this FMU's binary: `<fmu>/binaries/<platform>/libmujoco.so*`.
fn library_path(resource_dir: &Path) -> Result<PathBuf, String> {
    let dir = resource_dir.parent().unwrap_or(resource_dir).join("binaries").join(PLATFORM);
    std::fs::read_dir(&dir)
        .ok()
        .and_then(|d| {
            d.flatten()
                .map(|e| e.path())
                .find(|p| p.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.starts_with("libmujoco.so")))
        })
        .ok_or_else(|| format!("no MuJoCo library (libmujoco.so*) in {}: the FMU is incomplete", dir.display()))
}

/// The MuJoCo library at `path`, opened once per process and kept open: every dlopen/dlclose of
/// libmujoco leaks ~2.4 kB (tests/fuzz memory::mujoco_library_reloads_in_bounded_memory), so an importer
/// instantiating and freeing plants in a loop would grow without bound. Instantiation only (never in
/// fmi2DoStep), so the lock is no real-time concern.
fn library(path: &std::path::Path) -> Result<Arc<MuJoCo>, String> {
    static OPEN: std::sync::Mutex<Vec<(std::path::PathBuf, Arc<MuJoCo>)>> = std::sync::Mutex::new(Vec::new());
    let mut open = OPEN.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    if let Some((_, lib)) = open.iter().find(|(p, _)| p == path) {
        return Ok(lib.clone());
    }
    let lib = Arc::new(MuJoCo::open(path).map_err(|e| e.to_string())?);
    open.push((path.to_path_buf(), lib.clone()));
    Ok(lib)
}

fn new<const N: usize, const A: usize>(
    var: &'static Slots<N, A>,
    inst: &Instantiation,
) -> Result<Box<dyn Model>, String> {
    let lib = library(&library_path(&inst.resource_dir)?)?;
    Ok(Box::new(MujocoPlant {
        var,
        lib,
        resource_dir: inst.resource_dir.clone(),
        scene: None,
        filtered: [LowPass::new(0.0, 1.0); A],
        initializing: false,
    }))
}

pub fn create(inst: &Instantiation) -> Result<Box<dyn Model>, String> {
    new(&SLOTS7, inst)
}

pub fn create6(inst: &Instantiation) -> Result<Box<dyn Model>, String> {
    new(&SLOTS6, inst)
}

pub fn create_bimanual(inst: &Instantiation) -> Result<Box<dyn Model>, String> {
    new(&SLOTS_RIG, inst)
}

fn text(v: &Values, slot: usize, name: &str) -> Result<String, String> {
    v.string[slot].to_str().map(str::to_string).map_err(|_| format!("{name} is not UTF-8"))
}

impl<const N: usize, const A: usize> MujocoPlant<N, A> {
    fn setup(&self, v: &Values) -> Result<Setup<A>, String> {
        let mut payloads = [Payload { mass: 0.0, com: [0.0; 3], inertia: [0.0; 3] }; A];
        for (k, arm) in self.var.arms.iter().enumerate() {
            let inertia = v.reals(&arm.payload_inertia);
            let [a, b, c] = inertia;
            if a > b + c || b > a + c || c > a + b {
                return Err(format!(
                    "{}payload.inertia = {inertia:?} refused: principal moments must satisfy the triangle inequality",
                    self.var.prefixes[k]
                ));
            }
            payloads[k] = Payload { mass: v.real[arm.payload_mass], com: v.reals(&arm.payload_com), inertia };
        }
        Ok(Setup {
            scene: text(v, self.var.scene, "scene")?,
            timestep: v.real[self.var.timestep],
            mass_scale: v.real[self.var.mass_scale],
            payloads,
            push_body: text(v, self.var.push_body, "push_body")?,
        })
    }

    /// The simulation the parameters ask for, rebuilt only when they changed; on failure the
    /// current one stays.
    fn ensure_scene(&mut self, v: &Values, log: &Logger) -> Result<&mut Scene<N, A>, String> {
        let setup = self.setup(v)?;
        if self.scene.as_ref().map(|s| &s.setup) != Some(&setup) {
            let scene = Scene::build(&self.lib, &self.resource_dir, &setup, &self.var.prefixes)?;
            log.log(Category::Events, format_args!("MuJoCo {} loaded {}", self.lib.path().display(), setup.scene));
            self.scene = Some(scene);
        }
        Ok(self.scene.as_mut().expect("built above"))
    }

    fn push(&self, v: &Values) -> [f64; 6] {
        let (f, m) = (v.reals(&self.var.push_f), v.reals(&self.var.push_m));
        [f[0], f[1], f[2], m[0], m[1], m[2]]
    }

    fn schedule(&self, v: &Values) -> Schedule {
        let [t0, duration, ramp] = v.reals(&self.var.schedule);
        let (f, m) = (v.reals(&self.var.schedule_f), v.reals(&self.var.schedule_m));
        Schedule { t0, duration, ramp, wrench: [f[0], f[1], f[2], m[0], m[1], m[2]] }
    }

    fn torques(&self, v: &Values) -> [[f64; N]; A] {
        std::array::from_fn(|k| v.reals(&self.var.arms[k].tau))
    }

    /// The start state (q0, qd0) with the current inputs, its outputs published.
    fn start(&mut self, v: &mut Values, log: &Logger) -> Result<(), String> {
        let q0: [[f64; N]; A] = std::array::from_fn(|k| v.reals(&self.var.arms[k].q0));
        let qd0: [[f64; N]; A] = std::array::from_fn(|k| v.reals(&self.var.arms[k].qd0));
        let (tau, push) = (self.torques(v), self.push(v));
        let tau_filter = v.real[self.var.f_ext_filter];
        let scene = self.ensure_scene(v, log)?;
        scene.start(&q0, &qd0, &tau, &push);
        let dt = scene.timestep();
        self.filtered = std::array::from_fn(|k| {
            let mut f = LowPass::new(tau_filter, dt);
            f.step(&scene.wrench(k)); // starts at the initial reading
            f
        });
        self.publish(v);
        Ok(())
    }

    fn publish(&self, v: &mut Values) {
        let Some(scene) = &self.scene else { return };
        for (k, arm) in self.var.arms.iter().enumerate() {
            let o = scene.outputs(k);
            v.set_reals(&arm.q, &o.q);
            v.set_reals(&arm.qd, &o.qd);
            v.set_reals(&arm.p, &o.p);
            v.set_reals(&arm.quat, &o.quat);
            v.set_reals(&arm.v, &o.v);
            v.set_reals(&arm.omega, &o.omega);
            let w = self.filtered[k].value();
            v.set_reals(&arm.f_ext, &[w[0], w[1], w[2]]);
            v.set_reals(&arm.m_ext, &[w[3], w[4], w[5]]);
        }
    }
}

impl<const N: usize, const A: usize> Model for MujocoPlant<N, A> {
    /// The outputs in Initialization Mode are those of the start state (q0, qd0): an importer's initial
    /// exchange (libcosim's) passes them to the controllers before the first step, and an AdmittanceFtc
    /// takes its start posture from them. `initialize` starts again from the values at exit.
    fn enter_initialization(&mut self, v: &mut Values, log: &Logger) -> Result<(), String> {
        self.start(v, log)?;
        self.initializing = true;
        Ok(())
    }

    fn initialize(&mut self, v: &mut Values, log: &Logger) -> Result<(), String> {
        self.initializing = false;
        self.start(v, log)
    }

    /// The outputs are written by `initialize` and `do_step`: they depend on the state only. In
    /// Initialization Mode they follow the parameters and inputs set there (the start state again).
    fn evaluate(&mut self, v: &mut Values, log: &Logger) -> fmi2Status {
        if !self.initializing {
            return fmi2OK;
        }
        match self.start(v, log) {
            Ok(()) => fmi2OK,
            Err(e) => {
                log.log(Category::Error, format_args!("{e}"));
                fmi2Error
            }
        }
    }

    fn do_step(&mut self, v: &mut Values, t: f64, h: f64, _: &Logger) -> Result<fmi2Status, String> {
        let (tau, push, schedule) = (self.torques(v), self.push(v), self.schedule(v));
        let Some(scene) = self.scene.as_mut() else {
            return Err("MujocoPlant: no simulation (not initialized)".into());
        };
        let dt = scene.timestep();
        let n = super::sub_steps(h, dt, "timestep")?;
        let filters = &mut self.filtered;
        scene.step(t, n, &tau, &push, &schedule, |k, w| {
            filters[k].step(w);
        })?;
        self.publish(v);
        Ok(fmi2OK)
    }

    fn reset(&mut self) {
        self.scene = None;
        self.filtered.iter_mut().for_each(LowPass::reset);
        self.initializing = false;
    }

    fn save_state(&self, out: &mut Vec<u8>) {
        let state = self.scene.as_ref().map(|s| {
            let mut x = vec![0.0; s.state_size()];
            s.save(&mut x);
            x
        });
        let filtered: Vec<f64> = self.filtered.iter().flat_map(|f| *f.value()).collect();
        encode(&(state, filtered), out);
    }

    fn restore_state(&mut self, v: &Values, data: &[u8], log: &Logger) -> Result<(), String> {
        let (state, filtered): (Option<Vec<f64>>, Vec<f64>) = decode(data, "MujocoPlant state")?;
        if filtered.len() != 6 * A {
            return Err(format!("MujocoPlant state refused: {} filter values for {A} arms", filtered.len()));
        }
        // Checked in full before anything changes (a refused state leaves the instance as it was).
        match state {
            None => self.scene = None,
            Some(x) => {
                let setup = self.setup(v)?;
                let fresh = match &self.scene {
                    Some(s) if s.setup == setup => None,
                    _ => Some(Scene::build(&self.lib, &self.resource_dir, &setup, &self.var.prefixes)?),
                };
                let size = fresh.as_ref().or(self.scene.as_ref()).expect("one of them").state_size();
                if x.len() != size {
                    return Err(format!("MujocoPlant state refused: {} state values, the scene has {size}", x.len()));
                }
                if let Some(scene) = fresh {
                    log.log(Category::Events, format_args!("MuJoCo loaded {} to restore a state", setup.scene));
                    self.scene = Some(scene);
                }
                self.scene.as_mut().expect("set above").restore(&x);
            }
        }
        self.initializing = false;
        let tau_filter = v.real[self.var.f_ext_filter];
        let dt = self.scene.as_ref().map_or(1.0, |s| s.timestep());
        for (k, f) in self.filtered.iter_mut().enumerate() {
            *f = LowPass::new(tau_filter, dt);
            f.restore(std::array::from_fn(|i| filtered[6 * k + i]), true);
        }
        Ok(())
    }
}
