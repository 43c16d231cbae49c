//! The phase of a speed-scaled DMP (docs/methods.md §D.1, seed 004 §II).
//!
//! A [`SpeedScaledPhase`] owns the ONE canonical system (§A.1) and the phase-dependent speed profile
//! `ν(x)` ([`SpeedProfile`], §D.1). The total speed is `ν = ν_ext(t) · ν(x_f)` (x_f = the forward
//! phase) and `ν̇ = ν̇_ext ν(x_f) + ν_ext ν'(x_f) ẋ_f` with `ẋ_f = −ν α_x x_f/τ` (§D.1: "ν̇ = ν'(x) ẋ"
//! plus the external factor's derivative). It drives any number of [`ReversibleSystem`]s (the parts
//! of a [`super::skill::Skill`], the two pose pairs of the bimanual DMP).
//!
//! ν > 0 runs the forward DMPs at speed ν, ν = 0 stands still, ν < 0 runs the reversed DMPs at speed
//! |ν|. The switch happens at the start of the internal step in which the sign of ν is first seen
//! (§D.1): the phase is mirrored, `x_rev = x_T / x` with `x_T = exp(−α_x)` (τ = T after learning),
//! clamped to ≤ 1 (a switch after the end of the demonstration starts the other DMP at its
//! beginning); the systems hand over to their twins as [`super::reversible`] describes.
//!
//! Integration: each communication step is cut into internal steps ≤ `max_step` (default 1 ms,
//! §A.5); at the start of each the total ν, ν̇ are evaluated at the current phase and held to first
//! order over the step (the canonical module's [`PhaseStep`] contract: exact phase for that hold,
//! RK4 / RKMK4 in the transformation systems). At the end of the communication step the outputs are
//! refreshed with the exact ν, ν̇ at the final phase. Nothing in the step allocates.
//!
//! A sampled speed input (the FMU input `nu`, held over each communication step) reaches the phase
//! through a [`SpeedInput`]: the first-order filter `T ν̇_ext = u − ν_ext` (§D.1), solved exactly over
//! the held input, so ν_ext is continuous, ν̇_ext is defined and bounded by |Δu|/T at a jump of the
//! input, and the streamed accelerations contain it ([`SpeedScaledPhase::step_input`]).

use super::canonical::{CanonicalSystem, DmpParams, PhaseStep, Speed, TransformationSystem, DEFAULT_MAX_STEP};
use super::speed_profile::SpeedProfile;
use crate::dmp::error::DmpError;
use serde::{Deserialize, Serialize};

/// A system the [`SpeedScaledPhase`] can run in either direction.
pub trait ReversibleSystem: TransformationSystem {
    /// Switches to the reverse (`true`) or forward DMP, starting it at the current state with the
    /// velocity state reversed (docs/methods.md §D.1). A no-op when already in that direction.
    fn set_reversed(&mut self, reversed: bool);
}

/// Run-time state of a [`SpeedScaledPhase`] (Copy; FMU-state round trips).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PhaseState {
    /// Phase of the running DMP (forward or reverse).
    pub x: f64,
    pub t: f64,
    pub reversed: bool,
    pub nu: f64,
    pub nu_dot: f64,
}

/// The external speed factor ν_ext of a sampled input u (docs/methods.md §D.1): the first-order
/// filter `T ν̇_ext = u − ν_ext`, u held over each communication step, integrated exactly:
/// `ν_ext(s) = u + (ν₀ − u) e^(−s/T)`, `ν̇_ext(s) = (u − ν_ext(s))/T`. T = 0: no filter, ν_ext = u held
/// (ν̇_ext = 0). The state is ν_ext; a constant input that equals it gives exactly `Speed::constant(u)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpeedInput {
    pub nu: f64,
}

impl SpeedInput {
    /// Starts at the input (no transient for a constant input).
    pub fn new(nu: f64) -> Self {
        Self { nu }
    }
    /// ν_ext and ν̇_ext `s` seconds into a step with the held input `u` and time constant `t_c` [s].
    pub fn at(&self, u: f64, t_c: f64, s: f64) -> Speed {
        if !(t_c > 0.0) {
            return Speed::constant(u);
        }
        let nu = u + (self.nu - u) * (-s / t_c).exp();
        Speed { nu, nu_dot: (u - nu) / t_c }
    }
}

/// One canonical system (§A.1) with the speed profile ν(x) (§D.1) and the direction logic of the
/// reverse execution. See the module documentation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpeedScaledPhase {
    canon: CanonicalSystem,
    pub profile: SpeedProfile,
    /// Largest internal step (default 1 ms, §A.5).
    pub max_step: f64,
    reversed: bool,
    nu: f64,
    nu_dot: f64,
}

