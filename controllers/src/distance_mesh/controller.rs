//! The per-step path of distance-mesh imitation (docs/methods.md §J): mesh at the measured joints
//! (§J.1), GMR at the phase (§J.2), weights (§J.3), prioritised IK (§J.4) on the kept edges (§J.5).
//! Every buffer is sized in [`DistanceMesh::new`]; [`DistanceMesh::step`] does not allocate.
//!
//! Per kept edge e with `D̂_e = max(d̂_e, D₀)`, `s_e = w_e^½/D̂_e` (§J.4 weighted residual):
//! `G += s_e² J_dᵀJ_d` (row e), `h += s_e² J_dᵀ (ḋ̂_e − K_cf (d_e − d̂_e))`; edges with both ends static
//! are left out of the task and of c_cf (§J.1 [choice]).

use super::clearance::{candidates, Clearance};
use super::error::MeshError;
use super::gmr::{regress_compiled, Compiled};
use super::ik::{IkResult, IkSettings, PrioritisedIk, Row, Secondary};
use super::mesh::{Mesh, Row14};
use super::model::{MeshModel, ReductionDefault};
use super::weights::{inverse_variance, manipulability_1d, relative_deviation, scale};
use crate::bimanual_impedance::orientation_error::relative_orientation_error;
use crate::math::quaternion::Quat;
use crate::robot::{Frame, Rig};
use nalgebra::Vector3;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// K_cf, K_g, K_cl [1/s] (§J.4: the toy's 8, 10, 20 at dt = 5 ms).
    pub k_cf: f64,
    pub k_g: f64,
    pub k_cl: f64,
    /// Smallest allowed distance between the two arms' capsule axes [m] (§J.4 (a)).
    pub clearance: f64,
    /// Use the 1-D manipulability weighting (§J.3).
    pub manipulability: bool,
    /// Which edges (§J.5); `None`: all.
    pub reduction: Option<ReductionDefault>,
    pub ik: IkSettings,
}

impl Default for Settings {
    /// Gains of §J.4's toy; clearance 0.14 m = two 6 cm capsule radii (our choice for the WAM's
    /// forearm) plus 2 cm.
    fn default() -> Self {
        Self {
            k_cf: 8.0,
            k_g: 10.0,
            k_cl: 20.0,
            clearance: 0.14,
            manipulability: false,
            reduction: None,
            ik: IkSettings::default(),
        }
    }
}

/// One step's inputs: time since the start [s], both arms' measured joints, every object's pose.
#[derive(Clone, Copy, Debug)]
pub struct StepInput<'a> {
    pub t: f64,
    pub q: &'a [f64; 14],
    pub objects: &'a [Frame],
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOutput {
    pub qd: [f64; 14],
    pub phase: f64,
    pub done: bool,
    /// c_cf (§J.3 eq. 6) over the kept, non-static edges.
    pub cost: f64,
    pub primary_residual: f64,
    pub secondary_residual: f64,
    pub active: usize,
    pub held: bool,
}

/// The capsule pairs' candidate rows and joint-limit rows a step can have.
fn inequality_capacity(mesh: &Mesh) -> usize {
    28 + mesh.segments[0].len() * mesh.segments[1].len()
}

#[derive(Clone, Debug)]
pub struct DistanceMesh {
    model: MeshModel,
    rig: Rig,
    settings: Settings,
    mesh: Mesh,
    /// Model index of mesh edge e, and its compiled GMR states (`states[offsets[e]..offsets[e + 1]]`).
    edge_model: Vec<usize>,
    states: Vec<Compiled>,
    offsets: Vec<usize>,
    ik: PrioritisedIk,
    clear: Vec<Clearance>,
    sec: Secondary,
    lower: [f64; 14],
    upper: [f64; 14],
    /// The §E.1 relative pose at the grasp (closure target).
    target: Option<(Vector3<f64>, Quat)>,
    /// Per mesh edge at the last step: d̂, ḋ̂ [m/s], w.
    pub d_hat: Vec<f64>,
    pub d_hat_rate: Vec<f64>,
    pub weight: Vec<f64>,
}

