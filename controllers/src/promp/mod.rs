//! Probabilistic movement primitives, their symmetrisation about a plane, sphere or cylinder,
//! symmetry-surface estimation and REPS policy search (equations.md §H; seed 000 ch. 2–5).
//!
//! Dense weight-space algebra (3M × 3M) by faer, per-position 3×3 algebra by nalgebra.

pub mod basis;
pub mod condition;
pub mod gaussian;
mod linalg;
pub mod promp;
pub mod promp_symmetry;
pub mod rng;
pub mod symmetry;

pub use basis::{normalised_times, Basis};
pub use gaussian::{check_spd, kl_divergence, EigenSampler};
pub use promp::{LearnOptions, LearnReport, ProMp, ProMpData};
pub use promp_symmetry::{symmetrise_promp, RigidTransform, SymmetrisationMethod, SymmetriseOptions, SymmetriseReport, Symmetriser};
pub use rng::Rng;
pub use symmetry::{Surface, SurfaceKind};

#[cfg(test)]
mod tests;
