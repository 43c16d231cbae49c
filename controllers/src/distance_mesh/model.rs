//! The learned distance mesh as a JSON file (format `skillfmu-distance-mesh/1`, docs/methods.md §J),
//! and the objects file that names the object and environment points (`skillfmu-mesh-objects/1`).
//! Both are checked on load; every refusal names the element and its value.

use super::error::MeshError;
use super::gmm::State;
use super::mesh::{Attach, HandPoints, Point};
use serde::{Deserialize, Serialize};

pub const FORMAT: &str = "skillfmu-distance-mesh/1";
pub const OBJECTS_SCHEMA: &str = "skillfmu-mesh-objects/1";

/// A named set of points, in the object's frame (objects) or in the world (environment).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PointSet {
    pub name: String,
    pub points: Vec<[f64; 3]>,
}

/// Objects (their poses are demonstration columns and controller inputs) and environment points.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ObjectsFile {
    pub schema: String,
    pub objects: Vec<PointSet>,
    #[serde(default)]
    pub environment: Vec<PointSet>,
}

impl ObjectsFile {
    pub fn from_json(text: &str, origin: &str) -> Result<Self, MeshError> {
        let f: ObjectsFile = serde_json::from_str(text)
            .map_err(|e| MeshError::File { origin: origin.into(), message: e.to_string() })?;
        if f.schema != OBJECTS_SCHEMA {
            return Err(MeshError::File {
                origin: origin.into(),
                message: format!("schema '{}', expected '{OBJECTS_SCHEMA}'", f.schema),
            });
        }
        for set in f.objects.iter().chain(&f.environment) {
            if set.points.is_empty() {
                return Err(MeshError::Object { object: set.name.clone(), what: "has no points".into() });
            }
            if let Some(p) = set.points.iter().find(|p| p.iter().any(|v| !v.is_finite())) {
                return Err(MeshError::Object { object: set.name.clone(), what: format!("point {p:?} is not finite") });
            }
        }
        for (i, o) in f.objects.iter().enumerate() {
            if f.objects[..i].iter().chain(&f.environment).any(|p| p.name == o.name) {
                return Err(MeshError::Object { object: o.name.clone(), what: "name used twice".into() });
            }
        }
        Ok(f)
    }

    /// Object points, then environment points (§J.1 order).
    pub fn points(&self) -> Vec<Point> {
        let mut out = Vec::new();
        for (k, o) in self.objects.iter().enumerate() {
            for (i, p) in o.points.iter().enumerate() {
                out.push(Point { name: format!("{}.{i}", o.name), attach: Attach::Object { object: k, local: *p } });
            }
        }
        for e in &self.environment {
            for (i, p) in e.points.iter().enumerate() {
                out.push(Point { name: format!("{}.{i}", e.name), attach: Attach::Environment { p: *p } });
            }
        }
        out
    }
}

/// The §J.5 criterion.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Reduction {
    /// (a) largest time-averaged weights.
    Weight,
    /// (b) spring energy.
    Spring,
}

/// The object held between `start` and `end` (phases in [0, 1]): from the demonstrations, where it moves.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct Grasp {
    pub object: usize,
    pub start: f64,
    pub end: f64,
}

/// One element: its two points and its GMM states (§J.2).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct EdgeModel {
    pub points: [usize; 2],
    pub states: Vec<State>,
    /// Time average of the normalised weight on the demonstrated grid (§J.5 (a)).
    pub mean_weight: f64,
    /// Hand–object edge (kept by every reduction, §J.5).
    pub protected: bool,
}

/// The default reduction of the file (a controller may choose another fraction).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct ReductionDefault {
    pub criterion: Reduction,
    pub fraction: f64,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct MeshModel {
    pub format: String,
    /// The rig's name (the controller refuses another rig).
    pub rig: String,
    /// Duration of the aligned demonstrations [s]: phase = t / duration.
    pub duration: f64,
    /// Number of GMM states per element (a reported parameter, §J.2).
    pub states: usize,
    /// σ_f [m] (§J.2 floor, §J.3 weight floor).
    pub sigma_floor: f64,
    /// D₀ [m] (§J.3).
    pub d0: f64,
    /// w_max: the largest `1/max(σ̂², σ_f²)` over elements and the grid (§J.3 normaliser) [1/m²].
    pub weight_scale: f64,
    /// Arm 2's tool offset in the §E.1 coordinates (w, x, y, z).
    pub offset: [f64; 4],
    pub hand: HandPoints,
    /// Object names, in input order.
    pub objects: Vec<String>,
    pub points: Vec<Point>,
    /// The non-constant edges (§J.1).
    pub edges: Vec<EdgeModel>,
    /// Edges excluded as constant-length over all demonstrations (§J.1).
    pub constant_edges: usize,
    pub grasp: Option<Grasp>,
    /// §J.5 removal orders of the unprotected edges (first removed first).
    pub weight_removal: Vec<usize>,
    pub spring_removal: Vec<usize>,
    pub reduction: Option<ReductionDefault>,
    pub provenance: Vec<String>,
}

