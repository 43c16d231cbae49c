//! The distance mesh of a two-arm rig (docs/methods.md §J.1): points `p_i` (robot points of both
//! arms, then object points, then environment points), one element per edge `e = (i, j)`, and
//!
//! ```text
//! d_e = ‖p_j − p_i‖,   a_e = (p_j − p_i)/d_e,   ∂d_e/∂θ = a_eᵀ (J_{p_j} − J_{p_i})   (row e of J_d)
//! ```
//!
//! θ ∈ R¹⁴ holds both arms' joints, arm 1 first; a robot point's Jacobian has the other arm's columns
//! zero; static points (bases, environment, an object that is not held) have zero Jacobians. While an
//! object is held, its points ride on the absolute frame of §E.1: `p_k = p_a + R_a r_k`,
//! `J_{p_k} = J_{a,p} − [R_a r_k]× J_{a,ω}` with `r_k` frozen at the grasp (§J.1). The arm kinematics
//! are the rig's (`robot::Arm::frames`, `jacobian_of_point`); the absolute/relative Jacobians those of
//! §E.2 (`bimanual_impedance::jacobians`). Buffers are sized at construction: [`Mesh::eval`] does
//! not allocate.

use super::error::MeshError;
use crate::bimanual_impedance::jacobians::{abs_rel_jacobian, arm_pose, Mat12x14, Mat6x7, PairGeometry};
use crate::math::quaternion::Quat;
use crate::numerics::Rng;
use crate::robot::{Frame, Frames, Rig};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use serde::{Deserialize, Serialize};

pub type Row14 = SVector<f64, 14>;
pub type Mat3x14 = SMatrix<f64, 3, 14>;

/// What a robot point is on its arm (§J.1's list).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    Base,
    /// A DH/joint frame origin distinct from the points before it.
    Origin,
    Flange,
    Tcp,
    /// The lateral point off the flange axis (`TCP + finger x₇`), so that joint 7 has a mesh gradient.
    Finger,
}

impl Role {
    /// Flange, TCP and finger: the points whose edges to objects §J.5 always keeps.
    pub fn is_hand(self) -> bool {
        matches!(self, Role::Flange | Role::Tcp | Role::Finger)
    }
}

/// Where a point is carried.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Attach {
    /// On arm `arm` (0 or 1), at `offset` in the frame of link `link` (0 = the arm's base frame).
    Robot { arm: usize, link: usize, offset: [f64; 3], role: Role },
    /// At `local` in the frame of object `object` (its pose is an input).
    Object { object: usize, local: [f64; 3] },
    /// Fixed in the world.
    Environment { p: [f64; 3] },
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Point {
    pub name: String,
    #[serde(flatten)]
    pub attach: Attach,
}

/// Where the TCP and the finger point sit (§J.1: TCP `o₇ + 0.12 z₇`, finger `TCP + 0.04 x₇`).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct HandPoints {
    pub tcp: f64,
    pub finger: f64,
}

impl Default for HandPoints {
    fn default() -> Self {
        Self { tcp: 0.12, finger: 0.04 }
    }
}

/// Two frame origins closer than this at every sampled configuration are the same point (WAM o₁ = o₂
/// = base, o₆ = o₅; LWR-4 o₄ = o₃).
const SAME_POINT: f64 = 1e-9;

