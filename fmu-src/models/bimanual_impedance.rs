//! `BimanualImpedance`: seed 004's bimanual task-space impedance law in absolute/relative coordinates
//! with compliance estimation and stiffness adaptation (docs/methods.md §E.2–E.6;
//! `controllers::bimanual_impedance::BimanualImpedance`) for the two 7-DOF arms of a rig, as a
//! **sampled** controller.
//!
//! # Timing
//! Each `fmi2DoStep(t, h)` evaluates the law once with the inputs at t and writes the outputs, which
//! are held until the next step (ModelStructure `dependencies=""`): the torques read after
//! `fmi2DoStep(t, h)` are the ones to apply over [t, t + h]. The law itself is static; the only
//! dynamic state is the §E.4 estimator (one update per step — its forgetting factor is per sample, so
//! step with a constant h), its wrench pre-filter (`estimator_filter`, run every step), the W_a switch
//! (`wa_blend_time`: at a step whose W_a differs from the previous step's the absolute reference is
//! re-anchored to the actual absolute pose and blended back to `abs.*_ref` by minimum jerk; `abs.e`
//! is the error to that blended reference) and the saturation episode flags. Before the first step the outputs show the
//! hold torque h_e(q) (gravity of the nominal rig, clamped), K = κ, Σ = 0 and the task error at the
//! inputs.
//!
//! # Parameters
//! Tunable parameters (κ, K_min, M_d, ξ, λ, K_n, K_f, k_jl, α_s, thresholds, estimator_filter,
//! wa_blend_time) may change between steps: the next step rebuilds the controller (allocates once, logged
//! under logEvents) and carries the estimator, the pre-filter and the W_a switch over. `rig`, `sigma_profile` and `tool_offset` are fixed; the profile is loaded at
//! `fmi2EnterInitializationMode` from a path, or from a file name in `resources/`.
//!
//! # Frames and signs
//! Everything is in the rig's common base frame. The wrench inputs are the ones the environment applies
//! **to** each tool (a sensor reading, §E.3 note); the desired wrenches `abs.f_ref` … are in the same
//! sense (the reading wanted at equilibrium). Arm 2's orientation enters the coordinates as `q₂ * o`
//! with o = `tool_offset` (§E.1; set it equal to the BimanualDmp model's offset).
//!
//! # Errors and warnings
//! Out-of-range or non-finite values are refused by fmi2SetReal. Inputs the library rejects (a
//! reference quaternion that is not unit, adaptation enabled without a profile, phase outside (0, 1])
//! make `fmi2DoStep` return fmi2Error naming the value; state and outputs keep their last valid values.
//! Torques beyond a joint's limit are clamped; each saturation episode is logged once (logStatusWarning)
//! and counted (`saturation_episodes`).

use super::{Instantiation, Model};
use crate::fmu_state::{decode, encode};
use crate::log;
use crate::logger::{Category, Logger};
use crate::model_info::tables::bimanual_impedance as var;
use crate::types::*;
use crate::values::Values;
use controllers::bimanual_impedance::adaptation::AxisPair;
use controllers::bimanual_impedance::controller::{BimanualImpedance, BimanualImpedanceParams, StepInput, StepOutput};
use controllers::bimanual_impedance::impedance_law::Nominal;
use controllers::bimanual_impedance::jacobians::PairKinematics;
use controllers::bimanual_impedance::orientation_error::task_error;
use controllers::bimanual_impedance::profile::StiffnessProfile;
use controllers::bimanual_impedance::stiffness_estimation::StiffnessEstimator;
use controllers::bimanual_impedance::task_switch::TaskSwitch;
use controllers::bimanual_impedance::wrench_filter::WrenchFilter;
use controllers::dmp::bimanual::{AbsRel, AbsRelRates, Twist};
use controllers::math::quaternion::Quat;
use controllers::robot::{Payload, Rig};
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

const N: usize = 14;

