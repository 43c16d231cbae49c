//! Cartesian quaternion DMP (Ude et al. 2014; equations.md §C.1), ω in the base frame, η = τ ω:
//! `τ η̇ = ν [α_z(β_z · 2 log(g * q̄) − η) + s_o f(x)]`, `τ q̇ = ν · ½ η * q`, s_o = 1 **[choice]**.
//! Integrated on S³ with a Runge–Kutta–Munthe-Kaas RK4 step (classic RK4 in the local coordinates
//! `q = Exp(φ) * q_n`, `φ̇ = dexp⁻¹_φ(ω)`), so that every internal step is fourth order and the unit
//! norm holds to rounding (renormalised each step). Also holds the types shared with the RM-DMP.

use super::basis::{RbfBasis, RbfFit, RbfForcing};
use super::canonical::{CanonicalSystem, DmpParams, PhaseStep, Speed, TransformationSystem};
use super::forcing::{Forcing, ForcingData};
use super::step_forcing::StepForcing;
use crate::math::quaternion::{angular_velocities, dexp_inv, make_sign_continuous, rotation_vector_between, Quat};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// A demonstrated orientation trajectory (made sign-continuous and normalised before learning).
#[derive(Clone, Copy, Debug)]
pub struct OrientationDemonstration<'a> {
    pub t: &'a [f64],
    pub q: &'a [Quat],
}

/// The prepared demonstration: sign-continuous unit quaternions and base-frame ω (equations.md conventions).
pub(crate) struct Prepared {
    pub q: Vec<Quat>,
    pub omega: Vec<Vector3<f64>>,
    pub tau: f64,
}

pub(crate) fn prepare(demo: &OrientationDemonstration) -> Result<Prepared, String> {
    crate::math::check_times(demo.t, 4)?;
    if demo.q.len() != demo.t.len() {
        return Err(format!("orientation demonstration: {} quaternions for {} times", demo.q.len(), demo.t.len()));
    }
    if let Some(k) = demo.q.iter().position(|q| !q.is_finite() || !(q.norm() > 0.5) || !(q.norm() < 1.5)) {
        return Err(format!(
            "orientation demonstration: quaternion {k} = {:?} is not finite or far from unit norm",
            demo.q[k]
        ));
    }
    let mut q: Vec<Quat> = demo.q.iter().map(|q| q.normalized()).collect();
    make_sign_continuous(&mut q);
    let omega = angular_velocities(demo.t, &q)?;
    Ok(Prepared { q, omega, tau: demo.t[demo.t.len() - 1] - demo.t[0] })
}

pub(crate) fn gradient3(t: &[f64], v: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    let c: Vec<Vec<f64>> =
        (0..3).map(|i| crate::math::gradient(t, &v.iter().map(|v| v[i]).collect::<Vec<_>>())).collect();
    (0..t.len()).map(|k| Vector3::new(c[0][k], c[1][k], c[2][k])).collect()
}

pub(crate) fn phases(t: &[f64], alpha_x: f64, tau: f64) -> Vec<f64> {
    t.iter().map(|tk| (-alpha_x * (tk - t[0]) / tau).exp()).collect()
}

/// Run-time state of an orientation DMP (serde, for FMU-state round trips). `eta` is η (C.1: τω;
/// C.2: τ ż in the tangent space at z₀); omega, omega_dot are base-frame outputs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct OrientationState {
    pub q: Quat,
    pub eta: [f64; 3],
    pub omega: [f64; 3],
    pub omega_dot: [f64; 3],
    pub start: Quat,
    pub goal: Quat,
    pub started: bool,
}

impl OrientationState {
    pub(crate) fn at_rest(start: Quat, goal: Quat) -> Self {
        Self { q: start, eta: [0.0; 3], omega: [0.0; 3], omega_dot: [0.0; 3], start, goal, started: false }
    }
}

