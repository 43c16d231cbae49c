//! The canonical system (docs/methods.md §A.1) with speed factor ν (§D.1), and the stepping contract
//! through which ONE phase drives several transformation systems (position, orientation,
//! stiffness, …): [`CanonicalSystem::step`] subdivides a communication step into internal steps
//! ≤ `max_step` (§A.5) and hands each system a [`PhaseStep`] with the exact phase at the start, the
//! middle and the end of the internal step, so that every system can take one RK4 step.

use crate::dmp::error::DmpError;
use serde::{Deserialize, Serialize};

/// Default internal step (docs/methods.md §A.5): 1 ms.
pub const DEFAULT_MAX_STEP: f64 = 1e-3;

/// `α_x = −ln(0.01)`: the phase has decayed to 0.01 at t = τ (docs/methods.md §A.2).
pub fn default_alpha_x() -> f64 {
    -(0.01f64).ln()
}

/// The parameters every transformation system shares (docs/methods.md §A.2 defaults:
/// `α_z = 25`, `β_z = α_z/4`, `α_x = −ln 0.01`, τ = the demonstration's duration).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DmpParams {
    pub alpha_z: f64,
    pub beta_z: f64,
    pub alpha_x: f64,
    /// Learning overwrites it with the demonstration's duration.
    pub tau: f64,
}

impl Default for DmpParams {
    fn default() -> Self {
        Self { alpha_z: 25.0, beta_z: 25.0 / 4.0, alpha_x: default_alpha_x(), tau: 1.0 }
    }
}

impl DmpParams {
    pub fn check(&self) -> Result<(), DmpError> {
        for (name, v) in
            [("alpha_z", self.alpha_z), ("beta_z", self.beta_z), ("alpha_x", self.alpha_x), ("tau", self.tau)]
        {
            if !(v > 0.0) || !v.is_finite() {
                return Err(DmpError::OutOfRange { name, value: v, allowed: "finite and > 0" });
            }
        }
        Ok(())
    }
    /// A canonical system with these α_x and τ, at x = 1.
    pub fn canonical(&self) -> CanonicalSystem {
        CanonicalSystem { alpha_x: self.alpha_x, tau: self.tau, max_step: DEFAULT_MAX_STEP, x: 1.0, t: 0.0 }
    }
}

/// The speed input of one communication step (docs/methods.md §D.1): ν and dν/dt. Over the step ν is
/// taken as `ν(t₀ + s) = ν + ν̇ s` (first-order hold), so that ν and ν̇ are consistent.
/// ν multiplies every time derivative: ν = 0 stands still, ν < 0 runs the dynamics backward in time
/// (which is unstable for long; §D.1's reversed DMP is the way to go backward).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Speed {
    pub nu: f64,
    pub nu_dot: f64,
}

impl Speed {
    pub const NOMINAL: Speed = Speed { nu: 1.0, nu_dot: 0.0 };
    pub const STILL: Speed = Speed { nu: 0.0, nu_dot: 0.0 };
    pub fn constant(nu: f64) -> Self {
        Self { nu, nu_dot: 0.0 }
    }
}

/// One internal step as the transformation systems see it. Index 0/1/2 = start / middle / end.
/// `h == 0` asks a system only to refresh its outputs (velocity, acceleration) at `x[2]`, `nu[2]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhaseStep {
    pub h: f64,
    pub tau: f64,
    pub x: [f64; 3],
    pub nu: [f64; 3],
    pub nu_dot: f64,
}

/// A transformation system driven by a canonical system (docs/methods.md §A.2, §C.1, §C.2).
/// `advance` must not allocate.
pub trait TransformationSystem {
    /// Integrates the system over `step.h` (one RK4 step) and updates its streamed outputs to the end
    /// of the step; with `step.h == 0` only the outputs.
    fn advance(&mut self, step: &PhaseStep);
}

/// `τ ẋ = −ν α_x x`, `x(0) = 1` (docs/methods.md §A.1), integrated exactly:
/// `x(t₀ + s) = x(t₀) exp(−α_x (ν s + ½ ν̇ s²)/τ)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CanonicalSystem {
    pub alpha_x: f64,
    /// Temporal scaling; may be changed at run time (doubling it doubles the duration, §A.6).
    pub tau: f64,
    /// Largest internal step (default 1 ms, §A.5).
    pub max_step: f64,
    x: f64,
    t: f64,
}

