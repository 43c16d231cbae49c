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
use crate::model_info::tables;
use crate::types::*;
use crate::values::Values;
use controllers::admittance::{AdmittanceFtc, AdmittanceFtcOutput, AdmittanceFtcParams, CartesianInput, StepError};
use controllers::robot::{Arm, Frame, GRAVITY};
use nalgebra::{Rotation3, Vector3};
use std::path::PathBuf;

/// What the FMU state holds besides the values: rest posture, approach flags, the library's flat
/// controller state.
/// (Vectors: serde has no [T; N] for a generic N.)
type Saved = (Vec<f64>, Vec<bool>, Vec<f64>);

/// The slots of one build's variables (`tables::admittance_ftc`, `tables::admittance_ftc6`).
macro_rules! slot_table {
    ($d:tt $($field:ident: $ty:ty = $c:ident,)*) => {
        pub struct Slots<const N: usize> {
            $($field: $ty,)*
        }
        macro_rules! slots_of {
            ($d m:ident) => {
                Slots { $($field: tables::$d m::$c,)* }
            };
        }
    };
}

slot_table! { $
    a: usize = A,
    alpha_dot_tau: usize = ALPHA_DOT_TAU,
    a_ref: [usize; 3] = A_REF,
    aw_gain: usize = AW_GAIN,
    aw_tau: usize = AW_TAU,
    barrier_eps: usize = BARRIER_EPS,
    base_rpy: [usize; 3] = BASE_RPY,
    beta: [usize; N] = BETA,
    c: usize = C,
    clik_gain: [usize; 2] = CLIK_GAIN,
    dt: usize = DT,
    e1: [usize; N] = E1,
    funnel_near: [usize; N] = FUNNEL_NEAR,
    funnel_violated: [usize; N] = FUNNEL_VIOLATED,
    funnel_violations: usize = FUNNEL_VIOLATIONS,
    f_ext: [usize; 3] = F_EXT,
    gamma: usize = GAMMA,
    gamma_adapt: [usize; N] = GAMMA_ADAPT,
    h1: [usize; N] = H1,
    h2: [usize; N] = H2,
    k0: usize = K0,
    k1: [usize; N] = K1,
    k2: [usize; N] = K2,
    k_inf: usize = K_INF,
    k_ref: [usize; 6] = K_REF,
    l: usize = L,
    mu1: [usize; N] = MU1,
    mu2: [usize; N] = MU2,
    m_ext: [usize; 3] = M_EXT,
    omegadot_ref: [usize; 3] = OMEGADOT_REF,
    omega_cmd: [usize; 3] = OMEGA_CMD,
    omega_ref: [usize; 3] = OMEGA_REF,
    phi: usize = PHI,
    p_cmd: [usize; 3] = P_CMD,
    p_ref: [usize; 3] = P_REF,
    q: [usize; N] = Q,
    qd: [usize; N] = QD,
    qdd_cmd: [usize; N] = QDD_CMD,
    qdd_filter_tau: usize = QDD_FILTER_TAU,
    qd_cmd: [usize; N] = QD_CMD,
    quat_cmd: [usize; 4] = QUAT_CMD,
    quat_ref: [usize; 4] = QUAT_REF,
    q_cmd: [usize; N] = Q_CMD,
    q_rest: [usize; N] = Q_REST,
    rbf_at_reference: usize = RBF_AT_REFERENCE,
    rbf_spacing: usize = RBF_SPACING,
    rest_from_q0: usize = REST_FROM_Q0,
    rho: [usize; N] = RHO,
    rho_widened: [usize; N] = RHO_WIDENED,
    robot: usize = ROBOT,
    s: [usize; N] = S,
    saturated: [usize; N] = SATURATED,
    saturation_episodes: usize = SATURATION_EPISODES,
    sigma: usize = SIGMA,
    tau: [usize; N] = TAU,
    tau_max: [usize; N] = TAU_MAX,
    tau_unsaturated: [usize; N] = TAU_UNSATURATED,
    v_cmd: [usize; 3] = V_CMD,
    v_ref: [usize; 3] = V_REF,
    width_q: usize = WIDTH_Q,
    width_qd: usize = WIDTH_QD,
    wrench_filter_tau: usize = WRENCH_FILTER_TAU,
    w_norm: [usize; N] = W_NORM,
    zeta: usize = ZETA,
}

static SLOTS7: Slots<7> = slots_of!(admittance_ftc);
static SLOTS6: Slots<6> = slots_of!(admittance_ftc6);

