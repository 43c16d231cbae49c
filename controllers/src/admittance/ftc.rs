//! Adaptive RBF-NN finite-time backstepping controller (docs/methods.md §F.3–F.9, seed 002 §4) for a
//! N-joint arm (N = 7 by default) with nominal model M₀, C₀, G₀ from an [`Arm<N>`]. Per joint i, every step:
//! ```text
//! e₁ = q − q_r,  ė₁ = q̇ − q̇_r,  ρ = b k_a(t)                                    (§F.4, funnel.rs)
//! α  = q̇_r − K₁ e₁ − H₁ K_v1 + (k̇_a/k_a) e₁                                     (§F.5, eq. 35)
//! α̇  = first-order-filtered backward difference of α (τ_α = 5 ms)                (§F.5 [choice, verified])
//! e₂ = q̇ − α,  s = c e₁ + e₂,  K_v2 = e₁/(ρ² − e₁²),  K_s = pow(s, 2γ−1)        (§F.6, eq. 37)
//! u  = M₀ [α̇ − K_v2 − c ė₁ − H₂ K_s − K₂ s − β sat(s/φ) + Ŵᵀθ(Z)] + C₀ q̇ + G₀ − J₀ᵀ[F_e; τ_e]   (§F.7)
//! dŴᵢ/dt = −Γᵢ (θ(Z) sᵢ + σ Ŵᵢ)                                                   (§F.8, eq. 47; rbf.rs)
//! τ  = clamp(u, ±τ_max)                                                           (torque limits, §F.10)
//! ρ → ρ_w = ρ + χ₁, χ driven by |M₀⁻¹(u − τ)|ᵢ                                    (anti-windup, §F.11)
//! ```
//! θ is evaluated at the reference Z_r = [q_r; q̇_r] by default (§F.8 "network input", rbf.rs).
//! `Ŵᵀθ` is inside `M₀[…]` and the wrench term is `−J₀ᵀ[F_e; τ_e]` (both §F.7 [choice]); with the
//! plant `M q̈ + C q̇ + G = u + Jᵀ[F_e; τ_e]` (§F.3) the closed loop is `ṡ = −K_v2 − H₂K_s − K₂s
//! − β sat(s/φ) + W̃ᵀθ − ε`, and eq. 47 cancels `W̃ᵀθ sᵢ` in V̇ (the sign of §F.8's [correction]).
//!
//! # Choices for the parameters §F.9 leaves open (all exposed, defaults below)
//! * **β = 0.5 rad/s², φ = 0.05 rad/s**: sat(s/φ) replaces sign(s) (§F.7); β/φ = 10 /s is the
//!   same order as K₂, so the boundary layer adds robustness against the network residual ε
//!   without becoming the dominant (chattering-prone at 1 kHz) gain.
//! * **Γ = 100, σ = 1e-4, L = 64, widths 0.05 rad / 0.25 rad/s, spacing 1 width** (rbf.rs). Γ:
//!   linearising the loop per joint, `ṡ ≈ −e/ρ² − k₂ s + Ŵᵀθ − f` with `Ŵᵀθ ≈ −Γ‖θ‖²∫s` gives
//!   `p³ + (k₂+c+k₁)p² + (k₂(c+k₁) + 1/ρ² + Γ')p + (c+k₁)Γ'`, Hurwitz for every Γ' ≥ 0, slowest
//!   root ≈ (c+k₁)Γ'/(k₂(c+k₁) + 1/ρ² + Γ') ≈ 3 /s for Γ' = 100, ρ = 0.05. The sampled loop (1 ms,
//!   5 ms α̇ filter, nodes 0.05 rad wide crossed by errors of the same size) is less tolerant:
//!   a sweep on the perturbed WAM circle (tests.rs, k∞ = 0.05) gave 2nd-half joint RMSE 18.6, 13.8,
//!   7.9, 10.4, 11.8 mrad for Γ = 20, 50, 100, 200, 400 (Γ = 0: 21.4 mrad), and from Γ = 200 on
//!   torque saturation and brief funnel violations on the wrist. Γ = 100 is the default.
//!   σ small keeps the cap |θsᵢ|/σ on the weights far away (§F.8: σ ≈ 1e-4).
//! * **τ_α = 5 ms** (§F.5), **ε = 0.01** of the barrier clamp (funnel.rs).
//!
//! # Barrier safety, torque limits, bad inputs
//! * Barrier approach / violation: funnel.rs (clamped evaluation at (1 − ε)ρ, flags, counters).
//! * Torques are clamped to the arm's `torque_limit` (or `FtcParams::torque_limit`); the raw law is
//!   reported as `tau_unsaturated`, saturation per joint in `saturated`, new episodes in
//!   `saturation_started` and counted (crate::pd::Saturation).
//! * Inputs: NaN/±Inf anywhere → `StepError::NonFinite`; finite but implausible values (|q| >
//!   `max_abs_q`, |q̇| > `max_abs_qd`, ‖wrench‖∞ > `max_wrench`, |q̈_r| > 1e6) →
//!   `StepError::OutOfRange`. **Typed error, no state change** (filters, weights, counters except
//!   `rejected_inputs` untouched), and the caller decides the torque — [`Ftc::hold_torque`] gives
//!   the nominal gravity torque, clamped, as the safe fallback. A non-finite result of the law
//!   itself (not reachable with validated inputs) gives `StepError::Numerical`, also without state
//!   change. The step never returns NaN.

