//! The errors of the movement-primitive module. They become strings only at the FMU and CLI
//! boundary (`to_string()`); tests match the variants.

/// What went wrong learning, loading or running a DMP.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DmpError {
    /// Two inputs that must have one length per sample (or per dimension) do not.
    #[error("{what}: {found} where {expected} are needed")]
    Length { what: String, expected: usize, found: usize },
    /// An input value is NaN or infinite.
    #[error("{what} = {value} is not finite")]
    NotFinite { what: String, value: f64 },
    /// A number outside its allowed range.
    #[error("{name} = {value} must be {allowed}")]
    OutOfRange { name: &'static str, value: f64, allowed: &'static str },
    /// Amplitude scaling s = g − y₀ (docs/methods.md §A.2) in a dimension the caller did not list as
    /// unit-scaled although its |g − y₀| is ≤ 1e-12.
    #[error(
        "amplitude scaling is singular in dimension {dim}: goal − start = {amplitude:e}; list it as unit-scaled \
         (discrete::singular_amplitude_dims) or learn with scaling \"none\""
    )]
    SingularAmplitude { dim: usize, amplitude: f64 },
    /// A start override after the motion started.
    #[error("{what}: the start can only be overridden before the motion starts (reset first)")]
    AlreadyStarted { what: &'static str },
    /// Sample times or phases that must increase strictly do not.
    #[error("{what}: sample {index} does not increase strictly")]
    NotIncreasing { what: String, index: usize },
    /// A model file that is not JSON.
    #[error("{origin}:{line}:{column}: not JSON: {message}")]
    NotJson { origin: String, line: usize, column: usize, message: String },
    /// A model file of another format.
    #[error("{origin}: not a {kind} model (format \"{found}\", expected \"{expected}\")")]
    WrongFormat { origin: String, kind: &'static str, found: String, expected: &'static str },
    /// A model file of a version this build does not read.
    #[error("{origin}: {kind} model version {version} is not supported (this build reads versions {min} to {max})")]
    UnsupportedVersion { origin: String, kind: &'static str, version: u64, min: u32, max: u32 },
    /// JSON that does not have the model's structure.
    #[error("{origin}: malformed {kind} model: {message}")]
    Malformed { origin: String, kind: &'static str, message: String },
    /// A state restored into a model it does not fit.
    #[error("{what} state: {problem}")]
    StateMismatch { what: &'static str, problem: String },
    /// Any other invalid input, with the part it concerns (message from a lower layer).
    #[error("{what}: {problem}")]
    Invalid { what: String, problem: String },
    /// The same error with where it happened (a part, a demonstration, a file).
    #[error("{context}: {source}")]
    Context { context: String, source: Box<DmpError> },
}

impl DmpError {
    /// An invalid input of `what`, described by `problem` (also a lower layer's error message).
    pub fn invalid(what: impl Into<String>, problem: impl std::fmt::Display) -> Self {
        DmpError::Invalid { what: what.into(), problem: problem.to_string() }
    }
    /// This error inside `context`.
    pub fn context(self, context: impl Into<String>) -> Self {
        DmpError::Context { context: context.into(), source: Box::new(self) }
    }
    /// The innermost error (without the [`DmpError::Context`] wrappers).
    pub fn root(&self) -> &DmpError {
        match self {
            DmpError::Context { source, .. } => source.root(),
            e => e,
        }
    }
}

/// `DmpError::Invalid { what, problem: format!(…) }`.
macro_rules! invalid {
    ($what:expr, $($fmt:tt)+) => {
        $crate::dmp::error::DmpError::Invalid { what: $what.into(), problem: format!($($fmt)+) }
    };
}
pub(crate) use invalid;

/// The boundary conversion: callers that report errors as text (the FMU adapters, the CLI, and the
/// controllers that have no error type of their own yet) take the message.
impl From<DmpError> for String {
    fn from(e: DmpError) -> String {
        e.to_string()
    }
}

/// `DmpError::StateMismatch { what, problem: format!(…) }`.
macro_rules! state_mismatch {
    ($what:expr, $($fmt:tt)+) => {
        $crate::dmp::error::DmpError::StateMismatch { what: $what, problem: format!($($fmt)+) }
    };
}
pub(crate) use state_mismatch;
