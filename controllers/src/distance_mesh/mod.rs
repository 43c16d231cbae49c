//! Distance-mesh imitation (docs/methods.md §J; seed 001): a two-arm motion encoded as the time course
//! of the distances between robot, object and environment points, learned with its variance from
//! several demonstrations, and reproduced by prioritised differential IK.
//!
//! ```text
//! learning:  demos (q₁, q₂, object poses) ─▶ §B.1 alignment ─▶ mesh d(t) ─▶ §J.2 GMM per edge ─▶ §J.5 reduction ─▶ model
//! per step:  (t, q, object poses) ─▶ §J.1 d, J_d ─▶ §J.2 GMR d̂, ḋ̂, σ̂² ─▶ §J.3 weights ─▶ §J.4 IK ─▶ θ̇
//! ```
//! * [`mesh`]: points, edges, `d`, `J_d` (§J.1), objects attached to the absolute frame while held.
//! * [`gmm`]: EM over (t, d) per edge with k-means++ initialisation and covariance floors (§J.2).
//! * [`gmr`]: d̂(t), ḋ̂(t) and σ̂²(t) by the law of total variance (§J.2).
//! * [`weights`]: the §J.3 weights, relative deviation, cost, gradient, 1-D manipulability.
//! * [`clearance`]: arm–arm capsule distances for the §J.4 clearance rows.
//! * [`ik`]: the §J.4 prioritised IK (exact primary, damped weighted-residual secondary).
//! * [`reduce`]: §J.5 edge reductions (largest weights; spring energy).
//! * [`model`]: the learned mesh as a JSON file; [`learn`]: demos → model.
//! * [`controller`]: the allocation-free per-step path.
//! * [`synthetic`]: two-WAM lift-and-place demonstrations from task-space paths (tests, bench, validation).

pub mod clearance;
pub mod controller;
pub mod error;
pub mod gmm;
pub mod gmr;
pub mod ik;
pub mod learn;
pub mod mesh;
pub mod model;
pub mod reduce;
pub mod synthetic;
pub mod weights;

pub use controller::{DistanceMesh, StepInput, StepOutput};
pub use error::MeshError;
pub use learn::{learn, LearnDemo, LearnOptions, LearnReport};
pub use model::{MeshModel, ObjectsFile, Reduction};

#[cfg(test)]
mod tests;
