//! Demonstrations → [`MeshModel`] (docs/methods.md §J.1, §J.2, §J.3, §J.5):
//!
//! 1. align the demonstrations in time (§B.1 DTW to the medoid, on both arms' joints and the object
//!    poses), resampled to `grid` samples; phase = t / T on [0, 1];
//! 2. the mesh of every aligned sample (robot points of the rig, object points at the recorded poses,
//!    environment points); edges whose length ranges below 1e-9 m over all demonstrations are constant
//!    and excluded (§J.1);
//! 3. one GMM per remaining edge over the pooled (phase, d) (§J.2);
//! 4. the §J.3 normaliser w_max on the grid, each edge's time-averaged weight;
//! 5. the object that moves in the demonstrations is the held one: held from the first sample where
//!    it has moved more than `move_threshold` from its start to the last sample where it is farther than
//!    that from its end (mean phases over the demonstrations);
//! 6. both §J.5 removal orders (springs on 21 sampled times with the medoid's directions).

use super::error::MeshError;
use super::gmm::{self, Element, GmmOptions};
use super::gmr::regress;
use super::mesh::{robot_points, Attach, HandPoints, Mesh};
use super::model::{EdgeModel, Grasp, MeshModel, ObjectsFile, ReductionDefault, FORMAT};
use super::reduce::{spring_removal_order, weight_removal_order, Springs};
use super::weights::{inverse_variance, scale, D0};
use crate::dmp::align::{align_to_medoid, AlignOptions, Demo};
use crate::math::quaternion::Quat;
use crate::robot::{Frame, Rig};
use nalgebra::Vector3;

