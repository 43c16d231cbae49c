//! `AdmittanceFtc`: variable admittance + adaptive RBF-NN finite-time backstepping controller of
//! seed 002 (docs/methods.md §F; `controllers::admittance::AdmittanceFtc`) as a **sampled** controller.
//!
//! # Timing
//! * The control period is the fixed parameter `dt` (default 1 ms = the DefaultExperiment step).
//!   The controller — nominal model, IK, RBF network, every buffer — is built at
//!   `fmi2ExitInitializationMode`, so `fmi2DoStep` never allocates. A step with
//!   `|h − dt| > 1e-6 dt` is refused with fmi2Error (the library's filters, funnel clock and
//!   adaptation are discretised with dt; `canHandleVariableCommunicationStepSize="false"`).
//! * Each `fmi2DoStep(t, h)` runs exactly one controller step with the inputs at t and writes the
//!   outputs, which are then held until the next step: τ read after `fmi2DoStep(t, h)` is the torque
//!   to apply over [t, t + h] (a master that steps the controller before the plant applies it
//!   without delay). The outputs never depend directly on the current inputs (ModelStructure
//!   `dependencies=""`); before the first step they show the hold torque G₀(q) (nominal gravity,
//!   clamped) and the references as the command, fixed at `fmi2ExitInitializationMode`.
//!
//! # Parameters
//! Tunable parameters (every gain of §F.9 and the documented extras) may change between steps: the
//! next `fmi2DoStep` rebuilds the controller with the new values and carries the whole dynamic
//! state over (admittance deviation, joint command, filters, RBF nodes and weights, counters) via
//! the library's `save`/`load`. That rebuild allocates (once per change, logged under logEvents);
//! steps without a parameter change do not. `dt`, `L` (layout of the state), `robot`,
//! `base_rpy`, `q_rest` and `rest_from_q0` are fixed.
//!
//! # Frames
//! All Cartesian inputs and outputs are in the arm's base frame (DH frame 0); `base_rpy` only turns
//! gravity (world −z) into that frame for the nominal G₀, like `PdBaseline`.
//!
//! # Events and errors
//! * Torque saturation, the approach of the funnel boundary (|e₁| in the barrier band
//!   [(1 − ε)ρ, ρ) or beyond) and funnel violations (|e₁| ≥ ρ) are logged as warnings once per
//!   episode per joint, naming the joint and the values; the step then returns fmi2Warning.
//!   `saturated[i]`, `funnel_near[i]`, `funnel_violated[i]` show the current condition,
//!   `saturation_episodes` and `funnel_violations` count episodes.
//! * Non-finite values and values outside a variable's min/max are refused by fmi2SetReal. Inputs
//!   that the library still rejects (a reference quaternion whose norm is not within 1e-3 of 1, …)
//!   make `fmi2DoStep` return fmi2Error with the library's message and the offending values; the
//!   controller state and the outputs keep their last valid values.

use super::{Instantiation, Model};
use crate::fmu_state::{decode, encode};
use crate::log;
use crate::logger::{Category, Logger};
use crate::model_info::tables::admittance_ftc as var;
use crate::types::*;
use crate::values::Values;
use controllers::admittance::{AdmittanceFtc, AdmittanceFtcOutput, AdmittanceFtcParams, CartesianInput, StepError};
use controllers::robot::{Arm, Frame, GRAVITY};
use nalgebra::{Rotation3, Vector3};
use std::path::PathBuf;

const N: usize = 7;
/// Relative tolerance between the communication step and `dt`.
const STEP_TOLERANCE: f64 = 1e-6;
/// What the FMU state holds besides the values: rest posture, approach flags, the library's flat
/// controller state.
type Saved = ([f64; N], [bool; N], Vec<f64>);

pub struct AdmittanceFtcModel {
    robots_dir: PathBuf,
    /// The nominal model (base frame = DH frame 0, gravity turned by `base_rpy`) and the
    /// `robot` / `base_rpy` values it was built from.
    nominal: Option<Arm<N>>,
    loaded_for: Option<(String, [f64; 3])>,
    /// Built at fmi2ExitInitializationMode; `None` before.
    ctl: Option<AdmittanceFtc>,
    /// State buffer of the size of `ctl`'s state (parameter-change rebuilds).
    scratch: Vec<f64>,
    /// Per joint: inside an approach episode (|e₁| ≥ (1 − ε)ρ, violation included).
    approach: [bool; N],
}