impl DistanceMesh {
    /// `rig_name` must be the model's rig.
    pub fn new(model: MeshModel, rig: Rig, rig_name: &str, settings: Settings) -> Result<Self, MeshError> {
        model.check()?;
        if model.rig != rig_name {
            return Err(MeshError::RigMismatch { model: model.rig.clone(), given: rig_name.into() });
        }
        for (name, v, rule) in [
            ("k_cf", settings.k_cf, "≥ 0"),
            ("k_g", settings.k_g, "> 0"),
            ("k_cl", settings.k_cl, "≥ 0"),
            ("clearance", settings.clearance, "≥ 0"),
            ("lambda", settings.ik.lambda, "> 0"),
        ] {
            let ok = v.is_finite() && if rule == "> 0" { v > 0.0 } else { v >= 0.0 };
            if !ok {
                return Err(MeshError::Param { name, value: v, rule });
            }
        }
        if let Some(r) = settings.reduction {
            if !(r.fraction > 0.0 && r.fraction <= 1.0) {
                return Err(MeshError::Param { name: "edge fraction", value: r.fraction, rule: "in (0, 1]" });
            }
        }
        let edge_model = model.kept_edges(settings.reduction);
        let edges = edge_model.iter().map(|&e| model.edges[e].points).collect();
        let offset = Quat::from_array(model.offset);
        let mesh = Mesh::new(model.points.clone(), edges, offset)?;
        let m = edge_model.len();
        let cap = inequality_capacity(&mesh);
        let mut states = Vec::new();
        let mut offsets = vec![0];
        for &e in &edge_model {
            states.extend(model.edges[e].states.iter().map(Compiled::from));
            offsets.push(states.len());
        }
        let limits = |f: fn(&crate::robot::Link) -> f64| -> [f64; 14] {
            std::array::from_fn(|i| f(&rig.arms[i / 7].links[i % 7]))
        };
        Ok(Self {
            lower: limits(|l| l.lower),
            upper: limits(|l| l.upper),
            ik: PrioritisedIk::new(settings.ik, 6, cap),
            clear: Vec::with_capacity(cap),
            sec: Secondary::zeros(),
            model,
            rig,
            settings,
            mesh,
            edge_model,
            states,
            offsets,
            target: None,
            d_hat: vec![0.0; m],
            d_hat_rate: vec![0.0; m],
            weight: vec![0.0; m],
        })
    }

