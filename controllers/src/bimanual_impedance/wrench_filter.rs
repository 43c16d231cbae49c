//! The §E.4 estimator's wrench pre-filter: a first-order low-pass of F_e (§E.3 coordinates), run every
//! step, `y ← y + h/(τ + h) (F_e − y)`, started at the first sample, τ = 0 passes F_e through.
//!
//! Why: MuJoCo's sliding frictional contact makes raw contact forces flicker on and off every few steps
//! (§E.5 simulation note), and the estimator regresses force on displacement sample by sample; in the
//! peg-in-hole study the raw wrench gave Σ along the bore ~7.7e3 N/m (15 000 across), 10 ms-filtered
//! 500–610 N/m (validation/.../peg_in_hole_assembly FINDINGS[3]). The law itself keeps the raw wrench
//! (its force feedback and cancellation need the present value). This is the recursion the study's
//! master ran (`ph.lowpass`); it filters the abs/rel wrench instead of both tool wrenches — the §E.3 map
//! is linear in the wrenches and its geometry changes slowly against τ.

use super::jacobians::Vec12;
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WrenchFilter {
    /// The filtered F_e, `None` before the first sample.
    state: Option<[f64; 12]>,
}

impl WrenchFilter {
    /// One sample of F_e over the step `h` [s] with time constant `tau` [s] (both ≥ 0, checked by the
    /// caller); returns the filtered value.
    pub fn apply(&mut self, f: &Vec12, tau: f64, h: f64) -> Vec12 {
        let y = match self.state {
            None => (*f).into(),
            Some(prev) if tau > 0.0 => {
                let k = h / (tau + h);
                std::array::from_fn(|i| prev[i] + k * (f[i] - prev[i]))
            }
            Some(_) => (*f).into(),
        };
        self.state = Some(y);
        Vec12::from(y)
    }
    pub fn value(&self) -> Option<[f64; 12]> {
        self.state
    }
    pub fn is_finite(&self) -> bool {
        self.state.is_none_or(|s| s.iter().all(|v| v.is_finite()))
    }
}
