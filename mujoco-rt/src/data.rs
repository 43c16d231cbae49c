//! Simulation data (`mjData`) of one model, owned: stepping, state, the arrays the plant reads.
//! Every method takes the model it was made for (checked by pointer in debug builds).

use crate::abi::{self, data as f};
use crate::error::MjError;
use crate::library::{MuJoCo, D};
use crate::model::Model;
use std::sync::Arc;

pub struct Data {
    lib: Arc<MuJoCo>,
    pub(crate) ptr: D,
    model: *const std::ffi::c_void,
    nq: usize,
    nv: usize,
    nctrl: usize,
    nbody: usize,
    nsite: usize,
    nsensordata: usize,
}

// An mjData is plain memory owned by this value.
unsafe impl Send for Data {}

impl Drop for Data {
    fn drop(&mut self) {
        // SAFETY: ptr came from mj_makeData and is freed once.
        unsafe { (self.lib.delete_data)(self.ptr) }
    }
}

/// MuJoCo's counters of the warnings that mean the simulation diverged (mjData.warning[i].number).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Warnings {
    pub bad_qpos: i32,
    pub bad_qvel: i32,
    pub bad_qacc: i32,
    pub bad_ctrl: i32,
}

impl Data {
    pub fn new(model: &Model) -> Result<Data, MjError> {
        // SAFETY: a valid model.
        let ptr = unsafe { (model.lib.make_data)(model.ptr) };
        if ptr.is_null() {
            return Err(MjError::Data { path: model.lib.path.clone() });
        }
        Ok(Data {
            lib: model.lib.clone(),
            ptr,
            model: model.ptr,
            nq: model.nq(),
            nv: model.nv(),
            nctrl: model.nu(),
            nbody: model.nbody(),
            nsite: model.nsite(),
            nsensordata: model.nsensordata(),
        })
    }

    /// An mjData sized for another model would be read and written out of bounds: one pointer
    /// comparison per call, in every build.
    pub(crate) fn check(&self, m: &Model) {
        assert!(std::ptr::eq(m.ptr, self.model), "mjData used with another mjModel");
    }
    fn array(&self, offset: usize, len: usize) -> &[f64] {
        if len == 0 {
            return &[];
        }
        // SAFETY: offset is that of an mjtNum pointer field of mjData to at least len elements.
        unsafe {
            let p = std::ptr::read(self.ptr.cast::<u8>().add(offset).cast::<*const f64>());
            std::slice::from_raw_parts(p, len)
        }
    }
    fn array_mut(&mut self, offset: usize, len: usize) -> &mut [f64] {
        if len == 0 {
            return &mut [];
        }
        // SAFETY: as `array`; exclusive through &mut self.
        unsafe {
            let p = std::ptr::read(self.ptr.cast::<u8>().add(offset).cast::<*mut f64>());
            std::slice::from_raw_parts_mut(p, len)
        }
    }

    pub fn time(&self) -> f64 {
        // SAFETY: time is an mjtNum of mjData.
        unsafe { std::ptr::read(self.ptr.cast::<u8>().add(f::time).cast::<f64>()) }
    }
    pub fn set_time(&mut self, t: f64) {
        // SAFETY: as `time`.
        unsafe { std::ptr::write(self.ptr.cast::<u8>().add(f::time).cast::<f64>(), t) }
    }
    pub fn qpos(&self) -> &[f64] {
        self.array(f::qpos, self.nq)
    }
    pub fn qpos_mut(&mut self) -> &mut [f64] {
        self.array_mut(f::qpos, self.nq)
    }
    pub fn qvel(&self) -> &[f64] {
        self.array(f::qvel, self.nv)
    }
    pub fn qvel_mut(&mut self) -> &mut [f64] {
        self.array_mut(f::qvel, self.nv)
    }
    pub fn ctrl_mut(&mut self) -> &mut [f64] {
        self.array_mut(f::ctrl, self.nctrl)
    }
    /// Applied Cartesian wrenches (nbody × 6: force, torque; world axes, at each body's COM).
    pub fn xfrc_applied_mut(&mut self) -> &mut [f64] {
        self.array_mut(f::xfrc_applied, 6 * self.nbody)
    }
    pub fn sensordata(&self) -> &[f64] {
        self.array(f::sensordata, self.nsensordata)
    }
    pub fn site_xpos(&self) -> &[f64] {
        self.array(f::site_xpos, 3 * self.nsite)
    }
    pub fn site_xmat(&self) -> &[f64] {
        self.array(f::site_xmat, 9 * self.nsite)
    }

