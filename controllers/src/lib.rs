// `!(x > 0.0)` is deliberate throughout: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

//! The math of every skillfmu method: pure Rust, no FFI, no FMI, no allocation in the
//! per-step paths. FMU adapters in `fmu-src/` map FMI variables onto these types.

pub mod admittance;
pub mod bimanual_impedance;
pub mod distance_mesh;
pub mod dmp;
pub mod math;
pub mod numerics;
pub mod pd;
pub mod promp;
pub mod quintic;
pub mod robot;
pub mod symmetry;
