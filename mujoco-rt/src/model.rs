//! A compiled model (`mjModel`), owned: loaded from an MJCF file, freed on drop.

use crate::abi::{self, model as f};
use crate::data::Data;
use crate::error::MjError;
use crate::library::{MuJoCo, M};
use std::ffi::{c_char, CString};
use std::path::Path;
use std::sync::Arc;

pub struct Model {
    pub(crate) lib: Arc<MuJoCo>,
    pub(crate) ptr: M,
}

// An mjModel is plain memory owned by this value; MuJoCo keeps no thread affinity.
unsafe impl Send for Model {}

impl Drop for Model {
    fn drop(&mut self) {
        // SAFETY: ptr came from mj_loadXML and is freed once.
        unsafe { (self.lib.delete_model)(self.ptr) }
    }
}

impl Model {
    /// Compiles the MJCF file `path` (meshes and includes relative to its folder). MuJoCo's own
    /// message is kept when it refuses the file.
    pub fn load(lib: Arc<MuJoCo>, path: &Path) -> Result<Model, MjError> {
        let scene = |message: String| MjError::Scene { path: path.to_path_buf(), message };
        let c_path =
            CString::new(path.as_os_str().as_encoded_bytes()).map_err(|_| scene("the path holds NUL".into()))?;
        let mut error = [0 as c_char; 1000];
        // SAFETY: a NUL-terminated path, no VFS, an error buffer of the size passed.
        let ptr = unsafe { (lib.load_xml)(c_path.as_ptr(), std::ptr::null(), error.as_mut_ptr(), error.len() as i32) };
        if ptr.is_null() {
            // SAFETY: MuJoCo writes a NUL-terminated message into the buffer.
            let text = unsafe { std::ffi::CStr::from_ptr(error.as_ptr()) }.to_string_lossy().trim().to_string();
            return Err(scene(if text.is_empty() { "no message".into() } else { text }));
        }
        Ok(Model { lib, ptr })
    }

    fn count(&self, offset: usize) -> usize {
        // SAFETY: offset is that of an mjtSize field of mjModel (abi.rs, checked against the headers).
        unsafe { std::ptr::read(self.ptr.cast::<u8>().add(offset).cast::<i64>()) as usize }
    }
    /// The `len` elements of the array whose pointer sits at `offset`.
    fn array<T>(&self, offset: usize, len: usize) -> &[T] {
        // SAFETY: offset is that of a pointer field of mjModel to at least len elements of T.
        unsafe {
            let p = std::ptr::read(self.ptr.cast::<u8>().add(offset).cast::<*const T>());
            if len == 0 {
                &[]
            } else {
                std::slice::from_raw_parts(p, len)
            }
        }
    }
    fn array_mut<T>(&mut self, offset: usize, len: usize) -> &mut [T] {
        // SAFETY: as `array`; &mut self makes the borrow exclusive.
        unsafe {
            let p = std::ptr::read(self.ptr.cast::<u8>().add(offset).cast::<*mut T>());
            if len == 0 {
                &mut []
            } else {
                std::slice::from_raw_parts_mut(p, len)
            }
        }
    }

    pub fn nq(&self) -> usize {
        self.count(f::nq)
    }
    pub fn nv(&self) -> usize {
        self.count(f::nv)
    }
    pub fn nu(&self) -> usize {
        self.count(f::nu)
    }
    pub fn nactuator(&self) -> usize {
        self.count(f::nactuator)
    }
    pub fn nout(&self) -> usize {
        self.count(f::nout)
    }
    pub fn nbody(&self) -> usize {
        self.count(f::nbody)
    }
    pub fn njnt(&self) -> usize {
        self.count(f::njnt)
    }
    pub fn nsite(&self) -> usize {
        self.count(f::nsite)
    }
    pub fn nsensor(&self) -> usize {
        self.count(f::nsensor)
    }
    pub fn nsensordata(&self) -> usize {
        self.count(f::nsensordata)
    }

    pub fn timestep(&self) -> f64 {
        // SAFETY: opt.timestep is an mjtNum of mjModel.
        unsafe { std::ptr::read(self.ptr.cast::<u8>().add(f::opt_timestep).cast::<f64>()) }
    }
    pub fn set_timestep(&mut self, dt: f64) {
        // SAFETY: as `timestep`, exclusive through &mut self.
        unsafe { std::ptr::write(self.ptr.cast::<u8>().add(f::opt_timestep).cast::<f64>(), dt) }
    }
    /// `opt.integrator` (`abi::INT_*`).
    pub fn integrator(&self) -> i32 {
        // SAFETY: opt.integrator is an int of mjModel.
        unsafe { std::ptr::read(self.ptr.cast::<u8>().add(f::opt_integrator).cast::<i32>()) }
    }