pub fn create(inst: &Instantiation) -> Result<Box<dyn Model>, String> {
    Ok(Box::new(AdmittanceFtcModel {
        robots_dir: inst.resource_dir.join("robots"),
        nominal: None,
        loaded_for: None,
        ctl: None,
        scratch: Vec::new(),
        approach: [false; N],
    }))
}

/// The nominal arm named by `robot` (resources/robots/<robot>.json): Cartesian quantities in its
/// base frame, gravity turned into that frame by `base_rpy`.
fn build_nominal(dir: &std::path::Path, v: &Values) -> Result<(Arm<N>, (String, [f64; 3])), String> {
    let name = v.string[var::ROBOT].to_str().map_err(|_| "robot is not UTF-8".to_string())?.to_string();
    let rpy = v.reals(&var::BASE_RPY);
    let mut arm: Arm<N> = super::robot_file::read(dir, &name, "")?;
    arm.base = Frame::identity();
    if rpy != [0.0; 3] {
        let r = Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
        arm.gravity = r.inverse() * Vector3::from(GRAVITY);
    }
    Ok((arm, (name, rpy)))
}

fn check(ok: bool, name: &str, x: f64, rule: &str) -> Result<(), String> {
    if ok {
        Ok(())
    } else {
        Err(format!("{name} = {x} refused: {rule}"))
    }
}

/// The library parameters from the FMU's parameters (`rest` is set by the caller), checked with
/// messages that name the variable and the value.
fn params_from(v: &Values, arm: &Arm<N>, rest: [f64; N]) -> Result<AdmittanceFtcParams, String> {
    let r = |slot: usize| v.real[slot];
    let mut p = AdmittanceFtcParams::new(r(var::DT), rest);
    p.admittance.zeta = r(var::ZETA);
    p.wrench_filter_tau = r(var::WRENCH_FILTER_TAU);
    p.joint_command.clik_gain = v.reals(&var::CLIK_GAIN);
    p.joint_command.accel_filter_tau = r(var::QDD_FILTER_TAU);
    let f = &mut p.ftc;
    f.funnel.k0 = r(var::K0);
    f.funnel.k_inf = r(var::K_INF);
    f.funnel.a = r(var::A);
    f.funnel.mu1 = v.reals(&var::MU1);
    f.funnel.mu2 = v.reals(&var::MU2);
    f.funnel.barrier_eps = r(var::BARRIER_EPS);
    f.k1 = v.reals(&var::K1);
    f.k2 = v.reals(&var::K2);
    f.h1 = v.reals(&var::H1);
    f.h2 = v.reals(&var::H2);
    f.gamma = r(var::GAMMA);
    f.c = r(var::C);
    f.beta = v.reals(&var::BETA);
    f.phi = r(var::PHI);
    f.alpha_dot_tau = r(var::ALPHA_DOT_TAU);
    f.rbf.capacity = v.integer[var::L].max(0) as usize;
    f.rbf.width_q = r(var::WIDTH_Q);
    f.rbf.width_qd = r(var::WIDTH_QD);
    f.rbf.spacing = r(var::RBF_SPACING);
    f.rbf.gain = v.reals(&var::GAMMA_ADAPT);
    f.rbf.sigma = r(var::SIGMA);
    let tau_max = v.reals(&var::TAU_MAX);
    if tau_max.iter().any(|&x| x != 0.0) {
        f.torque_limit =
            Some(std::array::from_fn(|i| if tau_max[i] > 0.0 { tau_max[i] } else { arm.links[i].torque_limit }));
    }
    // The strict bounds that a modelDescription min/max cannot express.
    let pos = "must be > 0";
    check(p.dt > 0.0, "dt", p.dt, pos)?;
    check(f.funnel.k0 > 0.0, "k0", f.funnel.k0, "must be > 0 (docs/methods.md §F.4)")?;
    check(f.funnel.k_inf > 0.0, "k_inf", f.funnel.k_inf, "must be > 0 (docs/methods.md §F.4)")?;
    for (name, mu) in [("mu1", &f.funnel.mu1), ("mu2", &f.funnel.mu2)] {
        if let Some(i) = mu.iter().position(|&m| m.is_nan() || m <= 0.0) {
            return Err(format!("{name}[{}] = {} refused: {pos}", i + 1, mu[i]));
        }
    }
    check(
        f.gamma > 0.5 && f.gamma < 1.0,
        "gamma",
        f.gamma,
        "must be in the open interval (0.5, 1) (docs/methods.md §F.4)",
    )?;
    check(f.c > 0.0, "c", f.c, pos)?;
    check(f.phi > 0.0, "phi", f.phi, pos)?;
    let eps = f.funnel.barrier_eps;
    check(eps > 0.0 && eps < 1.0, "barrier_eps", eps, "must be in the open interval (0, 1)")?;
    check(p.admittance.zeta > 0.0, "zeta", p.admittance.zeta, pos)?;
    check(f.rbf.width_q > 0.0, "width_q", f.rbf.width_q, pos)?;
    check(f.rbf.width_qd > 0.0, "width_qd", f.rbf.width_qd, pos)?;
    check(f.rbf.spacing > 0.0, "rbf_spacing", f.rbf.spacing, pos)?;
    Ok(p)
}