pub struct AdmittanceFtcModel<const N: usize> {
    var: &'static Slots<N>,
    robots_dir: PathBuf,
    /// The nominal model (base frame = DH frame 0, gravity turned by `base_rpy`) and the
    /// `robot` / `base_rpy` values it was built from.
    nominal: Option<Arm<N>>,
    loaded_for: Option<(String, [f64; 3])>,
    /// Built at fmi2ExitInitializationMode; `None` before.
    ctl: Option<AdmittanceFtc<N>>,
    /// State buffer of the size of `ctl`'s state (parameter-change rebuilds).
    scratch: Vec<f64>,
    /// Per joint: inside an approach episode (|e₁| ≥ (1 − ε)ρ, violation included).
    approach: [bool; N],
}

pub fn create(inst: &Instantiation) -> Result<Box<dyn Model>, String> {
    Ok(new(&SLOTS7, inst))
}

pub fn create6(inst: &Instantiation) -> Result<Box<dyn Model>, String> {
    Ok(new(&SLOTS6, inst))
}

fn new<const N: usize>(var: &'static Slots<N>, inst: &Instantiation) -> Box<dyn Model> {
    Box::new(AdmittanceFtcModel {
        var,
        robots_dir: inst.resource_dir.join("robots"),
        nominal: None,
        loaded_for: None,
        ctl: None,
        scratch: Vec::new(),
        approach: [false; N],
    })
}