/// What the FMU state holds besides the values: saturation episodes, saturation flags,
/// `warned_no_profile`, the §E.4 estimator, its wrench pre-filter and the W_a switch.
type Saved = (i32, [bool; N], bool, StiffnessEstimator, WrenchFilter, TaskSwitch);

/// The fixed parameters a loaded rig depends on: `rig`, `sigma_profile` and both payloads (bits).
type LoadKey = (String, String, [u64; 14]);

/// What was loaded for the fixed parameters `rig`, `sigma_profile` and the payloads.
#[derive(Clone)]
struct Loaded {
    key: LoadKey,
    rig: Rig,
    profile: Option<StiffnessProfile>,
}

pub struct BimanualImpedanceModel {
    resource_dir: PathBuf,
    loaded: Option<Loaded>,
    ctl: Option<BimanualImpedance>,
    limits: [f64; N],
    saturated: [bool; N],
    episodes: i32,
    /// `adapt_stiffness` without a profile was already reported.
    warned_no_profile: bool,
}

pub fn create(inst: &Instantiation) -> Result<Box<dyn Model>, String> {
    Ok(Box::new(BimanualImpedanceModel {
        resource_dir: inst.resource_dir.clone(),
        loaded: None,
        ctl: None,
        limits: [f64::INFINITY; N],
        saturated: [false; N],
        episodes: 0,
        warned_no_profile: false,
    }))
}

fn string(v: &Values, slot: usize, name: &str) -> Result<String, String> {
    v.string[slot].to_str().map(str::to_string).map_err(|_| format!("{name} is not UTF-8"))
}

/// The rig named by `rig` (resources/robots/<rig>.json, its arms from the same folder) and the profile
/// named by `sigma_profile` (a path, or a file in resources/; empty = none).
fn load(resource_dir: &Path, v: &Values) -> Result<Loaded, String> {
    let name = string(v, var::RIG, "rig")?;
    let profile_name = string(v, var::SIGMA_PROFILE, "sigma_profile")?;
    let mut rig = super::robot_file::read_rig(&resource_dir.join("robots"), &name)?;
    // The tools held beyond the F/T sensors: merged into each arm's last link (robot/payload.rs).
    for (k, arm) in rig.arms.iter_mut().enumerate() {
        let p = payload(v, k);
        *arm = arm.with_payload(&p).map_err(|e| format!("arm{}.payload refused: {e}", k + 1))?;
    }
    let profile = if profile_name.is_empty() {
        None
    } else {
        let direct = PathBuf::from(&profile_name);
        let path = if direct.is_absolute() { direct } else { resource_dir.join(&profile_name) };
        let text = super::param_file::read("sigma_profile", &profile_name, &path)?;
        Some(
            StiffnessProfile::from_json(&text, &path.display().to_string())
                .map_err(|e| format!("sigma_profile = \"{profile_name}\" refused: {e}"))?,
        )
    };
    Ok(Loaded { key: key_of(v), rig, profile })
}

fn payload(v: &Values, arm: usize) -> Payload {
    let (m, c, i) = if arm == 0 {
        (var::ARM1_PAYLOAD_MASS, var::ARM1_PAYLOAD_COM, var::ARM1_PAYLOAD_INERTIA)
    } else {
        (var::ARM2_PAYLOAD_MASS, var::ARM2_PAYLOAD_COM, var::ARM2_PAYLOAD_INERTIA)
    };
    Payload { mass: v.real[m], com: v.reals(&c), inertia: v.reals(&i) }
}

/// Both arms' joint torque limits, arm 1 joints 1–7 then arm 2 (robots/*.json).
fn torque_limits(rig: &Rig) -> [f64; N] {
    std::array::from_fn(|i| rig.arms[i / 7].links[i % 7].torque_limit)
}