/// The robot points of a rig (§J.1), arm 1 first: base, the distinct frame origins o₁..o_{N−1},
/// flange, TCP, finger. An origin is kept if it moves and differs from every kept point at the zero
/// posture or one of 8 random in-limit postures.
pub fn robot_points(rig: &Rig, hand: HandPoints) -> Vec<Point> {
    let mut out = Vec::new();
    for (k, arm) in rig.arms.iter().enumerate() {
        let prefix = &rig.prefixes[k];
        let mut rng = Rng::new(0x6d65_7368 + k as u64);
        let samples: Vec<Frames<7>> = (0..9)
            .map(|s| {
                let q: [f64; 7] = std::array::from_fn(|i| {
                    let l = &arm.links[i];
                    let (lo, hi) = (l.lower.max(-3.0), l.upper.min(3.0));
                    if s == 0 {
                        0.0f64.clamp(lo, hi)
                    } else {
                        lo + (hi - lo) * rng.uniform()
                    }
                });
                arm.frames(&q)
            })
            .collect();
        let mut kept: Vec<usize> = vec![0];
        out.push(Point {
            name: format!("{prefix}base"),
            attach: Attach::Robot { arm: k, link: 0, offset: [0.0; 3], role: Role::Base },
        });
        for link in 1..7 {
            // An origin on the first axis never moves (LWR-4 o₁): the base stands for it.
            let moves = samples.iter().any(|f| (f.frame(link).p - samples[0].frame(link).p).norm() > SAME_POINT);
            let distinct =
                kept.iter().all(|&o| samples.iter().any(|f| (f.frame(link).p - f.frame(o).p).norm() > SAME_POINT));
            if moves && distinct {
                kept.push(link);
                out.push(Point {
                    name: format!("{prefix}o{link}"),
                    attach: Attach::Robot { arm: k, link, offset: [0.0; 3], role: Role::Origin },
                });
            }
        }
        let t = &arm.tool;
        let at = |x: f64, z: f64| -> [f64; 3] { (t.p + t.r * Vector3::new(x, 0.0, z)).into() };
        for (name, offset, role) in [
            ("flange", at(0.0, 0.0), Role::Flange),
            ("tcp", at(0.0, hand.tcp), Role::Tcp),
            ("finger", at(hand.finger, hand.tcp), Role::Finger),
        ] {
            out.push(Point {
                name: format!("{prefix}{name}"),
                attach: Attach::Robot { arm: k, link: 7, offset, role },
            });
        }
    }
    out
}

/// Capsule axes of one arm for the clearance rows: consecutive robot points base → … → TCP.
fn segments(points: &[Point], arm: usize) -> Vec<[usize; 2]> {
    let chain: Vec<usize> = points
        .iter()
        .enumerate()
        .filter(|(_, p)| matches!(p.attach, Attach::Robot { arm: a, role, .. } if a == arm && role != Role::Finger))
        .map(|(i, _)| i)
        .collect();
    chain.windows(2).map(|w| [w[0], w[1]]).collect()
}

/// The mesh geometry of one rig and its per-step buffers.
#[derive(Clone, Debug)]
pub struct Mesh {
    pub points: Vec<Point>,
    /// Edges `[i, j]`, i < j.
    pub edges: Vec<[usize; 2]>,
    /// Arm 2's tool enters the §E.1 coordinates as `q₂ ⊗ offset` (away from θ = π, §E.1).
    pub offset: Quat,
    /// Per arm, the capsule axes (point index pairs).
    pub segments: [Vec<[usize; 2]>; 2],
    /// Per point, `r_k` of a held object point (absolute-frame coordinates).
    held: Vec<Option<Vector3<f64>>>,
    /// World positions and position Jacobians of the points.
    pub p: Vec<Vector3<f64>>,
    pub jp: Vec<Mat3x14>,
    /// Whether a point's Jacobian is non-zero now.
    pub moving: Vec<bool>,
    /// Per edge: length, direction, row of J_d, and whether an end moves.
    pub d: Vec<f64>,
    pub a: Vec<Vector3<f64>>,
    pub jd: Vec<Row14>,
    pub edge_moving: Vec<bool>,
    /// Per edge, which arms' columns of J_d can be non-zero (bit 0: arm 1, bit 1: arm 2).
    pub edge_arms: Vec<u8>,
    /// Per point, the same for its Jacobian.
    arms: Vec<u8>,
    /// Frames and tool Jacobians of both arms, the §E.1/§E.2 pair geometry and `[J_a; J_r]`.
    pub frames: [Option<Frames<7>>; 2],
    pub tool_jacobians: [Mat6x7; 2],
    pub pair: Option<PairGeometry>,
    pub abs_rel: Mat12x14,
}

