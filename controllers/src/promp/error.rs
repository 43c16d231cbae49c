//! The errors of the ProMP module (model files, learning, symmetry surfaces, REPS). They become
//! strings only at the FMU and CLI boundary (`to_string()`); tests match the variants.

use crate::numerics::linalg::LinalgError;

/// What went wrong learning, loading, symmetrising or refining a ProMP.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PrompError {
    /// A covariance or linear system the linear algebra refused (not symmetric, not positive definite, …).
    #[error(transparent)]
    Linalg(#[from] LinalgError),
    /// An input outside its domain; `what` names the part (e.g. "ProMP basis", "REPS"), `problem`
    /// the variable and its value.
    #[error("{what}: {problem}")]
    Invalid { what: String, problem: String },
    /// A file that is not JSON.
    #[error("{origin}:{line}:{column}: not JSON: {message}")]
    NotJson { origin: String, line: usize, column: usize, message: String },
    /// A file of another format.
    #[error("{origin}: not a {kind} (format \"{found}\", expected \"{expected}\")")]
    WrongFormat { origin: String, kind: String, found: String, expected: String },
    /// A file of a version this build does not read.
    #[error("{origin}: {kind} version {version} is not supported (this build reads version {supported})")]
    UnsupportedVersion { origin: String, kind: String, version: u64, supported: u32 },
    /// JSON that does not have the file's structure.
    #[error("{origin}: malformed {kind}: {message}")]
    Malformed { origin: String, kind: String, message: String },
    /// Sphere or cylinder estimation from demonstrations whose end-effector lines are parallel.
    #[error(
        "surface estimation ({kind}): the lines through the two end-effectors are parallel (eigenvalues {lo:e} / {hi:e}): \
         the demonstrations are plane-symmetric, estimate a plane"
    )]
    ParallelLines { kind: String, lo: f64, hi: f64 },
    /// A surface kind name that is none of the three.
    #[error("surface kind '{name}': expected plane, sphere or cylinder")]
    UnknownSurfaceKind { name: String },
    /// A robust-learning (RSL) sample shorter than the surface parameters it must start with.
    #[error("RSL sample has {len} entries, fewer than the {needed} surface parameters")]
    ShortRslSample { len: usize, needed: usize },
    /// The mean trajectory leaves the region where the surface's reflection is defined.
    #[error("the mean trajectory at s = {s:.3} cannot be reflected: {source}")]
    NotReflectable { s: f64, source: Box<PrompError> },
    /// The same error with where it happened (a file, a demonstration pair, a conditioning time).
    #[error("{context}: {source}")]
    Context { context: String, source: Box<PrompError> },
}

impl PrompError {
    /// This error inside `context`.
    pub fn context(self, context: impl Into<String>) -> Self {
        PrompError::Context { context: context.into(), source: Box::new(self) }
    }
}

/// `PrompError::Invalid { what, problem: format!(…) }`.
macro_rules! invalid {
    ($what:expr, $($fmt:tt)+) => {
        $crate::promp::error::PrompError::Invalid { what: $what.into(), problem: format!($($fmt)+) }
    };
}
pub(crate) use invalid;

/// The boundary conversion: the FMU adapters and the CLI report errors as text.
impl From<PrompError> for String {
    fn from(e: PrompError) -> String {
        e.to_string()
    }
}