fn key_of(v: &Values) -> LoadKey {
    let p = [payload(v, 0), payload(v, 1)];
    let bits: [u64; 14] = std::array::from_fn(|k| {
        let q = &p[k / 7];
        [q.mass, q.com[0], q.com[1], q.com[2], q.inertia[0], q.inertia[1], q.inertia[2]][k % 7].to_bits()
    });
    (
        v.string[var::RIG].to_string_lossy().into_owned(),
        v.string[var::SIGMA_PROFILE].to_string_lossy().into_owned(),
        bits,
    )
}

fn check(ok: bool, name: &str, x: f64, rule: &str) -> Result<(), String> {
    if ok {
        Ok(())
    } else {
        Err(format!("{name} = {x} refused: {rule}"))
    }
}

/// The library parameters from the FMU's parameters, checked with messages naming variable and value.
fn params_from(v: &Values) -> Result<BimanualImpedanceParams, String> {
    let r = |slot: usize| v.real[slot];
    let pair = |s: &[usize; 2]| AxisPair { translation: r(s[0]), rotation: r(s[1]) };
    let mut p = BimanualImpedanceParams::default();
    p.adaptation.kappa = pair(&var::KAPPA);
    p.adaptation.k_min = pair(&var::K_MIN);
    p.adaptation.mass = pair(&var::MASS);
    p.adaptation.xi = r(var::XI);
    p.lambda = r(var::LAMBDA);
    p.k_n = r(var::K_N);
    p.force_gain = r(var::K_F);
    p.joint_limit_gain = r(var::K_JL);
    p.estimator.forgetting = r(var::ALPHA_S);
    p.estimator.contact_force = r(var::CONTACT_THRESHOLD);
    p.estimator.release_force = r(var::RELEASE_THRESHOLD);
    p.estimator_filter = r(var::ESTIMATOR_FILTER);
    p.wa_blend_time = r(var::WA_BLEND_TIME);
    let o = v.reals(&var::TOOL_OFFSET);
    let n = o.iter().map(|c| c * c).sum::<f64>().sqrt();
    check((n - 1.0).abs() < 1e-6, "tool_offset norm", n, "tool_offset[1..4] must be a unit quaternion (w, x, y, z)")?;
    p.tool_offset = Quat::from_array(o);
    // (messages are formatted only on failure: this runs every step and must not allocate)
    for i in 0..2 {
        let what = ["translational", "rotational"][i];
        let (k, kmin, m) = (r(var::KAPPA[i]), r(var::K_MIN[i]), r(var::MASS[i]));
        if k.is_nan() || kmin.is_nan() || k <= kmin {
            return Err(format!(
                "kappa[{}] = {k} refused: must exceed K_min[{}] = {kmin} ({what}, docs/methods.md §E.5)",
                i + 1,
                i + 1
            ));
        }
        if m.is_nan() || m <= 0.0 {
            return Err(format!("mass[{}] = {m} refused: must be > 0", i + 1));
        }
    }
    check(p.adaptation.xi > 0.0, "xi", p.adaptation.xi, "must be > 0")?;
    check(p.lambda > 0.0, "lambda", p.lambda, "must be > 0 (docs/methods.md §E.6)")?;
    check(p.estimator.forgetting > 0.0, "alpha_s", p.estimator.forgetting, "must be in (0, 1] (docs/methods.md §E.4)")?;
    check(p.estimator_filter >= 0.0, "estimator_filter", p.estimator_filter, "must be >= 0 s (0 = raw wrench)")?;
    check(p.wa_blend_time >= 0.0, "wa_blend_time", p.wa_blend_time, "must be >= 0 s (0 = no re-anchoring)")?;
    check(p.estimator.contact_force > 0.0, "contact_threshold", p.estimator.contact_force, "must be > 0")?;
    check(
        p.estimator.release_force < p.estimator.contact_force,
        "release_threshold",
        p.estimator.release_force,
        "must be below contact_threshold",
    )?;
    p.check()?;
    Ok(p)
}

fn build(l: &Loaded, p: BimanualImpedanceParams) -> Result<BimanualImpedance, String> {
    let mut c =
        BimanualImpedance::new(l.rig.clone(), p).map_err(|e| format!("BimanualImpedance parameters refused: {e}"))?;
    c.set_profile(l.profile.clone())?;
    Ok(c)
}