impl SpeedScaledPhase {
    pub fn new(params: DmpParams, profile: SpeedProfile) -> Result<Self, DmpError> {
        params.check()?;
        profile.check()?;
        Ok(Self {
            canon: params.canonical(),
            profile,
            max_step: DEFAULT_MAX_STEP,
            reversed: false,
            nu: 1.0,
            nu_dot: 0.0,
        })
    }
    pub fn tau(&self) -> f64 {
        self.canon.tau
    }
    /// The canonical system (its phase is that of the running DMP; its `max_step` is not used —
    /// [`Self::max_step`] is).
    pub fn canonical(&self) -> &CanonicalSystem {
        &self.canon
    }
    /// Mutable access, e.g. for temporal scaling (`tau`, §A.6) by a user of the plain canonical API.
    pub fn canonical_mut(&mut self) -> &mut CanonicalSystem {
        &mut self.canon
    }
    /// Temporal scaling at run time (§A.6; both directions share it).
    pub fn set_tau(&mut self, tau: f64) -> Result<(), DmpError> {
        if !(tau > 0.0) || !tau.is_finite() {
            return Err(DmpError::OutOfRange { name: "tau", value: tau, allowed: "finite and > 0" });
        }
        self.canon.tau = tau;
        Ok(())
    }
    pub fn alpha_x(&self) -> f64 {
        self.canon.alpha_x
    }
    /// `x_T = exp(−α_x T/τ) = exp(−α_x)` with τ = T as learned (§D.1).
    pub fn x_end(&self) -> f64 {
        (-self.canon.alpha_x).exp()
    }
    /// The phase of the running DMP.
    pub fn x(&self) -> f64 {
        self.canon.x()
    }
    /// The forward phase `x_f` (`x_T / x_rev` while reversed): what ν(x) and "phase" outputs use.
    pub fn forward_phase(&self) -> f64 {
        if self.reversed {
            self.x_end() / self.canon.x()
        } else {
            self.canon.x()
        }
    }
    /// The forward phase within its range [0, 1]: a reversed motion that went past the start (x_f > 1,
    /// growing without bound while ν < 0, infinite once the reversed phase underflows) stays at 1.
    /// What the speed profile is evaluated at and what "phase" outputs stream.
    pub fn bounded_phase(&self) -> f64 {
        self.forward_phase().min(1.0)
    }
    /// Wall time since reset.
    pub fn t(&self) -> f64 {
        self.canon.t()
    }
    pub fn reversed(&self) -> bool {
        self.reversed
    }
    /// The total (signed) ν and ν̇ of the last output refresh.
    pub fn nu(&self) -> f64 {
        self.nu
    }
    pub fn nu_dot(&self) -> f64 {
        self.nu_dot
    }
    /// Forward and the forward phase has reached x_T (t ≥ τ at nominal speed).
    pub fn done(&self) -> bool {
        !self.reversed && self.canon.x() <= self.x_end() * (1.0 + 1e-12)
    }
    /// Reversed and back at the start phase.
    pub fn at_start(&self) -> bool {
        self.reversed && self.canon.x() <= self.x_end() * (1.0 + 1e-12)
    }
    pub fn reset(&mut self) {
        self.canon.reset();
        self.reversed = false;
        self.nu = 1.0;
        self.nu_dot = 0.0;
    }
    pub fn state(&self) -> PhaseState {
        PhaseState { x: self.canon.x(), t: self.canon.t(), reversed: self.reversed, nu: self.nu, nu_dot: self.nu_dot }
    }
    pub fn set_state(&mut self, s: &PhaseState) {
        self.canon.set_state(s.x, s.t);
        self.reversed = s.reversed;
        self.nu = s.nu;
        self.nu_dot = s.nu_dot;
    }

    /// Total `(ν, ν̇)` at the current phase for the external factor `ext_nu`, `ext_nu_dot` (§D.1):
    /// `ν = ν_ext ν(x_f)`, `ν̇ = ν̇_ext ν(x_f) + ν_ext ν'(x_f) ẋ_f`, `ẋ_f = −ν α_x x_f/τ`, x_f the
    /// [bounded phase](Self::bounded_phase) (past the start the profile holds its value at x_f = 1).
    pub fn total_speed(&self, ext_nu: f64, ext_nu_dot: f64) -> (f64, f64) {
        let xf = self.bounded_phase();
        let (pv, dpv) = self.profile.eval(xf);
        let nu = ext_nu * pv;
        let xf_dot = -nu * self.canon.alpha_x * xf / self.canon.tau;
        (nu, ext_nu_dot * pv + ext_nu * dpv * xf_dot)
    }

    fn switch(&mut self, reversed: bool, systems: &mut [&mut dyn ReversibleSystem]) {
        // §D.1: x_rev = x_T / x (and back the same way), clamped to the DMP's start x ≤ 1.
        let xm = (self.x_end() / self.canon.x()).min(1.0);
        self.canon.set_state(xm, self.canon.t());
        self.reversed = reversed;
        for s in systems.iter_mut() {
            s.set_reversed(reversed);
        }
    }

