//! Variable admittance (docs/methods.md §F.1, seed 002 eq. 27–28), position and orientation, in the
//! **velocity-error form** [choice of §F.1]:
//! ```text
//! M_d (ÿ_r − ÿ_d) + B_p (ẏ_r − ẏ_d) + K_p (y_r − y_d)        = F_e
//! M_o (ω̇_r − ω̇_d) + B_o (ω_r − ω_d) + K_o · 2 log(z_r * z̄_d) = τ_e,   ż_r = ½ (0, ω_r) * z_r
//! B = max(ζ √K, B_min) elementwise,  M_d = 0 (default) gives the seed's first-order model.
//! ```
//! K (diagonal, 6: x, y, z, rx, ry, rz) may change every step (learned stiffness of the DMP).
//! The wrench is the one applied **to** the tool, base frame (§F sign convention): a push moves the
//! command with the push.
//!
//! # State and integration
//! The state is the *deviation* from the desired pose — `δ = y_r − y_d` (and `δ̇` with a virtual
//! mass) and the relative rotation `q_e = z_r * z̄_d` (and `ω_dev = ω_r − ω_d` with a virtual mass)
//! — so that with zero wrench the deviation stays exactly 0 and the command equals the desired
//! pose **bit for bit**, whatever the desired trajectory does (no drift from re-integrating ω_d).
//!
//! Integration per controller step, with K, B and the wrench held over the step:
//! * `M_d = 0`: exact exponential integrator of `B δ̇ + K δ = F` per axis,
//!   `δ⁺ = δ e^{−λΔt} + (F/B)(1 − e^{−λΔt})/λ`, λ = K/B (→ `δ + F Δt/B` for K = 0): unconditionally
//!   stable for any stiffness, exact steady state `δ = F/K`.
//! * `M_d > 0`: backward (implicit) Euler, `(M + ΔtB + Δt²K) δ̇⁺ = M δ̇ + Δt (F − K δ)`,
//!   `δ⁺ = δ + Δt δ̇⁺` — unconditionally stable, first order.
//! * Orientation: the same per-axis update on the rotation vector `r = 2 log(q_e)` gives the
//!   increment `Δr`; `q_e` is then advanced on S³ by `q_e ← exp(½ ω_e Δt) * q_e` with
//!   `ω_e = Δr/Δt + (ω_d − R(q_e) ω_d)`. The second term is the exact base-frame coupling
//!   `q̇_e = ½ (0, ω_r − R(q_e) ω_d) * q_e` (from ż_r and ż_d); it vanishes when q_e = 1. The only
//!   approximation is that the per-axis exponential step is applied to the components of r (exact
//!   for a rotation about a fixed axis, O(‖r‖²) otherwise). q_e is renormalised every step (unit).
//! * The reported ω_r (and ẏ_r) satisfy the admittance equation at the end of the step.

use super::error::ConfigError;
use super::state::{Reader, StateError, Writer};
use crate::math::quaternion::Quat;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The Taylor-series threshold of the orientation step's exponential (`Quat::exp_series_below`).
const EXP_SERIES_BELOW: f64 = 1e-8;

/// Parameters of [`Admittance`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AdmittanceParams {
    /// ζ of `B = ζ √K` [√kg for the linear rows, √(kg m²) for the angular ones]. Not given by the
    /// seed; default 1.0, so a 500 N/m axis has B ≈ 22 N s/m (time constant B/K = 45 ms).
    pub zeta: f64,
    /// Floor of B per axis (so that K → 0 stays well defined). Default 1 N s/m, 0.1 N m s/rad.
    pub min_damping: [f64; 6],
    /// Optional virtual mass / inertia M_d per axis; 0 (default) = first-order model of the seed.
    pub virtual_mass: [f64; 6],
}

impl Default for AdmittanceParams {
    fn default() -> Self {
        AdmittanceParams { zeta: 1.0, min_damping: [1.0, 1.0, 1.0, 0.1, 0.1, 0.1], virtual_mass: [0.0; 6] }
    }
}

impl AdmittanceParams {
    pub fn check(&self) -> Result<(), ConfigError> {
        let ok = |x: f64| x.is_finite() && x >= 0.0;
        if !(self.zeta.is_finite() && self.zeta > 0.0) {
            return Err(ConfigError::rule("admittance", "zeta must be positive and finite"));
        }
        if !self.min_damping.iter().all(|&b| b.is_finite() && b > 0.0) {
            return Err(ConfigError::rule("admittance", "min_damping must be positive and finite"));
        }
        if !self.virtual_mass.iter().all(|&m| ok(m)) {
            return Err(ConfigError::rule("admittance", "virtual_mass must be >= 0 and finite"));
        }
        Ok(())
    }
}

/// Desired Cartesian pose and twist (from the DMP).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CartesianTarget {
    pub p: [f64; 3],
    pub v: [f64; 3],
    /// Unit quaternion (w, x, y, z).
    pub quat: [f64; 4],
    /// Base-frame angular velocity.
    pub omega: [f64; 3],
}

/// Command pose and twist (y_r, ẏ_r, z_r, ω_r).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CommandPose {
    pub p: [f64; 3],
    pub v: [f64; 3],
    pub quat: [f64; 4],
    pub omega: [f64; 3],
}

/// The admittance model; Copy (fixed-size state), no allocation anywhere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Admittance {
    params: AdmittanceParams,
    /// δ = y_r − y_d.
    dev_p: [f64; 3],
    /// δ̇ (state only with a virtual mass).
    dev_v: [f64; 3],
    /// q_e = z_r * z̄_d.
    dev_q: Quat,
    /// ω_r − ω_d (state only with a virtual inertia).
    dev_w: [f64; 3],
}