// Index loops over the joints keep the per-joint formulas readable next to docs/methods.md.
#![allow(clippy::needless_range_loop)]

use super::anti_windup::{AntiWindupParams, Widening};
use super::error::ConfigError;
use super::funnel::{barrier_widened, spow, FunnelParams};
use super::joint_command::JointRef;
use super::rbf::{RbfNet, RbfParams};
use super::state::{Reader, StateError, Writer};
use super::StepError;
use crate::pd::Saturation;
use crate::robot::Arm;
use nalgebra::{SVector, Vector6};
use serde::{Deserialize, Serialize}; // AlphaDot

/// How α̇ is obtained (§F.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum AlphaDot {
    /// First-order-filtered backward difference of α, time constant `alpha_dot_tau` (default).
    Filtered,
    /// The seed's analytic derivative (contains |e₁|^(2γ−2) ė₁, unbounded as e₁ → 0; |e₁| is
    /// floored at 1e-12 so it stays finite). For comparison only — §F.5 rejects it.
    Analytic,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FtcParams<const N: usize = 7> {
    pub funnel: FunnelParams<N>,
    /// k₁ᵢ = 20, k₂ᵢ = 10, h₁ᵢ = h₂ᵢ = 0.01, γ = 0.6, c = 2 (§F.9).
    pub k1: [f64; N],
    pub k2: [f64; N],
    pub h1: [f64; N],
    pub h2: [f64; N],
    pub gamma: f64,
    pub c: f64,
    /// β [rad/s²] per joint. Default 0.5 (module notes).
    pub beta: [f64; N],
    /// φ [rad/s] of sat(s/φ). Default 0.05.
    pub phi: f64,
    pub alpha_dot: AlphaDot,
    /// τ_α [s]. Default 0.005.
    pub alpha_dot_tau: f64,
    pub rbf: RbfParams<N>,
    /// Funnel widening under torque saturation (§F.11, anti_windup.rs).
    pub anti_windup: AntiWindupParams,
    /// Torque limits [N m]; `None` (default) takes the arm's `torque_limit`s.
    pub torque_limit: Option<[f64; N]>,
    /// Input plausibility bounds (module notes). Defaults 4π rad, 50 rad/s, 1e4 N / N m.
    pub max_abs_q: f64,
    pub max_abs_qd: f64,
    pub max_wrench: f64,
}

