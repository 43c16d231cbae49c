//! Movement primitives (equations.md §A–§D, §G): discrete, orientation and speed-scaled DMPs,
//! their forcing terms (RBF/LWR and GPR), demonstration alignment and sEMG stiffness.

pub mod forcing;
