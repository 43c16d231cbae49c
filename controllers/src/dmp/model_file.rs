//! Reading a versioned JSON model file (the skill and the bimanual skill files): JSON with a
//! `format` tag and a `version` this build reads, then the model's own structure.

use super::error::DmpError;
use serde::de::DeserializeOwned;

/// What identifies one kind of model file.
pub(crate) struct FileKind {
    /// For messages ("skill", "bimanual skill").
    pub kind: &'static str,
    pub format: &'static str,
    /// The versions this build reads.
    pub versions: (u32, u32),
}

/// Parses `text` (from `origin`, named in every error) as a `T` after checking its format and version.
pub(crate) fn parse<T: DeserializeOwned>(text: &str, origin: &str, k: &FileKind) -> Result<T, DmpError> {
    let head: serde_json::Value = serde_json::from_str(text).map_err(|e| DmpError::NotJson {
        origin: origin.into(),
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    })?;
    let format = head.get("format").and_then(|v| v.as_str()).unwrap_or("");
    if format != k.format {
        return Err(DmpError::WrongFormat {
            origin: origin.into(),
            kind: k.kind,
            found: format.into(),
            expected: k.format,
        });
    }
    let version = head.get("version").and_then(|v| v.as_u64()).unwrap_or(0);
    let (min, max) = k.versions;
    if !(min as u64..=max as u64).contains(&version) {
        return Err(DmpError::UnsupportedVersion { origin: origin.into(), kind: k.kind, version, min, max });
    }
    serde_json::from_value(head).map_err(|e| DmpError::Malformed {
        origin: origin.into(),
        kind: k.kind,
        message: e.to_string(),
    })
}
