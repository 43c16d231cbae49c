//! A pose DMP pair of a speed-scaled DMP (docs/methods.md §D.1, seed 004 §II): a position DMP (§A.2,
//! a 3-D [`DiscreteDmp`]) plus a quaternion DMP (§C.1), once learned on the demonstration ("forward")
//! and once on the time-reversed demonstration ("reverse", seed 004 footnote 2). Only one of the two
//! runs at a time; the switch is [`Reversible`]'s. The [`super::bimanual::BimanualDmp`] runs two pairs
//! (absolute and relative coordinates) on one [`super::speed_scaled::SpeedScaledPhase`].

use super::basis::{RbfBasis, RbfFit, RbfForcing};
use super::canonical::{DmpParams, PhaseStep, TransformationSystem};
use super::discrete::{self, Demonstration, DiscreteDmp, DiscreteSpec, DiscreteState, Scaling};
use super::forcing::Forcing;
use super::orientation::{OrientationDemonstration, OrientationState, OrientationSystem};
use super::quaternion_dmp::{self as qd, QuaternionDmp, QuaternionSpec};
use super::reversible::{Reversal, Reversible};
use super::speed_scaled::ReversibleSystem;
use crate::dmp::error::DmpError;
use crate::dmp::error::{invalid, state_mismatch};
use crate::math::quaternion::Quat;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// How a speed-scaled pose DMP is learned (stored in the model so that a refined demonstration can be
/// re-encoded the same way).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SsConfig {
    /// α_z, β_z, α_x (τ is replaced by the demonstration's duration).
    pub params: DmpParams,
    /// Position amplitude scaling (default `None`, seed 004 eq. 6, §A.2).
    pub scaling: Scaling,
    pub n_basis: usize,
    pub overlap: f64,
    pub fit: RbfFit,
    /// Basis functions of ν(x).
    pub n_speed_basis: usize,
    /// Ridge of speed learning (§D.4), relative to trace(ΦᵀΦ)/N.
    pub speed_ridge: f64,
}

impl Default for SsConfig {
    fn default() -> Self {
        Self {
            params: DmpParams::default(),
            scaling: Scaling::None,
            n_basis: 50,
            overlap: 1.0,
            fit: RbfFit::LeastSquares { ridge: 1e-12 },
            n_speed_basis: 20,
            speed_ridge: 1e-6,
        }
    }
}

/// The serialisable part of one pose DMP (position §A + orientation §C.1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PoseModel {
    pub position: DiscreteSpec,
    pub position_forcing: RbfForcing,
    pub orientation: QuaternionSpec,
    pub orientation_forcing: RbfForcing,
}

/// Forward and reverse pose DMPs (docs/methods.md §D.1, seed 004 footnote 2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PosePairModel {
    pub forward: PoseModel,
    /// Learned on the time-reversed demonstration.
    pub reverse: PoseModel,
}

/// Run-time state of a [`PosePair`] (FMU-state round trips).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PosePairState {
    pub forward_position: DiscreteState,
    pub forward_orientation: OrientationState,
    pub reverse_position: DiscreteState,
    pub reverse_orientation: OrientationState,
    pub reversed: bool,
}

/// Position + quaternion DMP, forward and reverse (docs/methods.md §D.1). Start/goal are kept mirrored:
/// the reverse DMP's start is the forward goal and its goal the forward start.
#[derive(Debug)]
pub struct PosePair<F: ?Sized + Forcing = RbfForcing> {
    fwd_p: DiscreteDmp<F>,
    fwd_q: QuaternionDmp<F>,
    rev_p: DiscreteDmp<F>,
    rev_q: QuaternionDmp<F>,
    reversed: bool,
}

/// `t[0] + (T − t)` read backwards: the time grid of the reversed demonstration.
fn reversed_times(t: &[f64]) -> Vec<f64> {
    let n = t.len();
    (0..n).map(|k| t[0] + (t[n - 1] - t[n - 1 - k])).collect()
}

fn learn_pose(
    t: &[f64],
    p: &[Vector3<f64>],
    q: &[Quat],
    cfg: &SsConfig,
) -> Result<(DiscreteDmp<RbfForcing>, QuaternionDmp<RbfForcing>), DmpError> {
    if p.len() != t.len() || q.len() != t.len() {
        return Err(invalid!(
            "Cartesian demonstration",
            "{} times, {} positions, {} orientations",
            t.len(),
            p.len(),
            q.len()
        ));
    }
    let y: Vec<Vec<f64>> = (0..3).map(|i| p.iter().map(|v| v[i]).collect()).collect();
    let (spec, data) = discrete::forcing_targets(&Demonstration::new(t, &y), cfg.params, cfg.scaling)?;
    let fp = RbfForcing::fit(RbfBasis::new(cfg.n_basis, spec.params.alpha_x, cfg.overlap)?, &data, cfg.fit)?;
    let pos = position_dmp(spec, Box::new(fp))?;
    let ori = qd::learn_rbf(&OrientationDemonstration { t, q }, cfg.params, cfg.n_basis, cfg.overlap, cfg.fit)?;
    Ok((pos, ori))
}

