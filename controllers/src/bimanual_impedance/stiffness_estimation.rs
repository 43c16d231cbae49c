//! Effective environment stiffness per task axis (equations.md §E.4, seed 004 §III-A eq. 25).
//!
//! Sign convention: `F` is the wrench the environment applies **to** the robot (what the tool F/T
//! sensors measure, mapped by §E.3). A spring environment pushed by a displacement `p − p₀` pushes
//! back, `F_i = −Σ_i (p_i − p₀,i)` with Σ_i > 0. Seed 004 eq. 25 writes `F = Σ(p − p₀)` because its
//! forces are those the robot exerts (§E.3 **[correction]** note), so this module regresses
//! `y = −F_i` on `x = p_i − p₀,i`: a spring gives Σ > 0, and §E.5's `κ − Σ` then softens the robot.
//!
//! Estimation: weighted least squares with weights `α_s^k` (k samples ago), computed recursively as
//! the discounted sums `S_xy ← α S_xy + x y`, `S_xx ← α S_xx + x²`, `Σ = max(0, S_xy / (S_xx + ε))`.
//! For a scalar regressor this is exactly recursive least squares with forgetting factor α_s; the
//! constant ridge ε (instead of RLS's decaying `α^k/P₀`) keeps the estimate at 0 rather than winding up
//! when the axis is not excited. The effective window is `1/(1 − α_s)` samples (seed: "the last L").
//!
//! Contact events **[choice]**, separately for the absolute and the relative coordinates: contact
//! starts when the force norm (`‖F_a‖` resp. `‖F_r‖`, N) first exceeds `contact_force` and ends when it
//! drops below `release_force` < `contact_force` (hysteresis, so sensor noise near the threshold
//! does not chatter). At the start the pose `p_latch` and the wrench `F₀` are latched and the sums
//! cleared; the regression uses the increments `x = p − p_latch`, `y = −(F − F₀)`. For a linear
//! spring `F − F₀ = −Σ(p − p_latch)` exactly, i.e. this is eq. 25 with the contact position p₀
//! eliminated; regressing F itself on `p − p_latch` would bias Σ by `F_threshold/|p − p_latch|`.
//! Out of contact Σ = 0 (free space has no environment stiffness) and the sums are cleared.
//! Rotational axes use the displacement `2 log(q_a q̄_a,latch)` and `R_hᵀ 2 log(q_r q̄_r,latch)`
//! (the negative §E.6 errors: the frames of ω_a, ω_r and of the §E.3 moments M_a, M_r).

use super::jacobians::{PairGeometry, Vec12};
use super::orientation_error::task_error;
use crate::dmp::bimanual::AbsRel;
use crate::math::quaternion::Quat;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EstimatorParams {
    /// α_s ∈ (0, 1], per sample (window ≈ 1/(1 − α_s) samples).
    pub forgetting: f64,
    /// Contact starts when the force norm exceeds this [N].
    pub contact_force: f64,
    /// Contact ends when the force norm drops below this [N] (< `contact_force`).
    pub release_force: f64,
    /// Ridge ε of the translational axes [m² per unit weight].
    pub ridge_translation: f64,
    /// Ridge ε of the rotational axes [rad² per unit weight].
    pub ridge_rotation: f64,
}

impl Default for EstimatorParams {
    /// α_s = 0.995 (200-sample window, 0.2 s at 1 kHz), contact at 5 N, release at 2.5 N, ε = 1e-8 m²
    /// (0.1 mm displacement over one sample's weight) and 1e-6 rad² (1 mrad).
    fn default() -> Self {
        Self { forgetting: 0.995, contact_force: 5.0, release_force: 2.5, ridge_translation: 1e-8, ridge_rotation: 1e-6 }
    }
}

impl EstimatorParams {
    pub fn check(&self) -> Result<(), String> {
        if !(self.forgetting > 0.0 && self.forgetting <= 1.0) {
            return Err(format!("stiffness estimation: forgetting factor α_s = {} must be in (0, 1]", self.forgetting));
        }
        if !(self.contact_force > 0.0) || !self.contact_force.is_finite() {
            return Err(format!("stiffness estimation: contact force threshold = {} N must be finite and > 0", self.contact_force));
        }
        if !(self.release_force >= 0.0 && self.release_force < self.contact_force) {
            return Err(format!("stiffness estimation: release force = {} N must be ≥ 0 and below the contact threshold {} N", self.release_force, self.contact_force));
        }
        for (name, v) in [("ridge_translation", self.ridge_translation), ("ridge_rotation", self.ridge_rotation)] {
            if !(v > 0.0) || !v.is_finite() {
                return Err(format!("stiffness estimation: {name} = {v} must be finite and > 0"));
            }
        }
        Ok(())
    }
}

