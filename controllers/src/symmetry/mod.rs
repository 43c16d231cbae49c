//! Symmetry as a prior (docs/methods.md §K; seed 003, SARD): the dihedral group Dih_n, its subgroups
//! and their neighbours, the group's action on a parameter vector, the projection φ_G onto the
//! G-symmetric parameters and the middle points between subgroups.

pub mod action;
pub mod dihedral;
pub mod error;
pub mod projection;
pub mod subgroups;

pub use action::{Action, Attribute, RigFrame};
pub use dihedral::{Dihedral, Element};
pub use error::SymmetryError;
pub use projection::{MiddlePoint, Projection};
pub use subgroups::{by_name, closure, conjugate, neighbours, subgroups, Subgroup, SubgroupKind};

#[cfg(test)]
mod tests;