/// A 3-D discrete DMP (the position part of a pose).
fn position_dmp<F: ?Sized + Forcing>(spec: DiscreteSpec, forcing: Box<F>) -> Result<DiscreteDmp<F>, DmpError> {
    if spec.dims() != 3 {
        return Err(invalid!("position DMP", "{} dimensions, 3 are needed", spec.dims()));
    }
    DiscreteDmp::new(spec, forcing)
}

fn vec3(v: &[f64]) -> Vector3<f64> {
    Vector3::from_column_slice(v)
}

impl PosePair<RbfForcing> {
    /// Learns the forward pair on (t, p, q) and the reverse pair on the time-reversed samples
    /// (docs/methods.md §D.1). Quaternions are normalised and made sign-continuous by the learner.
    pub fn learn(t: &[f64], p: &[Vector3<f64>], q: &[Quat], cfg: &SsConfig) -> Result<Self, DmpError> {
        let (fwd_p, fwd_q) = learn_pose(t, p, q, cfg)?;
        let tr = reversed_times(t);
        let pr: Vec<Vector3<f64>> = p.iter().rev().copied().collect();
        let qr: Vec<Quat> = q.iter().rev().copied().collect();
        let (rev_p, rev_q) = learn_pose(&tr, &pr, &qr, cfg).map_err(|e| invalid!("reversed demonstration", "{e}"))?;
        Self::from_parts(fwd_p, fwd_q, rev_p, rev_q)
    }
    pub fn model(&self) -> PosePairModel {
        let m = |p: &DiscreteDmp<RbfForcing>, q: &QuaternionDmp<RbfForcing>| PoseModel {
            position: p.spec().clone(),
            position_forcing: p.forcing().clone(),
            orientation: *q.spec(),
            orientation_forcing: q.forcing().clone(),
        };
        PosePairModel { forward: m(&self.fwd_p, &self.fwd_q), reverse: m(&self.rev_p, &self.rev_q) }
    }
    pub fn from_model(m: &PosePairModel) -> Result<Self, DmpError> {
        let build = |m: &PoseModel| -> Result<(DiscreteDmp<RbfForcing>, QuaternionDmp<RbfForcing>), DmpError> {
            m.position_forcing.check()?;
            m.orientation_forcing.check()?;
            Ok((
                position_dmp(m.position.clone(), Box::new(m.position_forcing.clone()))?,
                QuaternionDmp::new(m.orientation, Box::new(m.orientation_forcing.clone()))?,
            ))
        };
        let (fp, fq) = build(&m.forward).map_err(|e| invalid!("forward pose DMP", "{e}"))?;
        let (rp, rq) = build(&m.reverse).map_err(|e| invalid!("reverse pose DMP", "{e}"))?;
        Self::from_parts(fp, fq, rp, rq)
    }
}