    pub fn warnings(&self) -> Warnings {
        let number = |i: usize| {
            // SAFETY: warning[i] for i < mjNWARNING, an int at WARNING_NUMBER in each entry.
            unsafe {
                std::ptr::read(
                    self.ptr.cast::<u8>().add(f::warning + i * f::WARNING_STAT_SIZE + f::WARNING_NUMBER).cast::<i32>(),
                )
            }
        };
        Warnings {
            bad_qpos: number(abi::WARN_BADQPOS),
            bad_qvel: number(abi::WARN_BADQVEL),
            bad_qacc: number(abi::WARN_BADQACC),
            bad_ctrl: number(abi::WARN_BADCTRL),
        }
    }

    /// Zeroes MuJoCo's warning counters, so that the next divergence counts from zero (MuJoCo's own
    /// reset sets the counter of the warning that caused it to 1 and leaves it there).
    pub fn clear_warnings(&mut self) {
        // SAFETY: warning[mjNWARNING] of mjWarningStat (plain ints) inside mjData.
        unsafe { std::ptr::write_bytes(self.ptr.cast::<u8>().add(f::warning), 0, f::NWARNING * f::WARNING_STAT_SIZE) }
    }

    pub fn reset(&mut self, m: &Model) {
        self.check(m);
        // SAFETY: data made for m.
        unsafe { (self.lib.reset_data)(m.ptr, self.ptr) }
    }
    pub fn step(&mut self, m: &Model) {
        self.check(m);
        // SAFETY: data made for m.
        unsafe { (self.lib.step)(m.ptr, self.ptr) }
    }
    /// Position and velocity stages at the current state (`mj_step1`); with [`Data::step2`] after the
    /// controls are set this is `mj_step` (MuJoCo: exact for every integrator but RK4).
    pub fn step1(&mut self, m: &Model) {
        self.check(m);
        // SAFETY: data made for m.
        unsafe { (self.lib.step1)(m.ptr, self.ptr) }
    }
    pub fn step2(&mut self, m: &Model) {
        self.check(m);
        // SAFETY: data made for m.
        unsafe { (self.lib.step2)(m.ptr, self.ptr) }
    }
    pub fn forward(&mut self, m: &Model) {
        self.check(m);
        // SAFETY: data made for m.
        unsafe { (self.lib.forward)(m.ptr, self.ptr) }
    }

    /// Length of the full integration state (`mjSTATE_INTEGRATION`: time, qpos, qvel, act, history,
    /// warm start, controls, applied forces, mocap, user data, plugin state).
    pub fn state_size(&self, m: &Model) -> usize {
        self.check(m);
        // SAFETY: a valid model.
        unsafe { (self.lib.state_size)(m.ptr, abi::STATE_INTEGRATION) as usize }
    }
    /// Writes the full integration state into `out` (of length [`Data::state_size`]).
    pub fn get_state(&self, m: &Model, out: &mut [f64]) {
        assert_eq!(out.len(), self.state_size(m), "state buffer of the wrong length");
        // SAFETY: a buffer of mj_stateSize elements.
        unsafe { (self.lib.get_state)(m.ptr, self.ptr, out.as_mut_ptr(), abi::STATE_INTEGRATION) }
    }
    pub fn set_state(&mut self, m: &Model, state: &[f64]) {
        assert_eq!(state.len(), self.state_size(m), "state buffer of the wrong length");
        // SAFETY: a buffer of mj_stateSize elements.
        unsafe { (self.lib.set_state)(m.ptr, self.ptr, state.as_ptr(), abi::STATE_INTEGRATION) }
    }

    /// The 6-D velocity (angular, linear) of site `site` at its origin, in world axes.
    pub fn site_velocity(&self, m: &Model, site: usize) -> [f64; 6] {
        self.check(m);
        assert!(site < self.nsite, "site id {site} of {} sites", self.nsite);
        let mut res = [0.0; 6];
        // SAFETY: a site id of m, a 6-element buffer; flg_local = 0 (world orientation).
        unsafe { (self.lib.object_velocity)(m.ptr, self.ptr, abi::OBJ_SITE, site as i32, res.as_mut_ptr(), 0) };
        res
    }

    /// The unit quaternion (w, x, y, z) of a rotation matrix (row-major).
    pub fn mat_to_quat(&self, mat: &[f64]) -> [f64; 4] {
        assert_eq!(mat.len(), 9);
        let mut q = [0.0; 4];
        // SAFETY: 4- and 9-element buffers.
        unsafe { (self.lib.mat2quat)(q.as_mut_ptr(), mat.as_ptr()) };
        q
    }
}