/// A sampled orientation rollout.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OrientationRollout {
    pub t: Vec<f64>,
    pub x: Vec<f64>,
    pub q: Vec<Quat>,
    pub omega: Vec<[f64; 3]>,
    pub omega_dot: Vec<[f64; 3]>,
}

/// Shared by both orientation DMPs: a transformation system with an [`OrientationState`].
pub trait OrientationSystem: TransformationSystem {
    fn orientation_state(&self) -> &OrientationState;
    fn orientation_state_mut(&mut self) -> &mut OrientationState;
    /// Called after start/goal changes (recomputes derived quantities).
    fn changed(&mut self) {}
    fn learned(&self) -> &DmpParams;

    fn q(&self) -> Quat {
        self.orientation_state().q
    }
    fn omega(&self) -> Vector3<f64> {
        Vector3::from(self.orientation_state().omega)
    }
    fn omega_dot(&self) -> Vector3<f64> {
        Vector3::from(self.orientation_state().omega_dot)
    }
    /// Run-time goal change (q and −q are the same goal).
    fn set_goal(&mut self, goal: Quat) -> Result<(), String> {
        if !goal.is_finite() || !(goal.norm() > 0.5) {
            return Err(format!("orientation DMP: goal {goal:?} is not a unit quaternion"));
        }
        self.orientation_state_mut().goal = goal.normalized();
        self.changed();
        Ok(())
    }
    /// Start override, only before the first step.
    fn set_start(&mut self, start: Quat) -> Result<(), String> {
        if self.orientation_state().started {
            return Err(
                "orientation DMP: the start can only be overridden before the motion starts (reset first)".into()
            );
        }
        if !start.is_finite() || !(start.norm() > 0.5) {
            return Err(format!("orientation DMP: start {start:?} is not a unit quaternion"));
        }
        let s = self.orientation_state_mut();
        s.start = start.normalized();
        s.q = s.start;
        s.eta = [0.0; 3];
        self.changed();
        Ok(())
    }
    /// Back to rest at the current start, keeping the current goal.
    fn reset(&mut self) {
        let s = self.orientation_state_mut();
        s.q = s.start;
        s.eta = [0.0; 3];
        s.started = false;
        self.changed();
    }
    /// Resets, then samples every `dt` for `duration` with a canonical system of the learned α_x, τ.
    fn rollout(&mut self, dt: f64, duration: f64) -> OrientationRollout
    where
        Self: Sized,
    {
        let mut canon = self.learned().canonical();
        self.rollout_with(&mut canon, dt, duration, Speed::NOMINAL)
    }
    fn rollout_with(&mut self, canon: &mut CanonicalSystem, dt: f64, duration: f64, speed: Speed) -> OrientationRollout
    where
        Self: Sized,
    {
        self.reset();
        canon.reset();
        let steps = (duration / dt).round() as usize;
        let mut r = OrientationRollout::default();
        canon.refresh(speed, &mut [self]);
        for k in 0..=steps {
            if k > 0 {
                canon.step(dt, speed, &mut [self]);
            }
            let s = self.orientation_state();
            r.t.push(k as f64 * dt);
            r.x.push(canon.x());
            r.q.push(s.q);
            r.omega.push(s.omega);
            r.omega_dot.push(s.omega_dot);
        }
        r
    }
}

/// Start, goal and parameters of a quaternion DMP (serde; part of a model file).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct QuaternionSpec {
    pub params: DmpParams,
    pub start: Quat,
    pub goal: Quat,
}

