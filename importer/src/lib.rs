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

pub mod ffi;
pub mod log;
pub mod regression;

use ffi::*;
pub use log::{LogBuffer, LogRecord};
pub use model_description as md;
pub use model_description::{Causality, ModelDescription, VarType, Variability, Variable};
use std::ffi::{CStr, CString};
use std::os::raw::c_void;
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

macro_rules! define_api {
    ($($f:ident : $t:ident),* $(,)?) => {
        /// The function table of one FMI 2.0 Co-Simulation library.
        #[allow(non_snake_case)]
        pub struct Fmi2Api {
            $(pub $f: $t,)*
            /// Model Exchange functions of `fmi2Functions.h` that the library does not export
            /// (informational: a Co-Simulation importer does not need them).
            pub missing_model_exchange: Vec<&'static str>,
            _lib: Option<libloading::Library>,
        }

        impl Fmi2Api {
            /// Build the table from a symbol lookup that returns null for an unknown name.
            /// Fails, naming every missing one, unless every common and Co-Simulation function
            /// of `fmi2Functions.h` is found.
            ///
            /// # Safety
            /// Each non-null address must be a function with the signature of the standard.
            pub unsafe fn from_lookup(mut lookup: impl FnMut(&str) -> *const c_void) -> Result<Fmi2Api, String> {
                let mut missing: Vec<&'static str> = Vec::new();
                $(
                    let $f = lookup(stringify!($f));
                    if $f.is_null() { missing.push(stringify!($f)); }
                )*
                if !missing.is_empty() {
                    return Err(format!("the FMU library does not export {} of the FMI 2.0 functions: {}", missing.len(), missing.join(", ")));
                }
                let missing_model_exchange =
                    MODEL_EXCHANGE_FUNCTIONS.iter().copied().filter(|n| lookup(n).is_null()).collect();
                Ok(Fmi2Api {
                    $($f: std::mem::transmute::<*const c_void, $t>($f),)*
                    missing_model_exchange,
                    _lib: None,
                })
            }
        }
    };
}

define_api!(
    fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE,
    fmi2GetVersion: fmi2GetVersionTYPE,
    fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE,
    fmi2Instantiate: fmi2InstantiateTYPE,
    fmi2FreeInstance: fmi2FreeInstanceTYPE,
    fmi2SetupExperiment: fmi2SetupExperimentTYPE,
    fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE,
    fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE,
    fmi2Terminate: fmi2TerminateTYPE,
    fmi2Reset: fmi2ResetTYPE,
    fmi2GetReal: fmi2GetRealTYPE,
    fmi2GetInteger: fmi2GetIntegerTYPE,
    fmi2GetBoolean: fmi2GetBooleanTYPE,
    fmi2GetString: fmi2GetStringTYPE,
    fmi2SetReal: fmi2SetRealTYPE,
    fmi2SetInteger: fmi2SetIntegerTYPE,
    fmi2SetBoolean: fmi2SetBooleanTYPE,
    fmi2SetString: fmi2SetStringTYPE,
    fmi2GetFMUstate: fmi2GetFMUstateTYPE,
    fmi2SetFMUstate: fmi2SetFMUstateTYPE,
    fmi2FreeFMUstate: fmi2FreeFMUstateTYPE,
    fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE,
    fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE,
    fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE,
    fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE,
    fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE,
    fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE,
    fmi2DoStep: fmi2DoStepTYPE,
    fmi2CancelStep: fmi2CancelStepTYPE,
    fmi2GetStatus: fmi2GetStatusTYPE,
    fmi2GetRealStatus: fmi2GetRealStatusTYPE,
    fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE,
    fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE,
    fmi2GetStringStatus: fmi2GetStringStatusTYPE,
);

impl Fmi2Api {
    /// dlopen a shared library (RTLD_NOW | RTLD_LOCAL, so an unresolved symbol fails here) and
    /// resolve every FMI 2.0 function.
    pub fn load(path: &Path) -> Result<Fmi2Api, String> {
        #[cfg(unix)]
        let lib: libloading::Library = unsafe {
            libloading::os::unix::Library::open(
                Some(path),
                libloading::os::unix::RTLD_NOW | libloading::os::unix::RTLD_LOCAL,
            )
        }
        .map_err(|e| format!("cannot load {}: {e}", path.display()))?
        .into();
        #[cfg(not(unix))]
        let lib =
            unsafe { libloading::Library::new(path) }.map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        let mut api = unsafe {
            Fmi2Api::from_lookup(|name| {
                let mut sym = name.as_bytes().to_vec();
                sym.push(0);
                match lib.get::<unsafe extern "C" fn()>(&sym) {
                    Ok(s) => *s as *const c_void,
                    Err(_) => std::ptr::null(),
                }
            })
        }
        .map_err(|e| format!("{}: {e}", path.display()))?;
        api._lib = Some(lib);
        Ok(api)
    }

