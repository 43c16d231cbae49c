//! The orientation system shared by the quaternion DMP (docs/methods.md §C.1) and the RM-DMP (§C.2):
//! state, forcing samples, the RKMK4 step on S³ and the run-time API are one implementation; the two
//! DMPs differ only in their right-hand side ([`OrientationRhs`]). RKMK4 is classic RK4 in the local
//! coordinates `q = Exp(φ) * q_n`, `φ̇ = dexp⁻¹_φ(ω)`, so that every internal step is fourth order and
//! the unit norm holds to rounding (renormalised each step).

use super::canonical::{CanonicalSystem, DmpParams, PhaseStep, Speed, TransformationSystem};
use super::forcing::Forcing;
use super::step_forcing::StepForcing;
use crate::dmp::error::{invalid, DmpError};
use crate::math::quaternion::{angular_velocities, make_sign_continuous, Quat};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// A demonstrated orientation trajectory (made sign-continuous and normalised before learning).
#[derive(Clone, Copy, Debug)]
pub struct OrientationDemonstration<'a> {
    pub t: &'a [f64],
    pub q: &'a [Quat],
}

/// The prepared demonstration: sign-continuous unit quaternions and base-frame ω (docs/methods.md conventions).
pub(crate) struct Prepared {
    pub q: Vec<Quat>,
    pub omega: Vec<Vector3<f64>>,
    pub tau: f64,
}