/// The nominal arm named by `robot` (resources/robots/<robot>.json): Cartesian quantities in its
/// base frame, gravity turned into that frame by `base_rpy`.
fn build_nominal<const N: usize>(
    var: &Slots<N>,
    dir: &std::path::Path,
    v: &Values,
) -> Result<(Arm<N>, (String, [f64; 3])), String> {
    let name = v.string[var.robot].to_str().map_err(|_| "robot is not UTF-8".to_string())?.to_string();
    let rpy = v.reals(&var.base_rpy);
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
fn params_from<const N: usize>(
    var: &Slots<N>,
    v: &Values,
    arm: &Arm<N>,
    rest: [f64; N],
) -> Result<AdmittanceFtcParams<N>, String> {
    let r = |slot: usize| v.real[slot];
    let mut p = AdmittanceFtcParams::new(r(var.dt), rest);
    p.admittance.zeta = r(var.zeta);
    p.wrench_filter_tau = r(var.wrench_filter_tau);
    p.joint_command.clik_gain = v.reals(&var.clik_gain);
    p.joint_command.accel_filter_tau = r(var.qdd_filter_tau);
    let f = &mut p.ftc;
    f.funnel.k0 = r(var.k0);
    f.funnel.k_inf = r(var.k_inf);
    f.funnel.a = r(var.a);
    f.funnel.mu1 = v.reals(&var.mu1);
    f.funnel.mu2 = v.reals(&var.mu2);
    f.funnel.barrier_eps = r(var.barrier_eps);
    f.k1 = v.reals(&var.k1);
    f.k2 = v.reals(&var.k2);
    f.h1 = v.reals(&var.h1);
    f.h2 = v.reals(&var.h2);
    f.gamma = r(var.gamma);
    f.c = r(var.c);
    f.beta = v.reals(&var.beta);
    f.phi = r(var.phi);
    f.alpha_dot_tau = r(var.alpha_dot_tau);
    f.rbf.capacity = v.integer[var.l].max(0) as usize;
    f.rbf.width_q = r(var.width_q);
    f.rbf.width_qd = r(var.width_qd);
    f.rbf.spacing = r(var.rbf_spacing);
    f.rbf.gain = v.reals(&var.gamma_adapt);
    f.rbf.sigma = r(var.sigma);
    f.rbf.at_reference = v.boolean[var.rbf_at_reference];
    f.anti_windup.gain = r(var.aw_gain);
    f.anti_windup.tau = r(var.aw_tau);
    let tau_max = v.reals(&var.tau_max);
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
    check(f.anti_windup.tau > 0.0, "aw_tau", f.anti_windup.tau, "must be > 0 (docs/methods.md §F.11)")?;
    Ok(p)
}

fn build<const N: usize>(arm: &Arm<N>, p: AdmittanceFtcParams<N>) -> Result<AdmittanceFtc<N>, String> {
    AdmittanceFtc::new(arm, p).map_err(|e| format!("AdmittanceFtc parameters refused: {e}"))
}

fn input<const N: usize>(var: &Slots<N>, v: &Values) -> CartesianInput<N> {
    CartesianInput {
        p_ref: v.reals(&var.p_ref),
        v_ref: v.reals(&var.v_ref),
        a_ref: v.reals(&var.a_ref),
        quat_ref: v.reals(&var.quat_ref),
        omega_ref: v.reals(&var.omega_ref),
        omegadot_ref: v.reals(&var.omegadot_ref),
        k_ref: v.reals(&var.k_ref),
        f_ext: v.reals(&var.f_ext),
        m_ext: v.reals(&var.m_ext),
        q: v.reals(&var.q),
        qd: v.reals(&var.qd),
    }
}

/// The message of a refused step, with the values the library objected to (error path only).
fn describe<const N: usize>(e: &StepError, x: &CartesianInput<N>, t: f64) -> String {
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
fn write_outputs<const N: usize>(var: &Slots<N>, v: &mut Values, o: &AdmittanceFtcOutput<N>, ctl: &AdmittanceFtc<N>) {
    let f = &o.ftc;
    v.set_reals(&var.tau, &f.tau);
    v.set_reals(&var.tau_unsaturated, &f.tau_unsaturated);
    v.set_reals(&var.p_cmd, &o.pose.p);
    v.set_reals(&var.v_cmd, &o.pose.v);
    v.set_reals(&var.quat_cmd, &o.pose.quat);
    v.set_reals(&var.omega_cmd, &o.pose.omega);
    v.set_reals(&var.q_cmd, &o.joint.q);
    v.set_reals(&var.qd_cmd, &o.joint.qd);
    v.set_reals(&var.qdd_cmd, &o.joint.qdd);
    v.set_reals(&var.rho, &f.rho);
    v.set_reals(&var.rho_widened, &f.rho_widened);
    v.set_reals(&var.e1, &f.e1);
    v.set_reals(&var.s, &f.s);
    v.set_reals(&var.w_norm, &f.weight_norm);
    for i in 0..N {
        v.boolean[var.saturated[i]] = f.saturated[i];
        v.boolean[var.funnel_near[i]] = f.near_barrier[i];
        v.boolean[var.funnel_violated[i]] = f.violation[i];
    }
    let c = ctl.ftc().counters();
    v.integer[var.funnel_violations] = c.violation_episodes.min(i32::MAX as u64) as i32;
    v.integer[var.saturation_episodes] = c.saturation_episodes.min(i32::MAX as u64) as i32;
}

/// The outputs before the first step: hold torque G₀(q) (clamped to the torque limits), the
/// references as the command, the joint command at q, the funnel at its initial width.
fn write_pre_step_outputs<const N: usize>(
    var: &Slots<N>,
    v: &mut Values,
    arm: Option<&Arm<N>>,
    limits: Option<&[f64; N]>,
) {
    let q = v.reals(&var.q);
    let g = arm.map_or([0.0; N], |a| a.gravity_torque(&q));
    let tau_max = v.reals(&var.tau_max);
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
    v.set_reals(&var.tau, &tau);
    v.set_reals(&var.tau_unsaturated, &g);
    let copy = |v: &mut Values, to: &[usize], from: &[usize]| {
        for (a, b) in to.iter().zip(from) {
            v.real[*a] = v.real[*b];
        }
    };
    copy(v, &var.p_cmd, &var.p_ref);
    copy(v, &var.v_cmd, &var.v_ref);
    copy(v, &var.quat_cmd, &var.quat_ref);
    copy(v, &var.omega_cmd, &var.omega_ref);
    copy(v, &var.q_cmd, &var.q);
    let k0 = v.real[var.k0];
    let mu1 = v.reals(&var.mu1);
    v.set_reals(&var.rho, &std::array::from_fn(|i| k0 / mu1[i]));
    v.set_reals(&var.rho_widened, &std::array::from_fn(|i| k0 / mu1[i]));
    for slots in [&var.qd_cmd, &var.qdd_cmd, &var.e1, &var.s, &var.w_norm] {
        v.set_reals(slots, &[0.0; N]);
    }
    for i in 0..N {
        v.boolean[var.saturated[i]] = false;
        v.boolean[var.funnel_near[i]] = false;
        v.boolean[var.funnel_violated[i]] = false;
    }
    v.integer[var.funnel_violations] = 0;
    v.integer[var.saturation_episodes] = 0;
}

impl<const N: usize> AdmittanceFtcModel<N> {
    fn load_nominal(&mut self, v: &Values, log: &Logger) -> Result<(), String> {
        let var = self.var;
        let key = (v.string[var.robot].to_string_lossy().into_owned(), v.reals(&var.base_rpy));
        if self.loaded_for.as_ref() == Some(&key) && self.nominal.is_some() {
            return Ok(());
        }
        let (arm, key) = build_nominal(self.var, &self.robots_dir, v)?;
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
        let want = params_from(self.var, v, arm, ctl.params().rest)?;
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
    fn log_episodes(&mut self, o: &AdmittanceFtcOutput<N>, t: f64, log: &Logger) -> bool {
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
                    "t = {t}: joint {} approaches its funnel boundary: |e1[{}]| = {} rad >= (1 - barrier_eps) rho_widened = {} rad (rho_widened[{}] = {} rad); barrier terms evaluated at the clamp (logged once per episode)",
                    i + 1,
                    i + 1,
                    f.e1[i].abs(),
                    (1.0 - eps) * f.rho_widened[i],
                    i + 1,
                    f.rho_widened[i]
                );
            }
            self.approach[i] = approach;
            if f.violation_started[i] {
                warned = true;
                log!(
                    log,
                    Category::Warning,
                    "t = {t}: joint {} left its funnel: |e1[{}]| = {} rad >= rho_widened[{}] = {} rad; fallback law active (barrier terms at the clamp, torque finite and within limits) (logged once per episode)",
                    i + 1,
                    i + 1,
                    f.e1[i].abs(),
                    i + 1,
                    f.rho_widened[i]
                );
            }
        }
        warned
    }
}

