//! Why the bimanual impedance controller refused a parameter, a profile, an input or a step. The
//! messages name the quantity and its value; the FMU layer prints them as they are.

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BimanualError {
    /// A law parameter is non-finite or out of range (`rule`: "> 0" or "≥ 0").
    #[error("bimanual impedance: {name} = {value} must be finite and {rule}")]
    Param { name: &'static str, value: f64, rule: &'static str },
    #[error("bimanual impedance: {name}[{index}] = {value} is not finite")]
    NotFinite { name: &'static str, index: usize, value: f64 },
    #[error("bimanual impedance: {name}[{index}] = {value} must be ≥ 0")]
    Negative { name: &'static str, index: usize, value: f64 },
    #[error("bimanual impedance: {name} = {value:?} is not a unit quaternion")]
    NotUnitQuaternion { name: &'static str, value: [f64; 4] },
    #[error("bimanual impedance: tool offset {value:?} is not a unit quaternion")]
    ToolOffset { value: [f64; 4] },
    #[error("bimanual impedance: joint {joint} has the range half-width {half_width} (need finite > 0)")]
    JointRange { joint: usize, half_width: f64 },
    #[error("bimanual impedance: the joint inertia at q = {q:?} is not positive definite")]
    JointInertia { q: [f64; 14] },
    #[error("bimanual impedance: J_e H⁻¹ J_eᵀ + λI is not positive definite (λ = {lambda})")]
    TaskInertia { lambda: f64 },
    #[error("bimanual impedance: torque {joint} is not finite ({value})")]
    Torque { joint: usize, value: f64 },
    #[error("bimanual impedance: stiffness adaptation is enabled but no stiffness profile is loaded")]
    NoProfile,
    #[error("bimanual impedance: phase = {phase} is not in (0, 1]")]
    Phase { phase: f64 },
    /// A stiffness-adaptation parameter (`kind`: "translational" or "rotational").
    #[error("stiffness adaptation: {kind} K_min = {value} must be finite and ≥ 0")]
    KMin { kind: &'static str, value: f64 },
    #[error("stiffness adaptation: {kind} target stiffness κ = {kappa} must be finite and > K_min = {k_min}")]
    Kappa { kind: &'static str, kappa: f64, k_min: f64 },
    #[error("stiffness adaptation: {kind} apparent mass = {value} must be finite and > 0")]
    AdaptationMass { kind: &'static str, value: f64 },
    #[error("stiffness adaptation: damping ratio ξ = {value} must be finite and > 0")]
    DampingRatio { value: f64 },
    #[error("stiffness adaptation: Σ[{index}] = {value} is not finite")]
    Sigma { index: usize, value: f64 },
    #[error("stiffness estimation: forgetting factor α_s = {value} must be in (0, 1]")]
    Forgetting { value: f64 },
    #[error("stiffness estimation: contact force threshold = {value} N must be finite and > 0")]
    ContactForce { value: f64 },
    #[error(
        "stiffness estimation: release force = {release} N must be ≥ 0 and below the contact threshold {contact} N"
    )]
    ReleaseForce { release: f64, contact: f64 },
    #[error("stiffness estimation: {name} = {value} must be finite and > 0")]
    EstimatorParam { name: &'static str, value: f64 },
    /// The profile's RBF basis was refused (the DMP basis' message).
    #[error("{message}")]
    ProfileBasis { message: String },
    #[error("phase profile: no dimensions")]
    ProfileEmpty,
    #[error("phase profile: dimension {dim} has {weights} weights for {basis} basis functions")]
    ProfileWeightCount { dim: usize, weights: usize, basis: usize },
    #[error("phase profile: weight [{dim}][{index}] = {value} is not finite")]
    ProfileWeight { dim: usize, index: usize, value: f64 },
    #[error("phase profile: {phases} phases and {samples} samples (need equal, ≥ 1)")]
    ProfileSampleCount { phases: usize, samples: usize },
    #[error("phase profile: phase[{k}] = {phase} is not in (0, 1]")]
    ProfilePhase { k: usize, phase: f64 },
    #[error("phase profile: sample {k} = {sample:?} is not finite")]
    ProfileSample { k: usize, sample: Vec<f64> },
    #[error("phase profile: ridge = {ridge} must be finite and > 0")]
    ProfileRidge { ridge: f64 },
    #[error("phase profile: the regularised normal equations are not positive definite (ridge = {ridge})")]
    ProfileNormalEquations { ridge: f64 },
    /// The `name` ("sigma" or "wrench") profile of a stiffness profile is refused.
    #[error("stiffness profile {name}: {source}")]
    InProfile { name: &'static str, source: Box<BimanualError> },
    #[error("stiffness profile {name}: {dims} dimensions, the 12 task axes are needed")]
    ProfileDims { name: &'static str, dims: usize },
    /// The text is not valid JSON for a profile (serde_json's line and column).
    #[error("{origin}:{line}:{column}: {message}")]
    Json { origin: String, line: usize, column: usize, message: String },
    /// A rule broken inside the file `origin`.
    #[error("{origin}: {source}")]
    InFile { origin: String, source: Box<BimanualError> },
}

/// The FMU and CLI boundary takes the message.
impl From<BimanualError> for String {
    fn from(e: BimanualError) -> String {
        e.to_string()
    }
}
