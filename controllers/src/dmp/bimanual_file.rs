//! The bimanual skill model file (versioned JSON): what `skillfmu learn bimanual` writes and the
//! BimanualDmp FMU reads (equations.md §D.1, §E.1).

use super::bimanual::{BimanualDmp, BimanualModel};
use crate::dmp::error::DmpError;
use serde::{Deserialize, Serialize};

pub const BIMANUAL_FORMAT: &str = "skillfmu-bimanual-skill";
pub const BIMANUAL_VERSION: u32 = 1;

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BimanualFile {
    pub format: String,
    pub version: u32,
    pub model: BimanualModel,
    #[serde(default)]
    pub provenance: Vec<String>,
}

impl BimanualFile {
    pub fn new(model: BimanualModel, provenance: Vec<String>) -> Self {
        BimanualFile { format: BIMANUAL_FORMAT.into(), version: BIMANUAL_VERSION, model, provenance }
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a bimanual model serialises")
    }

    /// Parses a model file and builds the DMP from it (which checks the model).
    pub fn from_json(text: &str, origin: &str) -> Result<(BimanualFile, BimanualDmp), DmpError> {
        let head: serde_json::Value = serde_json::from_str(text).map_err(|e| DmpError::NotJson {
            origin: origin.into(),
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })?;
        let format = head.get("format").and_then(|v| v.as_str()).unwrap_or("");
        if format != BIMANUAL_FORMAT {
            return Err(DmpError::WrongFormat {
                origin: origin.into(),
                kind: "bimanual skill",
                found: format.into(),
                expected: BIMANUAL_FORMAT,
            });
        }
        let version = head.get("version").and_then(|v| v.as_u64()).unwrap_or(0);
        if version != BIMANUAL_VERSION as u64 {
            return Err(DmpError::UnsupportedVersion {
                origin: origin.into(),
                kind: "bimanual skill",
                version,
                min: BIMANUAL_VERSION,
                max: BIMANUAL_VERSION,
            });
        }
        let file: BimanualFile = serde_json::from_value(head).map_err(|e| DmpError::Malformed {
            origin: origin.into(),
            kind: "bimanual skill",
            message: e.to_string(),
        })?;
        let dmp = BimanualDmp::from_model(&file.model).map_err(|e| e.context(origin))?;
        Ok((file, dmp))
    }
}