fn build(arm: &Arm<N>, p: AdmittanceFtcParams) -> Result<AdmittanceFtc, String> {
    AdmittanceFtc::new(arm, p).map_err(|e| format!("AdmittanceFtc parameters refused: {e}"))
}

fn input(v: &Values) -> CartesianInput {
    CartesianInput {
        p_ref: v.reals(&var::P_REF),
        v_ref: v.reals(&var::V_REF),
        a_ref: v.reals(&var::A_REF),
        quat_ref: v.reals(&var::QUAT_REF),
        omega_ref: v.reals(&var::OMEGA_REF),
        omegadot_ref: v.reals(&var::OMEGADOT_REF),
        k_ref: v.reals(&var::K_REF),
        f_ext: v.reals(&var::F_EXT),
        m_ext: v.reals(&var::M_EXT),
        q: v.reals(&var::Q),
        qd: v.reals(&var::QD),
    }
}

/// The message of a refused step, with the values the library objected to (error path only).
fn describe(e: &StepError, x: &CartesianInput, t: f64) -> String {
    let values = |what: &str| -> String {
        let show = |name: &str, a: &[f64]| -> String {
            let items: Vec<String> = a.iter().enumerate().map(|(i, v)| format!("{name}[{}] = {v}", i + 1)).collect();
            items.join(", ")
        };
        match what {
            "p_ref" => show("p_ref", &x.p_ref),
            "v_ref" => show("v_ref", &x.v_ref),
            "a_ref" => show("a_ref", &x.a_ref),
            "omega_ref" => show("omega_ref", &x.omega_ref),
            "omegadot_ref" => show("omegadot_ref", &x.omegadot_ref),
            "K_ref" => show("K_ref", &x.k_ref),
            "f_ext" => show("f_ext", &x.f_ext),
            "m_ext" => show("m_ext", &x.m_ext),
            "wrench" => format!("{}, {}", show("f_ext", &x.f_ext), show("m_ext", &x.m_ext)),
            "q" => show("q", &x.q),
            "qd" => show("qd", &x.qd),
            "quat_ref" => show("quat_ref", &x.quat_ref),
            "t" => format!("t = {t}"),
            _ => String::new(), // internal signals (q_r, …): the message says it all
        }
    };
    let detail = match e {
        StepError::NonFinite { what } | StepError::OutOfRange { what } => values(what),
        StepError::BadQuaternion => {
            let n = x.quat_ref.iter().map(|c| c * c).sum::<f64>().sqrt();
            format!("{} (norm {n}, must be within 1e-3 of 1)", values("quat_ref"))
        }
        _ => String::new(),
    };
    format!(
        "t = {t}: input rejected — {e}{}{detail}; the controller state and the outputs keep their last valid values",
        if detail.is_empty() { "" } else { ": " }
    )
}