impl CanonicalSystem {
    pub fn new(alpha_x: f64, tau: f64) -> Result<Self, DmpError> {
        DmpParams { alpha_x, tau, ..DmpParams::default() }.check()?;
        Ok(DmpParams { alpha_x, tau, ..DmpParams::default() }.canonical())
    }
    /// The phase x.
    pub fn x(&self) -> f64 {
        self.x
    }
    /// Time since the last reset (wall time, not phase time).
    pub fn t(&self) -> f64 {
        self.t
    }
    /// ẋ = −ν α_x x / τ.
    pub fn xdot(&self, nu: f64) -> f64 {
        -nu * self.alpha_x * self.x / self.tau
    }
    /// x = 1, t = 0.
    pub fn reset(&mut self) {
        self.x = 1.0;
        self.t = 0.0;
    }
    /// For FMU-state restore.
    pub fn set_state(&mut self, x: f64, t: f64) {
        self.x = x;
        self.t = t;
    }
    /// The phase `s` after a phase `x0` under the speed `speed` (first-order hold of ν).
    pub fn phase_after(&self, x0: f64, s: f64, speed: Speed) -> f64 {
        x0 * (-self.alpha_x * (speed.nu * s + 0.5 * speed.nu_dot * s * s) / self.tau).exp()
    }

    /// Advances the phase and every system in `systems` by `dt` (internal steps ≤ `max_step`), with
    /// ν(t₀ + s) = ν + ν̇ s over the step. Allocation-free: call as
    /// `canon.step(dt, speed, &mut [&mut position, &mut orientation, &mut stiffness])`.
    pub fn step(&mut self, dt: f64, speed: Speed, systems: &mut [&mut dyn TransformationSystem]) {
        if !(dt > 0.0) {
            self.refresh(speed, systems);
            return;
        }
        let n = (dt / self.max_step).ceil().max(1.0) as usize;
        let h = dt / n as f64;
        for i in 0..n {
            let s0 = i as f64 * h;
            let nu = |s: f64| speed.nu + speed.nu_dot * s;
            // Exact phase at the stage times, from the start of this internal step.
            let sp = Speed { nu: nu(s0), nu_dot: speed.nu_dot };
            let x0 = self.x;
            let step = PhaseStep {
                h,
                tau: self.tau,
                x: [x0, self.phase_after(x0, 0.5 * h, sp), self.phase_after(x0, h, sp)],
                nu: [nu(s0), nu(s0 + 0.5 * h), nu(s0 + h)],
                nu_dot: speed.nu_dot,
            };
            for s in systems.iter_mut() {
                s.advance(&step);
            }
            self.x = step.x[2];
            self.t += h;
        }
    }

    /// Recomputes every system's outputs at the current phase with ν = `speed.nu` (after a reset,
    /// a goal change or a start override, before the first step).
    pub fn refresh(&self, speed: Speed, systems: &mut [&mut dyn TransformationSystem]) {
        let step = PhaseStep { h: 0.0, tau: self.tau, x: [self.x; 3], nu: [speed.nu; 3], nu_dot: speed.nu_dot };
        for s in systems.iter_mut() {
            s.advance(&step);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phase_is_exact_and_reaches_0_01_at_tau() {
        let mut c = DmpParams { tau: 2.0, ..DmpParams::default() }.canonical();
        c.step(2.0, Speed::NOMINAL, &mut []);
        assert!((c.x() - 0.01).abs() < 1e-14 && (c.t() - 2.0).abs() < 1e-12);
        // ν = 0 stands still; ν = ½ halves the rate; a ramp of ν integrates exactly.
        c.reset();
        c.step(0.7, Speed::STILL, &mut []);
        assert_eq!(c.x(), 1.0);
        c.step(2.0, Speed::constant(0.5), &mut []);
        assert!((c.x() - 0.1).abs() < 1e-14);
        c.reset();
        c.step(1.0, Speed { nu: 0.0, nu_dot: 2.0 }, &mut []); // ∫ν = 1 s
        assert!((c.x() - 0.1).abs() < 1e-13, "{}", c.x());
    }
}
