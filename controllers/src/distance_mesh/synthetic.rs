//! Synthetic bimanual lift-and-place demonstrations on a two-WAM rig (docs/methods.md §J.6's plan):
//! task-space hand paths (each hand approaches, both lift the box together with a constant relative
//! pose, each backs off), turned into joints by the WAM analytic IK (§I.2); the box rests, rides on
//! the §E.1 absolute frame while held (exactly as the controller attaches it, §J.1), and rests again.
//! Used by the tests, the no-allocation test and the benchmark; the validation generator builds on it.

use super::error::MeshError;
use super::learn::LearnDemo;
use super::model::ObjectsFile;
use crate::bimanual_impedance::jacobians::{arm_pose, PairGeometry};
use crate::math::quaternion::Quat;
use crate::numerics::Rng;
use crate::robot::wam_ik::WamIk;
use crate::robot::{Frame, Rig};
use nalgebra::Vector3;

/// A 0.3 × 0.2 × 0.2 m box (8 corners) and a table top (4 corners at z = 0), §J.1's object points.
pub fn box_and_table() -> ObjectsFile {
    let corners = (0..8).map(|i| [0.15 * sign(i, 0), 0.1 * sign(i, 1), 0.1 * sign(i, 2)]).collect::<Vec<_>>();
    let text = format!(
        r#"{{"schema": "skillfmu-mesh-objects/1",
            "objects": [{{"name": "box", "points": {corners:?}}}],
            "environment": [{{"name": "table", "points": [[0.3, 0.6, 0.0], [0.9, 0.6, 0.0], [0.9, -0.6, 0.0], [0.3, -0.6, 0.0]]}}]}}"#
    );
    ObjectsFile::from_json(&text, "synthetic objects").unwrap_or_else(|e| unreachable!("a fixed, valid file: {e}"))
}

fn sign(i: usize, bit: usize) -> f64 {
    if (i >> bit) & 1 == 1 {
        1.0
    } else {
        -1.0
    }
}

/// Both hands in front of the rig, elbows bent, arms mirrored (inside every WAM limit).
pub const Q_START: [f64; 14] = [0.3, 0.8, 0.0, 1.6, 0.0, 0.5, 0.0, -0.3, 0.8, 0.0, 1.6, 0.0, 0.5, 0.0];
pub const OFFSET: Quat = Quat::new(0.0, 1.0, 0.0, 0.0);
/// Grasp and release phases of the synthetic demonstrations.
pub const GRASP: (f64, f64) = (0.35, 0.75);

/// The §E.1 absolute frame of the rig at q (arm 2's tool with [`OFFSET`]).
pub fn absolute_frame(rig: &Rig, q: &[f64; 14]) -> Frame {
    let [t1, mut t2] = rig.tool_poses(q);
    t2.r *= OFFSET.rotation_matrix();
    let g = PairGeometry::new(&arm_pose(&t1), &arm_pose(&t2));
    Frame { r: g.r_a, p: g.coords.p_a }
}

fn ramp(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * x * (10.0 - 15.0 * x + 6.0 * x * x)
}

/// One demonstration's task-space shape: each hand's approach offset, the common lift of the held
/// box, and the duration.
#[derive(Clone, Copy, Debug)]
pub struct DemoShape {
    pub approach: [Vector3<f64>; 2],
    pub lift: Vector3<f64>,
    pub duration: f64,
}

/// World translations of both tools from their pose at [`Q_START`] at phase s: each hand approaches
/// (to [`GRASP`].0), both translate by the same lift while the box is held (so the hands' relative
/// pose is constant, as a rigid grasp requires), then each hand backs off by half its approach.
fn hand_offsets(k: &DemoShape, s: f64) -> [Vector3<f64>; 2] {
    let lift = k.lift * ramp((s - GRASP.0) / (GRASP.1 - GRASP.0));
    std::array::from_fn(|i| {
        k.approach[i] * ramp(s / GRASP.0) + lift - k.approach[i] * 0.5 * ramp((s - GRASP.1) / (1.0 - GRASP.1))
    })
}

/// `count` demonstrations of `samples` samples, joints from the WAM analytic IK (§I.2) along
/// [`hand_offsets`]; the box rests at the grasp pose, rides on the absolute frame from [`GRASP`].0 to
/// .1, then rests where it was released.
pub fn lift_demos(rig: &Rig, count: usize, samples: usize, seed: u64) -> Result<Vec<LearnDemo>, MeshError> {
    let mut rng = Rng::new(seed);
    let ik =
        |a: usize| WamIk::new(&rig.arms[a]).map_err(|e| MeshError::Synthetic { what: format!("arm {}: {e}", a + 1) });
    let iks = [ik(0)?, ik(1)?];
    let start = rig.tool_poses(&Q_START);
    let mut v = |scale: f64| Vector3::new(rng.symmetric(), rng.symmetric(), rng.symmetric()) * scale;
    (0..count)
        .map(|_| {
            // Where the box is differs by up to ±6 cm between demonstrations (both hands go there), each
            // hand's grasp by ±1 cm: the hand–box distances vary less than the hand–table ones.
            let place = v(0.06);
            let shape = DemoShape {
                approach: [
                    Vector3::new(0.05, -0.08, -0.05) + place + v(0.01),
                    Vector3::new(0.05, 0.08, -0.05) + place + v(0.01),
                ],
                lift: Vector3::new(0.0, 0.1, 0.15) + v(0.03),
                duration: 2.0 + 0.2 * v(1.0).x,
            };
            let mut q = Q_START;
            let mut d = LearnDemo { t: Vec::new(), q: Vec::new(), objects: Vec::new() };
            let joints = |s: f64, q: &mut [f64; 14]| -> Result<[f64; 14], MeshError> {
                let off = hand_offsets(&shape, s);
                for a in 0..2 {
                    let target = Frame { r: start[a].r, p: start[a].p + off[a] };
                    let prev: [f64; 7] = std::array::from_fn(|i| q[7 * a + i]);
                    let sol = iks[a].solve(&target, &prev).map_err(|e| MeshError::Synthetic {
                        what: format!("arm {} at phase {s:.3}: hand target out of reach ({e:?})", a + 1),
                    })?;
                    q[7 * a..7 * a + 7].copy_from_slice(&sol);
                }
                Ok(*q)
            };
            let (mut qg, mut qr) = (Q_START, Q_START);
            for s in [GRASP.0, GRASP.1] {
                let mut qq = Q_START;
                for i in 0..=50 {
                    joints(s * i as f64 / 50.0, &mut qq)?;
                }
                if s == GRASP.0 {
                    qg = qq;
                } else {
                    qr = qq;
                }
            }
            let (grasp, release) = (absolute_frame(rig, &qg), absolute_frame(rig, &qr));
            for i in 0..samples {
                let s = i as f64 / (samples - 1) as f64;
                d.t.push(s * shape.duration);
                d.q.push(joints(s, &mut q)?);
                d.objects.push(vec![if s < GRASP.0 {
                    grasp
                } else if s < GRASP.1 {
                    absolute_frame(rig, &q)
                } else {
                    release
                }]);
            }
            Ok(d)
        })
        .collect()
}