impl<const N: usize> Default for FtcParams<N> {
    fn default() -> Self {
        FtcParams {
            funnel: FunnelParams::default(),
            k1: [20.0; N],
            k2: [10.0; N],
            h1: [0.01; N],
            h2: [0.01; N],
            gamma: 0.6,
            c: 2.0,
            beta: [0.5; N],
            phi: 0.05,
            alpha_dot: AlphaDot::Filtered,
            alpha_dot_tau: 0.005,
            rbf: RbfParams::default(),
            anti_windup: AntiWindupParams::default(),
            torque_limit: None,
            max_abs_q: 4.0 * std::f64::consts::PI,
            max_abs_qd: 50.0,
            max_wrench: 1e4,
        }
    }
}

impl<const N: usize> FtcParams<N> {
    pub fn check(&self) -> Result<(), ConfigError> {
        self.funnel.check()?;
        self.rbf.check()?;
        self.anti_windup.check()?;
        let nonneg = |x: &f64| x.is_finite() && *x >= 0.0;
        if ![&self.k1, &self.k2, &self.h1, &self.h2, &self.beta].iter().all(|a| a.iter().all(nonneg)) {
            return Err(ConfigError::rule("ftc", "k1, k2, h1, h2, beta must be >= 0 and finite"));
        }
        if !(self.gamma > 0.5 && self.gamma < 1.0) {
            return Err(ConfigError::rule("ftc", "gamma must be in (0.5, 1) (§F.4)"));
        }
        if !(self.c.is_finite() && self.c > 0.0 && self.phi.is_finite() && self.phi > 0.0) {
            return Err(ConfigError::rule("ftc", "c and phi must be > 0 and finite"));
        }
        if !(self.alpha_dot_tau.is_finite() && self.alpha_dot_tau >= 0.0) {
            return Err(ConfigError::rule("ftc", "alpha_dot_tau must be >= 0 and finite"));
        }
        if let Some(t) = &self.torque_limit {
            if !t.iter().all(|&x| x.is_finite() && x > 0.0) {
                return Err(ConfigError::rule("ftc", "torque limits must be > 0 and finite"));
            }
        }
        if ![self.max_abs_q, self.max_abs_qd, self.max_wrench].iter().all(|&x| x.is_finite() && x > 0.0) {
            return Err(ConfigError::rule("ftc", "input bounds must be > 0 and finite"));
        }
        Ok(())
    }
}

/// Everything one step computes (per joint), for the FMU's outputs and for logging.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FtcOutput<const N: usize = 7> {
    /// Commanded torque (saturated).
    pub tau: [f64; N],
    /// The law before saturation.
    pub tau_unsaturated: [f64; N],
    pub e1: [f64; N],
    pub e1_dot: [f64; N],
    pub s: [f64; N],
    /// Nominal funnel half-width b k_a (§F.4).
    pub rho: [f64; N],
    /// Funnel half-width in force: ρ + χ₁ of the anti-windup widening (§F.11); = `rho` while the
    /// torque never saturated.
    pub rho_widened: [f64; N],
    pub alpha: [f64; N],
    pub alpha_dot: [f64; N],
    /// Ŵᵢᵀθ(Z).
    pub network: [f64; N],
    /// ‖Ŵᵢ‖ (after this step's adaptation).
    pub weight_norm: [f64; N],
    /// Barrier value ½ ln(ρ²/(ρ² − e_c²)) per joint.
    pub barrier: [f64; N],
    pub saturated: [bool; N],
    pub saturation_started: [bool; N],
    /// |e₁| in the band [(1 − ε)ρ, ρ): barrier evaluated at its clamp.
    pub near_barrier: [bool; N],
    /// |e₁| ≥ ρ: funnel violated, fallback law active (funnel.rs).
    pub violation: [bool; N],
    pub violation_started: [bool; N],
}

/// Event counters for the FMU's log (saved with the state).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct FtcCounters {
    pub steps: u64,
    /// Steps with at least one joint saturated / near the barrier / violating the funnel.
    pub saturated_steps: u64,
    pub near_steps: u64,
    pub violation_steps: u64,
    /// Joint-episodes started (a joint entering saturation / violation).
    pub saturation_episodes: u64,
    pub violation_episodes: u64,
    /// Steps refused with a typed error.
    pub rejected_inputs: u64,
}

