//! Effective environment stiffness per task axis (docs/methods.md §E.4, seed 004 §III-A eq. 25).
//!
//! Sign convention: `F` is the wrench the environment applies **to** the robot (what the tool F/T
//! sensors measure, mapped by §E.3). A spring environment pushed by a displacement `p − p₀` pushes
//! back, `F_i = −Σ_i (p_i − p₀,i)` with Σ_i > 0. Seed 004 eq. 25 writes `F = Σ(p − p₀)` because its
//! forces are those the robot exerts (§E.3 **[correction]** note), so this module regresses
//! `y = −F_i` on `x = p_i − p₀,i`: a spring gives Σ > 0, and §E.5's `κ − Σ` then softens the robot.
//!
//! Estimation: per axis, weighted least squares with weights `α_s^k` (k samples ago) of the model
//! `y = Σ x + c`, `x = p − p_latch`, `y = −F`, computed recursively from the discounted sums
//! `S ← α S + (1, x, y, x², xy)`. The offset c = Σ(p_latch − p₀) is the force already present at the
//! latch (p₀ the contact position, eq. 25; p_latch is where ‖F‖ first exceeded the threshold): without
//! it Σ would be biased by F_threshold/|x|. Ridges: ε_Σ on Σ (towards 0: no wind-up when the axis is
//! not excited) and ε_c on c towards the latched `c₀ = −F_latch` (weight in samples: a single static
//! push still gives `Σ = (y − c₀)/x`, eq. 25 with the latched contact). The normal equations
//! `[S_xx+ε_Σ, S_x; S_x, S₁+ε_c][Σ; c] = [S_xy; S_y + ε_c c₀]` are solved in closed form; Σ is
//! clipped ≥ 0 (§E.4). This is recursive least squares with forgetting factor α_s, with constant
//! instead of decaying priors. The effective window is `1/(1 − α_s)` samples (seed: "the last L").
//!
//! Contact events **[choice]**, separately for the absolute and the relative coordinates: contact
//! starts when the force norm (`‖F_a‖` resp. `‖F_r‖`, N) first exceeds `contact_force` and ends when it
//! drops below `release_force` < `contact_force` (hysteresis, so sensor noise near the threshold
//! does not chatter). At the start the pose and the wrench are latched and the sums cleared. Out of
//! contact Σ = 0 (free space has no environment stiffness) and the sums are cleared.
//! Rotational axes use the displacement `2 log(q_a q̄_a,latch)` and `R_hᵀ 2 log(q_r q̄_r,latch)`
//! (the negative §E.6 errors: the frames of ω_a, ω_r and of the §E.3 moments M_a, M_r).

use super::error::BimanualError;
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
    /// Weight ε_c of the prior c = c₀ (latched force) [samples].
    pub offset_prior: f64,
}

impl Default for EstimatorParams {
    /// α_s = 0.995 (200-sample window, 0.2 s at 1 kHz), contact at 5 N, release at 2.5 N, ε_Σ = 1e-8 m²
    /// (0.1 mm over one sample's weight) and 1e-6 rad² (1 mrad), ε_c = 1 sample.
    fn default() -> Self {
        Self {
            forgetting: 0.995,
            contact_force: 5.0,
            release_force: 2.5,
            ridge_translation: 1e-8,
            ridge_rotation: 1e-6,
            offset_prior: 1.0,
        }
    }
}

impl EstimatorParams {
    pub fn check(&self) -> Result<(), BimanualError> {
        if !(self.forgetting > 0.0 && self.forgetting <= 1.0) {
            return Err(BimanualError::Forgetting { value: self.forgetting });
        }
        if !(self.contact_force > 0.0) || !self.contact_force.is_finite() {
            return Err(BimanualError::ContactForce { value: self.contact_force });
        }
        if !(self.release_force >= 0.0 && self.release_force < self.contact_force) {
            return Err(BimanualError::ReleaseForce { release: self.release_force, contact: self.contact_force });
        }
        for (name, v) in [
            ("ridge_translation", self.ridge_translation),
            ("ridge_rotation", self.ridge_rotation),
            ("offset_prior", self.offset_prior),
        ] {
            if !(v > 0.0) || !v.is_finite() {
                return Err(BimanualError::EstimatorParam { name, value: v });
            }
        }
        Ok(())
    }
}

/// One axis: the discounted sums of exponentially weighted least squares of `y = Σ x + c`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AxisLs {
    pub s1: f64,
    pub sx: f64,
    pub sy: f64,
    pub sxx: f64,
    pub sxy: f64,
}

impl AxisLs {
    /// §E.4 recursion: older samples are discounted by α_s per step.
    pub fn update(&mut self, alpha: f64, x: f64, y: f64) {
        self.s1 = alpha * self.s1 + 1.0;
        self.sx = alpha * self.sx + x;
        self.sy = alpha * self.sy + y;
        self.sxx = alpha * self.sxx + x * x;
        self.sxy = alpha * self.sxy + x * y;
    }
    /// `(Σ, c)` of the regularised normal equations (module doc), unclipped. The matrix is positive
    /// definite for ε_Σ, ε_c > 0 (a weighted Gram matrix plus a positive diagonal).
    pub fn estimate(&self, ridge: f64, prior: f64, c0: f64) -> (f64, f64) {
        let (a, b, d) = (self.sxx + ridge, self.sx, self.s1 + prior);
        let (r1, r2) = (self.sxy, self.sy + prior * c0);
        let det = a * d - b * b;
        ((d * r1 - b * r2) / det, (a * r2 - b * r1) / det)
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
    /// Latched wrench F_latch (c₀ = −F_latch).
    f0: [f64; 12],
    axes: [AxisLs; 12],
    sigma: [f64; 12],
}

impl StiffnessEstimator {
    pub fn new(params: EstimatorParams) -> Result<Self, BimanualError> {
        params.check()?;
        Ok(Self {
            params,
            contact: [false; 2],
            latch_p: [[0.0; 3]; 2],
            latch_q: [Quat::IDENTITY; 2],
            f0: [0.0; 12],
            axes: [AxisLs::default(); 12],
            sigma: [0.0; 12],
        })
    }
    pub fn params(&self) -> &EstimatorParams {
        &self.params
    }
    /// The same estimate and contact state under new parameters (a tunable-parameter change): the
    /// discounted sums stay valid, the new forgetting factor and thresholds apply from the next sample.
    pub fn with_params(&self, params: EstimatorParams) -> Result<Self, BimanualError> {
        params.check()?;
        Ok(Self { params, ..*self })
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
                (self.latch_p[set], self.latch_q[set]) =
                    if set == 0 { (c.p_a.into(), c.q_a) } else { (c.p_r.into(), c.q_r) };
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
        let latch = AbsRel {
            p_a: self.latch_p[0].into(),
            q_a: self.latch_q[0],
            p_r: self.latch_p[1].into(),
            q_r: self.latch_q[1],
        };
        let delta = -task_error(&latch, g);
        for i in 0..12 {
            if !self.contact[i / 6] {
                continue;
            }
            let ridge = if (i / 3) % 2 == 0 { p.ridge_translation } else { p.ridge_rotation };
            self.axes[i].update(p.forgetting, delta[i], -f[i]); // §E.4 sign: y = −F
            let (sigma, _) = self.axes[i].estimate(ridge, p.offset_prior, -self.f0[i]);
            self.sigma[i] = sigma.max(0.0); // §E.4: clip Σ ≥ 0
        }
        &self.sigma
    }
}