/// One axis of `M δ̈ + B δ̇ + K δ = F` over dt (module notes). Returns (δ⁺, δ̇⁺).
fn axis_step(m: f64, b: f64, k: f64, f: f64, x: f64, v: f64, dt: f64) -> (f64, f64) {
    if m > 0.0 {
        let v1 = (m * v + dt * (f - k * x)) / (m + dt * b + dt * dt * k);
        (x + dt * v1, v1)
    } else {
        let lam = k / b;
        let ldt = lam * dt;
        let decay = (-ldt).exp();
        let gain = if ldt > 1e-12 { -(-ldt).exp_m1() / lam } else { dt };
        let x1 = x * decay + (f / b) * gain;
        (x1, (f - k * x1) / b)
    }
}

impl Admittance {
    pub fn new(params: AdmittanceParams) -> Result<Self, ConfigError> {
        params.check()?;
        Ok(Admittance { params, dev_p: [0.0; 3], dev_v: [0.0; 3], dev_q: Quat::IDENTITY, dev_w: [0.0; 3] })
    }

    pub fn params(&self) -> &AdmittanceParams {
        &self.params
    }

    /// Back to zero deviation (command = desired).
    pub fn reset(&mut self) {
        self.dev_p = [0.0; 3];
        self.dev_v = [0.0; 3];
        self.dev_q = Quat::IDENTITY;
        self.dev_w = [0.0; 3];
    }

    /// Current deviation (δ, rotation vector 2 log q_e).
    pub fn deviation(&self) -> ([f64; 3], [f64; 3]) {
        let r = self.dev_q.shortest().log();
        (self.dev_p, [2.0 * r[0], 2.0 * r[1], 2.0 * r[2]])
    }

    fn damping(&self, k: &[f64; 6], j: usize) -> f64 {
        (self.params.zeta * k[j].sqrt()).max(self.params.min_damping[j])
    }

    /// Advances by dt with stiffness `k` (x, y, z [N/m], rx, ry, rz [N m/rad]; ≥ 0) and the wrench
    /// `[F_e; τ_e]` on the tool (base frame). Inputs are validated by the caller (finite, K ≥ 0,
    /// unit quaternion); this function does not fail.
    pub fn step(&mut self, d: &CartesianTarget, k: &[f64; 6], wrench: &[f64; 6], dt: f64) -> CommandPose {
        let m = &self.params.virtual_mass;
        let mut out = CommandPose { p: d.p, v: d.v, quat: d.quat, omega: d.omega };
        for j in 0..3 {
            let b = self.damping(k, j);
            let (x, v) = axis_step(m[j], b, k[j], wrench[j], self.dev_p[j], self.dev_v[j], dt);
            self.dev_p[j] = x;
            self.dev_v[j] = if m[j] > 0.0 { v } else { 0.0 };
            out.p[j] = d.p[j] + x;
            out.v[j] = d.v[j] + v;
        }
        // Orientation (module notes): per-axis step on r, then the geometric update on S³.
        let h = self.dev_q.shortest().log();
        let r = [2.0 * h[0], 2.0 * h[1], 2.0 * h[2]];
        // R(q_e) ω_d in the product form q_e (0, ω_d) q̄_e: `Quat::rotate`'s cross-product form rounds
        // differently, and AdmittanceFtc's outputs are pinned to this one.
        let rw = (self.dev_q * Quat::from_parts(0.0, Vector3::from(d.omega)) * self.dev_q.conj()).vec();
        let mut half = [0.0; 3];
        for j in 0..3 {
            let b = self.damping(k, 3 + j);
            let (r1, w1) = axis_step(m[3 + j], b, k[3 + j], wrench[3 + j], r[j], self.dev_w[j], dt);
            self.dev_w[j] = if m[3 + j] > 0.0 { w1 } else { 0.0 };
            half[j] = 0.5 * ((r1 - r[j]) + (d.omega[j] - rw[j]) * dt);
        }
        self.dev_q = (Quat::exp_series_below(&Vector3::from(half), EXP_SERIES_BELOW) * self.dev_q).normalized();
        let h = self.dev_q.shortest().log();
        for j in 0..3 {
            // ω_r from the law at the end of the step (first order), or the mass state.
            let w = if m[3 + j] > 0.0 {
                self.dev_w[j]
            } else {
                (wrench[3 + j] - k[3 + j] * 2.0 * h[j]) / self.damping(k, 3 + j)
            };
            out.omega[j] = d.omega[j] + w;
        }
        // With no deviation the desired quaternion is passed through untouched (exactness, §F.1).
        if self.dev_q != Quat::IDENTITY {
            out.quat = (self.dev_q * Quat::from_array(d.quat)).normalized().to_array();
        }
        out
    }

    pub const STATE_LEN: usize = 13;

    pub fn save(&self, w: &mut Writer) -> Result<(), StateError> {
        w.put(&self.dev_p)?;
        w.put(&self.dev_v)?;
        w.put(&self.dev_q.to_array())?;
        w.put(&self.dev_w)
    }

    pub fn load(&mut self, r: &mut Reader) -> Result<(), StateError> {
        let mut s = *self;
        r.get(&mut s.dev_p)?;
        r.get(&mut s.dev_v)?;
        let mut dev_q = [0.0; 4];
        r.get(&mut dev_q)?;
        r.get(&mut s.dev_w)?;
        let n = Quat::from_array(dev_q).norm();
        if !((n - 1.0).abs() < 1e-6) {
            return Err(StateError::Invalid { what: "admittance relative quaternion is not unit" });
        }
        s.dev_q = Quat::from_array(dev_q).normalized();
        *self = s;
        Ok(())
    }
}