    /// Advances the phase and `systems` by `dt` with the external speed `ext` (ν_ext(t₀ + s) =
    /// ext.nu + ext.nu_dot s over the step), switching direction where the total ν changes sign.
    /// Allocation-free.
    pub fn step(&mut self, dt: f64, ext: Speed, systems: &mut [&mut dyn ReversibleSystem]) {
        let end = Speed { nu: ext.nu + ext.nu_dot * dt.max(0.0), nu_dot: ext.nu_dot };
        self.step_with(dt, |s, _| Speed { nu: ext.nu + ext.nu_dot * s, nu_dot: ext.nu_dot }, end, systems);
    }

    /// [`Self::step`] with the external speed of the sampled input `u` through the filter `input`
    /// of time constant `t_c` (advanced to the end of the step). Each internal step holds the
    /// filter's secant, exact ν_ext at both of its ends (the tangent would overshoot u when the
    /// internal step is longer than t_c); the outputs at the end get the exact ν̇_ext. Allocation-free.
    pub fn step_input(
        &mut self,
        dt: f64,
        u: f64,
        t_c: f64,
        input: &mut SpeedInput,
        systems: &mut [&mut dyn ReversibleSystem],
    ) {
        let start = *input;
        let end = start.at(u, t_c, dt.max(0.0));
        let secant = |s: f64, h: f64| {
            let nu = start.at(u, t_c, s).nu;
            Speed { nu, nu_dot: (start.at(u, t_c, s + h).nu - nu) / h }
        };
        self.step_with(dt, secant, end, systems);
        input.nu = end.nu;
    }

    /// The step of [`Self::step`] for any external speed: `hold(s, h)` is the (ν_ext, ν̇_ext) held to
    /// first order over the internal step [s, s + h] of the communication step (§D.1), `end` the
    /// exact one at its end.
    fn step_with(
        &mut self,
        dt: f64,
        hold: impl Fn(f64, f64) -> Speed,
        end: Speed,
        systems: &mut [&mut dyn ReversibleSystem],
    ) {
        // The running (ν, ν̇) the systems' outputs were last computed with, at the current phase.
        let mut last = None;
        if dt > 0.0 {
            // (1 − 1e-12): a step that is an integer multiple of max_step is not cut once more by rounding.
            let n = (dt / self.max_step * (1.0 - 1e-12)).ceil().max(1.0) as usize;
            let h = dt / n as f64;
            let (ax, tau) = (self.canon.alpha_x, self.canon.tau);
            for i in 0..n {
                let e = hold(i as f64 * h, h);
                let (nu, nu_dot) = self.total_speed(e.nu, e.nu_dot);
                let want = if nu < 0.0 {
                    true
                } else if nu > 0.0 {
                    false
                } else {
                    self.reversed
                };
                if want != self.reversed {
                    self.switch(want, systems);
                }
                let sg = if self.reversed { -1.0 } else { 1.0 };
                let (n0, nd) = (sg * nu, sg * nu_dot);
                let x0 = self.canon.x();
                // Exact phase for the first-order hold ν_run(s) = n0 + nd s (as CanonicalSystem::phase_after).
                let xa = |s: f64| x0 * (-ax * (n0 * s + 0.5 * nd * s * s) / tau).exp();
                let step = PhaseStep {
                    h,
                    tau,
                    x: [x0, xa(0.5 * h), xa(h)],
                    nu: [n0, n0 + 0.5 * nd * h, n0 + nd * h],
                    nu_dot: nd,
                };
                for s in systems.iter_mut() {
                    s.advance(&step);
                }
                self.canon.set_state(step.x[2], self.canon.t() + h);
                last = Some((step.nu[2], nd));
            }
        }
        // The outputs of the last internal step already hold when the exact ν, ν̇ at the end equal
        // the held ones (e.g. constant ν with a flat profile): skip re-evaluating every forcing term.
        let (nu, nu_dot) = self.total_speed(end.nu, end.nu_dot);
        let sg = if self.reversed { -1.0 } else { 1.0 };
        if last == Some((sg * nu, sg * nu_dot)) {
            self.nu = nu;
            self.nu_dot = nu_dot;
        } else {
            self.refresh(end, systems);
        }
    }

    /// Recomputes the systems' outputs at the current phase with the exact total ν, ν̇ (no switch).
    pub fn refresh(&mut self, ext: Speed, systems: &mut [&mut dyn ReversibleSystem]) {
        let (nu, nu_dot) = self.total_speed(ext.nu, ext.nu_dot);
        self.nu = nu;
        self.nu_dot = nu_dot;
        let sg = if self.reversed { -1.0 } else { 1.0 };
        let x = self.canon.x();
        let step = PhaseStep { h: 0.0, tau: self.canon.tau, x: [x; 3], nu: [sg * nu; 3], nu_dot: sg * nu_dot };
        for s in systems.iter_mut() {
            s.advance(&step);
        }
    }
}