/// One axis: exponentially weighted least squares of `y = Σ x` (the recursive form).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AxisLs {
    pub sxy: f64,
    pub sxx: f64,
}

impl AxisLs {
    /// §E.4 recursion: older samples are discounted by α_s per step.
    pub fn update(&mut self, alpha: f64, x: f64, y: f64) {
        self.sxy = alpha * self.sxy + x * y;
        self.sxx = alpha * self.sxx + x * x;
    }
    /// `S_xy/(S_xx + ε)`, unclipped.
    pub fn estimate(&self, ridge: f64) -> f64 {
        self.sxy / (self.sxx + ridge)
    }
}

/// §E.4 estimator for the 12 task axes `[p_a; o_a; p_r; o_r]`. Copy + serde: FMU-state round trips.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StiffnessEstimator {
    params: EstimatorParams,
    /// `[absolute, relative]` in contact.
    contact: [bool; 2],
    /// Latched `[p_a, p_r]` and `[q_a, q_r]` (each from its own contact event).
    latch_p: [[f64; 3]; 2],
    latch_q: [Quat; 2],
    /// Latched wrench F₀.
    f0: [f64; 12],
    axes: [AxisLs; 12],
    sigma: [f64; 12],
}

impl StiffnessEstimator {
    pub fn new(params: EstimatorParams) -> Result<Self, String> {
        params.check()?;
        Ok(Self { params, contact: [false; 2], latch_p: [[0.0; 3]; 2], latch_q: [Quat::IDENTITY; 2], f0: [0.0; 12], axes: [AxisLs::default(); 12], sigma: [0.0; 12] })
    }
    pub fn params(&self) -> &EstimatorParams {
        &self.params
    }
    /// Σ estimates `[abs x y z, abs rx ry rz, rel x y z, rel rx ry rz]` (N/m, N·m/rad), ≥ 0.
    pub fn sigma(&self) -> &[f64; 12] {
        &self.sigma
    }
    /// `[absolute, relative]` contact flags.
    pub fn contact(&self) -> [bool; 2] {
        self.contact
    }
    pub fn reset(&mut self) {
        *self = Self { params: self.params, ..Self::new(self.params).expect("parameters were checked") };
    }

    /// One sample: the current pair geometry and `F_e = [F_a; M_a; F_r; M_r]` (§E.3, applied to the
    /// robot). Allocation-free.
    pub fn update(&mut self, g: &PairGeometry, f: &Vec12) -> &[f64; 12] {
        let p = self.params;
        for set in 0..2 {
            let r = 6 * set;
            let force = Vector3::new(f[r], f[r + 1], f[r + 2]).norm();
            let was = self.contact[set];
            // §E.4 contact latching with hysteresis (module doc).
            let now = if was { force >= p.release_force } else { force > p.contact_force };
            if now && !was {
                let c = &g.coords;
                (self.latch_p[set], self.latch_q[set]) = if set == 0 { (c.p_a.into(), c.q_a) } else { (c.p_r.into(), c.q_r) };
                for i in r..r + 6 {
                    self.f0[i] = f[i];
                }
            }
            if !now {
                for i in r..r + 6 {
                    self.axes[i] = AxisLs::default();
                    self.sigma[i] = 0.0;
                }
            }
            self.contact[set] = now;
        }
        if self.contact == [false; 2] {
            return &self.sigma;
        }
        // Displacement from the latched pose = −(error of the current pose w.r.t. the latch), §E.6 frames.
        let latch = AbsRel { p_a: self.latch_p[0].into(), q_a: self.latch_q[0], p_r: self.latch_p[1].into(), q_r: self.latch_q[1] };
        let delta = -task_error(&latch, g);
        for i in 0..12 {
            if !self.contact[i / 6] {
                continue;
            }
            let ridge = if (i / 3) % 2 == 0 { p.ridge_translation } else { p.ridge_rotation };
            self.axes[i].update(p.forgetting, delta[i], -(f[i] - self.f0[i])); // §E.4 sign: y = −ΔF
            self.sigma[i] = self.axes[i].estimate(ridge).max(0.0); // §E.4: clip Σ ≥ 0
        }
        &self.sigma
    }
}