    /// Any symbol of the loaded library (None for a table built with `from_lookup`).
    pub fn symbol(&self, name: &str) -> Option<*const c_void> {
        let lib = self._lib.as_ref()?;
        let mut sym = name.as_bytes().to_vec();
        sym.push(0);
        unsafe { lib.get::<unsafe extern "C" fn()>(&sym) }.ok().map(|s| *s as *const c_void)
    }

    pub fn types_platform(&self) -> String {
        unsafe { cstr_to_string((self.fmi2GetTypesPlatform)()) }
    }
    pub fn version(&self) -> String {
        unsafe { cstr_to_string((self.fmi2GetVersion)()) }
    }
}

/// A symbol lookup over the `fmi2*` exports of an in-process crate (e.g. the rlib `skillfmu`),
/// for [`Fmi2Api::from_lookup`]. Every export is assigned to the function-pointer type transcribed
/// in [`ffi`], so a signature that differs from the standard header fails to compile (except
/// `fmi2Instantiate`, whose callback-struct parameter is a different nominal type in each crate).
///
/// ```ignore
/// let api = unsafe { importer::Fmi2Api::from_lookup(importer::in_process_lookup!(skillfmu)) }?;
/// ```
#[macro_export]
macro_rules! in_process_lookup {
    ($krate:ident) => {
        |name: &str| -> *const ::std::os::raw::c_void {
            macro_rules! entry {
                ($f:ident, $t:ident) => {{
                    let f: $crate::ffi::$t = $krate::$f;
                    f as *const ::std::os::raw::c_void
                }};
            }
            match name {
                "fmi2GetTypesPlatform" => entry!(fmi2GetTypesPlatform, fmi2GetTypesPlatformTYPE),
                "fmi2GetVersion" => entry!(fmi2GetVersion, fmi2GetVersionTYPE),
                "fmi2SetDebugLogging" => entry!(fmi2SetDebugLogging, fmi2SetDebugLoggingTYPE),
                // The callback struct is a nominal type of each crate: only the pointer is checked here
                // (the importer's own repr(C) transcription is what the FMU receives).
                "fmi2Instantiate" => $krate::fmi2Instantiate as *const ::std::os::raw::c_void,
                "fmi2FreeInstance" => entry!(fmi2FreeInstance, fmi2FreeInstanceTYPE),
                "fmi2SetupExperiment" => entry!(fmi2SetupExperiment, fmi2SetupExperimentTYPE),
                "fmi2EnterInitializationMode" => entry!(fmi2EnterInitializationMode, fmi2EnterInitializationModeTYPE),
                "fmi2ExitInitializationMode" => entry!(fmi2ExitInitializationMode, fmi2ExitInitializationModeTYPE),
                "fmi2Terminate" => entry!(fmi2Terminate, fmi2TerminateTYPE),
                "fmi2Reset" => entry!(fmi2Reset, fmi2ResetTYPE),
                "fmi2GetReal" => entry!(fmi2GetReal, fmi2GetRealTYPE),
                "fmi2GetInteger" => entry!(fmi2GetInteger, fmi2GetIntegerTYPE),
                "fmi2GetBoolean" => entry!(fmi2GetBoolean, fmi2GetBooleanTYPE),
                "fmi2GetString" => entry!(fmi2GetString, fmi2GetStringTYPE),
                "fmi2SetReal" => entry!(fmi2SetReal, fmi2SetRealTYPE),
                "fmi2SetInteger" => entry!(fmi2SetInteger, fmi2SetIntegerTYPE),
                "fmi2SetBoolean" => entry!(fmi2SetBoolean, fmi2SetBooleanTYPE),
                "fmi2SetString" => entry!(fmi2SetString, fmi2SetStringTYPE),
                "fmi2GetFMUstate" => entry!(fmi2GetFMUstate, fmi2GetFMUstateTYPE),
                "fmi2SetFMUstate" => entry!(fmi2SetFMUstate, fmi2SetFMUstateTYPE),
                "fmi2FreeFMUstate" => entry!(fmi2FreeFMUstate, fmi2FreeFMUstateTYPE),
                "fmi2SerializedFMUstateSize" => entry!(fmi2SerializedFMUstateSize, fmi2SerializedFMUstateSizeTYPE),
                "fmi2SerializeFMUstate" => entry!(fmi2SerializeFMUstate, fmi2SerializeFMUstateTYPE),
                "fmi2DeSerializeFMUstate" => entry!(fmi2DeSerializeFMUstate, fmi2DeSerializeFMUstateTYPE),
                "fmi2GetDirectionalDerivative" => {
                    entry!(fmi2GetDirectionalDerivative, fmi2GetDirectionalDerivativeTYPE)
                }
                "fmi2SetRealInputDerivatives" => entry!(fmi2SetRealInputDerivatives, fmi2SetRealInputDerivativesTYPE),
                "fmi2GetRealOutputDerivatives" => {
                    entry!(fmi2GetRealOutputDerivatives, fmi2GetRealOutputDerivativesTYPE)
                }
                "fmi2DoStep" => entry!(fmi2DoStep, fmi2DoStepTYPE),
                "fmi2CancelStep" => entry!(fmi2CancelStep, fmi2CancelStepTYPE),
                "fmi2GetStatus" => entry!(fmi2GetStatus, fmi2GetStatusTYPE),
                "fmi2GetRealStatus" => entry!(fmi2GetRealStatus, fmi2GetRealStatusTYPE),
                "fmi2GetIntegerStatus" => entry!(fmi2GetIntegerStatus, fmi2GetIntegerStatusTYPE),
                "fmi2GetBooleanStatus" => entry!(fmi2GetBooleanStatus, fmi2GetBooleanStatusTYPE),
                "fmi2GetStringStatus" => entry!(fmi2GetStringStatus, fmi2GetStringStatusTYPE),
                _ => ::std::ptr::null(),
            }
        }
    };
}