/// Forcing targets of a quaternion DMP from one demonstration (equations.md §C.1):
/// `η = τ ω_demo`, `f_target = τ η̇ − α_z(β_z 2 log(g * q̄) − η)` (s_o = 1), τ = duration, g = last sample.
pub fn forcing_targets(
    demo: &OrientationDemonstration,
    params: DmpParams,
) -> Result<(QuaternionSpec, ForcingData), String> {
    let p = prepare(demo)?;
    let params = DmpParams { tau: p.tau, ..params };
    params.check()?;
    let tau = p.tau;
    let (start, goal) = (p.q[0], p.q[p.q.len() - 1]);
    let eta: Vec<Vector3<f64>> = p.omega.iter().map(|w| w * tau).collect();
    let eta_dot = gradient3(demo.t, &eta);
    let f: Vec<Vector3<f64>> = (0..eta.len())
        .map(|k| eta_dot[k] * tau - (rotation_vector_between(&goal, &p.q[k]) * params.beta_z - eta[k]) * params.alpha_z)
        .collect();
    let data = ForcingData {
        phase: phases(demo.t, params.alpha_x, tau),
        target: (0..3).map(|i| f.iter().map(|v| v[i]).collect()).collect(),
    };
    data.check()?;
    Ok((QuaternionSpec { params, start, goal }, data))
}

/// Learns a quaternion DMP with an RBF forcing term (equations.md §C.1, §A.3–A.4).
pub fn learn_rbf(
    demo: &OrientationDemonstration,
    params: DmpParams,
    n_basis: usize,
    overlap: f64,
    fit: RbfFit,
) -> Result<QuaternionDmp<RbfForcing>, String> {
    let (spec, data) = forcing_targets(demo, params)?;
    let forcing = RbfForcing::fit(RbfBasis::new(n_basis, spec.params.alpha_x, overlap)?, &data, fit)?;
    QuaternionDmp::new(spec, Box::new(forcing))
}

/// The Cartesian quaternion DMP of equations.md §C.1 (any [`Forcing`] with 3 dimensions).
#[derive(Debug)]
pub struct QuaternionDmp<F: ?Sized + Forcing = dyn Forcing> {
    spec: QuaternionSpec,
    state: OrientationState,
    /// The forcing term at the phases of the current step (step_forcing.rs).
    fs: StepForcing<[f64; 3]>,
    forcing: Box<F>,
}

impl<F: ?Sized + Forcing> QuaternionDmp<F> {
    pub fn new(spec: QuaternionSpec, forcing: Box<F>) -> Result<Self, String> {
        spec.params.check()?;
        if forcing.dims() != 3 {
            return Err(format!("quaternion DMP: the forcing term has {} dimensions, 3 are needed", forcing.dims()));
        }
        let (s, g) = (spec.start.normalized(), spec.goal.normalized());
        if !s.is_finite() || !g.is_finite() {
            return Err("quaternion DMP: start and goal must be finite non-zero quaternions".into());
        }
        let mut dmp = Self { spec, state: OrientationState::at_rest(s, g), fs: StepForcing::new([0.0; 3]), forcing };
        dmp.advance(&PhaseStep { h: 0.0, tau: spec.params.tau, x: [1.0; 3], nu: [1.0; 3], nu_dot: 0.0 });
        Ok(dmp)
    }
    pub fn spec(&self) -> &QuaternionSpec {
        &self.spec
    }
    pub fn forcing(&self) -> &F {
        &self.forcing
    }
    pub fn canonical(&self) -> CanonicalSystem {
        self.spec.params.canonical()
    }
    pub fn state(&self) -> &OrientationState {
        &self.state
    }
    pub fn set_state(&mut self, s: &OrientationState) {
        self.state = *s;
        self.fs.invalidate();
    }

    /// (φ̇, η̇) of §C.1 at `q = Exp(φ) * q_n`.
    #[inline]
    fn rhs(
        &self,
        qn: &Quat,
        phi: &Vector3<f64>,
        eta: &Vector3<f64>,
        nu: f64,
        tau: f64,
        f: &[f64; 3],
    ) -> (Vector3<f64>, Vector3<f64>) {
        let p = &self.spec.params;
        let q = Quat::from_rotation_vector(phi) * *qn;
        let e = rotation_vector_between(&self.state.goal, &q);
        let eta_dot = ((e * p.beta_z - eta) * p.alpha_z + Vector3::from(*f)) * (nu / tau);
        (dexp_inv(phi, &(eta * (nu / tau))), eta_dot)
    }