/// Per-step state besides the network (Copy: committed at the end of a successful step).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Dyn<const N: usize> {
    started: bool,
    t0: f64,
    have_prev: bool,
    alpha_prev: [f64; N],
    alpha_dot: [f64; N],
    saturation: Saturation<N>,
    violation_active: [bool; N],
    widening: Widening<N>,
    counters: FtcCounters,
}

pub struct Ftc<const N: usize = 7> {
    arm: Arm<N>,
    params: FtcParams<N>,
    dt: f64,
    tau_max: [f64; N],
    net: RbfNet<N>,
    st: Dyn<N>,
    out: FtcOutput<N>,
}

impl<const N: usize> Default for FtcOutput<N> {
    fn default() -> Self {
        let (z, f) = ([0.0; N], [false; N]);
        FtcOutput {
            tau: z,
            tau_unsaturated: z,
            e1: z,
            e1_dot: z,
            s: z,
            rho: z,
            rho_widened: z,
            alpha: z,
            alpha_dot: z,
            network: z,
            weight_norm: z,
            barrier: z,
            saturated: f,
            saturation_started: f,
            near_barrier: f,
            violation: f,
            violation_started: f,
        }
    }
}

impl<const N: usize> Default for Dyn<N> {
    fn default() -> Self {
        Dyn {
            started: false,
            t0: 0.0,
            have_prev: false,
            alpha_prev: [0.0; N],
            alpha_dot: [0.0; N],
            saturation: Saturation::default(),
            violation_active: [false; N],
            widening: Widening::default(),
            counters: FtcCounters::default(),
        }
    }
}

pub(crate) fn check_finite(x: &[f64], what: &'static str) -> Result<(), StepError> {
    if x.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(StepError::NonFinite { what })
    }
}

pub(crate) fn check_bound(x: &[f64], bound: f64, what: &'static str) -> Result<(), StepError> {
    if x.iter().all(|v| v.abs() <= bound) {
        Ok(())
    } else {
        Err(StepError::OutOfRange { what })
    }
}

