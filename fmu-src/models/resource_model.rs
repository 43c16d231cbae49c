//! The learned model a skill FMU streams (CartesianDmp, BimanualDmp, SymmetricProMp): the file
//! named by its `model` String parameter — a path, or empty for `resources/model.json` of the FMU —
//! read, parsed and kept, so that re-initialization and fmi2SetFMUstate load a file only when the
//! parameter names another one.

use super::Instantiation;
use std::ffi::CStr;
use std::path::{Path, PathBuf};

pub struct ResourceModel<T> {
    default: PathBuf,
    loaded: Option<(PathBuf, T)>,
}

impl<T> ResourceModel<T> {
    pub fn new(inst: &Instantiation) -> Self {
        Self { default: inst.resource_dir.join("model.json"), loaded: None }
    }

    pub fn get(&self) -> Option<&T> {
        self.loaded.as_ref().map(|(_, t)| t)
    }

    pub fn get_mut(&mut self) -> Option<&mut T> {
        self.loaded.as_mut().map(|(_, t)| t)
    }

    fn path(&self, model: &CStr) -> Result<PathBuf, String> {
        let name = model.to_str().map_err(|_| "model is not UTF-8".to_string())?;
        Ok(if name.is_empty() { self.default.clone() } else { PathBuf::from(name) })
    }

    /// `model` = `value` names `path`: read through [`super::param_file`]; parse errors name the
    /// parameter too.
    fn read(value: &str, path: &Path, parse: impl FnOnce(&str, &Path) -> Result<T, String>) -> Result<T, String> {
        let text = super::param_file::read("model", value, path)?;
        parse(&text, path).map_err(|e| format!("model = \"{value}\" refused: {e}"))
    }

    /// Makes the model named by the parameter value `model` the kept one: unchanged if it came
    /// from the same path, else the file read and turned into a `T` by `parse(text, path)`.
    pub fn load(&mut self, model: &CStr, parse: impl FnOnce(&str, &Path) -> Result<T, String>) -> Result<(), String> {
        self.load_and(model, parse, |_| Ok(()))
    }

    /// Like [`load`](Self::load), then `apply` on the model; a newly read model replaces the kept
    /// one only if `apply` succeeds (fmi2SetFMUstate: a refused state changes nothing).
    pub fn load_and<R>(
        &mut self,
        model: &CStr,
        parse: impl FnOnce(&str, &Path) -> Result<T, String>,
        apply: impl FnOnce(&mut T) -> Result<R, String>,
    ) -> Result<R, String> {
        let path = self.path(model)?;
        match &mut self.loaded {
            Some((kept, t)) if *kept == path => apply(t),
            slot => {
                let mut t = Self::read(&model.to_string_lossy(), &path, parse)?;
                let r = apply(&mut t)?;
                *slot = Some((path, t));
                Ok(r)
            }
        }
    }
}