/// Writes the outputs of one controller step.
fn write_outputs(v: &mut Values, o: &AdmittanceFtcOutput, ctl: &AdmittanceFtc) {
    let f = &o.ftc;
    v.set_reals(&var::TAU, &f.tau);
    v.set_reals(&var::TAU_UNSATURATED, &f.tau_unsaturated);
    v.set_reals(&var::P_CMD, &o.pose.p);
    v.set_reals(&var::V_CMD, &o.pose.v);
    v.set_reals(&var::QUAT_CMD, &o.pose.quat);
    v.set_reals(&var::OMEGA_CMD, &o.pose.omega);
    v.set_reals(&var::Q_CMD, &o.joint.q);
    v.set_reals(&var::QD_CMD, &o.joint.qd);
    v.set_reals(&var::QDD_CMD, &o.joint.qdd);
    v.set_reals(&var::RHO, &f.rho);
    v.set_reals(&var::E1, &f.e1);
    v.set_reals(&var::S, &f.s);
    v.set_reals(&var::W_NORM, &f.weight_norm);
    for i in 0..N {
        v.boolean[var::SATURATED[i]] = f.saturated[i];
        v.boolean[var::FUNNEL_NEAR[i]] = f.near_barrier[i];
        v.boolean[var::FUNNEL_VIOLATED[i]] = f.violation[i];
    }
    let c = ctl.ftc().counters();
    v.integer[var::FUNNEL_VIOLATIONS] = c.violation_episodes.min(i32::MAX as u64) as i32;
    v.integer[var::SATURATION_EPISODES] = c.saturation_episodes.min(i32::MAX as u64) as i32;
}

/// The outputs before the first step: hold torque G₀(q) (clamped to the torque limits), the
/// references as the command, the joint command at q, the funnel at its initial width.
fn write_pre_step_outputs(v: &mut Values, arm: Option<&Arm<N>>, limits: Option<&[f64; N]>) {
    let q = v.reals(&var::Q);
    let g = arm.map_or([0.0; N], |a| a.gravity_torque(&q));
    let tau_max = v.reals(&var::TAU_MAX);
    let tau: [f64; N] = std::array::from_fn(|i| {
        // The controller's limits, or the ones it will use: tau_max[i], 0 = the robot's.
        let own = || if tau_max[i] > 0.0 { tau_max[i] } else { arm.map_or(f64::INFINITY, |a| a.links[i].torque_limit) };
        let lim = limits.map_or_else(own, |l| l[i]);
        if g[i].is_finite() {
            g[i].clamp(-lim, lim)
        } else {
            0.0
        }
    });
    v.set_reals(&var::TAU, &tau);
    v.set_reals(&var::TAU_UNSATURATED, &g);
    let copy = |v: &mut Values, to: &[usize], from: &[usize]| {
        for (a, b) in to.iter().zip(from) {
            v.real[*a] = v.real[*b];
        }
    };
    copy(v, &var::P_CMD, &var::P_REF);
    copy(v, &var::V_CMD, &var::V_REF);
    copy(v, &var::QUAT_CMD, &var::QUAT_REF);
    copy(v, &var::OMEGA_CMD, &var::OMEGA_REF);
    copy(v, &var::Q_CMD, &var::Q);
    let k0 = v.real[var::K0];
    let mu1 = v.reals(&var::MU1);
    v.set_reals(&var::RHO, &std::array::from_fn(|i| k0 / mu1[i]));
    for slots in [&var::QD_CMD, &var::QDD_CMD, &var::E1, &var::S, &var::W_NORM] {
        v.set_reals(slots, &[0.0; N]);
    }
    for i in 0..N {
        v.boolean[var::SATURATED[i]] = false;
        v.boolean[var::FUNNEL_NEAR[i]] = false;
        v.boolean[var::FUNNEL_VIOLATED[i]] = false;
    }
    v.integer[var::FUNNEL_VIOLATIONS] = 0;
    v.integer[var::SATURATION_EPISODES] = 0;
}

