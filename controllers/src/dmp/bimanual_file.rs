//! The bimanual skill model file (versioned JSON): what `skillfmu learn bimanual` writes and the
//! BimanualDmp FMU reads (docs/methods.md §D.1, §E.1).

use super::bimanual::{BimanualDmp, BimanualModel};
use super::model_file::{self, FileKind};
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
        let kind = FileKind {
            kind: "bimanual skill",
            format: BIMANUAL_FORMAT,
            versions: (BIMANUAL_VERSION, BIMANUAL_VERSION),
        };
        let file: BimanualFile = model_file::parse(text, origin, &kind)?;
        let dmp = BimanualDmp::from_model(&file.model).map_err(|e| e.context(origin))?;
        Ok((file, dmp))
    }
}