    pub fn body_parent(&self) -> &[i32] {
        self.array(f::body_parentid, self.nbody())
    }
    pub fn body_mass_mut(&mut self) -> &mut [f64] {
        let n = self.nbody();
        self.array_mut(f::body_mass, n)
    }
    /// Principal moments (nbody × 3) about the COM, in the body's inertial frame.
    pub fn body_inertia_mut(&mut self) -> &mut [f64] {
        let n = self.nbody();
        self.array_mut(f::body_inertia, 3 * n)
    }
    /// COM position (nbody × 3) in the body frame.
    pub fn body_ipos_mut(&mut self) -> &mut [f64] {
        let n = self.nbody();
        self.array_mut(f::body_ipos, 3 * n)
    }
    pub fn jnt_type(&self) -> &[i32] {
        self.array(f::jnt_type, self.njnt())
    }
    pub fn jnt_qposadr(&self) -> &[i32] {
        self.array(f::jnt_qposadr, self.njnt())
    }
    pub fn jnt_dofadr(&self) -> &[i32] {
        self.array(f::jnt_dofadr, self.njnt())
    }
    pub fn jnt_bodyid(&self) -> &[i32] {
        self.array(f::jnt_bodyid, self.njnt())
    }
    pub fn actuator_trntype(&self) -> &[i32] {
        self.array(f::actuator_trntype, self.nactuator())
    }
    /// Transmission targets (nactuator × 2): for a joint transmission, the joint id first.
    pub fn actuator_trnid(&self) -> &[i32] {
        self.array(f::actuator_trnid, 2 * self.nactuator())
    }
    pub fn actuator_dyntype(&self) -> &[i32] {
        self.array(f::actuator_dyntype, self.nactuator())
    }
    pub fn actuator_gaintype(&self) -> &[i32] {
        self.array(f::actuator_gaintype, self.nactuator())
    }
    pub fn actuator_biastype(&self) -> &[i32] {
        self.array(f::actuator_biastype, self.nactuator())
    }
    /// Index of each actuator's first control in `ctrl` (MuJoCo 4: an actuator may take several).
    pub fn actuator_ctrladr(&self) -> &[i32] {
        self.array(f::actuator_ctrladr, self.nactuator())
    }
    pub fn actuator_ctrlnum(&self) -> &[i32] {
        self.array(f::actuator_ctrlnum, self.nactuator())
    }
    pub fn actuator_outadr(&self) -> &[i32] {
        self.array(f::actuator_outadr, self.nactuator())
    }
    /// Gain parameters (nactuator × `abi::NGAIN`).
    pub fn actuator_gainprm(&self) -> &[f64] {
        self.array(f::actuator_gainprm, abi::NGAIN * self.nactuator())
    }
    /// Gear of each force output (nout × 6).
    pub fn actuator_gear(&self) -> &[f64] {
        self.array(f::actuator_gear, 6 * self.nout())
    }
    pub fn sensor_type(&self) -> &[i32] {
        self.array(f::sensor_type, self.nsensor())
    }
    pub fn sensor_objid(&self) -> &[i32] {
        self.array(f::sensor_objid, self.nsensor())
    }
    pub fn sensor_adr(&self) -> &[i32] {
        self.array(f::sensor_adr, self.nsensor())
    }
    pub fn sensor_dim(&self) -> &[i32] {
        self.array(f::sensor_dim, self.nsensor())
    }
    pub fn site_bodyid(&self) -> &[i32] {
        self.array(f::site_bodyid, self.nsite())
    }

    /// The id of the object of type `obj` (`abi::OBJ_*`) named `name`.
    pub fn id(&self, obj: i32, name: &str) -> Option<usize> {
        let c = CString::new(name).ok()?;
        // SAFETY: a valid model and a NUL-terminated name.
        let id = unsafe { (self.lib.name2id)(self.ptr, obj, c.as_ptr()) };
        (id >= 0).then_some(id as usize)
    }
    pub fn body(&self, name: &str) -> Option<usize> {
        self.id(abi::OBJ_BODY, name)
    }

    /// Recomputes the constants derived from masses and inertias (`mj_setConst`) after they changed.
    pub fn set_const(&mut self, data: &mut Data) {
        data.check(self);
        // SAFETY: data was made for this model (checked).
        unsafe { (self.lib.set_const)(self.ptr, data.ptr) }
    }
}