fn vec3(v: &Values, s: &[usize; 3]) -> Vector3<f64> {
    Vector3::from(v.reals(s))
}

fn twist(v: &Values, lin: &[usize; 3], ang: &[usize; 3]) -> Twist {
    Twist { linear: vec3(v, lin), angular: vec3(v, ang) }
}

fn nominal(v: &Values) -> Nominal {
    Nominal {
        pose: AbsRel {
            p_a: vec3(v, &var::ABS_P_REF),
            q_a: Quat::from_array(v.reals(&var::ABS_QUAT_REF)),
            p_r: vec3(v, &var::REL_P_REF),
            q_r: Quat::from_array(v.reals(&var::REL_QUAT_REF)),
        },
        velocity: AbsRelRates {
            abs: twist(v, &var::ABS_V_REF, &var::ABS_OMEGA_REF),
            rel: twist(v, &var::REL_V_REF, &var::REL_OMEGA_REF),
        },
        acceleration: AbsRelRates {
            abs: twist(v, &var::ABS_A_REF, &var::ABS_OMEGADOT_REF),
            rel: twist(v, &var::REL_A_REF, &var::REL_OMEGADOT_REF),
        },
    }
}

fn joined(a: [f64; 7], b: [f64; 7]) -> [f64; N] {
    std::array::from_fn(|i| if i < 7 { a[i] } else { b[i - 7] })
}

fn six(f: [f64; 3], m: [f64; 3]) -> [f64; 6] {
    [f[0], f[1], f[2], m[0], m[1], m[2]]
}

fn input(v: &Values, h: f64) -> StepInput {
    let wrench = [
        six(v.reals(&var::ARM1_F_EXT), v.reals(&var::ARM1_M_EXT)),
        six(v.reals(&var::ARM2_F_EXT), v.reals(&var::ARM2_M_EXT)),
    ];
    let (af, am, rf, rm) =
        (v.reals(&var::ABS_F_REF), v.reals(&var::ABS_M_REF), v.reals(&var::REL_F_REF), v.reals(&var::REL_M_REF));
    StepInput {
        q: joined(v.reals(&var::ARM1_Q), v.reals(&var::ARM2_Q)),
        qd: joined(v.reals(&var::ARM1_QD), v.reals(&var::ARM2_QD)),
        wrench,
        nominal: nominal(v),
        desired_wrench: std::array::from_fn(|i| [af, am, rf, rm][i / 3][i % 3]),
        w_a: v.reals(&var::W_A),
        phase: v.real[var::PHASE],
        adapt: v.boolean[var::ADAPT_STIFFNESS],
        estimate: v.boolean[var::ESTIMATE_STIFFNESS],
        dt: h,
    }
}

fn split_set(v: &mut Values, abs: &[usize; 6], rel: &[usize; 6], x: &[f64; 12]) {
    v.set_reals(abs, &std::array::from_fn(|i| x[i]));
    v.set_reals(rel, &std::array::from_fn(|i| x[6 + i]));
}

fn write_torques(v: &mut Values, tau: &[f64; N]) {
    v.set_reals(&var::ARM1_TAU, &std::array::from_fn(|i| tau[i]));
    v.set_reals(&var::ARM2_TAU, &std::array::from_fn(|i| tau[7 + i]));
}

impl BimanualImpedanceModel {
    fn ensure_loaded(&mut self, v: &Values, log: &Logger) -> Result<(), String> {
        if self.loaded.as_ref().is_some_and(|l| l.key == key_of(v)) {
            return Ok(());
        }
        let l = load(&self.resource_dir, v)?;
        log!(
            log,
            Category::Events,
            "rig \"{}\" loaded; stiffness profile: {}",
            l.key.0,
            if l.profile.is_some() { l.key.1.as_str() } else { "none" }
        );
        self.limits = torque_limits(&l.rig);
        self.loaded = Some(l);
        Ok(())
    }

