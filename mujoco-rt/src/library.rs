//! The opened library and the functions of MuJoCo's C API this crate calls.

use crate::abi;
use crate::error::MjError;
use std::ffi::{c_char, c_int, c_void};
use std::path::{Path, PathBuf};

pub(crate) type M = *mut c_void;
pub(crate) type D = *mut c_void;

/// Function pointers into one opened copy of libmujoco; valid while `_lib` lives.
pub struct MuJoCo {
    pub(crate) path: PathBuf,
    pub(crate) load_xml: unsafe extern "C" fn(*const c_char, *const c_void, *mut c_char, c_int) -> M,
    pub(crate) delete_model: unsafe extern "C" fn(M),
    pub(crate) make_data: unsafe extern "C" fn(M) -> D,
    pub(crate) delete_data: unsafe extern "C" fn(D),
    pub(crate) reset_data: unsafe extern "C" fn(M, D),
    pub(crate) step: unsafe extern "C" fn(M, D),
    pub(crate) step1: unsafe extern "C" fn(M, D),
    pub(crate) step2: unsafe extern "C" fn(M, D),
    pub(crate) forward: unsafe extern "C" fn(M, D),
    pub(crate) set_const: unsafe extern "C" fn(M, D),
    pub(crate) state_size: unsafe extern "C" fn(M, c_int) -> c_int,
    pub(crate) get_state: unsafe extern "C" fn(M, D, *mut f64, c_int),
    pub(crate) set_state: unsafe extern "C" fn(M, D, *const f64, c_int),
    pub(crate) name2id: unsafe extern "C" fn(M, c_int, *const c_char) -> c_int,
    pub(crate) object_velocity: unsafe extern "C" fn(M, D, c_int, c_int, *mut f64, c_int),
    pub(crate) mat2quat: unsafe extern "C" fn(*mut f64, *const f64),
    _lib: libloading::Library,
}

// The function pointers are plain C functions that MuJoCo documents as safe to call from any
// thread on distinct mjModel/mjData pairs.
unsafe impl Send for MuJoCo {}
unsafe impl Sync for MuJoCo {}

impl MuJoCo {
    /// Opens `path` (RTLD_LOCAL: its symbols never satisfy another library's), checks its version
    /// against the headers [`abi`] was generated from, and routes its log messages to
    /// [`crate::log`] (MuJoCo's default handler prints and writes MUJOCO_LOG.TXT).
    pub fn open(path: &Path) -> Result<Self, MjError> {
        // SAFETY: opening runs libmujoco's initialisers, which only set up its own globals.
        let lib = unsafe { libloading::Library::new(path) }
            .map_err(|e| MjError::Open { path: path.to_path_buf(), reason: e.to_string() })?;
        macro_rules! sym {
            ($name:literal) => {{
                // SAFETY: the type is the function's prototype in mujoco.h of the pinned version.
                *unsafe { lib.get(concat!($name, "\0").as_bytes()) }.map_err(|e: libloading::Error| {
                    MjError::Symbol { path: path.to_path_buf(), symbol: $name, reason: e.to_string() }
                })?
            }};
        }
        let version: unsafe extern "C" fn() -> c_int = sym!("mj_version");
        // SAFETY: mj_version takes nothing and returns an int.
        let found = unsafe { version() };
        if found != abi::VERSION {
            return Err(MjError::Version { path: path.to_path_buf(), found, expected: abi::VERSION });
        }
        let set_log_handler: unsafe extern "C" fn(Option<unsafe extern "C" fn(*const c_void)>) -> *const c_void =
            sym!("mju_setLogHandler");
        // SAFETY: the handler only copies the message into a thread-local buffer.
        unsafe { set_log_handler(Some(crate::log::handler)) };
        Ok(MuJoCo {
            path: path.to_path_buf(),
            load_xml: sym!("mj_loadXML"),
            delete_model: sym!("mj_deleteModel"),
            make_data: sym!("mj_makeData"),
            delete_data: sym!("mj_deleteData"),
            reset_data: sym!("mj_resetData"),
            step: sym!("mj_step"),
            step1: sym!("mj_step1"),
            step2: sym!("mj_step2"),
            forward: sym!("mj_forward"),
            set_const: sym!("mj_setConst"),
            state_size: sym!("mj_stateSize"),
            get_state: sym!("mj_getState"),
            set_state: sym!("mj_setState"),
            name2id: sym!("mj_name2id"),
            object_velocity: sym!("mj_objectVelocity"),
            mat2quat: sym!("mju_mat2Quat"),
            _lib: lib,
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}
