//! Bimanual impedance control with stiffness adaptation (docs/methods.md §E.2–§E.6; seed 004 §III-A, §IV)
//! for two 7-DOF arms of a [`Rig`](crate::robot::Rig):
//!
//! ```text
//! refinement pass:  (q, q̇, tool wrenches) ─▶ §E.3 F_e ─▶ §E.4 Σ estimate ─▶ record (x, Σ) ─▶ profile.rs fit
//! execution:        profile Σ(x) ─▶ §E.5 K, D ─▶ §E.6 law (nominal abs/rel motion, F_e) ─▶ ρ (14 torques)
//! ```
//! * [`jacobians`]: exact §E.2 J_a, J_r (the tan(θ/4) terms, the corrected sign) and J̇_e θ̇.
//! * [`wrenches`]: §E.3 dual wrenches F_a, M_a, F_r, M_r.
//! * [`orientation_error`]: §E.6 task errors in the frames of the §E.2 velocities.
//! * [`stiffness_estimation`]: §E.4 per-axis Σ by exponentially weighted least squares with latching.
//! * [`profile`]: §E.4 phase-dependent RBF encoding of Σ(x) (and wrenches), serde with validation.
//! * [`adaptation`]: §E.5 K = clip(κ − Σ, K_min, κ), D = 2ξ√(Km).
//! * [`wrench_filter`]: the §E.4 estimator's wrench pre-filter; [`task_switch`]: re-anchoring at a W_a
//!   change (§E.6).
//! * [`impedance_law`]: the §E.6 law; [`controller`]: all of it in one allocation-free step.
//!
//! Sign convention everywhere: wrenches are those the environment applies **to** the robot's tools.

pub mod adaptation;
pub mod controller;
pub mod error;
pub mod impedance_law;
pub mod jacobians;
pub mod orientation_error;
pub mod profile;
pub mod stiffness_estimation;
pub mod task_switch;
pub mod wrench_filter;
pub mod wrenches;

pub use adaptation::{AdaptationParams, AxisPair};
pub use controller::{BimanualImpedance, BimanualImpedanceParams, StepInput, StepOutput};
pub use error::BimanualError;
pub use impedance_law::{ImpedanceLaw, LawInput, LawOutput, LawParams, Nominal};
pub use profile::{PhaseProfile, StiffnessProfile};
pub use stiffness_estimation::{EstimatorParams, StiffnessEstimator};

#[cfg(test)]
mod tests;