    fn build(&self, p: BimanualImpedanceParams) -> Result<BimanualImpedance, String> {
        build(self.loaded.as_ref().ok_or("the rig is not loaded")?, p)
    }

    /// The outputs before the first step: hold torque (nominal gravity, clamped), K = κ, Σ = 0 and the
    /// task error of the inputs (when they are valid).
    fn write_pre_step(&self, v: &mut Values) {
        let q = joined(v.reals(&var::ARM1_Q), v.reals(&var::ARM2_Q));
        let mut tau = [0.0; N];
        let mut err = [0.0; 12];
        if let Some(l) = &self.loaded {
            let g = l.rig.gravity_torque(&q);
            tau = std::array::from_fn(
                |i| if g[i].is_finite() { g[i].clamp(-self.limits[i], self.limits[i]) } else { 0.0 },
            );
            if let Ok(p) = params_from(v) {
                let k = PairKinematics::new(&l.rig, &q, &[0.0; N], &p.tool_offset);
                let e = task_error(&nominal(v).pose, &k.geometry);
                if e.iter().all(|x| x.is_finite()) {
                    err = std::array::from_fn(|i| e[i]);
                }
            }
        }
        write_torques(v, &tau);
        let kappa = AxisPair { translation: v.real[var::KAPPA[0]], rotation: v.real[var::KAPPA[1]] }.expand();
        split_set(v, &var::ABS_K, &var::REL_K, &kappa);
        split_set(v, &var::ABS_SIGMA, &var::REL_SIGMA, &[0.0; 12]);
        split_set(v, &var::ABS_E, &var::REL_E, &err);
        v.integer[var::SATURATION_EPISODES] = self.episodes;
    }

    /// Clamps, writes the outputs and logs the saturation episodes that start now.
    fn write_step(&mut self, v: &mut Values, o: &StepOutput, t: f64, log: &Logger) -> bool {
        let mut tau = o.law.tau;
        let mut warned = false;
        for (i, (x, was)) in tau.iter_mut().zip(self.saturated.iter_mut()).enumerate() {
            let lim = self.limits[i];
            let sat = x.abs() > lim;
            if sat && !*was {
                warned = true;
                self.episodes = self.episodes.saturating_add(1);
                log!(
                    log,
                    Category::Warning,
                    "t = {t}: arm{}.tau[{}] saturated: the law commands {} N.m, the limit is +-{lim} N.m; output clamped (logged once per episode)",
                    i / 7 + 1,
                    i % 7 + 1,
                    *x
                );
            }
            *was = sat;
            *x = x.clamp(-lim, lim);
        }
        write_torques(v, &tau);
        split_set(v, &var::ABS_K, &var::REL_K, &o.k);
        split_set(v, &var::ABS_SIGMA, &var::REL_SIGMA, &o.sigma);
        split_set(v, &var::ABS_E, &var::REL_E, &o.law.error);
        v.integer[var::SATURATION_EPISODES] = self.episodes;
        warned
    }

    /// Rebuilds when a tunable parameter changed, carrying the estimator over.
    fn sync_parameters(&mut self, v: &Values, log: &Logger) -> Result<(), String> {
        let want = params_from(v)?;
        let ctl = self.ctl.as_ref().ok_or("the controller is not initialized")?;
        if *ctl.params() == want {
            return Ok(());
        }
        let carried = ctl.estimator().with_params(want.estimator)?;
        let (filter, switch) = ctl.filters();
        let mut next = self.build(want)?;
        next.set_estimator(carried)?;
        next.set_filters(filter, switch)?;
        self.ctl = Some(next);
        log!(
            log,
            Category::Events,
            "tunable parameters changed: controller rebuilt, the stiffness estimator, its wrench filter and the W_a switch carried over"
        );
        Ok(())
    }
}

impl Model for BimanualImpedanceModel {
    fn enter_initialization(&mut self, v: &mut Values, log: &Logger) -> Result<(), String> {
        self.ensure_loaded(v, log)
    }