fn positive(name: &'static str, value: f64) -> Result<(), MeshError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(MeshError::Param { name, value, rule: "> 0" })
    }
}

impl MeshModel {
    pub fn from_json(text: &str, origin: &str) -> Result<Self, MeshError> {
        let m: MeshModel = serde_json::from_str(text)
            .map_err(|e| MeshError::File { origin: origin.into(), message: e.to_string() })?;
        m.check().map_err(|e| MeshError::File { origin: origin.into(), message: e.to_string() })?;
        Ok(m)
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| unreachable!("plain data serialises: {e}"))
    }

    pub fn check(&self) -> Result<(), MeshError> {
        let file = |message: String| MeshError::File { origin: "model".into(), message };
        if self.format != FORMAT {
            return Err(file(format!("format '{}', expected '{FORMAT}'", self.format)));
        }
        positive("duration", self.duration)?;
        positive("sigma_floor", self.sigma_floor)?;
        positive("d0", self.d0)?;
        positive("weight_scale", self.weight_scale)?;
        if self.edges.is_empty() {
            return Err(MeshError::NoEdges);
        }
        let n = self.points.len();
        for (e, edge) in self.edges.iter().enumerate() {
            for &point in &edge.points {
                if point >= n {
                    return Err(MeshError::EdgePoint { edge: e, point, points: n });
                }
            }
            if edge.states.is_empty() {
                return Err(file(format!("edge {e} has no GMM states")));
            }
            for (s, st) in edge.states.iter().enumerate() {
                let det = st.s_tt * st.s_dd - st.s_td * st.s_td;
                let ok = [st.weight, st.mu_t, st.mu_d, st.s_tt, st.s_td, st.s_dd].iter().all(|v| v.is_finite())
                    && st.weight > 0.0
                    && st.s_tt > 0.0
                    && det > 0.0;
                if !ok {
                    return Err(file(format!(
                        "edge {e} state {s}: {st:?} is not a valid Gaussian (π > 0, Σ positive definite)"
                    )));
                }
            }
        }
        for p in &self.points {
            if let Attach::Object { object, .. } = p.attach {
                if object >= self.objects.len() {
                    return Err(file(format!(
                        "point '{}' is on object {object}; the model has {} objects",
                        p.name,
                        self.objects.len()
                    )));
                }
            }
        }
        if let Some(g) = &self.grasp {
            if g.object >= self.objects.len() || !(0.0..=1.0).contains(&g.start) || !(g.start <= g.end && g.end <= 1.0)
            {
                return Err(file(format!(
                    "grasp {g:?}: needs an object index < {} and 0 ≤ start ≤ end ≤ 1",
                    self.objects.len()
                )));
            }
        }
        for (name, order) in [("weight_removal", &self.weight_removal), ("spring_removal", &self.spring_removal)] {
            if let Some(&j) = order.iter().find(|&&j| j >= self.edges.len() || self.edges[j].protected) {
                return Err(file(format!("{name} names edge {j}: not an unprotected edge of {}", self.edges.len())));
            }
        }
        if let Some(r) = &self.reduction {
            if !(r.fraction > 0.0 && r.fraction <= 1.0) {
                return Err(MeshError::Param { name: "reduction.fraction", value: r.fraction, rule: "in (0, 1]" });
            }
        }
        Ok(())
    }

    /// The kept edges for a criterion and fraction (§J.5); all edges for `None`.
    pub fn kept_edges(&self, reduction: Option<ReductionDefault>) -> Vec<usize> {
        let protected: Vec<bool> = self.edges.iter().map(|e| e.protected).collect();
        match reduction {
            None => (0..self.edges.len()).collect(),
            Some(r) => super::reduce::kept(
                &protected,
                match r.criterion {
                    Reduction::Weight => &self.weight_removal,
                    Reduction::Spring => &self.spring_removal,
                },
                r.fraction,
            ),
        }
    }
}