impl Mesh {
    /// A mesh over `points` with `edges`; checks that the edges name existing points and that robot
    /// points name arms 0/1 and links 0..7.
    pub fn new(points: Vec<Point>, edges: Vec<[usize; 2]>, offset: Quat) -> Result<Self, MeshError> {
        for (i, p) in points.iter().enumerate() {
            let bad = |what: String| MeshError::Point { point: i, name: p.name.clone(), what };
            match &p.attach {
                Attach::Robot { arm, link, offset, .. } => {
                    if *arm > 1 || *link > 7 {
                        return Err(bad(format!("arm {arm}, link {link}: a rig has arms 0, 1 and links 0..7")));
                    }
                    if offset.iter().any(|v| !v.is_finite()) {
                        return Err(bad(format!("offset {offset:?} is not finite")));
                    }
                }
                Attach::Object { local, .. } if local.iter().any(|v| !v.is_finite()) => {
                    return Err(bad(format!("local position {local:?} is not finite")))
                }
                Attach::Environment { p } if p.iter().any(|v| !v.is_finite()) => {
                    return Err(bad(format!("position {p:?} is not finite")))
                }
                _ => {}
            }
        }
        for (e, &[i, j]) in edges.iter().enumerate() {
            for point in [i, j] {
                if point >= points.len() {
                    return Err(MeshError::EdgePoint { edge: e, point, points: points.len() });
                }
            }
        }
        let (n, m) = (points.len(), edges.len());
        let segments = [segments(&points, 0), segments(&points, 1)];
        Ok(Mesh {
            points,
            edges,
            offset: offset.normalized(),
            segments,
            held: vec![None; n],
            p: vec![Vector3::zeros(); n],
            jp: vec![Mat3x14::zeros(); n],
            moving: vec![false; n],
            d: vec![0.0; m],
            a: vec![Vector3::zeros(); m],
            jd: vec![Row14::zeros(); m],
            edge_moving: vec![false; m],
            edge_arms: vec![0; m],
            arms: vec![0; n],
            frames: [None, None],
            tool_jacobians: [Mat6x7::zeros(); 2],
            pair: None,
            abs_rel: Mat12x14::zeros(),
        })
    }

    /// All pairs i < j of `n` points.
    pub fn all_pairs(n: usize) -> Vec<[usize; 2]> {
        (0..n).flat_map(|i| (i + 1..n).map(move |j| [i, j])).collect()
    }

    /// Whether object `object` is attached to the hands.
    pub fn is_held(&self, object: usize) -> bool {
        self.points
            .iter()
            .zip(&self.held)
            .any(|(p, h)| h.is_some() && matches!(p.attach, Attach::Object { object: o, .. } if o == object))
    }

    /// Attaches object `object` to the absolute frame of the last [`Mesh::eval`]: `r_k = R_aᵀ(p_k − p_a)`
    /// with `p_k` at the object's current pose (§J.1).
    pub fn grasp(&mut self, object: usize, pose: &Frame) {
        let Some(g) = self.pair else { return };
        for (p, h) in self.points.iter().zip(self.held.iter_mut()) {
            if let Attach::Object { object: o, local } = p.attach {
                if o == object {
                    let world = pose.apply(&Vector3::from(local));
                    *h = Some(g.r_a.transpose() * (world - g.coords.p_a));
                }
            }
        }
    }

    pub fn release(&mut self, object: usize) {
        for (p, h) in self.points.iter().zip(self.held.iter_mut()) {
            if matches!(p.attach, Attach::Object { object: o, .. } if o == object) {
                *h = None;
            }
        }
    }