unsafe fn cstr_to_string(p: *const std::os::raw::c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        CStr::from_ptr(p).to_string_lossy().into_owned()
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

/// Arguments of `fmi2Instantiate`. `None` strings are passed as null pointers.
#[derive(Clone, Debug)]
pub struct InstanceConfig {
    pub name: String,
    pub fmu_type: fmi2Type,
    pub guid: Option<String>,
    pub resource_location: Option<String>,
    pub visible: bool,
    pub logging_on: bool,
    /// Store log messages (otherwise only count them, allocation-free).
    pub record_log: bool,
    /// Pass a callback struct whose logger is null.
    pub null_logger: bool,
    /// Pass a null `functions` pointer.
    pub null_callbacks: bool,
}

/// `fmi2Instantiate` returned null; the log holds what the FMU said.
pub struct InstantiateFailure {
    pub log: Arc<LogBuffer>,
}

impl std::fmt::Debug for InstantiateFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "fmi2Instantiate returned NULL; log:\n{}", self.log.dump())
    }
}

impl std::fmt::Display for InstantiateFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(self, f)
    }
}

/// One FMU instance. Dropping it calls `fmi2FreeInstance`.
pub struct Instance {
    api: Arc<Fmi2Api>,
    md: Option<Arc<ModelDescription>>,
    comp: fmi2Component,
    log: Arc<LogBuffer>,
    // The FMU may keep the pointer to the callback struct: it lives as long as the instance.
    _callbacks: Box<fmi2CallbackFunctions>,
    name: CString,
}

// The instance is driven from one thread at a time (FMI 2.0 allows moving it between threads).
unsafe impl Send for Instance {}

fn cstring_opt(s: &Option<String>) -> Option<CString> {
    s.as_ref().map(|s| CString::new(s.as_str()).expect("string with an interior NUL"))
}

