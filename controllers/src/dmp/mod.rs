//! Movement primitives (docs/methods.md §A–§D, §G): discrete, orientation and speed-scaled DMPs,
//! their forcing terms (RBF/LWR and GPR), reverse execution, kinesthetic refinement, demonstration
//! alignment and sEMG stiffness.

pub mod align;
pub mod basis;
pub mod bimanual;
pub mod bimanual_file;
pub mod canonical;
pub mod discrete;
pub mod error;
pub mod forcing;
pub mod gpr;
mod model_file;
pub mod orientation;
pub mod pose_pair;
pub mod quaternion_dmp;
pub mod refinement;
pub mod reversible;
pub mod rm_dmp;
pub mod rollout_fit;
pub mod semg;
pub mod skill;
pub mod speed_profile;
pub mod speed_scaled;
mod step_forcing;
pub mod stiffness;
#[cfg(test)]
mod tests;
