//! `MujocoPlant` (7 joints) and `MujocoPlant6`: MuJoCo simulating the MJCF scene packed in the
//! FMU's resources (`mujoco_scene.rs`), driven by joint torques and an external push. The MuJoCo
//! library is the one in the FMU's own `binaries/<platform>/`, opened at fmi2Instantiate of this
//! model only: no other model of this library touches it.

use super::mujoco_scene::{Scene, Setup};
use super::{Instantiation, Model};
use crate::fmu_state::{decode, encode};
use crate::logger::{Category, Logger};
use crate::model_info::tables;
use crate::types::*;
use crate::values::Values;
use mujoco_rt::MuJoCo;
use std::path::{Path, PathBuf};
use std::sync::Arc;

pub struct Slots<const N: usize> {
    scene: usize,
    timestep: usize,
    q0: [usize; N],
    qd0: [usize; N],
    mass_scale: usize,
    payload_mass: usize,
    payload_com: [usize; 3],
    payload_inertia: [usize; 3],
    push_body: usize,
    f_ext_filter: usize,
    tau: [usize; N],
    push_f: [usize; 3],
    push_m: [usize; 3],
    q: [usize; N],
    qd: [usize; N],
    p: [usize; 3],
    quat: [usize; 4],
    v: [usize; 3],
    omega: [usize; 3],
    f_ext: [usize; 3],
    m_ext: [usize; 3],
}

macro_rules! slots {
    ($m:ident) => {
        Slots {
            scene: tables::$m::SCENE,
            timestep: tables::$m::TIMESTEP,
            q0: tables::$m::Q0,
            qd0: tables::$m::QD0,
            mass_scale: tables::$m::MASS_SCALE,
            payload_mass: tables::$m::PAYLOAD_MASS,
            payload_com: tables::$m::PAYLOAD_COM,
            payload_inertia: tables::$m::PAYLOAD_INERTIA,
            push_body: tables::$m::PUSH_BODY,
            f_ext_filter: tables::$m::F_EXT_FILTER,
            tau: tables::$m::TAU,
            push_f: tables::$m::PUSH_F,
            push_m: tables::$m::PUSH_M,
            q: tables::$m::Q,
            qd: tables::$m::QD,
            p: tables::$m::P,
            quat: tables::$m::QUAT,
            v: tables::$m::V,
            omega: tables::$m::OMEGA,
            f_ext: tables::$m::F_EXT,
            m_ext: tables::$m::M_EXT,
        }
    };
}

static SLOTS7: Slots<7> = slots!(mujoco_plant);
static SLOTS6: Slots<6> = slots!(mujoco_plant6);

pub struct MujocoPlant<const N: usize> {
    var: &'static Slots<N>,
    lib: Arc<MuJoCo>,
    resource_dir: PathBuf,
    scene: Option<Scene<N>>,
    /// The filtered wrench (force, torque) before the current sample (docs: f_ext_filter).
    filtered: [f64; 6],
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

fn new<const N: usize>(var: &'static Slots<N>, inst: &Instantiation) -> Result<Box<dyn Model>, String> {
    let path = library_path(&inst.resource_dir)?;
    let lib = MuJoCo::open(&path).map_err(|e| e.to_string())?;
    Ok(Box::new(MujocoPlant {
        var,
        lib: Arc::new(lib),
        resource_dir: inst.resource_dir.clone(),
        scene: None,
        filtered: [0.0; 6],
    }))
}

pub fn create(inst: &Instantiation) -> Result<Box<dyn Model>, String> {
    new(&SLOTS7, inst)
}

pub fn create6(inst: &Instantiation) -> Result<Box<dyn Model>, String> {
    new(&SLOTS6, inst)
}

fn text(v: &Values, slot: usize, name: &str) -> Result<String, String> {
    v.string[slot].to_str().map(str::to_string).map_err(|_| format!("{name} is not UTF-8"))
}

impl<const N: usize> MujocoPlant<N> {
    fn setup(&self, v: &Values) -> Result<Setup, String> {
        let r = |s: usize| v.real[s];
        let inertia = v.reals(&self.var.payload_inertia);
        let [a, b, c] = inertia;
        if a > b + c || b > a + c || c > a + b {
            return Err(format!(
                "payload.inertia = {inertia:?} refused: principal moments must satisfy the triangle inequality"
            ));
        }
        Ok(Setup {
            scene: text(v, self.var.scene, "scene")?,
            timestep: r(self.var.timestep),
            mass_scale: r(self.var.mass_scale),
            payload_mass: r(self.var.payload_mass),
            payload_com: v.reals(&self.var.payload_com),
            payload_inertia: inertia,
            push_body: text(v, self.var.push_body, "push_body")?,
        })
    }