impl AdmittanceFtcModel {
    fn load_nominal(&mut self, v: &Values, log: &Logger) -> Result<(), String> {
        let key = (v.string[var::ROBOT].to_string_lossy().into_owned(), v.reals(&var::BASE_RPY));
        if self.loaded_for.as_ref() == Some(&key) && self.nominal.is_some() {
            return Ok(());
        }
        let (arm, key) = build_nominal(&self.robots_dir, v)?;
        log!(log, Category::Events, "nominal model: robot \"{}\", base_rpy = {:?}", key.0, key.1);
        self.nominal = Some(arm);
        self.loaded_for = Some(key);
        Ok(())
    }

    /// Rebuilds the controller when a tunable parameter changed since the last step, carrying the
    /// dynamic state over. Allocation-free when nothing changed.
    fn sync_parameters(&mut self, v: &Values, log: &Logger) -> Result<(), String> {
        let (Some(ctl), Some(arm)) = (self.ctl.as_mut(), self.nominal.as_ref()) else {
            return Err("the controller is not initialized".into());
        };
        let want = params_from(v, arm, ctl.params().rest)?;
        if *ctl.params() == want {
            return Ok(());
        }
        let mut next = build(arm, want)?;
        ctl.save(&mut self.scratch).map_err(|e| format!("parameter change: {e}"))?;
        next.load(&self.scratch).map_err(|e| format!("parameter change: {e}"))?;
        *ctl = next;
        log!(log, Category::Events, "tunable parameters changed: controller rebuilt, its state carried over");
        Ok(())
    }

    /// Logs the episodes that start in this step (once per episode). Returns whether any did.
    fn log_episodes(&mut self, o: &AdmittanceFtcOutput, t: f64, log: &Logger) -> bool {
        let ctl = self.ctl.as_ref().unwrap();
        let f = &o.ftc;
        let eps = ctl.params().ftc.funnel.barrier_eps;
        let mut warned = false;
        for i in 0..N {
            if f.saturation_started[i] {
                warned = true;
                let lim = ctl.ftc().torque_limits()[i];
                log!(
                    log,
                    Category::Warning,
                    "t = {t}: tau[{}] saturated: the law commands {} N.m, the limit is +-{lim} N.m; output clamped (logged once per episode)",
                    i + 1,
                    f.tau_unsaturated[i]
                );
            }
            let approach = f.near_barrier[i] || f.violation[i];
            if approach && !self.approach[i] {
                warned = true;
                log!(
                    log,
                    Category::Warning,
                    "t = {t}: joint {} approaches its funnel boundary: |e1[{}]| = {} rad >= (1 - barrier_eps) rho = {} rad (rho[{}] = {} rad); barrier terms evaluated at the clamp (logged once per episode)",
                    i + 1,
                    i + 1,
                    f.e1[i].abs(),
                    (1.0 - eps) * f.rho[i],
                    i + 1,
                    f.rho[i]
                );
            }
            self.approach[i] = approach;
            if f.violation_started[i] {
                warned = true;
                log!(
                    log,
                    Category::Warning,
                    "t = {t}: joint {} left its funnel: |e1[{}]| = {} rad >= rho[{}] = {} rad; fallback law active (barrier terms at the clamp, torque finite and within limits) (logged once per episode)",
                    i + 1,
                    i + 1,
                    f.e1[i].abs(),
                    i + 1,
                    f.rho[i]
                );
            }
        }
        warned
    }
}

impl Model for AdmittanceFtcModel {
    fn enter_initialization(&mut self, v: &mut Values, log: &Logger) -> Result<(), String> {
        self.load_nominal(v, log)
    }

    /// Builds the controller (every allocation of a run happens here) and fixes the outputs
    /// shown before the first step.
    fn initialize(&mut self, v: &mut Values, log: &Logger) -> Result<(), String> {
        self.load_nominal(v, log)?;
        let arm = self.nominal.as_ref().unwrap();
        let rest = if v.boolean[var::REST_FROM_Q0] { v.reals(&var::Q) } else { v.reals(&var::Q_REST) };
        let ctl = build(arm, params_from(v, arm, rest)?)?;
        self.scratch = vec![0.0; ctl.state_len()];
        self.approach = [false; N];
        write_pre_step_outputs(v, Some(arm), Some(ctl.ftc().torque_limits()));
        log!(
            log,
            Category::Events,
            "AdmittanceFtc ready: control period dt = {} s, RBF capacity L = {} per joint, rest posture {:?}",
            ctl.params().dt,
            ctl.params().ftc.rbf.capacity,
            rest
        );
        self.ctl = Some(ctl);
        Ok(())
    }