impl<F: ?Sized + Forcing> PosePair<F> {
    /// Checks that all four systems share α_x and τ (one canonical system drives them, §D.1).
    pub fn from_parts(
        fwd_p: DiscreteDmp<F>,
        fwd_q: QuaternionDmp<F>,
        rev_p: DiscreteDmp<F>,
        rev_q: QuaternionDmp<F>,
    ) -> Result<Self, DmpError> {
        if fwd_p.dims() != 3 || rev_p.dims() != 3 {
            return Err(invalid!(
                "pose DMP pair",
                "the position DMPs have {} and {} dimensions, 3 are needed",
                fwd_p.dims(),
                rev_p.dims()
            ));
        }
        let p = fwd_p.spec().params;
        for (name, o) in [
            ("forward orientation", fwd_q.spec().params),
            ("reverse position", rev_p.spec().params),
            ("reverse orientation", rev_q.spec().params),
        ] {
            if (o.alpha_x - p.alpha_x).abs() > 1e-12 * p.alpha_x || (o.tau - p.tau).abs() > 1e-9 * p.tau {
                return Err(invalid!(
                    "pose DMP pair",
                    "the {name} DMP has α_x = {}, τ = {} but the forward position DMP α_x = {}, τ = {}",
                    o.alpha_x,
                    o.tau,
                    p.alpha_x,
                    p.tau
                ));
            }
        }
        let mut pair = Self { fwd_p, fwd_q, rev_p, rev_q, reversed: false };
        pair.mirror_ends();
        Ok(pair)
    }
    /// The learned parameters (α_x, τ) shared by the four systems.
    pub fn params(&self) -> DmpParams {
        self.fwd_p.spec().params
    }
    /// Reverse start = forward goal, reverse goal = forward start.
    fn mirror_ends(&mut self) {
        self.rev_p.mirror_ends(&self.fwd_p);
        self.rev_q.mirror_ends(&self.fwd_q);
    }
    pub fn reversed(&self) -> bool {
        self.reversed
    }
    fn active_p(&self) -> &DiscreteDmp<F> {
        if self.reversed {
            &self.rev_p
        } else {
            &self.fwd_p
        }
    }
    fn active_q(&self) -> &OrientationState {
        if self.reversed {
            self.rev_q.orientation_state()
        } else {
            self.fwd_q.orientation_state()
        }
    }
    pub fn p(&self) -> Vector3<f64> {
        vec3(self.active_p().y())
    }
    pub fn v(&self) -> Vector3<f64> {
        vec3(self.active_p().yd())
    }
    pub fn a(&self) -> Vector3<f64> {
        vec3(self.active_p().ydd())
    }
    pub fn q(&self) -> Quat {
        self.active_q().q
    }
    pub fn omega(&self) -> Vector3<f64> {
        Vector3::from(self.active_q().omega)
    }
    pub fn omega_dot(&self) -> Vector3<f64> {
        Vector3::from(self.active_q().omega_dot)
    }
    pub fn goal(&self) -> (Vector3<f64>, Quat) {
        (vec3(self.fwd_p.goal()), self.fwd_q.orientation_state().goal)
    }
    pub fn start(&self) -> (Vector3<f64>, Quat) {
        (vec3(self.fwd_p.start()), self.fwd_q.orientation_state().start)
    }
    /// Run-time goal change of the forward motion (§A.6); the reverse DMP's start follows.
    pub fn set_goal(&mut self, p: &Vector3<f64>, q: Quat) -> Result<(), DmpError> {
        self.fwd_p.set_goal(p.as_slice())?;
        self.fwd_q.set_goal(q)?;
        self.mirror_ends();
        Ok(())
    }
    /// Start override before the motion starts; the reverse DMP's goal follows.
    pub fn set_start(&mut self, p: &Vector3<f64>, q: Quat) -> Result<(), DmpError> {
        if self.reversed || self.fwd_p.started() || self.fwd_q.orientation_state().started {
            return Err(DmpError::AlreadyStarted { what: "pose DMP" });
        }
        self.fwd_p.set_start(p.as_slice())?;
        self.fwd_q.set_start(q)?;
        self.mirror_ends();
        Ok(())
    }
    /// Forward, at rest at the start (goals kept).
    pub fn reset(&mut self) {
        self.fwd_p.reset();
        OrientationSystem::reset(&mut self.fwd_q);
        self.rev_p.reset();
        OrientationSystem::reset(&mut self.rev_q);
        self.reversed = false;
    }
    pub fn state(&self) -> PosePairState {
        PosePairState {
            forward_position: self.fwd_p.state().clone(),
            forward_orientation: *self.fwd_q.orientation_state(),
            reverse_position: self.rev_p.state().clone(),
            reverse_orientation: *self.rev_q.orientation_state(),
            reversed: self.reversed,
        }
    }
    /// Restores a state of a pair of the same dimensions; checks before changing anything. No
    /// allocation.
    pub fn set_state(&mut self, s: &PosePairState) -> Result<(), DmpError> {
        for (what, st) in [("forward", &s.forward_position), ("reverse", &s.reverse_position)] {
            if !st.has_dims(3) {
                return Err(state_mismatch!("pose DMP", "the {what} position state does not have 3 dimensions"));
            }
        }
        self.fwd_p.set_state(&s.forward_position)?;
        self.rev_p.set_state(&s.reverse_position)?;
        self.fwd_q.set_state(&s.forward_orientation);
        self.rev_q.set_state(&s.reverse_orientation);
        self.reversed = s.reversed;
        Ok(())
    }
    /// Runs `f` on the position and the orientation switch (docs/methods.md §D.1).
    fn with_switches(&mut self, mut f: impl FnMut(&mut dyn ReversibleSystem)) {
        let Self { fwd_p, fwd_q, rev_p, rev_q, reversed } = self;
        f(&mut Reversible { fwd: fwd_p, rev: rev_p, reversed: *reversed });
        f(&mut Reversible { fwd: fwd_q, rev: rev_q, reversed: *reversed });
    }
}

impl<F: ?Sized + Forcing> TransformationSystem for PosePair<F> {
    fn advance(&mut self, step: &PhaseStep) {
        self.with_switches(|s| s.advance(step));
    }
}

impl<F: ?Sized + Forcing> ReversibleSystem for PosePair<F> {
    fn set_reversed(&mut self, reversed: bool) {
        self.with_switches(|s| s.set_reversed(reversed));
        self.reversed = reversed;
    }
}

#[cfg(test)]
mod tests;