impl<const N: usize> Ftc<N> {
    /// `arm` is the controller's nominal model (M₀, C₀, G₀, J₀); `dt` the control period [s].
    pub fn new(arm: &Arm<N>, params: FtcParams<N>, dt: f64) -> Result<Self, ConfigError> {
        params.check()?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(ConfigError::rule("ftc", "dt must be > 0 and finite"));
        }
        let tau_max = params.torque_limit.unwrap_or(std::array::from_fn(|i| arm.links[i].torque_limit));
        Ok(Ftc {
            arm: arm.clone(),
            params,
            dt,
            tau_max,
            net: RbfNet::new(params.rbf)?,
            st: Dyn::default(),
            out: FtcOutput::default(),
        })
    }

    pub fn params(&self) -> &FtcParams<N> {
        &self.params
    }
    pub fn arm(&self) -> &Arm<N> {
        &self.arm
    }
    pub fn dt(&self) -> f64 {
        self.dt
    }
    pub fn torque_limits(&self) -> &[f64; N] {
        &self.tau_max
    }
    pub fn network(&self) -> &RbfNet<N> {
        &self.net
    }
    #[cfg(test)]
    pub(crate) fn network_mut(&mut self) -> &mut RbfNet<N> {
        &mut self.net
    }
    pub fn counters(&self) -> &FtcCounters {
        &self.st.counters
    }
    pub fn output(&self) -> &FtcOutput<N> {
        &self.out
    }
    /// Funnel start time (None before the first step).
    pub fn funnel_start(&self) -> Option<f64> {
        self.st.started.then_some(self.st.t0)
    }
    /// Starts the funnel at t0 (otherwise it starts at the first step's t).
    pub fn start_funnel(&mut self, t0: f64) {
        self.st.started = true;
        self.st.t0 = t0;
    }
    /// Back to the state after construction (weights and nodes cleared).
    pub fn reset(&mut self) {
        self.st = Dyn::default();
        self.out = FtcOutput::default();
        self.net.reset();
    }
    pub(crate) fn note_rejected(&mut self) {
        self.st.counters.rejected_inputs += 1;
    }

    /// Safe fallback torque: the nominal gravity torque G₀(q), clamped to the limits (for a caller
    /// that received an error; `q` must be finite).
    pub fn hold_torque(&self, q: &[f64; N]) -> [f64; N] {
        let g = self.arm.gravity_torque(q);
        std::array::from_fn(|i| if g[i].is_finite() { g[i].clamp(-self.tau_max[i], self.tau_max[i]) } else { 0.0 })
    }

    pub(crate) fn validate(
        &self,
        t: f64,
        q: &[f64; N],
        qd: &[f64; N],
        r: &JointRef<N>,
        wrench: &[f64; 6],
    ) -> Result<(), StepError> {
        let p = &self.params;
        check_finite(&[t], "t")?;
        check_finite(q, "q")?;
        check_finite(qd, "qd")?;
        check_finite(&r.q, "q_r")?;
        check_finite(&r.qd, "qd_r")?;
        check_finite(&r.qdd, "qdd_r")?;
        check_finite(wrench, "wrench")?;
        check_bound(q, p.max_abs_q, "q")?;
        check_bound(qd, p.max_abs_qd, "qd")?;
        check_bound(&r.q, p.max_abs_q, "q_r")?;
        check_bound(&r.qd, p.max_abs_qd, "qd_r")?;
        check_bound(&r.qdd, 1e6, "qdd_r")?;
        check_bound(wrench, p.max_wrench, "wrench")
    }

    /// One control step at time t (module notes). On error nothing but `rejected_inputs` changes.
    /// Allocation-free.
    pub fn step(
        &mut self,
        t: f64,
        q: &[f64; N],
        qd: &[f64; N],
        r: &JointRef<N>,
        wrench: &[f64; 6],
    ) -> Result<&FtcOutput<N>, StepError> {
        if let Err(e) = self.validate(t, q, qd, r, wrench) {
            self.note_rejected();
            return Err(e);
        }
        let p = self.params;
        let dt = self.dt;
        let mut st = self.st;
        if !st.started {
            st.started = true;
            st.t0 = t;
        }
        let tf = t - st.t0;
        let (ka, ka_dot) = p.funnel.k_a(tf);
        let ka_ddot = -p.funnel.a * ka_dot;
        let (g, pw) = (p.gamma, 2.0 * p.gamma - 1.0);
        let mut o = FtcOutput::default();
        let mut kv2 = [0.0; N];
        let mut alpha_analytic = [0.0; N];
        for i in 0..N {
            let e = q[i] - r.q[i];
            let ed = qd[i] - r.qd[i];
            // The funnel in force: widened by the anti-windup state (§F.11; exactly ρ while it is 0).
            let (w, w_dot) = st.widening.of(i, &p.anti_windup);
            let b = barrier_widened(&p.funnel, i, e, ka, ka_dot, g, (w, w_dot));
            o.e1[i] = e;
            o.e1_dot[i] = ed;
            o.rho[i] = p.funnel.b(i, e) * ka;
            o.rho_widened[i] = b.rho;
            o.barrier[i] = b.v1;
            o.near_barrier[i] = b.near;
            o.violation[i] = b.violation;
            kv2[i] = b.k_v2;
            // ρ̇/ρ (b is constant per sign); the nominal expression while the widening is 0.
            let kr = if w == 0.0 && w_dot == 0.0 { ka_dot / ka } else { b.rho_dot / b.rho };
            o.alpha[i] = r.qd[i] - p.k1[i] * e - p.h1[i] * b.k_v1 + kr * e;
            if p.alpha_dot == AlphaDot::Analytic {
                // d/dt of eq. 35 with e_c's derivative (ė inside the clamp, (1−ε)ρ̇ on it).
                let clamped = b.e_c != e;
                let ecd = if clamped { (1.0 - p.funnel.barrier_eps) * b.rho_dot * e.signum() } else { ed };
                let gap_dot = 2.0 * b.rho * b.rho_dot - 2.0 * b.e_c * ecd;
                let kv1_dot = pw * b.e_c.abs().max(1e-12).powf(pw - 1.0) * ecd * b.gap.powf(1.0 - g)
                    + spow(b.e_c, pw) * (1.0 - g) * b.gap.powf(-g) * gap_dot;
                let kr_dot = ka_ddot / ka - kr * kr;
                alpha_analytic[i] = r.qdd[i] - p.k1[i] * ed - p.h1[i] * kv1_dot + kr_dot * e + kr * ed;
            }
        }
        // α̇ (§F.5): filtered backward difference, 0 on the first step.
        let a = if p.alpha_dot_tau > 0.0 { (-dt / p.alpha_dot_tau).exp() } else { 0.0 };
        for i in 0..N {
            o.alpha_dot[i] = match p.alpha_dot {
                AlphaDot::Analytic => alpha_analytic[i],
                AlphaDot::Filtered if st.have_prev => {
                    a * st.alpha_dot[i] + (1.0 - a) * (o.alpha[i] - st.alpha_prev[i]) / dt
                }
                AlphaDot::Filtered => 0.0,
            };
        }
        // Network at Z_r = [q_r; q̇_r] (default) or Z = [q; q̇] (§F.8 "Network input", rbf.rs).
        o.network = if p.rbf.at_reference { self.net.eval(&r.q, &r.qd) } else { self.net.eval(q, qd) };
        let mut v = SVector::<f64, N>::zeros();
        for i in 0..N {
            let e2 = qd[i] - o.alpha[i];
            let s = p.c * o.e1[i] + e2;
            o.s[i] = s;
            let sat = (s / p.phi).clamp(-1.0, 1.0);
            v[i] = o.alpha_dot[i] - kv2[i] - p.c * o.e1_dot[i] - p.h2[i] * spow(s, pw) - p.k2[i] * s - p.beta[i] * sat
                + o.network[i];
        }
        // u = M₀ v + C₀ q̇ + G₀ − J₀ᵀ w  (§F.7)
        let m0 = self.arm.mass_matrix(q);
        let cg = self.arm.rnea(q, qd, &[0.0; N], true);
        let jt_w = self.arm.tool_jacobian(q).transpose() * Vector6::from(*wrench);
        let mv = m0 * v;
        for i in 0..N {
            o.tau_unsaturated[i] = mv[i] + cg[i] - jt_w[i];
        }
        if !o.tau_unsaturated.iter().chain(&o.alpha_dot).chain(&o.s).all(|x| x.is_finite()) {
            self.note_rejected();
            return Err(StepError::Numerical);
        }
        o.tau = o.tau_unsaturated;
        o.saturation_started = st.saturation.apply(&mut o.tau, &self.tau_max);
        o.saturated = st.saturation.active;
        // Anti-windup (§F.11): the acceleration shortfall M₀⁻¹(u − τ), only when something saturated.
        let mut shortfall = [0.0; N];
        if p.anti_windup.gain > 0.0 && o.saturated.iter().any(|&x| x) {
            let excess = SVector::<f64, N>::from_fn(|i, _| o.tau_unsaturated[i] - o.tau[i]);
            if let Some(ch) = m0.cholesky() {
                let a = ch.solve(&excess);
                shortfall = std::array::from_fn(|i| a[i]);
            }
        }
        // Commit: filters, events, counters, then the network (adaptation + node placement).
        let c = &mut st.counters;
        c.steps += 1;
        c.saturated_steps += o.saturated.iter().any(|&x| x) as u64;
        c.near_steps += o.near_barrier.iter().any(|&x| x) as u64;
        c.violation_steps += o.violation.iter().any(|&x| x) as u64;
        for i in 0..N {
            o.violation_started[i] = o.violation[i] && !st.violation_active[i];
            c.saturation_episodes += o.saturation_started[i] as u64;
            c.violation_episodes += o.violation_started[i] as u64;
        }
        st.violation_active = o.violation;
        st.alpha_prev = o.alpha;
        st.alpha_dot = o.alpha_dot;
        st.have_prev = true;
        st.widening.step(&p.anti_windup, &shortfall, dt);
        self.net.adapt(&o.s, dt);
        self.net.place(&r.q, &r.qd);
        o.weight_norm = self.net.weight_norms();
        self.st = st;
        self.out = o;
        Ok(&self.out)
    }

    pub fn state_len(&self) -> usize {
        // started, t0, have_prev, α_prev, α̇, saturation, violation, 7 counters, widening, output, network
        3 + 4 * N + 7 + Widening::<N>::STATE_LEN + 17 * N + self.net.state_len()
    }

    pub fn save(&self, w: &mut Writer) -> Result<(), StateError> {
        let s = &self.st;
        w.put_bools(&[s.started])?;
        w.put1(s.t0)?;
        w.put_bools(&[s.have_prev])?;
        w.put(&s.alpha_prev)?;
        w.put(&s.alpha_dot)?;
        w.put_bools(&s.saturation.active)?;
        w.put_bools(&s.violation_active)?;
        let c = &s.counters;
        for n in [
            c.steps,
            c.saturated_steps,
            c.near_steps,
            c.violation_steps,
            c.saturation_episodes,
            c.violation_episodes,
            c.rejected_inputs,
        ] {
            w.put1(n as f64)?;
        }
        s.widening.save(w)?;
        save_output(&self.out, w)?;
        self.net.save(w)
    }

    /// Reads the whole state; commits only if all of it is valid (the network is loaded into a
    /// copy first — loading is not a per-step path, so that allocation is allowed).
    pub fn load(&mut self, r: &mut Reader) -> Result<(), StateError> {
        let mut s = Dyn::default();
        let mut b = [false];
        r.get_bools(&mut b)?;
        s.started = b[0];
        s.t0 = r.get1()?;
        r.get_bools(&mut b)?;
        s.have_prev = b[0];
        r.get(&mut s.alpha_prev)?;
        r.get(&mut s.alpha_dot)?;
        r.get_bools(&mut s.saturation.active)?;
        r.get_bools(&mut s.violation_active)?;
        let c = &mut s.counters;
        for n in [
            &mut c.steps,
            &mut c.saturated_steps,
            &mut c.near_steps,
            &mut c.violation_steps,
            &mut c.saturation_episodes,
            &mut c.violation_episodes,
            &mut c.rejected_inputs,
        ] {
            *n = r.get_count()?;
        }
        s.widening = Widening::load(r)?;
        let out = load_output(r)?;
        let mut net = self.net.clone();
        net.load(r)?;
        self.net = net;
        self.st = s;
        self.out = out;
        Ok(())
    }
}