impl<const N: usize> Model for AdmittanceFtcModel<N> {
    fn enter_initialization(&mut self, v: &mut Values, log: &Logger) -> Result<(), String> {
        self.load_nominal(v, log)
    }

    /// Builds the controller (every allocation of a run happens here) and fixes the outputs
    /// shown before the first step.
    fn initialize(&mut self, v: &mut Values, log: &Logger) -> Result<(), String> {
        let var = self.var;
        self.load_nominal(v, log)?;
        let arm = self.nominal.as_ref().unwrap();
        let rest = if v.boolean[var.rest_from_q0] { v.reals(&var.q) } else { v.reals(&var.q_rest) };
        let ctl = build(arm, params_from(self.var, v, arm, rest)?)?;
        self.scratch = vec![0.0; ctl.state_len()];
        self.approach = [false; N];
        write_pre_step_outputs(self.var, v, Some(arm), Some(ctl.ftc().torque_limits()));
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
            write_pre_step_outputs(self.var, v, self.nominal.as_ref(), None);
        }
        fmi2OK
    }

    /// A communication step of n control periods runs the controller n times with the inputs held
    /// (a generic importer's step size, e.g. the Compliance Checker's 2 ms at dt = 1 ms); the outputs
    /// are those of the last period.
    fn do_step(&mut self, v: &mut Values, t: f64, h: f64, log: &Logger) -> Result<fmi2Status, String> {
        let var = self.var;
        let dt = self.ctl.as_ref().map_or(v.real[var.dt], |c| c.params().dt);
        let n = super::sub_steps(h, dt, "the control period dt")
            .map_err(|e| format!("{e}. AdmittanceFtc is a sampled controller that runs whole control periods (or set the parameter dt before initialization)"))?;
        self.sync_parameters(v, log)?;
        let x = input(self.var, v);
        let mut warned = false;
        for j in 0..n {
            let tj = t + j as f64 * dt;
            let ctl = self.ctl.as_mut().unwrap();
            let o = match ctl.step(tj, &x) {
                Ok(o) => *o,
                Err(e) => return Err(describe(&e, &x, tj)),
            };
            if j + 1 == n {
                write_outputs(self.var, v, &o, ctl);
            }
            warned |= self.log_episodes(&o, tj, log);
        }
        Ok(if warned { fmi2Warning } else { fmi2OK })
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
            (ctl.params().rest.to_vec(), self.approach.to_vec(), state)
        });
        encode(&saved, out);
    }

    /// Builds the nominal model and the controller of the restored values (unless the ones in use
    /// fit) before anything is replaced, so a refused state changes nothing.
    fn restore_state(&mut self, v: &Values, data: &[u8], _: &Logger) -> Result<(), String> {
        let var = self.var;
        let saved: Option<Saved> = decode(data, "AdmittanceFtc state")?;
        let key = (v.string[var.robot].to_string_lossy().into_owned(), v.reals(&var.base_rpy));
        let kept = self.nominal.is_some() && self.loaded_for.as_ref() == Some(&key);
        let fresh = (!kept).then(|| build_nominal(self.var, &self.robots_dir, v));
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
        let rest: [f64; N] = rest
            .try_into()
            .map_err(|r: Vec<f64>| bad(&format!("a rest posture of {} joints, this FMU has {N}", r.len())))?;
        let approach: [bool; N] = approach
            .try_into()
            .map_err(|a: Vec<bool>| bad(&format!("{} approach flags, this FMU has {N} joints", a.len())))?;
        let fresh = fresh.transpose()?;
        let Some(arm) = fresh.as_ref().map(|(a, _)| a).or(self.nominal.as_ref()) else {
            return Err(bad("no nominal model"));
        };
        let mut params = params_from(self.var, v, arm, [0.0; N])?;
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
