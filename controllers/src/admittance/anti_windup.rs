//! Anti-windup funnel widening under torque saturation (docs/methods.md §F.11).
//!
//! The prescribed-performance law of §F.4–F.7 assumes that every torque it commands is applied. When
//! τ is clamped, the joint accelerations fall short by the saturation excess mapped to joint space,
//! `Δa = M₀⁻¹ (u − τ)`, and the error leaves a funnel that nothing could have held. Per joint, an
//! auxiliary second-order system driven by that shortfall widens the funnel while it lasts and
//! decays back once the torque is inside its limits:
//! ```text
//! χ̇₁ = χ₂ − χ₁/T,   χ̇₂ = −χ₂/T + κ |Δaᵢ|,   ρ_w = ρ + χ₁        (χ₁, χ₂ ≥ 0)
//! ```
//! With T → ∞ and κ = 1, χ₁ is the double integral of the acceleration shortfall: the position
//! error the clamp causes if nothing else acts. The update is the exact zero-order-hold
//! discretisation of this linear system over the control period (a double pole at −1/T), so it is
//! stable for every T > 0. While Δa = 0 and χ = 0 the widening stays exactly 0 and the law is the
//! nominal one bit for bit (ftc.rs takes the nominal branch then).

use super::error::ConfigError;
use super::state::{Reader, StateError, Writer};

/// κ (1) and T (s) of §F.11.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AntiWindupParams {
    /// κ: 0 disables the widening. Default 1 (the shortfall's own double integral).
    pub gain: f64,
    /// T [s]: decay time back to the nominal funnel. Default 0.2 s (§F.11).
    pub tau: f64,
}

impl Default for AntiWindupParams {
    fn default() -> Self {
        AntiWindupParams { gain: 1.0, tau: 0.2 }
    }
}

impl AntiWindupParams {
    pub fn check(&self) -> Result<(), ConfigError> {
        if !(self.gain.is_finite() && self.gain >= 0.0) {
            return Err(ConfigError::rule("anti-windup", "aw_gain must be >= 0 and finite (§F.11)"));
        }
        if !(self.tau.is_finite() && self.tau > 0.0) {
            return Err(ConfigError::rule("anti-windup", "aw_tau must be > 0 and finite (§F.11)"));
        }
        Ok(())
    }

    /// The ZOH transition over dt: (decay e^{−dt/T}, dt, input gains to χ₁ and χ₂).
    fn discrete(&self, dt: f64) -> [f64; 4] {
        let (t, e) = (self.tau, (-dt / self.tau).exp());
        [e, e * dt, t * t * (1.0 - e * (1.0 + dt / t)), t * (1.0 - e)]
    }
}

/// The auxiliary states χ₁ [rad], χ₂ [rad/s] of every joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Widening<const N: usize> {
    pub chi1: [f64; N],
    pub chi2: [f64; N],
}

impl<const N: usize> Default for Widening<N> {
    fn default() -> Self {
        Widening { chi1: [0.0; N], chi2: [0.0; N] }
    }
}

impl<const N: usize> Widening<N> {
    /// (χ₁, χ̇₁) of joint i: the widening of ρ and its rate.
    pub fn of(&self, i: usize, p: &AntiWindupParams) -> (f64, f64) {
        (self.chi1[i], self.chi2[i] - self.chi1[i] / p.tau)
    }

    pub fn is_zero(&self) -> bool {
        self.chi1.iter().chain(&self.chi2).all(|&x| x == 0.0)
    }

    /// One control period with the shortfall Δa [rad/s²] held over it.
    pub fn step(&mut self, p: &AntiWindupParams, shortfall: &[f64; N], dt: f64) {
        if self.is_zero() && shortfall.iter().all(|&x| x == 0.0) {
            return;
        }
        let [e, edt, b1, b2] = p.discrete(dt);
        for i in 0..N {
            let u = p.gain * shortfall[i].abs();
            let (c1, c2) = (self.chi1[i], self.chi2[i]);
            // Below 1e-300 rad the widening is no widening: return to the exact nominal law.
            self.chi1[i] = flush(e * c1 + edt * c2 + b1 * u);
            self.chi2[i] = flush(e * c2 + b2 * u);
        }
    }

    pub const STATE_LEN: usize = 2 * N;

    pub fn save(&self, w: &mut Writer) -> Result<(), StateError> {
        w.put(&self.chi1)?;
        w.put(&self.chi2)
    }

    pub fn load(r: &mut Reader) -> Result<Self, StateError> {
        let mut s = Widening::default();
        r.get(&mut s.chi1)?;
        r.get(&mut s.chi2)?;
        if !s.chi1.iter().chain(&s.chi2).all(|&x| x.is_finite() && x >= 0.0) {
            return Err(StateError::Invalid { what: "anti-windup widening must be >= 0 and finite" });
        }
        Ok(s)
    }
}

fn flush(x: f64) -> f64 {
    if x < 1e-300 {
        0.0
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zoh_update_matches_fine_euler_and_decays_back_to_exactly_zero() {
        let p = AntiWindupParams { gain: 2.0, tau: 0.1 };
        let (mut a, mut b) = (Widening::<1>::default(), Widening::<1>::default());
        let dt = 1e-3;
        let f = |c: [f64; 2], u: f64| [c[1] - c[0] / p.tau, -c[1] / p.tau + p.gain * u];
        let mut worst = 0.0f64;
        for k in 0..300 {
            let u = if k < 50 { [3.0] } else { [0.0] };
            a.step(&p, &u, dt);
            // Reference: RK4 with 100 sub-steps, the input held over the period.
            let h = dt / 100.0;
            for _ in 0..100 {
                let c = [b.chi1[0], b.chi2[0]];
                let k1 = f(c, u[0]);
                let k2 = f([c[0] + 0.5 * h * k1[0], c[1] + 0.5 * h * k1[1]], u[0]);
                let k3 = f([c[0] + 0.5 * h * k2[0], c[1] + 0.5 * h * k2[1]], u[0]);
                let k4 = f([c[0] + h * k3[0], c[1] + h * k3[1]], u[0]);
                b.chi1[0] += h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]);
                b.chi2[0] += h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]);
            }
            worst = worst.max((a.chi1[0] - b.chi1[0]).abs() / b.chi1[0]);
        }
        eprintln!("ZOH vs RK4: worst relative difference of chi1 {worst:.2e}");
        assert!(worst <= 1e-9, "{worst:e}");
        assert!(a.chi1[0] > 0.0);
        for _ in 0..200_000 {
            a.step(&p, &[0.0], dt);
        }
        assert!(a.is_zero(), "{a:?}");
    }

    #[test]
    fn bad_parameters_are_refused() {
        assert!(AntiWindupParams { gain: -1.0, tau: 0.2 }.check().is_err());
        assert!(AntiWindupParams { gain: 1.0, tau: 0.0 }.check().is_err());
        assert!(AntiWindupParams { gain: f64::NAN, tau: 0.2 }.check().is_err());
        assert!(AntiWindupParams::default().check().is_ok());
    }
}
