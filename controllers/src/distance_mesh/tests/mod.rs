//! Tests of distance-mesh imitation (docs/methods.md §J) on the two-WAM rig (robots/rig_wam2.json),
//! one file per problem class. Shared here: the rig, a box with a table, and synthetic bimanual
//! demonstrations that are kinematically consistent (the box rides on the §E.1 absolute frame while
//! held, exactly as the controller attaches it).

mod gmr;
mod ik;
mod jacobian;
mod model;
mod reduce;

use super::learn::{learn, LearnDemo, LearnOptions, LearnReport};
use super::model::{MeshModel, ObjectsFile};
use crate::bimanual_impedance::jacobians::{arm_pose, PairGeometry};
use crate::math::quaternion::Quat;
use crate::numerics::Rng;
use crate::robot::{Frame, Rig};
use std::sync::OnceLock;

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

/// A 0.3 × 0.2 × 0.2 m box (8 corners) and a table top (4 corners at z = 0), §J.1's object points.
pub(super) fn box_and_table() -> ObjectsFile {
    let corners =
        (0..8).map(|i| [0.15 * sign(i, 0), 0.1 * sign(i, 1), 0.1 * sign(i, 2)]).collect::<Vec<_>>();
    let text = format!(
        r#"{{"schema": "skillfmu-mesh-objects/1",
            "objects": [{{"name": "box", "points": {corners:?}}}],
            "environment": [{{"name": "table", "points": [[0.3, 0.6, 0.0], [0.9, 0.6, 0.0], [0.9, -0.6, 0.0], [0.3, -0.6, 0.0]]}}]}}"#
    );
    ObjectsFile::from_json(&text, "test objects").unwrap()
}

fn sign(i: usize, bit: usize) -> f64 {
    if (i >> bit) & 1 == 1 {
        1.0
    } else {
        -1.0
    }
}

/// Both hands in front of the rig, elbows bent, arms mirrored (inside every WAM limit).
pub(super) const Q_START: [f64; 14] = [0.3, 0.8, 0.0, 1.6, 0.0, 0.5, 0.0, -0.3, 0.8, 0.0, 1.6, 0.0, 0.5, 0.0];
const DIRECTION: [f64; 7] = [0.2, -0.3, 0.1, -0.4, 0.2, 0.3, 0.1];
pub(super) const OFFSET: Quat = Quat::new(0.0, 1.0, 0.0, 0.0);
/// Grasp and release phases of the synthetic demonstrations.
pub(super) const GRASP: (f64, f64) = (0.35, 0.75);

/// The §E.1 absolute frame of the rig at q (arm 2's tool with [`OFFSET`]).
pub(super) fn absolute_frame(rig: &Rig, q: &[f64; 14]) -> Frame {
    let [t1, mut t2] = rig.tool_poses(q);
    t2.r *= OFFSET.rotation_matrix();
    let g = PairGeometry::new(&arm_pose(&t1), &arm_pose(&t2));
    Frame { r: g.r_a, p: g.coords.p_a }
}

/// Joints of demonstration `k` at phase s: a smooth reach whose amplitude and a superposed wave vary by demo.
pub(super) fn demo_q(k: &DemoShape, s: f64) -> [f64; 14] {
    let ramp = 0.5 * (1.0 - (std::f64::consts::PI * s).cos());
    std::array::from_fn(|i| {
        let (j, arm_sign) = (i % 7, if i < 7 { 1.0 } else { -1.0 });
        let mirrored = if matches!(j, 0 | 2 | 4 | 6) { arm_sign } else { 1.0 };
        Q_START[i] + mirrored * (k.amplitude * DIRECTION[j] * ramp + k.wave * (std::f64::consts::TAU * s + j as f64).sin())
    })
}

#[derive(Clone, Copy, Debug)]
pub(super) struct DemoShape {
    pub amplitude: f64,
    pub wave: f64,
    pub duration: f64,
}

/// `count` demonstrations of `samples` samples: the box rests at the grasp pose, rides on the absolute
/// frame from [`GRASP`].0 to .1, then rests where it was released.
pub(super) fn demos(rig: &Rig, count: usize, samples: usize, seed: u64) -> Vec<LearnDemo> {
    let mut rng = Rng::new(seed);
    (0..count)
        .map(|_| {
            let shape =
                DemoShape { amplitude: 1.0 + 0.2 * rng.symmetric(), wave: 0.03 * rng.symmetric(), duration: 2.0 + 0.2 * rng.symmetric() };
            let at = |s: f64| absolute_frame(rig, &demo_q(&shape, s));
            let (grasp, release) = (at(GRASP.0), at(GRASP.1));
            let mut d = LearnDemo { t: Vec::new(), q: Vec::new(), objects: Vec::new() };
            for i in 0..samples {
                let s = i as f64 / (samples - 1) as f64;
                d.t.push(s * shape.duration);
                d.q.push(demo_q(&shape, s));
                d.objects.push(vec![if s < GRASP.0 {
                    grasp
                } else if s < GRASP.1 {
                    at(s)
                } else {
                    release
                }]);
            }
            d
        })
        .collect()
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
