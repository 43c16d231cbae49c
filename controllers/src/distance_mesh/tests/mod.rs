//! Tests of distance-mesh imitation (docs/methods.md §J) on the two-WAM rig (robots/rig_wam2.json),
//! one file per problem class. Shared here: the rigs, the synthetic demonstrations of `synthetic.rs`
//! and one model learned from them.

mod gmr;
mod ik;
mod jacobian;
mod model;
mod reduce;

use super::learn::{learn, LearnDemo, LearnOptions, LearnReport};
use super::model::MeshModel;
pub(super) use super::synthetic::{absolute_frame, box_and_table, GRASP, OFFSET, Q_START};
use crate::robot::Rig;
use std::sync::OnceLock;

pub(super) fn demos(rig: &Rig, count: usize, samples: usize, seed: u64) -> Vec<LearnDemo> {
    super::synthetic::lift_demos(rig, count, samples, seed).unwrap()
}

pub(super) fn wam_rig() -> Rig {
    let robot = |name: &str| match name {
        "wam" => Ok(include_str!("../../../../robots/wam.json").to_string()),
        _ => Err(format!("no robot {name}")),
    };
    Rig::from_json(include_str!("../../../../robots/rig_wam2.json"), "rig_wam2", robot).unwrap()
}

pub(super) fn lwr_rig() -> Rig {
    let robot = |name: &str| match name {
        "lwr4" => Ok(include_str!("../../../../robots/lwr4.json").to_string()),
        _ => Err(format!("no robot {name}")),
    };
    Rig::from_json(include_str!("../../../../robots/rig_lwr2.json"), "rig_lwr2", robot).unwrap()
}

pub(super) fn options() -> LearnOptions {
    let mut o = LearnOptions { grid: 40, ..LearnOptions::default() };
    o.gmm.states = 6;
    o
}

/// One model learned from 4 demonstrations (shared by the tests; learning is the slow part).
pub(super) fn learned() -> &'static (MeshModel, LearnReport) {
    static MODEL: OnceLock<(MeshModel, LearnReport)> = OnceLock::new();
    MODEL.get_or_init(|| {
        let rig = wam_rig();
        learn(&rig, "rig_wam2", &box_and_table(), &demos(&rig, 4, 60, 7), &options(), vec!["test".into()]).unwrap()
    })
}