    pub fn model(&self) -> &MeshModel {
        &self.model
    }
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }
    pub fn settings(&self) -> &Settings {
        &self.settings
    }
    /// Number of edges in the task.
    pub fn edges(&self) -> usize {
        self.edge_model.len()
    }

    /// Back to the start: nothing held.
    pub fn reset(&mut self) {
        if let Some(g) = self.model.grasp {
            self.mesh.release(g.object);
        }
        self.target = None;
    }

    fn check(&self, u: &StepInput) -> Result<(), MeshError> {
        if !u.t.is_finite() {
            return Err(MeshError::Input { name: "t", index: 0, value: u.t });
        }
        if let Some(i) = u.q.iter().position(|v| !v.is_finite()) {
            return Err(MeshError::Input { name: "q", index: i, value: u.q[i] });
        }
        if u.objects.len() != self.model.objects.len() {
            return Err(MeshError::InputObjects { found: u.objects.len(), expected: self.model.objects.len() });
        }
        for (b, f) in u.objects.iter().enumerate() {
            if let Some(i) = f.p.iter().chain(f.r.iter()).position(|v| !v.is_finite()) {
                let value = if i < 3 { f.p[i] } else { f.r[i - 3] };
                return Err(MeshError::Input { name: "object pose", index: 12 * b + i, value });
            }
        }
        Ok(())
    }

    /// Grasps or releases by phase (the model's grasp interval); re-evaluates the mesh on a change.
    fn update_grasp(&mut self, phase: f64, u: &StepInput) {
        let Some(g) = self.model.grasp else { return };
        let hold = phase >= g.start && phase < g.end;
        let held = self.target.is_some();
        if hold && !held {
            self.mesh.grasp(g.object, &u.objects[g.object]);
            self.target = self.mesh.pair.map(|p| (p.coords.p_r, p.coords.q_r));
        } else if !hold && held {
            self.mesh.release(g.object);
            self.target = None;
        } else {
            return;
        }
        self.mesh.eval(&self.rig, u.q, u.objects);
    }

    /// One control step (module docs): the joint velocity command θ̇.
    pub fn step(&mut self, u: &StepInput) -> Result<StepOutput, MeshError> {
        self.check(u)?;
        let duration = self.model.duration;
        let phase = (u.t / duration).clamp(0.0, 1.0);
        let done = u.t >= duration;
        self.mesh.eval(&self.rig, u.q, u.objects);
        self.update_grasp(phase, u);
        let s = &self.settings;
        let (floor, d0, w_max) = (self.model.sigma_floor, self.model.d0, self.model.weight_scale);
        self.sec = Secondary::zeros();
        let mut cost = 0.0;
        for e in 0..self.edge_model.len() {
            // Both ends static: no joint motion changes the edge (§J.1 [choice]).
            if !self.mesh.edge_moving[e] {
                self.weight[e] = 0.0;
                continue;
            }
            let r = regress_compiled(&self.states[self.offsets[e]..self.offsets[e + 1]], phase);
            let rate = if done { 0.0 } else { r.rate / duration };
            let jd = &self.mesh.jd[e];
            let mut w = inverse_variance(r.var, floor) / w_max;
            if s.manipulability {
                w *= manipulability_1d(jd);
            }
            self.d_hat[e] = r.mean;
            self.d_hat_rate[e] = rate;
            self.weight[e] = w;
            let d = self.mesh.d[e];
            cost += w * relative_deviation(d, r.mean, d0).powi(2);
            let s2 = w / scale(r.mean, d0).powi(2);
            let target = rate - s.k_cf * (d - r.mean);
            // Rows of edges that touch one arm only are zero in the other arm's 7 columns.
            match self.mesh.edge_arms[e] {
                1 => {
                    let a = jd.fixed_rows::<7>(0);
                    self.sec.g.fixed_view_mut::<7, 7>(0, 0).syger(s2, &a, &a, 1.0);
                }
                2 => {
                    let b = jd.fixed_rows::<7>(7);
                    self.sec.g.fixed_view_mut::<7, 7>(7, 7).syger(s2, &b, &b, 1.0);
                }
                _ => self.sec.g.syger(s2, jd, jd, 1.0),
            }
            self.sec.h += jd * (s2 * target);
            self.sec.rr += s2 * target * target;
        }
        self.sec.g.fill_upper_triangle_with_lower_triangle();
        let result = self.primary_and_solve(u);
        Ok(StepOutput {
            qd: result.qd.into(),
            phase,
            done,
            cost,
            primary_residual: result.primary_residual,
            secondary_residual: result.secondary_residual,
            active: result.active,
            held: self.target.is_some(),
        })
    }

    fn primary_and_solve(&mut self, u: &StepInput) -> IkResult {
        let s = self.settings;
        self.ik.clear();
        if let (Some((p_g, q_g)), Some((jr, p_r, q_r, r_h))) = (self.target, self.mesh.relative()) {
            let e_p = p_g - p_r;
            let e_o = relative_orientation_error(&q_g, &q_r, &r_h);
            for k in 0..6 {
                let e = if k < 3 { e_p[k] } else { e_o[k - 3] };
                self.ik.push_equality(Row { row: jr.row(k).transpose(), rhs: s.k_cl * e });
            }
        }
        for i in 0..14 {
            let mut unit = Row14::zeros();
            unit[i] = 1.0;
            if self.upper[i].is_finite() {
                self.ik.push_inequality(Row { row: -unit, rhs: -s.k_g * (self.upper[i] - u.q[i]) });
            }
            if self.lower[i].is_finite() {
                self.ik.push_inequality(Row { row: unit, rhs: -s.k_g * (u.q[i] - self.lower[i]) });
            }
        }
        candidates(&self.mesh, s.clearance + 0.2, &mut self.clear);
        for c in &self.clear {
            self.ik.push_inequality(Row { row: c.row, rhs: -s.k_g * (c.distance - s.clearance) });
        }
        self.ik.solve(&self.sec)
    }
}