    /// Before initialization ends the outputs follow the inputs (hold torque, references); after
    /// it they change only in `do_step` (sampled controller).
    fn evaluate(&mut self, v: &mut Values, _: &Logger) -> fmi2Status {
        if self.ctl.is_none() {
            write_pre_step_outputs(v, self.nominal.as_ref(), None);
        }
        fmi2OK
    }

    fn do_step(&mut self, v: &mut Values, t: f64, h: f64, log: &Logger) -> Result<fmi2Status, String> {
        let dt = self.ctl.as_ref().map_or(v.real[var::DT], |c| c.params().dt);
        if (h - dt).abs() > STEP_TOLERANCE * dt {
            return Err(format!(
                "communicationStepSize = {h} s differs from the control period dt = {dt} s. AdmittanceFtc is a sampled controller that runs one control period per step: step with h = dt, or set the parameter dt to the step size before initialization"
            ));
        }
        self.sync_parameters(v, log)?;
        let x = input(v);
        let ctl = self.ctl.as_mut().unwrap();
        let o = match ctl.step(t, &x) {
            Ok(o) => *o,
            Err(e) => return Err(describe(&e, &x, t)),
        };
        write_outputs(v, &o, ctl);
        Ok(if self.log_episodes(&o, t, log) { fmi2Warning } else { fmi2OK })
    }

    fn reset(&mut self) {
        self.ctl = None;
        self.scratch = Vec::new();
        self.approach = [false; N];
    }

    /// `None` before initialization.
    fn save_state(&self, out: &mut Vec<u8>) {
        let saved: Option<Saved> = self.ctl.as_ref().map(|ctl| {
            let mut state = vec![0.0; ctl.state_len()];
            ctl.save(&mut state).expect("the state buffer has the controller's length");
            (ctl.params().rest, self.approach, state)
        });
        encode(&saved, out);
    }

    /// Builds the nominal model and the controller of the restored values (unless the ones in use
    /// fit) before anything is replaced, so a refused state changes nothing.
    fn restore_state(&mut self, v: &Values, data: &[u8], _: &Logger) -> Result<(), String> {
        let saved: Option<Saved> = decode(data, "AdmittanceFtc state")?;
        let key = (v.string[var::ROBOT].to_string_lossy().into_owned(), v.reals(&var::BASE_RPY));
        let kept = self.nominal.is_some() && self.loaded_for.as_ref() == Some(&key);
        let fresh = (!kept).then(|| build_nominal(&self.robots_dir, v));
        let Some((rest, approach, state)) = saved else {
            // A state from before initialization: no controller.
            if let Some(Ok((arm, key))) = fresh {
                self.nominal = Some(arm);
                self.loaded_for = Some(key);
            }
            self.ctl = None;
            self.scratch = Vec::new();
            self.approach = [false; N];
            return Ok(());
        };
        let bad = |what: &str| format!("AdmittanceFtc state: {what}");
        let fresh = fresh.transpose()?;
        let Some(arm) = fresh.as_ref().map(|(a, _)| a).or(self.nominal.as_ref()) else {
            return Err(bad("no nominal model"));
        };
        let mut params = params_from(v, arm, [0.0; N])?;
        params.rest = rest;
        if fresh.is_none() && self.ctl.as_ref().is_some_and(|c| *c.params() == params) {
            self.ctl.as_mut().unwrap().load(&state).map_err(|e| bad(&e.to_string()))?;
        } else {
            let mut ctl = build(arm, params)?;
            ctl.load(&state).map_err(|e| bad(&e.to_string()))?;
            self.ctl = Some(ctl);
            if let Some((arm, key)) = fresh {
                self.nominal = Some(arm);
                self.loaded_for = Some(key);
            }
        }
        self.scratch = vec![0.0; state.len()];
        self.approach = approach;
        Ok(())
    }
}