    fn initialize(&mut self, v: &mut Values, log: &Logger) -> Result<(), String> {
        self.ensure_loaded(v, log)?;
        let ctl = self.build(params_from(v)?)?;
        self.saturated = [false; N];
        self.episodes = 0;
        self.warned_no_profile = false;
        self.ctl = Some(ctl);
        self.write_pre_step(v);
        log!(log, Category::Events, "BimanualImpedance ready: rig \"{}\"", self.loaded.as_ref().unwrap().key.0);
        Ok(())
    }

    fn evaluate(&mut self, v: &mut Values, _: &Logger) -> fmi2Status {
        if self.ctl.is_none() {
            self.write_pre_step(v);
        }
        fmi2OK
    }

    fn do_step(&mut self, v: &mut Values, t: f64, h: f64, log: &Logger) -> Result<fmi2Status, String> {
        self.sync_parameters(v, log)?;
        let mut u = input(v, h);
        let mut warned = false;
        let ctl = self.ctl.as_mut().unwrap();
        if u.adapt && ctl.profile().is_none() {
            // Documented fallback: K = κ, once-per-run warning (not an error: refinement runs may switch
            // the flag on before a profile exists).
            u.adapt = false;
            if !self.warned_no_profile {
                self.warned_no_profile = true;
                warned = true;
                log!(log, Category::Warning, "t = {t}: adapt_stiffness = true but sigma_profile is empty: stiffness stays at kappa (logged once)");
            }
        }
        let o = ctl.step(&u).map_err(|e| {
            format!("t = {t}: input rejected — {e}; the estimator and the outputs keep their last valid values")
        })?;
        warned |= self.write_step(v, &o, t, log);
        Ok(if warned { fmi2Warning } else { fmi2OK })
    }

    fn reset(&mut self) {
        self.ctl = None;
        self.saturated = [false; N];
        self.episodes = 0;
        self.warned_no_profile = false;
    }

    /// `None` before initialization.
    fn save_state(&self, out: &mut Vec<u8>) {
        let saved: Option<Saved> = self.ctl.as_ref().map(|c| {
            let (filter, switch) = c.filters();
            (self.episodes, self.saturated, self.warned_no_profile, *c.estimator(), filter, switch)
        });
        encode(&saved, out);
    }

    /// Loads the rig and profile of the restored values (unless the ones in use fit) and builds the
    /// controller before anything is replaced, so a refused state changes nothing.
    fn restore_state(&mut self, v: &Values, data: &[u8], _: &Logger) -> Result<(), String> {
        let saved: Option<Saved> = decode(data, "BimanualImpedance state")?;
        let fresh = match &self.loaded {
            Some(l) if l.key == key_of(v) => None,
            _ => Some(load(&self.resource_dir, v)),
        };
        let Some((episodes, saturated, warned_no_profile, estimator, filter, switch)) = saved else {
            if let Some(Ok(l)) = fresh {
                self.limits = torque_limits(&l.rig);
                self.loaded = Some(l);
            }
            self.reset();
            return Ok(());
        };
        let bad = |what: &str| format!("BimanualImpedance state: {what}");
        if episodes < 0 {
            return Err(bad("episode counter out of range"));
        }
        let fresh = fresh.transpose()?;
        let params = params_from(v)?;
        let l = fresh.as_ref().or(self.loaded.as_ref()).ok_or_else(|| bad("the rig is not loaded"))?;
        let ctl = build(l, params)
            .and_then(|mut c| {
                c.set_estimator(estimator)?;
                c.set_filters(filter, switch)?;
                Ok(c)
            })
            .map_err(|e| bad(&e))?;
        if let Some(l) = fresh {
            self.limits = torque_limits(&l.rig);
            self.loaded = Some(l);
        }
        self.ctl = Some(ctl);
        self.episodes = episodes;
        self.saturated = saturated;
        self.warned_no_profile = warned_no_profile;
        Ok(())
    }
}
