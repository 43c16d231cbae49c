//! Probabilistic movement primitives, their symmetrisation about a plane, sphere or cylinder,
//! symmetry-surface estimation and REPS policy search (docs/methods.md §H; seed 000 ch. 2–5).
//!
//! Dense weight-space algebra (3M × 3M) by faer, per-position 3×3 algebra by nalgebra.

pub mod basis;
pub mod condition;
pub mod error;
pub mod files;
pub mod gaussian;
pub mod learning;
pub mod model;
pub mod motion;
pub mod promp_symmetry;
pub mod refine;
pub mod reps;
pub mod surface_estimation;
pub mod symmetry;

pub use basis::{normalised_times, Basis};
pub use error::PrompError;
pub use files::{ProMpFile, SurfaceFile, SymmetricProMpFile};
pub use gaussian::{check_spd, kl_divergence, EigenSampler};
pub use learning::{split_robust_sample, Reps, RepsStep};
pub use model::{LearnOptions, LearnReport, ProMp, ProMpData};
pub use motion::{Motion, WeightMotion};
pub use promp_symmetry::{
    symmetrise_promp, RigidTransform, SymmetrisationMethod, SymmetriseOptions, SymmetriseReport, Symmetriser,
};
pub use refine::{kl_to_symmetric, refine_surface, RefineOptions, RefineReport};
pub use reps::{reps_weights, weighted_update, RepsWeights};
pub use surface_estimation::{
    estimate_cylinder, estimate_from_promps, estimate_plane, estimate_sphere, estimate_surface, surface_statistics,
    SurfaceStatistics,
};
pub use symmetry::{Surface, SurfaceKind};

#[cfg(test)]
mod tests;
