//! The errors of the symmetry module: an input outside its domain, naming the part and the value.

/// What went wrong building a group, a subgroup, a layout or a middle point.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{what}: {problem}")]
pub struct SymmetryError {
    pub what: String,
    pub problem: String,
}

/// `invalid!("part", "format", args…)` → [`SymmetryError`].
macro_rules! invalid {
    ($what:expr, $($arg:tt)*) => {
        $crate::symmetry::error::SymmetryError { what: $what.to_string(), problem: format!($($arg)*) }
    };
}
pub(crate) use invalid;
