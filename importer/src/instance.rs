//! [`Instance`]: one `fmi2Component` with its own log; every method returns the raw status.

use crate::api::{cstr_to_string, Fmi2Api};
use crate::ffi::*;
use crate::log::{self, LogBuffer};
use model_description::{ModelDescription, VarType};
use std::ffi::CString;
use std::os::raw::c_void;
use std::sync::Arc;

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
