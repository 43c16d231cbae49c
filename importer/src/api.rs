//! [`Fmi2Api`]: the function table of one FMI 2.0 Co-Simulation library, resolved by dlopen or
//! from any symbol lookup.

use crate::ffi::*;
use std::ffi::CStr;
use std::os::raw::c_void;
use std::path::Path;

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
/// in [`ffi`](crate::ffi), so a signature that differs from the standard header fails to compile (except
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

pub(crate) unsafe fn cstr_to_string(p: *const std::os::raw::c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        CStr::from_ptr(p).to_string_lossy().into_owned()
    }
}
