//! Why learning a distance mesh, loading its file or taking a step was refused. Every message names
//! the element (edge, point, demonstration, object, joint) and the value.

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MeshError {
    #[error("distance mesh: {count} demonstration(s); at least {needed} are needed (the weights are the across-demonstration variance, §J.2)")]
    TooFewDemos { count: usize, needed: usize },
    #[error("distance mesh: demonstration {demo}: {what}")]
    Demo { demo: usize, what: String },
    #[error("distance mesh: demonstration {demo} has {found} samples; at least {needed} (the number of GMM states) are needed")]
    DemoTooShort { demo: usize, found: usize, needed: usize },
    #[error("distance mesh: demonstration {demo} has {found} object poses per sample, the objects file has {expected} objects")]
    ObjectCount { demo: usize, found: usize, expected: usize },
    #[error("distance mesh: object {object}: {what}")]
    Object { object: String, what: String },
    #[error("distance mesh: {name} = {value} must be finite and {rule}")]
    Param { name: &'static str, value: f64, rule: &'static str },
    #[error("distance mesh: edge {edge} ({points}): GMM with {states} states on {distinct} distinct times is degenerate (need states ≤ distinct times)")]
    GmmTooManyStates { edge: usize, points: String, states: usize, distinct: usize },
    #[error("distance mesh: edge {edge} ({points}): GMM state {state} collapsed (responsibility mass {mass:e} of {samples} samples)")]
    GmmCollapsed { edge: usize, points: String, state: usize, mass: f64, samples: usize },
    #[error(
        "distance mesh: edge {edge} ({points}): the GMM log-likelihood is not finite after {iterations} EM iterations"
    )]
    GmmNotFinite { edge: usize, points: String, iterations: usize },
    #[error("distance mesh: every edge has a constant length over all demonstrations: nothing to imitate")]
    NoEdges,
    #[error("distance mesh: {what}")]
    Alignment { what: String },
    #[error("distance mesh: {origin}: {message}")]
    File { origin: String, message: String },
    #[error("distance mesh: the model was learned on rig '{model}', the controller was given rig '{given}'")]
    RigMismatch { model: String, given: String },
    #[error("distance mesh: model point {point} ('{name}'): {what}")]
    Point { point: usize, name: String, what: String },
    #[error("distance mesh: model edge {edge} refers to point {point}, the model has {points} points")]
    EdgePoint { edge: usize, point: usize, points: usize },
    #[error("distance mesh: input {name}[{index}] = {value} is not finite")]
    Input { name: &'static str, index: usize, value: f64 },
    #[error("distance mesh: synthetic demonstration: {what}")]
    Synthetic { what: String },
    #[error("distance mesh: {found} object poses given, the model has {expected} objects")]
    InputObjects { found: usize, expected: usize },
}