pub(crate) fn prepare(demo: &OrientationDemonstration) -> Result<Prepared, DmpError> {
    crate::math::check_times(demo.t, 4).map_err(|e| DmpError::invalid("orientation demonstration", e))?;
    if demo.q.len() != demo.t.len() {
        return Err(invalid!("orientation demonstration", "{} quaternions for {} times", demo.q.len(), demo.t.len()));
    }
    if let Some(k) = demo.q.iter().position(|q| !q.is_finite() || !(q.norm() > 0.5) || !(q.norm() < 1.5)) {
        return Err(invalid!(
            "orientation demonstration",
            "quaternion {k} = {:?} is not finite or far from unit norm",
            demo.q[k]
        ));
    }
    let mut q: Vec<Quat> = demo.q.iter().map(|q| q.normalized()).collect();
    make_sign_continuous(&mut q);
    let omega = angular_velocities(demo.t, &q).map_err(|e| DmpError::invalid("orientation demonstration", e))?;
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
    /// See [`OrientationRhs::reversed_eta`].
    fn reversed_eta(&self, src: &OrientationState) -> Vector3<f64>;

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
    fn set_goal(&mut self, goal: Quat) -> Result<(), DmpError> {
        if !goal.is_finite() || !(goal.norm() > 0.5) {
            return Err(invalid!("orientation DMP", "goal {goal:?} is not a unit quaternion"));
        }
        self.orientation_state_mut().goal = goal.normalized();
        self.changed();
        Ok(())
    }
    /// Start override, only before the first step.
    fn set_start(&mut self, start: Quat) -> Result<(), DmpError> {
        if self.orientation_state().started {
            return Err(DmpError::AlreadyStarted { what: "orientation DMP" });
        }
        if !start.is_finite() || !(start.norm() > 0.5) {
            return Err(invalid!("orientation DMP", "start {start:?} is not a unit quaternion"));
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

/// The right-hand side that makes an [`OrientationDmp`] a quaternion DMP (§C.1) or an RM-DMP (§C.2).
pub trait OrientationRhs: std::fmt::Debug {
    fn params(&self) -> &DmpParams;
    /// (φ̇, η̇) at `q = Exp(φ) * q_n` for the state `st` (its start and goal), speed ν, forcing `f`.
    #[allow(clippy::too_many_arguments)]
    fn rhs(
        &self,
        st: &OrientationState,
        qn: &Quat,
        phi: &Vector3<f64>,
        eta: &Vector3<f64>,
        nu: f64,
        tau: f64,
        f: &[f64; 3],
    ) -> (Vector3<f64>, Vector3<f64>);
    /// The streamed ω, ω̇ of `st` with the forcing value `f1` (docs/methods.md §D.1 applied to §C).
    fn outputs(&self, st: &mut OrientationState, f1: &[f64; 3], nu: f64, nu_dot: f64, tau: f64);
    /// Recomputes what depends on start and goal.
    fn changed(&mut self, _st: &OrientationState) {}
    /// The velocity state η for this DMP when it takes over from `src` (its twin running the other
    /// direction, §D.1), so that ω is continuous; `own` is this DMP's state (its start z₀).
    fn reversed_eta(&self, own: &OrientationState, src: &OrientationState) -> Vector3<f64>;
}

/// An orientation DMP: state, forcing and the RKMK4 step, with the right-hand side `R`
/// ([`super::quaternion_dmp::QuaternionDmp`], [`super::rm_dmp::RmDmp`]).
#[derive(Debug)]
pub struct OrientationDmp<R, F: ?Sized + Forcing = dyn Forcing> {
    pub(crate) rhs: R,
    state: OrientationState,
    /// The forcing term at the phases of the current step (step_forcing.rs).
    fs: StepForcing<[f64; 3]>,
    forcing: Box<F>,
}

impl<R: OrientationRhs, F: ?Sized + Forcing> OrientationDmp<R, F> {
    /// Checks the parameters, the forcing term (3 dimensions) and start/goal (`what` names the DMP in
    /// errors); at rest at `start` (normalised), outputs refreshed at x = 1, ν = 1.
    pub(crate) fn with_rhs(
        what: &'static str,
        mut rhs: R,
        start: Quat,
        goal: Quat,
        forcing: Box<F>,
    ) -> Result<Self, DmpError> {
        rhs.params().check()?;
        if forcing.dims() != 3 {
            return Err(invalid!(what, "the forcing term has {} dimensions, 3 are needed", forcing.dims()));
        }
        let (start, goal) = (start.normalized(), goal.normalized());
        if !start.is_finite() || !goal.is_finite() {
            return Err(invalid!(what, "start and goal must be finite non-zero quaternions"));
        }
        let state = OrientationState::at_rest(start, goal);
        rhs.changed(&state);
        let tau = rhs.params().tau;
        let mut dmp = Self { rhs, state, fs: StepForcing::new([0.0; 3]), forcing };
        dmp.advance(&PhaseStep { h: 0.0, tau, x: [1.0; 3], nu: [1.0; 3], nu_dot: 0.0 });
        Ok(dmp)
    }
    pub fn forcing(&self) -> &F {
        &self.forcing
    }
    pub fn canonical(&self) -> CanonicalSystem {
        self.rhs.params().canonical()
    }
    pub fn state(&self) -> &OrientationState {
        &self.state
    }
    pub fn set_state(&mut self, s: &OrientationState) {
        self.state = *s;
        self.changed();
    }
    fn outputs(&mut self, nu: f64, nu_dot: f64, tau: f64) {
        self.rhs.outputs(&mut self.state, &self.fs.f1, nu, nu_dot, tau);
    }
    /// The same DMP with its forcing term behind `dyn Forcing`.
    pub fn into_dyn(self) -> OrientationDmp<R>
    where
        F: Sized + 'static,
    {
        let Self { rhs, state, fs, forcing } = self;
        OrientationDmp { rhs, state, fs, forcing }
    }
}

/// One RKMK4 step on S³ (docs/methods.md §C): classic RK4 on (φ, η) with φ(0) = 0 in the tangent space at
/// q, then `q⁺ = exp(φ) q`. `samples` are (ν, f) at the step's start, midpoint and end; `rhs(φ, η, ν, f)`
/// returns (φ̇, η̇).
fn rkmk4(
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

impl<R: OrientationRhs, F: ?Sized + Forcing> TransformationSystem for OrientationDmp<R, F> {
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
        let (fs, rhs, st) = (&self.fs, &self.rhs, &self.state);
        let (q, eta) = rkmk4(
            &qn,
            &Vector3::from(self.state.eta),
            h,
            [(n0, &fs.f0), (nm, &fs.fm), (n1, &fs.f1)],
            |phi, eta, nu, f| rhs.rhs(st, &qn, phi, eta, nu, tau, f),
        );
        self.state.q = q;
        self.state.eta = eta.into();
        self.outputs(n1, step.nu_dot, tau);
    }
}

impl<R: OrientationRhs, F: ?Sized + Forcing> OrientationSystem for OrientationDmp<R, F> {
    fn orientation_state(&self) -> &OrientationState {
        &self.state
    }
    fn orientation_state_mut(&mut self) -> &mut OrientationState {
        &mut self.state
    }
    fn changed(&mut self) {
        self.rhs.changed(&self.state);
        self.fs.invalidate();
    }
    fn learned(&self) -> &DmpParams {
        self.rhs.params()
    }
    fn reversed_eta(&self, src: &OrientationState) -> Vector3<f64> {
        self.rhs.reversed_eta(&self.state, src)
    }
}
