//! Movement primitives (equations.md §A–§D, §G): discrete, orientation and speed-scaled DMPs,
//! their forcing terms (RBF/LWR and GPR), demonstration alignment and sEMG stiffness.

pub mod align;
pub mod basis;
pub mod bimanual;
pub mod bimanual_file;
pub mod canonical;
pub mod discrete;
pub mod forcing;
pub mod gpr;
pub mod quaternion_dmp;
pub mod rm_dmp;
pub mod semg;
pub mod skill;
pub mod speed_scaled;
mod step_forcing;
pub mod stiffness;
#[cfg(test)]
mod tests;
