//! General numerics shared by the method modules: a seeded random source, Brent's bounded 1-D
//! minimisation, the Nelder–Mead simplex and dense symmetric-matrix helpers on faer.

pub mod brent;
pub mod linalg;
pub mod low_pass;
pub mod nelder_mead;
pub mod rng;

pub use rng::Rng;