    /// Points, their Jacobians, every edge's `d`, `a`, `J_d` row at joints `q` and object poses
    /// `objects` (an object that is held follows the hands instead).
    pub fn eval(&mut self, rig: &Rig, q: &[f64; 14], objects: &[Frame]) {
        for k in 0..2 {
            let qk: [f64; 7] = std::array::from_fn(|i| q[7 * k + i]);
            let arm = &rig.arms[k];
            let f = arm.frames(&qk);
            let tool_p = f.links[6].apply(&arm.tool.p);
            self.tool_jacobians[k] = arm.jacobian_of_point(&f, 7, &tool_p);
            self.frames[k] = Some(f);
        }
        let tool = |k: usize| self.frames[k].as_ref().map(|f| f.links[6].compose(&rig.arms[k].tool));
        let (Some(t1), Some(mut t2)) = (tool(0), tool(1)) else { unreachable!("both arms' frames set above") };
        t2.r *= self.offset.rotation_matrix();
        let g = PairGeometry::new(&arm_pose(&t1), &arm_pose(&t2));
        self.abs_rel = abs_rel_jacobian(&g, &self.tool_jacobians[0], &self.tool_jacobians[1]);
        self.pair = Some(g);
        let (ja_p, ja_w) = (self.abs_rel.fixed_view::<3, 14>(0, 0), self.abs_rel.fixed_view::<3, 14>(3, 0));
        for i in 0..self.points.len() {
            let (p, jp, arms) = match &self.points[i].attach {
                Attach::Robot { arm, link, offset, .. } => {
                    let f = self.frames[*arm].as_ref().unwrap_or_else(|| unreachable!("set above"));
                    let p = f.frame(*link).apply(&Vector3::from(*offset));
                    let j = rig.arms[*arm].jacobian_of_point(f, *link, &p);
                    let mut jp = Mat3x14::zeros();
                    jp.fixed_view_mut::<3, 7>(0, 7 * arm).copy_from(&j.fixed_view::<3, 7>(0, 0));
                    (p, jp, if *link > 0 { 1u8 << arm } else { 0 })
                }
                Attach::Object { object, local } => match self.held[i] {
                    Some(r) => {
                        let rr = g.r_a * r;
                        let jp = ja_p - rr.cross_matrix() * ja_w;
                        (g.coords.p_a + rr, jp, 3)
                    }
                    None => (objects[*object].apply(&Vector3::from(*local)), Mat3x14::zeros(), 0),
                },
                Attach::Environment { p } => (Vector3::from(*p), Mat3x14::zeros(), 0),
            };
            self.p[i] = p;
            self.jp[i] = jp;
            self.moving[i] = arms != 0;
            self.arms[i] = arms;
        }
        for (e, &[i, j]) in self.edges.iter().enumerate() {
            let v = self.p[j] - self.p[i];
            let d = v.norm();
            // Coincident ends have no direction; §J.1 chooses points so that this does not happen.
            let a = if d > 0.0 { v / d } else { Vector3::zeros() };
            self.d[e] = d;
            self.a[e] = a;
            self.edge_moving[e] = self.moving[i] || self.moving[j];
            self.edge_arms[e] = self.arms[i] | self.arms[j];
            self.jd[e] = if self.edge_moving[e] { (self.jp[j] - self.jp[i]).transpose() * a } else { Row14::zeros() };
        }
    }

    /// Positions of the points only (learning), into `out` (one per point).
    pub fn positions(&self, rig: &Rig, q: &[f64; 14], objects: &[Frame], out: &mut [Vector3<f64>]) {
        let f: [Frames<7>; 2] = std::array::from_fn(|k| rig.arms[k].frames(&std::array::from_fn(|i| q[7 * k + i])));
        for (p, o) in self.points.iter().zip(out.iter_mut()) {
            *o = match &p.attach {
                Attach::Robot { arm, link, offset, .. } => f[*arm].frame(*link).apply(&Vector3::from(*offset)),
                Attach::Object { object, local } => objects[*object].apply(&Vector3::from(*local)),
                Attach::Environment { p } => Vector3::from(*p),
            };
        }
    }

    /// The relative-pose part of `[J_a; J_r]` (rows 6..12) and the §E.1 relative coordinates of the
    /// last [`Mesh::eval`] (for the §J.4 closure row).
    pub fn relative(&self) -> Option<(SMatrix<f64, 6, 14>, Vector3<f64>, Quat, Matrix3<f64>)> {
        let g = self.pair?;
        Some((self.abs_rel.fixed_view::<6, 14>(6, 0).into_owned(), g.coords.p_r, g.coords.q_r, g.r_h))
    }
}