/// One demonstration: time stamps, both arms' joints (arm 1 first) and every object's world pose per
/// sample.
#[derive(Clone, Debug, PartialEq)]
pub struct LearnDemo {
    pub t: Vec<f64>,
    pub q: Vec<[f64; 14]>,
    pub objects: Vec<Vec<Frame>>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct LearnOptions {
    pub gmm: GmmOptions,
    pub d0: f64,
    pub hand: HandPoints,
    /// Arm 2's tool offset in the §E.1 coordinates (w, x, y, z); default 180° about flange x (§E.1).
    pub offset: [f64; 4],
    /// Samples of the aligned grid.
    pub grid: usize,
    /// Times sampled by the spring criterion (§J.5: 21).
    pub spring_times: usize,
    /// [m] an object has moved (grasp detection).
    pub move_threshold: f64,
    pub reduction: Option<ReductionDefault>,
}

impl Default for LearnOptions {
    fn default() -> Self {
        Self {
            gmm: GmmOptions::default(),
            d0: D0,
            hand: HandPoints::default(),
            offset: [0.0, 1.0, 0.0, 0.0],
            grid: 100,
            spring_times: 21,
            move_threshold: 1e-3,
            reduction: None,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct LearnReport {
    pub medoid: usize,
    pub points: usize,
    pub edges: usize,
    pub constant_edges: usize,
    /// EM fits whose log-likelihood decreased at some iteration, and the most iterations any fit took.
    pub non_monotone: usize,
    pub max_iterations: usize,
}

/// The minimum number of demonstrations (an across-demonstration variance needs two).
pub const MIN_DEMOS: usize = 2;

/// An edge shorter-ranged than this over all demonstrations has a constant length (§J.1).
pub const CONSTANT_RANGE: f64 = 1e-9;

fn check_demo(k: usize, d: &LearnDemo, objects: usize, states: usize) -> Result<(), MeshError> {
    let bad = |what: String| MeshError::Demo { demo: k, what };
    if d.q.len() != d.t.len() || d.objects.len() != d.t.len() {
        return Err(bad(format!(
            "{} time stamps, {} joint rows, {} object-pose rows",
            d.t.len(),
            d.q.len(),
            d.objects.len()
        )));
    }
    if d.t.len() < states.max(2) {
        return Err(MeshError::DemoTooShort { demo: k, found: d.t.len(), needed: states.max(2) });
    }
    if let Some(row) = d.objects.iter().find(|o| o.len() != objects) {
        return Err(MeshError::ObjectCount { demo: k, found: row.len(), expected: objects });
    }
    for (s, q) in d.q.iter().enumerate() {
        if let Some(j) = q.iter().position(|v| !v.is_finite()) {
            return Err(bad(format!("sample {s}: joint {} = {} is not finite", j + 1, q[j])));
        }
    }
    Ok(())
}

fn pose_values(f: &Frame) -> [f64; 7] {
    let q = Quat::from_rotation_matrix(&f.r);
    [f.p.x, f.p.y, f.p.z, q.w, q.x, q.y, q.z]
}

fn pose_from(v: &[f64]) -> Frame {
    let q = Quat::new(v[3], v[4], v[5], v[6]).normalized();
    Frame { r: q.rotation_matrix(), p: Vector3::new(v[0], v[1], v[2]) }
}

/// Learns the mesh model (module docs). `rig_name` is stored for the controller's check.
pub fn learn(
    rig: &Rig,
    rig_name: &str,
    objects: &ObjectsFile,
    demos: &[LearnDemo],
    o: &LearnOptions,
    provenance: Vec<String>,
) -> Result<(MeshModel, LearnReport), MeshError> {
    if demos.len() < MIN_DEMOS {
        return Err(MeshError::TooFewDemos { count: demos.len(), needed: MIN_DEMOS });
    }
    let n_obj = objects.objects.len();
    for (k, d) in demos.iter().enumerate() {
        check_demo(k, d, n_obj, o.gmm.states)?;
    }
    if !(o.gmm.sigma_floor > 0.0 && o.gmm.sigma_floor.is_finite()) {
        return Err(MeshError::Param { name: "sigma_floor", value: o.gmm.sigma_floor, rule: "> 0" });
    }
    if !(o.d0 > 0.0 && o.d0.is_finite()) {
        return Err(MeshError::Param { name: "d0", value: o.d0, rule: "> 0" });
    }
    // A grid with fewer samples than states leaves the GMM degenerate: `gmm::fit` says so, per edge.
    if o.grid < 2 {
        return Err(MeshError::Param { name: "grid", value: o.grid as f64, rule: "≥ 2" });
    }
    // 1. Alignment on joints and object poses (§B.1).
    let series: Vec<Demo> = demos
        .iter()
        .map(|d| {
            let mut y = vec![Vec::with_capacity(d.t.len()); 14 + 7 * n_obj];
            for (q, objs) in d.q.iter().zip(&d.objects) {
                for i in 0..14 {
                    y[i].push(q[i]);
                }
                for (b, f) in objs.iter().enumerate() {
                    for (i, v) in pose_values(f).into_iter().enumerate() {
                        y[14 + 7 * b + i].push(v);
                    }
                }
            }
            Demo { t: d.t.clone(), y }
        })
        .collect();
    let al = align_to_medoid(&series, &AlignOptions { len: Some(o.grid), ..AlignOptions::default() })
        .map_err(|e| MeshError::Alignment { what: e.to_string() })?;
    let duration = al.duration();
    let phase: Vec<f64> = al.t.iter().map(|t| t / duration).collect();
    let l = phase.len();
    // 2. Mesh of every aligned sample.
    let mut points = robot_points(rig, o.hand);
    points.extend(objects.points());
    let n = points.len();
    let mesh = Mesh::new(points.clone(), Vec::new(), Quat::IDENTITY)?;
    let pairs = Mesh::all_pairs(n);
    let p_count = demos.len();
    // pos[demo][sample][point]
    let mut pos = vec![vec![vec![Vector3::zeros(); n]; l]; p_count];
    let mut obj_pos = vec![vec![vec![Vector3::zeros(); n_obj]; l]; p_count];
    for (k, y) in al.y.iter().enumerate() {
        for j in 0..l {
            let q: [f64; 14] = std::array::from_fn(|i| y[i][j]);
            let frames: Vec<Frame> =
                (0..n_obj).map(|b| pose_from(&(0..7).map(|i| y[14 + 7 * b + i][j]).collect::<Vec<_>>())).collect();
            mesh.positions(rig, &q, &frames, &mut pos[k][j]);
            for (b, f) in frames.iter().enumerate() {
                obj_pos[k][j][b] = f.p;
            }
        }
    }
    let dist = |e: &[usize; 2], k: usize, j: usize| (pos[k][j][e[1]] - pos[k][j][e[0]]).norm();
    let mut kept_pairs = Vec::new();
    for e in &pairs {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..p_count {
            for j in 0..l {
                let d = dist(e, k, j);
                lo = lo.min(d);
                hi = hi.max(d);
            }
        }
        if hi - lo >= CONSTANT_RANGE {
            kept_pairs.push(*e);
        }
    }
    if kept_pairs.is_empty() {
        return Err(MeshError::NoEdges);
    }
    let constant_edges = pairs.len() - kept_pairs.len();
    // 3. GMM per edge; 4. weights on the grid.
    let floor = o.gmm.sigma_floor;
    let t_all: Vec<f64> = (0..p_count).flat_map(|_| phase.iter().copied()).collect();
    let mut edges = Vec::with_capacity(kept_pairs.len());
    let (mut non_monotone, mut max_iterations) = (0, 0);
    let mut raw = Vec::with_capacity(kept_pairs.len());
    for (ei, e) in kept_pairs.iter().enumerate() {
        let d_all: Vec<f64> =
            (0..p_count).flat_map(|k| (0..l).map(move |j| (k, j))).map(|(k, j)| dist(e, k, j)).collect();
        let name = format!("{}–{}", points[e[0]].name, points[e[1]].name);
        let (states, rep) = gmm::fit(&t_all, &d_all, &o.gmm, Element { edge: ei, points: &name })?;
        non_monotone += usize::from(!rep.monotone);
        max_iterations = max_iterations.max(rep.iterations);
        let reg: Vec<_> = phase.iter().map(|&s| regress(&states, s)).collect();
        raw.push(reg.iter().map(|r| (inverse_variance(r.var, floor), r.mean)).collect::<Vec<_>>());
        let hand_object = |a: usize, b: usize| {
            matches!(points[a].attach, Attach::Robot { role, .. } if role.is_hand())
                && matches!(points[b].attach, Attach::Object { .. })
        };
        let protected = hand_object(e[0], e[1]) || hand_object(e[1], e[0]);
        edges.push(EdgeModel { points: *e, states, mean_weight: 0.0, protected });
    }
    let weight_scale = raw.iter().flatten().map(|r| r.0).fold(0.0, f64::max);
    for (edge, r) in edges.iter_mut().zip(&raw) {
        edge.mean_weight = r.iter().map(|v| v.0 / weight_scale).sum::<f64>() / l as f64;
    }
    // 5. Grasp from the object that moves.
    let thr = o.move_threshold;
    let mut grasp = None;
    for b in 0..n_obj {
        let (mut starts, mut ends) = (Vec::new(), Vec::new());
        for k in 0..p_count {
            let track = |j: usize| obj_pos[k][j][b];
            let start = (0..l).find(|&j| (track(j) - track(0)).norm() > thr);
            let end = (0..l).rev().find(|&j| (track(j) - track(l - 1)).norm() > thr);
            if let (Some(s), Some(e)) = (start, end) {
                starts.push(phase[s]);
                ends.push(phase[e]);
            }
        }
        if starts.is_empty() {
            continue;
        }
        if let Some(Grasp { object, .. }) = grasp {
            return Err(MeshError::Object {
                object: objects.objects[b].name.clone(),
                what: format!(
                    "moves in the demonstrations, as does '{}'; one held object is supported",
                    objects.objects[object].name
                ),
            });
        }
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        grasp = Some(Grasp { object: b, start: mean(&starts), end: mean(&ends).max(mean(&starts)) });
    }
    // 6. Removal orders.
    let protected: Vec<bool> = edges.iter().map(|e| e.protected).collect();
    let mean_weight: Vec<f64> = edges.iter().map(|e| e.mean_weight).collect();
    let weight_removal = weight_removal_order(&mean_weight, &protected);
    let samples: Vec<usize> = (0..o.spring_times.max(1))
        .map(|i| ((i as f64 / (o.spring_times.max(2) - 1) as f64) * (l - 1) as f64).round() as usize)
        .collect();
    let stiffness: Vec<Vec<f64>> = raw
        .iter()
        .map(|r| samples.iter().map(|&j| r[j].0 / weight_scale / scale(r[j].1, o.d0).powi(2)).collect())
        .collect();
    let direction: Vec<Vec<Vector3<f64>>> = kept_pairs
        .iter()
        .map(|e| {
            samples
                .iter()
                .map(|&j| {
                    let v = pos[al.medoid][j][e[1]] - pos[al.medoid][j][e[0]];
                    v / v.norm().max(f64::MIN_POSITIVE)
                })
                .collect()
        })
        .collect();
    let counted: Vec<bool> =
        points.iter().map(|p| matches!(p.attach, Attach::Robot { link, .. } if link > 0)).collect();
    let spring_removal = spring_removal_order(&Springs {
        edges: &kept_pairs,
        stiffness: &stiffness,
        direction: &direction,
        counted: &counted,
        protected: &protected,
    });
    let report =
        LearnReport { medoid: al.medoid, points: n, edges: edges.len(), constant_edges, non_monotone, max_iterations };
    let model = MeshModel {
        format: FORMAT.into(),
        rig: rig_name.into(),
        duration,
        states: o.gmm.states,
        sigma_floor: floor,
        d0: o.d0,
        weight_scale,
        offset: o.offset,
        hand: o.hand,
        objects: objects.objects.iter().map(|b| b.name.clone()).collect(),
        points,
        edges,
        constant_edges,
        grasp,
        weight_removal,
        spring_removal,
        reduction: o.reduction,
        provenance,
    };
    model.check()?;
    Ok((model, report))
}