    fn outputs(&mut self, nu: f64, nu_dot: f64, tau: f64) {
        // ω = ν η/τ, ω̇ = ν² [α_z(β_z e − η) + f]/τ² + ν̇ η/τ (equations.md §D.1 applied to §C.1).
        let p = &self.spec.params;
        let eta = Vector3::from(self.state.eta);
        let e = rotation_vector_between(&self.state.goal, &self.state.q);
        let acc = (e * p.beta_z - eta) * p.alpha_z + Vector3::from(self.fs.f1);
        self.state.omega = (eta * (nu / tau)).into();
        self.state.omega_dot = (acc * (nu * nu / (tau * tau)) + eta * (nu_dot / tau)).into();
    }
}

/// One RKMK4 step on S³ (equations.md §C): classic RK4 on (φ, η) with φ(0) = 0 in the tangent space at
/// q, then `q⁺ = exp(φ) q`. `samples` are (ν, f) at the step's start, midpoint and end; `rhs(φ, η, ν, f)`
/// returns (φ̇, η̇). Shared by the quaternion and the Riemannian DMP, which differ only in `rhs`.
pub(crate) fn rkmk4(
    q: &Quat,
    eta: &Vector3<f64>,
    h: f64,
    samples: [(f64, &[f64; 3]); 3],
    rhs: impl Fn(&Vector3<f64>, &Vector3<f64>, f64, &[f64; 3]) -> (Vector3<f64>, Vector3<f64>),
) -> (Quat, Vector3<f64>) {
    let [(n0, f0), (nm, fm), (n1, f1)] = samples;
    let k1 = rhs(&Vector3::zeros(), eta, n0, f0);
    let k2 = rhs(&(k1.0 * (0.5 * h)), &(eta + k1.1 * (0.5 * h)), nm, fm);
    let k3 = rhs(&(k2.0 * (0.5 * h)), &(eta + k2.1 * (0.5 * h)), nm, fm);
    let k4 = rhs(&(k3.0 * h), &(eta + k3.1 * h), n1, f1);
    let phi = (k1.0 + (k2.0 + k3.0) * 2.0 + k4.0) * (h / 6.0);
    let eta = eta + (k1.1 + (k2.1 + k3.1) * 2.0 + k4.1) * (h / 6.0);
    ((Quat::from_rotation_vector(&phi) * *q).normalized(), eta)
}

impl<F: ?Sized + Forcing> TransformationSystem for QuaternionDmp<F> {
    fn advance(&mut self, step: &PhaseStep) {
        let tau = step.tau;
        if step.h == 0.0 {
            self.fs.at(&*self.forcing, step.x[2]);
            self.outputs(step.nu[2], step.nu_dot, tau);
            return;
        }
        self.state.started = true;
        self.fs.step(&*self.forcing, &step.x);
        let h = step.h;
        let [n0, nm, n1] = step.nu;
        let qn = self.state.q;
        let fs = &self.fs;
        let (q, eta) = rkmk4(
            &qn,
            &Vector3::from(self.state.eta),
            h,
            [(n0, &fs.f0), (nm, &fs.fm), (n1, &fs.f1)],
            |phi, eta, nu, f| self.rhs(&qn, phi, eta, nu, tau, f),
        );
        self.state.q = q;
        self.state.eta = eta.into();
        self.outputs(n1, step.nu_dot, tau);
    }
}

impl<F: ?Sized + Forcing> OrientationSystem for QuaternionDmp<F> {
    fn orientation_state(&self) -> &OrientationState {
        &self.state
    }
    fn orientation_state_mut(&mut self) -> &mut OrientationState {
        &mut self.state
    }
    fn changed(&mut self) {
        self.fs.invalidate();
    }
    fn learned(&self) -> &DmpParams {
        &self.spec.params
    }
}

impl QuaternionDmp<RbfForcing> {
    pub fn into_dyn(self) -> QuaternionDmp {
        let Self { spec, state, fs, forcing } = self;
        QuaternionDmp { spec, state, fs, forcing }
    }
}
