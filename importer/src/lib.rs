//! A small, safe FMI 2.0 Co-Simulation importer used by the Rust integration tests, the benchmarks
//! and `cargo xtask regress`.
//!
//! * [`ffi`]: the C types of the standard headers, transcribed independently of the exporter.
//! * [`Fmi2Api`]: every function of the common and Co-Simulation part of `fmi2Functions.h`,
//!   resolved from a dlopen'ed library ([`Fmi2Api::load`]) or from any symbol lookup
//!   ([`Fmi2Api::from_lookup`], e.g. the exports of an in-process rlib, see
//!   [`in_process_lookup!`]).
//! * [`Fmu`]: a packaged `.fmu` unzipped into a temporary directory, its
//!   [`ModelDescription`] (read by [`md`], the `model-description` crate that also checks the
//!   descriptions at build time) and its library.
//! * [`Instance`]: one `fmi2Component` with a per-instance [`LogBuffer`]; every method returns the
//!   raw `fmi2Status` so that tests can assert exact statuses.
//! * [`regression`]: the controller regression cases of `tests/regression/`.

#![allow(non_snake_case, non_upper_case_globals)]
// The Instance methods hand FMU-state pointers straight to the FMU: a test importer must be able
// to pass any pointer (the FMU is what is under test), so they stay safe methods.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

mod api;
pub mod ffi;
mod instance;
pub mod log;
pub mod regression;

pub use api::Fmi2Api;
use ffi::*;
pub use instance::{Instance, InstanceConfig, InstantiateFailure};
pub use log::{LogBuffer, LogRecord};
pub use model_description as md;
pub use model_description::{Causality, ModelDescription, VarType, Variability, Variable};
use std::path::{Path, PathBuf};
use std::sync::Arc;
pub use tempfile::TempDir;

/// The name of an `fmi2Status` value.
pub fn status_name(s: fmi2Status) -> &'static str {
    match s {
        fmi2OK => "fmi2OK",
        fmi2Warning => "fmi2Warning",
        fmi2Discard => "fmi2Discard",
        fmi2Error => "fmi2Error",
        fmi2Fatal => "fmi2Fatal",
        fmi2Pending => "fmi2Pending",
        _ => "fmi2Status(?)",
    }
}

/// Reads a modelDescription.xml (`file` names it in messages) and checks what instantiation
/// needs: a GUID.
pub fn parse_model_description(xml: &str, file: &str) -> Result<ModelDescription, String> {
    let md = model_description::parse_str(xml, file)?;
    if md.guid().trim().is_empty() {
        return Err(format!("{file}: no guid attribute (fmi2Instantiate needs it)"));
    }
    Ok(md)
}

/// A packaged FMU: unzipped, described and loaded.
pub struct Fmu {
    pub md: Arc<ModelDescription>,
    pub api: Arc<Fmi2Api>,
    /// Where the archive was unzipped (removed when the `Fmu` is dropped, `None` for in-process).
    pub dir: Option<TempDir>,
    pub path: PathBuf,
}

impl Fmu {
    /// Unzip `fmu_path`, parse its modelDescription.xml and load
    /// `binaries/linux64/<modelIdentifier>.so`.
    pub fn load(fmu_path: &Path) -> Result<Fmu, String> {
        let file = std::fs::File::open(fmu_path).map_err(|e| format!("cannot open {}: {e}", fmu_path.display()))?;
        let mut zip =
            zip::ZipArchive::new(file).map_err(|e| format!("{} is not a zip archive: {e}", fmu_path.display()))?;
        let dir = TempDir::with_prefix("importer-fmu-")
            .map_err(|e| format!("cannot create a temporary directory for {}: {e}", fmu_path.display()))?;
        zip.extract(dir.path()).map_err(|e| format!("cannot unzip {}: {e}", fmu_path.display()))?;
        let md_path = dir.path().join("modelDescription.xml");
        let xml = std::fs::read_to_string(&md_path)
            .map_err(|e| format!("{}: no modelDescription.xml: {e}", fmu_path.display()))?;
        let md = parse_model_description(&xml, &format!("{}: modelDescription.xml", fmu_path.display()))?;
        if md.model_identifier().is_empty() {
            return Err(format!("{}: no <CoSimulation> interface", fmu_path.display()));
        }
        let lib = dir.path().join("binaries").join(platform_dir()).join(format!(
            "{}{}",
            md.model_identifier(),
            std::env::consts::DLL_SUFFIX
        ));
        if !lib.is_file() {
            return Err(format!(
                "{}: no {}",
                fmu_path.display(),
                lib.strip_prefix(dir.path()).unwrap_or(&lib).display()
            ));
        }
        let api = Fmi2Api::load(&lib)?;
        Ok(Fmu { md: Arc::new(md), api: Arc::new(api), dir: Some(dir), path: fmu_path.to_path_buf() })
    }

