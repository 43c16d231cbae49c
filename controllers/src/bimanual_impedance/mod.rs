//! Bimanual impedance control with stiffness adaptation (equations.md §E.2–§E.6, seed 004 §III-A, §IV).
pub mod adaptation;
pub mod impedance_law;
pub mod jacobians;
pub mod orientation_error;
pub mod profile;
pub mod stiffness_estimation;
pub mod wrenches;

#[cfg(test)]
mod tests;