    /// The simulation the parameters ask for, rebuilt only when they changed.
    fn ensure_scene(&mut self, v: &Values, log: &Logger) -> Result<&mut Scene<N>, String> {
        let setup = self.setup(v)?;
        if self.scene.as_ref().map(|s| &s.setup) != Some(&setup) {
            self.scene = None;
            let scene = Scene::build(&self.lib, &self.resource_dir, &setup)?;
            log.log(Category::Events, format_args!("MuJoCo {} loaded {}", self.lib.path().display(), setup.scene));
            self.scene = Some(scene);
        }
        Ok(self.scene.as_mut().expect("built above"))
    }

    fn push(&self, v: &Values) -> [f64; 6] {
        let f = v.reals(&self.var.push_f);
        let m = v.reals(&self.var.push_m);
        [f[0], f[1], f[2], m[0], m[1], m[2]]
    }

    fn publish(&self, v: &mut Values) {
        let Some(scene) = &self.scene else { return };
        let o = scene.outputs();
        v.set_reals(&self.var.q, &o.q);
        v.set_reals(&self.var.qd, &o.qd);
        v.set_reals(&self.var.p, &o.p);
        v.set_reals(&self.var.quat, &o.quat);
        v.set_reals(&self.var.v, &o.v);
        v.set_reals(&self.var.omega, &o.omega);
        let w = self.filtered;
        v.set_reals(&self.var.f_ext, &[w[0], w[1], w[2]]);
        v.set_reals(&self.var.m_ext, &[w[3], w[4], w[5]]);
    }
}

impl<const N: usize> Model for MujocoPlant<N> {
    /// The outputs in Initialization Mode are those of the start state (q0, qd0): an importer's initial
    /// exchange (libcosim's iterations) passes them to the controllers before the first step, and an
    /// AdmittanceFtc takes its start posture from them. `initialize` starts again from the values at exit.
    fn enter_initialization(&mut self, v: &mut Values, log: &Logger) -> Result<(), String> {
        self.initialize(v, log)
    }

    fn initialize(&mut self, v: &mut Values, log: &Logger) -> Result<(), String> {
        let (q0, qd0, tau, push) =
            (v.reals(&self.var.q0), v.reals(&self.var.qd0), v.reals(&self.var.tau), self.push(v));
        let scene = self.ensure_scene(v, log)?;
        scene.start(&q0, &qd0, &tau, &push);
        self.filtered = scene.wrench();
        self.publish(v);
        Ok(())
    }

    /// The outputs are written by `initialize` and `do_step`: they depend on the state only.
    fn evaluate(&mut self, _: &mut Values, _: &Logger) -> fmi2Status {
        fmi2OK
    }

    fn do_step(&mut self, v: &mut Values, _t: f64, h: f64, _: &Logger) -> Result<fmi2Status, String> {
        let (tau, push) = (v.reals(&self.var.tau), self.push(v));
        let Some(scene) = self.scene.as_mut() else {
            return Err("MujocoPlant: no simulation (not initialized)".into());
        };
        let dt = scene.timestep();
        let n = (h / dt).round();
        if n < 1.0 || (n * dt - h).abs() > 1e-9 * h.max(dt) {
            return Err(format!(
                "communication step h = {h} s refused: not a whole multiple of timestep = {dt} s (h / timestep = {})",
                h / dt
            ));
        }
        // First-order low-pass sampled at the physics step, exact discretisation (α = 1: raw).
        let t_filter = v.real[self.var.f_ext_filter];
        let alpha = if t_filter > 0.0 { 1.0 - (-dt / t_filter).exp() } else { 1.0 };
        let y = &mut self.filtered;
        scene.step(n as usize, &tau, &push, |w| {
            for k in 0..6 {
                y[k] += alpha * (w[k] - y[k]);
            }
        })?;
        self.publish(v);
        Ok(fmi2OK)
    }

    fn reset(&mut self) {
        self.scene = None;
        self.filtered = [0.0; 6];
    }

    fn save_state(&self, out: &mut Vec<u8>) {
        let state = self.scene.as_ref().map(|s| {
            let mut x = vec![0.0; s.state_size()];
            s.save(&mut x);
            x
        });
        encode(&(state, self.filtered.to_vec()), out);
    }

    fn restore_state(&mut self, v: &Values, data: &[u8], log: &Logger) -> Result<(), String> {
        let (state, filtered): (Option<Vec<f64>>, Vec<f64>) = decode(data, "MujocoPlant state")?;
        let filtered: [f64; 6] = filtered
            .try_into()
            .map_err(|f: Vec<f64>| format!("MujocoPlant state refused: {} filter values", f.len()))?;
        match state {
            None => self.scene = None,
            Some(x) => {
                let scene = self.ensure_scene(v, log)?;
                if x.len() != scene.state_size() {
                    return Err(format!(
                        "MujocoPlant state refused: {} state values, the scene has {}",
                        x.len(),
                        scene.state_size()
                    ));
                }
                scene.restore(&x);
            }
        }
        self.filtered = filtered;
        Ok(())
    }
}
