//! Switching the absolute task (W_a) on and off without a jolt (docs/methods.md §E.6 W_a switch).
//!
//! While W_a = 0 the absolute coordinates are free and drift from the nominal; when W_a rises the whole
//! accumulated error would be removed at once — a raised-cosine ramp does not help, because J_e and the
//! error are both weighted by W_a and the task's authority is scale-invariant once W_a²J_aH⁻¹J_aᵀ ≫ λ
//! (peg-in-hole study: 113 rad/s² filtered peak joint acceleration for a step, 85 for a 0.2 s ramp).
//! Rule **[choice]**: at every step whose W_a differs from the previous step's, the absolute reference
//! is re-anchored to the actual absolute pose (offset δp = p_a − p_a,n, φ = 2 log(q_a q̄_a,n), world axes),
//! and the offset then decays to zero by minimum jerk over T (`wa_blend_time`):
//! ```text
//! c = 1 − s(u), u = τ/T, s = 10u³ − 15u⁴ + 6u⁵      (τ: time since the anchor)
//! p_ref = p_n + c δp,   v_ref = v_n + ċ δp,   a_ref = a_n + c̈ δp
//! q_ref = Δ q_n, Δ = exp(½ c φ),   ω_ref = ċ φ + R_Δ ω_n,   ω̇_ref = c̈ φ + (ċ φ) × (R_Δ ω_n) + R_Δ ω̇_n
//! ```
//! (φ's axis is fixed, so ċφ is Δ's angular velocity and the rates are exact.) At the anchor c = 1 and
//! ċ = c̈ = 0: the absolute error is zero and the reference velocity is the nominal's. A ramp of W_a
//! re-anchors at each of its steps and blends back after it ends. T = 0 disables re-anchoring.

use crate::dmp::bimanual::{AbsRel, Twist};
use crate::math::quaternion::Quat;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::impedance_law::Nominal;

/// Minimum jerk s(u) and its u-derivatives, u clipped to [0, 1].
fn min_jerk(u: f64) -> (f64, f64, f64) {
    let u = u.clamp(0.0, 1.0);
    let (u2, u3) = (u * u, u * u * u);
    (
        10.0 * u3 - 15.0 * u3 * u + 6.0 * u3 * u2,
        30.0 * u2 - 60.0 * u3 + 30.0 * u3 * u,
        60.0 * u - 180.0 * u2 + 120.0 * u3,
    )
}

/// The re-anchoring state (Copy + serde: FMU state).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TaskSwitch {
    /// W_a of the previous step (`None` before the first).
    previous: Option<[f64; 6]>,
    /// Position and rotation offsets at the anchor, and the time since it [s]; `None`: no blend running.
    anchor: Option<([f64; 3], [f64; 3], f64)>,
}

impl TaskSwitch {
    /// The absolute reference of this step (module doc): `w_a` this step's weights, `actual` the actual
    /// coordinates (used only when re-anchoring), `blend` T [s], `h` the step [s].
    pub fn reference(
        &mut self,
        nominal: &Nominal,
        w_a: &[f64; 6],
        actual: impl FnOnce() -> AbsRel,
        blend: f64,
        h: f64,
    ) -> Nominal {
        let switched = self.previous.is_some_and(|p| p != *w_a);
        self.previous = Some(*w_a);
        if !(blend > 0.0) {
            self.anchor = None;
            return *nominal;
        }
        if switched {
            let a = actual();
            let dp = a.p_a - nominal.pose.p_a;
            let phi = (a.q_a * nominal.pose.q_a.conj()).rotation_vector();
            self.anchor = Some((dp.into(), phi.into(), 0.0));
        } else if let Some((_, _, tau)) = &mut self.anchor {
            *tau += h;
        }
        let Some((dp, phi, tau)) = self.anchor else {
            return *nominal;
        };
        if tau >= blend {
            self.anchor = None;
            return *nominal;
        }
        let (s, sd, sdd) = min_jerk(tau / blend);
        let (c, cd, cdd) = (1.0 - s, -sd / blend, -sdd / (blend * blend));
        let (dp, phi) = (Vector3::from(dp), Vector3::from(phi));
        let mut out = *nominal;
        let n = &nominal.pose;
        let delta = Quat::from_rotation_vector(&(phi * c));
        let r = delta.rotation_matrix();
        let (w_n, wd_n) = (r * nominal.velocity.abs.angular, r * nominal.acceleration.abs.angular);
        out.pose.p_a = n.p_a + dp * c;
        out.pose.q_a = (delta * n.q_a).normalized();
        out.velocity.abs = Twist { linear: nominal.velocity.abs.linear + dp * cd, angular: phi * cd + w_n };
        out.acceleration.abs = Twist {
            linear: nominal.acceleration.abs.linear + dp * cdd,
            angular: phi * cdd + (phi * cd).cross(&w_n) + wd_n,
        };
        out
    }

    /// Whether a blend is running (for the outputs and tests).
    pub fn blending(&self) -> bool {
        self.anchor.is_some()
    }

    pub fn is_finite(&self) -> bool {
        self.previous.is_none_or(|p| p.iter().all(|v| v.is_finite()))
            && self
                .anchor
                .is_none_or(|(a, b, t)| a.iter().chain(b.iter()).all(|v| v.is_finite()) && t.is_finite() && t >= 0.0)
    }
}
