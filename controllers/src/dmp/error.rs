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
    /// Sample times or phases that must increase strictly do not.
    #[error("{what}: sample {index} does not increase strictly")]
    NotIncreasing { what: String, index: usize },
    /// A model file of another format or an unsupported version, or malformed JSON.
    #[error("{origin}: {problem}")]
    ModelFile { origin: String, problem: String },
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
