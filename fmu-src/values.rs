//! The value storage of one instance: one vector per FMI type, indexed by the slots that build.rs
//! generates (`tables::<model>::Q[i]` …). Sized once at instantiation; never resized afterwards.

use crate::model_info::{ModelInfo, Start, VarType};
use std::ffi::CString;

#[derive(Clone, Debug, PartialEq)]
pub struct Values {
    pub real: Vec<f64>,
    pub integer: Vec<i32>,
    pub boolean: Vec<bool>,
    pub string: Vec<CString>,
}

impl Values {
    /// Storage with every variable at its start value (0 / false / "" where it has none).
    pub fn from_start(info: &ModelInfo) -> Self {
        let mut v = Values {
            real: vec![0.0; info.counts[0]],
            integer: vec![0; info.counts[1]],
            boolean: vec![false; info.counts[2]],
            string: vec![CString::default(); info.counts[3]],
        };
        v.reset_to_start(info);
        v
    }

    pub fn reset_to_start(&mut self, info: &ModelInfo) {
        for var in info.variables {
            match (var.ty, var.start) {
                (VarType::Real, Start::Real(x)) => self.real[var.slot] = x,
                (VarType::Real, _) => self.real[var.slot] = 0.0,
                (VarType::Integer, Start::Integer(x)) => self.integer[var.slot] = x,
                (VarType::Integer, _) => self.integer[var.slot] = 0,
                (VarType::Boolean, Start::Boolean(x)) => self.boolean[var.slot] = x,
                (VarType::Boolean, _) => self.boolean[var.slot] = false,
                (VarType::String, Start::String(s)) => {
                    // Start strings come from XML attributes and cannot hold NUL.
                    self.string[var.slot] = CString::new(s).unwrap_or_default()
                }
                (VarType::String, _) => self.string[var.slot] = CString::default(),
            }
        }
    }

    /// Copies `N` Real slots into an array (adapters read their inputs this way).
    pub fn reals<const N: usize>(&self, slots: &[usize; N]) -> [f64; N] {
        std::array::from_fn(|i| self.real[slots[i]])
    }

    pub fn set_reals<const N: usize>(&mut self, slots: &[usize; N], x: &[f64; N]) {
        for i in 0..N {
            self.real[slots[i]] = x[i];
        }
    }
}