fn save_output<const N: usize>(o: &FtcOutput<N>, w: &mut Writer) -> Result<(), StateError> {
    for a in [
        &o.tau,
        &o.tau_unsaturated,
        &o.e1,
        &o.e1_dot,
        &o.s,
        &o.rho,
        &o.rho_widened,
        &o.alpha,
        &o.alpha_dot,
        &o.network,
        &o.weight_norm,
        &o.barrier,
    ] {
        w.put(a)?;
    }
    for b in [&o.saturated, &o.saturation_started, &o.near_barrier, &o.violation, &o.violation_started] {
        w.put_bools(b)?;
    }
    Ok(())
}

fn load_output<const N: usize>(r: &mut Reader) -> Result<FtcOutput<N>, StateError> {
    let mut o = FtcOutput::default();
    for a in [
        &mut o.tau,
        &mut o.tau_unsaturated,
        &mut o.e1,
        &mut o.e1_dot,
        &mut o.s,
        &mut o.rho,
        &mut o.rho_widened,
        &mut o.alpha,
        &mut o.alpha_dot,
        &mut o.network,
        &mut o.weight_norm,
        &mut o.barrier,
    ] {
        r.get(a)?;
    }
    for b in
        [&mut o.saturated, &mut o.saturation_started, &mut o.near_barrier, &mut o.violation, &mut o.violation_started]
    {
        r.get_bools(b)?;
    }
    Ok(o)
}