    /// An FMU whose library is already in the process (see [`in_process_lookup!`]), described by a
    /// modelDescription.xml file.
    pub fn in_process(api: Fmi2Api, model_description: &Path) -> Result<Fmu, String> {
        let xml = std::fs::read_to_string(model_description)
            .map_err(|e| format!("cannot read {}: {e}", model_description.display()))?;
        let md = parse_model_description(&xml, &model_description.display().to_string())?;
        Ok(Fmu { md: Arc::new(md), api: Arc::new(api), dir: None, path: model_description.to_path_buf() })
    }

    /// The `file://` URI of the unzipped `resources/` folder (for an in-process FMU: of a
    /// `resources` folder beside the modelDescription, which need not exist).
    pub fn resource_uri(&self) -> String {
        let base = match &self.dir {
            Some(d) => d.path().to_path_buf(),
            None => match self.path.parent() {
                Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
                _ => PathBuf::from("."),
            },
        };
        resources_uri(&base)
    }

    /// The default configuration: Co-Simulation, the modelDescription's GUID, the unzipped
    /// resources, not visible, logging on, messages recorded.
    pub fn config(&self, name: &str) -> InstanceConfig {
        InstanceConfig {
            name: name.to_string(),
            fmu_type: fmi2CoSimulation,
            guid: Some(self.md.guid().to_string()),
            resource_location: Some(self.resource_uri()),
            visible: false,
            logging_on: true,
            record_log: true,
            null_logger: false,
            null_callbacks: false,
        }
    }

    /// Instantiate with [`Fmu::config`].
    pub fn instantiate(&self, name: &str) -> Result<Instance, InstantiateFailure> {
        self.instantiate_with(&self.config(name))
    }

    pub fn instantiate_with(&self, cfg: &InstanceConfig) -> Result<Instance, InstantiateFailure> {
        Instance::instantiate(self.api.clone(), Some(self.md.clone()), cfg)
    }
}

/// The `file://` URI of `base/resources`, percent-encoded (RFC 8089).
fn resources_uri(base: &Path) -> String {
    // An absolute path always has a file URI; canonical where it exists (no `..`, no links).
    let abs = std::fs::canonicalize(base)
        .or_else(|_| std::path::absolute(base))
        .unwrap_or_else(|e| panic!("{}: no absolute path: {e}", base.display()));
    let mut uri = url::Url::from_file_path(&abs).unwrap_or_else(|()| panic!("{} has no file:// URI", abs.display()));
    uri.path_segments_mut().expect("a file URI has a path").pop_if_empty().push("resources");
    uri.into()
}

/// The platform folder of `binaries/` for this build (`linux64`, `darwin64`, `win64`).
pub fn platform_dir() -> &'static str {
    if cfg!(target_os = "linux") {
        if cfg!(target_pointer_width = "64") {
            "linux64"
        } else {
            "linux32"
        }
    } else if cfg!(target_os = "macos") {
        "darwin64"
    } else if cfg!(target_pointer_width = "64") {
        "win64"
    } else {
        "win32"
    }
}

fn _assert_sync() {
    fn s<T: Send + Sync>() {}
    s::<Fmi2Api>();
    s::<Fmu>();
}

#[cfg(test)]
mod tests {
    #[test]
    fn resources_uri_is_absolute_and_percent_encoded() {
        let uri = super::resources_uri(std::path::Path::new("/nonexistent dir/50%"));
        assert_eq!(uri, "file:///nonexistent%20dir/50%25/resources");
        let here = super::resources_uri(std::path::Path::new("."));
        let cwd = std::fs::canonicalize(".").unwrap();
        assert_eq!(url::Url::parse(&here).unwrap().to_file_path().unwrap(), cwd.join("resources"));
    }
}
