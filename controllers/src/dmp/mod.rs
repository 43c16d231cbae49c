//! Movement primitives (equations.md §A–§D, §G): discrete, orientation and speed-scaled DMPs,
//! their forcing terms (RBF/LWR and GPR), demonstration alignment and sEMG stiffness.

pub mod forcing;
pub mod align;
pub mod gpr;
pub mod semg;
pub mod stiffness;
pub mod basis;
pub mod canonical;
pub mod discrete;
pub mod quaternion_dmp;
pub mod rm_dmp;
pub mod speed_scaled;
mod step_forcing;
pub mod bimanual;
pub mod bimanual_file;
pub mod skill;
#[cfg(test)]
mod tests;