impl Instance {
    pub fn instantiate(
        api: Arc<Fmi2Api>,
        md: Option<Arc<ModelDescription>>,
        cfg: &InstanceConfig,
    ) -> Result<Instance, InstantiateFailure> {
        let log = Arc::new(LogBuffer::new());
        log.set_recording(cfg.record_log);
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: if cfg.null_logger { None } else { Some(log::importer_logger) },
            allocateMemory: None,
            freeMemory: None,
            stepFinished: Some(log::importer_step_finished),
            componentEnvironment: Arc::as_ptr(&log) as *mut c_void,
        });
        let name = CString::new(cfg.name.as_str()).expect("instance name with an interior NUL");
        let guid = cstring_opt(&cfg.guid);
        let res = cstring_opt(&cfg.resource_location);
        let p = |c: &Option<CString>| c.as_ref().map_or(std::ptr::null(), |c| c.as_ptr());
        let comp = unsafe {
            (api.fmi2Instantiate)(
                name.as_ptr(),
                cfg.fmu_type,
                p(&guid),
                p(&res),
                if cfg.null_callbacks { std::ptr::null() } else { &*callbacks },
                cfg.visible as fmi2Boolean,
                cfg.logging_on as fmi2Boolean,
            )
        };
        if comp.is_null() {
            return Err(InstantiateFailure { log });
        }
        Ok(Instance { api, md, comp, log, _callbacks: callbacks, name })
    }

    pub fn raw(&self) -> fmi2Component {
        self.comp
    }
    pub fn api(&self) -> &Fmi2Api {
        &self.api
    }
    pub fn log(&self) -> &Arc<LogBuffer> {
        &self.log
    }
    pub fn name(&self) -> &str {
        self.name.to_str().unwrap_or("")
    }
    pub fn model_description(&self) -> Option<&ModelDescription> {
        self.md.as_deref()
    }
    /// The value reference of a named variable (panics if the name is unknown or no
    /// modelDescription is attached — a test bug).
    pub fn vr(&self, name: &str) -> u32 {
        let md = self.md.as_ref().expect("no modelDescription attached to this instance");
        md.vr(name).unwrap_or_else(|e| panic!("{e}"))
    }
    pub fn vrs(&self, names: &[&str]) -> Vec<u32> {
        names.iter().map(|n| self.vr(n)).collect()
    }

    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> fmi2Status {
        let cs: Vec<CString> = categories.iter().map(|c| CString::new(*c).unwrap()).collect();
        let ps: Vec<fmi2String> = cs.iter().map(|c| c.as_ptr()).collect();
        let ptr = if ps.is_empty() { std::ptr::null() } else { ps.as_ptr() };
        unsafe { (self.api.fmi2SetDebugLogging)(self.comp, on as fmi2Boolean, ps.len(), ptr) }
    }
    pub fn setup_experiment(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> fmi2Status {
        unsafe {
            (self.api.fmi2SetupExperiment)(
                self.comp,
                tolerance.is_some() as fmi2Boolean,
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some() as fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn enter_initialization_mode(&self) -> fmi2Status {
        unsafe { (self.api.fmi2EnterInitializationMode)(self.comp) }
    }
    pub fn exit_initialization_mode(&self) -> fmi2Status {
        unsafe { (self.api.fmi2ExitInitializationMode)(self.comp) }
    }
    /// setupExperiment(start, stop) + enter + exit initialization; the first status that is not
    /// fmi2OK/fmi2Warning, or the worst.
    pub fn initialize(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        let mut worst = fmi2OK;
        for s in [
            self.setup_experiment(None, start, stop),
            self.enter_initialization_mode(),
            self.exit_initialization_mode(),
        ] {
            if s > fmi2Warning {
                return s;
            }
            worst = worst.max(s);
        }
        worst
    }
    pub fn terminate(&self) -> fmi2Status {
        unsafe { (self.api.fmi2Terminate)(self.comp) }
    }
    pub fn reset(&self) -> fmi2Status {
        unsafe { (self.api.fmi2Reset)(self.comp) }
    }
    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { (self.api.fmi2DoStep)(self.comp, t, h, fmi2True) }
    }
    pub fn do_step_ext(&self, t: f64, h: f64, no_set_prior: bool) -> fmi2Status {
        unsafe { (self.api.fmi2DoStep)(self.comp, t, h, no_set_prior as fmi2Boolean) }
    }
    pub fn cancel_step(&self) -> fmi2Status {
        unsafe { (self.api.fmi2CancelStep)(self.comp) }
    }

    pub fn set_real(&self, vr: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vr.len(), values.len());
        unsafe { (self.api.fmi2SetReal)(self.comp, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }
    pub fn get_real(&self, vr: &[u32], values: &mut [f64]) -> fmi2Status {
        assert_eq!(vr.len(), values.len());
        unsafe { (self.api.fmi2GetReal)(self.comp, vr.as_ptr(), vr.len(), values.as_mut_ptr()) }
    }
    pub fn set_integer(&self, vr: &[u32], values: &[i32]) -> fmi2Status {
        assert_eq!(vr.len(), values.len());
        unsafe { (self.api.fmi2SetInteger)(self.comp, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }
    pub fn get_integer(&self, vr: &[u32], values: &mut [i32]) -> fmi2Status {
        assert_eq!(vr.len(), values.len());
        unsafe { (self.api.fmi2GetInteger)(self.comp, vr.as_ptr(), vr.len(), values.as_mut_ptr()) }
    }
    pub fn set_boolean(&self, vr: &[u32], values: &[bool]) -> fmi2Status {
        assert_eq!(vr.len(), values.len());
        let v: Vec<fmi2Boolean> = values.iter().map(|b| *b as fmi2Boolean).collect();
        unsafe { (self.api.fmi2SetBoolean)(self.comp, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }
    pub fn get_boolean(&self, vr: &[u32], values: &mut [bool]) -> fmi2Status {
        assert_eq!(vr.len(), values.len());
        let mut v = vec![0 as fmi2Boolean; vr.len()];
        let s = unsafe { (self.api.fmi2GetBoolean)(self.comp, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        for (o, i) in values.iter_mut().zip(v) {
            *o = i != 0;
        }
        s
    }
    pub fn set_string(&self, vr: &[u32], values: &[&str]) -> fmi2Status {
        assert_eq!(vr.len(), values.len());
        let cs: Vec<CString> = values.iter().map(|s| CString::new(*s).unwrap()).collect();
        let ps: Vec<fmi2String> = cs.iter().map(|c| c.as_ptr()).collect();
        unsafe { (self.api.fmi2SetString)(self.comp, vr.as_ptr(), vr.len(), ps.as_ptr()) }
    }
    pub fn get_string(&self, vr: &[u32]) -> (fmi2Status, Vec<Option<String>>) {
        let mut ps: Vec<fmi2String> = vec![std::ptr::null(); vr.len()];
        let s = unsafe { (self.api.fmi2GetString)(self.comp, vr.as_ptr(), vr.len(), ps.as_mut_ptr()) };
        let out = ps.iter().map(|p| if p.is_null() { None } else { Some(unsafe { cstr_to_string(*p) }) }).collect();
        (s, out)
    }

    /// Set one variable of any numeric type by name (Integer rounded, Boolean != 0).
    pub fn set_by_name(&self, name: &str, value: f64) -> Result<fmi2Status, String> {
        let md = self.md.as_ref().ok_or("no modelDescription attached")?;
        let v = md.variable(name).ok_or_else(|| format!("no variable named {name:?}"))?;
        let vr = [v.value_reference];
        Ok(match v.ty {
            VarType::Real => self.set_real(&vr, &[value]),
            VarType::Integer => self.set_integer(&vr, &[value.round() as i32]),
            VarType::Boolean => self.set_boolean(&vr, &[value != 0.0]),
            VarType::String => return Err(format!("{name} is a String variable")),
        })
    }
    /// Get one variable of any numeric type by name, as f64.
    pub fn get_by_name(&self, name: &str) -> Result<(fmi2Status, f64), String> {
        let md = self.md.as_ref().ok_or("no modelDescription attached")?;
        let v = md.variable(name).ok_or_else(|| format!("no variable named {name:?}"))?;
        let vr = [v.value_reference];
        Ok(match v.ty {
            VarType::Real => {
                let mut x = [0.0];
                (self.get_real(&vr, &mut x), x[0])
            }
            VarType::Integer => {
                let mut x = [0];
                (self.get_integer(&vr, &mut x), x[0] as f64)
            }
            VarType::Boolean => {
                let mut x = [false];
                (self.get_boolean(&vr, &mut x), if x[0] { 1.0 } else { 0.0 })
            }
            VarType::String => return Err(format!("{name} is a String variable")),
        })
    }
    pub fn set_real_by_name(&self, names: &[&str], values: &[f64]) -> fmi2Status {
        self.set_real(&self.vrs(names), values)
    }
    pub fn get_real_by_name(&self, names: &[&str]) -> (fmi2Status, Vec<f64>) {
        let vr = self.vrs(names);
        let mut v = vec![0.0; vr.len()];
        let s = self.get_real(&vr, &mut v);
        (s, v)
    }

    /// `fmi2GetFMUstate`: `state` may hold an existing state object to be overwritten.
    pub fn get_fmu_state(&self, state: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api.fmi2GetFMUstate)(self.comp, state) }
    }
    pub fn set_fmu_state(&self, state: fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api.fmi2SetFMUstate)(self.comp, state) }
    }
    pub fn free_fmu_state(&self, state: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api.fmi2FreeFMUstate)(self.comp, state) }
    }
    pub fn serialized_fmu_state_size(&self, state: fmi2FMUstate, size: &mut usize) -> fmi2Status {
        unsafe { (self.api.fmi2SerializedFMUstateSize)(self.comp, state, size) }
    }
    pub fn serialize_fmu_state(&self, state: fmi2FMUstate, bytes: &mut [u8]) -> fmi2Status {
        unsafe { (self.api.fmi2SerializeFMUstate)(self.comp, state, bytes.as_mut_ptr() as *mut fmi2Byte, bytes.len()) }
    }
    /// Size + serialize in one go.
    pub fn serialize(&self, state: fmi2FMUstate) -> Result<Vec<u8>, fmi2Status> {
        let mut n = 0usize;
        let s = self.serialized_fmu_state_size(state, &mut n);
        if s != fmi2OK {
            return Err(s);
        }
        let mut bytes = vec![0u8; n];
        let s = self.serialize_fmu_state(state, &mut bytes);
        if s != fmi2OK {
            return Err(s);
        }
        Ok(bytes)
    }
    pub fn deserialize_fmu_state(&self, bytes: &[u8], state: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api.fmi2DeSerializeFMUstate)(self.comp, bytes.as_ptr() as *const fmi2Byte, bytes.len(), state) }
    }

    pub fn get_status(&self, kind: fmi2StatusKind, value: &mut fmi2Status) -> fmi2Status {
        unsafe { (self.api.fmi2GetStatus)(self.comp, kind, value) }
    }
    pub fn get_real_status(&self, kind: fmi2StatusKind, value: &mut f64) -> fmi2Status {
        unsafe { (self.api.fmi2GetRealStatus)(self.comp, kind, value) }
    }
    pub fn get_integer_status(&self, kind: fmi2StatusKind, value: &mut i32) -> fmi2Status {
        unsafe { (self.api.fmi2GetIntegerStatus)(self.comp, kind, value) }
    }
    pub fn get_boolean_status(&self, kind: fmi2StatusKind, value: &mut fmi2Boolean) -> fmi2Status {
        unsafe { (self.api.fmi2GetBooleanStatus)(self.comp, kind, value) }
    }
    pub fn get_string_status(&self, kind: fmi2StatusKind, value: &mut fmi2String) -> fmi2Status {
        unsafe { (self.api.fmi2GetStringStatus)(self.comp, kind, value) }
    }
    pub fn get_directional_derivative(
        &self,
        unknown: &[u32],
        known: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> fmi2Status {
        assert_eq!(known.len(), dv_known.len());
        assert_eq!(unknown.len(), dv_unknown.len());
        unsafe {
            (self.api.fmi2GetDirectionalDerivative)(
                self.comp,
                unknown.as_ptr(),
                unknown.len(),
                known.as_ptr(),
                known.len(),
                dv_known.as_ptr(),
                dv_unknown.as_mut_ptr(),
            )
        }
    }
    pub fn set_real_input_derivatives(&self, vr: &[u32], order: &[i32], values: &[f64]) -> fmi2Status {
        unsafe {
            (self.api.fmi2SetRealInputDerivatives)(self.comp, vr.as_ptr(), vr.len(), order.as_ptr(), values.as_ptr())
        }
    }
    pub fn get_real_output_derivatives(&self, vr: &[u32], order: &[i32], values: &mut [f64]) -> fmi2Status {
        unsafe {
            (self.api.fmi2GetRealOutputDerivatives)(
                self.comp,
                vr.as_ptr(),
                vr.len(),
                order.as_ptr(),
                values.as_mut_ptr(),
            )
        }
    }

    /// Call `fmi2FreeInstance` now (also done on drop).
    pub fn free(mut self) {
        self.free_now();
    }
    fn free_now(&mut self) {
        if !self.comp.is_null() {
            unsafe { (self.api.fmi2FreeInstance)(self.comp) };
            self.comp = std::ptr::null_mut();
        }
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        self.free_now();
    }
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
