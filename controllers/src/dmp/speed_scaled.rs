//! Speed-scaled Cartesian DMP (equations.md §D.1, seed 004 §II), the refinement update (§D.3) and
//! speed learning (§D.4).
//!
//! * A [`PosePair`] is a position DMP (§A.2, 3-D, [`PositionDmp`]) plus a quaternion DMP (§C.1), once
//!   learned on the demonstration ("forward") and once on the time-reversed demonstration ("reverse",
//!   seed 004 footnote 2). Only one of the two is integrated at a time.
//! * A [`SpeedScaledPhase`] owns the ONE canonical system (§A.1) and the phase-dependent speed profile
//!   `ν(x) = Σ vⱼΨⱼ(x)/ΣΨⱼ(x)` ([`SpeedProfile`], §D.1). The total speed is `ν = ν_ext(t) · ν(x_f)`
//!   (x_f = the forward phase) and `ν̇ = ν̇_ext ν(x_f) + ν_ext ν'(x_f) ẋ_f` with `ẋ_f = −ν α_x x_f/τ`
//!   (§D.1: "ν̇ = ν'(x) ẋ" plus the external factor's derivative). It drives any number of
//!   [`ReversibleSystem`]s (one pose pair for [`SsCartesianDmp`], two for the bimanual DMP).
//! * ν > 0 runs the forward pair at speed ν, ν = 0 stands still, ν < 0 runs the reverse pair at speed
//!   |ν|. The switch happens at the start of the internal step in which the sign of ν is first seen
//!   (§D.1): the phase is mirrored, `x_rev = x_T / x` with `x_T = exp(−α_x)` (τ = T after learning),
//!   clamped to ≤ 1 (a switch after the end of the demonstration starts the other DMP at its
//!   beginning); the other DMP starts at the current pose with **the velocity state reversed**:
//!   `z_rev = −z_fwd`, `η_rev = −η_fwd`. Velocity continuity follows: the streamed velocity is
//!   `ẏ = ν_run z/τ` with ν_run = ±ν the speed of the running system, so before the switch it is
//!   `ν z_fwd/τ` and after it `(−ν)(−z_fwd)/τ` — the same function of the (continuous) total ν. The
//!   streamed acceleration is continuous too: `ÿ = ν_run²[…]/τ² + ν̇_run z/τ` and at ν = 0 both sides
//!   equal `ν̇ z_fwd/τ`. (If ν itself jumps, e.g. from +1 to −1, the velocity reverses, as it must.)
//!
//! Integration: each communication step is cut into internal steps ≤ `max_step` (default 1 ms,
//! §A.5); at the start of each the total ν, ν̇ are evaluated at the current phase and held to first
//! order over the step (the canonical module's [`PhaseStep`] contract: exact phase for that hold,
//! RK4 / RKMK4 in the transformation systems). At the end of the communication step the outputs are
//! refreshed with the exact ν, ν̇ at the final phase. Nothing in the step allocates.

use super::basis::{RbfBasis, RbfFit, RbfForcing};
use super::canonical::{CanonicalSystem, DmpParams, PhaseStep, Speed, TransformationSystem, DEFAULT_MAX_STEP};
use super::discrete::{self, Demonstration, DiscreteSpec, Scaling};
use super::forcing::Forcing;
use super::quaternion_dmp::{
    self as qd, OrientationDemonstration, OrientationState, OrientationSystem, QuaternionDmp, QuaternionSpec,
};
use super::step_forcing::StepForcing;
use crate::math::quaternion::{make_sign_continuous, Quat};
use nalgebra::{DMatrix, DVector, Vector3};
use serde::{Deserialize, Serialize};

// ------------------------------------------------------------------------------------------------
// Speed profile ν(x) (equations.md §D.1, §D.4)

/// `ν(x) = Σ vⱼ Ψⱼ(x) / Σ Ψⱼ(x)` (equations.md §D.1: the RBF form of §A.3 without the factor x).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpeedProfile {
    pub basis: RbfBasis,
    pub v: Vec<f64>,
}

impl SpeedProfile {
    /// All vⱼ = 1 (§D.1: the initial profile).
    pub fn nominal(basis: RbfBasis) -> Self {
        let n = basis.len();
        Self { basis, v: vec![1.0; n] }
    }
    pub fn check(&self) -> Result<(), String> {
        self.basis.check()?;
        if self.v.len() != self.basis.len() {
            return Err(format!("speed profile: {} weights for {} basis functions", self.v.len(), self.basis.len()));
        }
        if let Some(j) = self.v.iter().position(|v| !v.is_finite()) {
            return Err(format!("speed profile: v[{j}] = {} is not finite", self.v[j]));
        }
        Ok(())
    }
    /// `(ν(x), dν/dx)`. With `Ψⱼ' = −2hⱼ(x − cⱼ)Ψⱼ`: `ν' = (ΣΨⱼ'vⱼ − ν ΣΨⱼ')/ΣΨⱼ`. No allocation.
    #[inline]
    pub fn eval(&self, x: f64) -> (f64, f64) {
        let (c, h, v) = (&self.basis.centres, &self.basis.widths, &self.v);
        let (mut a, mut da, mut ds) = (0.0, 0.0, 0.0);
        let s = self.basis.for_each_scaled(x, |i, p| {
            let dp = -2.0 * h[i] * (x - c[i]) * p;
            a += p * v[i];
            da += dp * v[i];
            ds += dp;
        });
        let nu = a / s;
        (nu, (da - nu * ds) / s)
    }

    /// Speed learning (equations.md §D.4): the vⱼ from ν recorded at phases `phase` by least squares
    /// on the normalised basis, `min ‖Φv − ν‖² + λ‖v − 1‖²`, λ = `ridge` · trace(ΦᵀΦ)/N **[choice: the
    /// ridge pulls towards the nominal speed 1, so basis functions the pass never visited keep ν = 1]**.
    /// Phases are forward phases (a pass that went back and forth gives several ν per phase; least
    /// squares averages them).
    pub fn fit(basis: RbfBasis, phase: &[f64], nu: &[f64], ridge: f64) -> Result<Self, String> {
        basis.check()?;
        if phase.len() != nu.len() || phase.is_empty() {
            return Err(format!("speed learning: {} phases and {} speeds (need equal, ≥ 1)", phase.len(), nu.len()));
        }
        if let Some(k) = phase.iter().zip(nu).position(|(x, v)| !x.is_finite() || !v.is_finite()) {
            return Err(format!("speed learning: sample {k} (x = {}, ν = {}) is not finite", phase[k], nu[k]));
        }
        if !(ridge >= 0.0) {
            return Err(format!("speed learning: ridge = {ridge} must be ≥ 0"));
        }
        let n = basis.len();
        let mut ata = DMatrix::<f64>::zeros(n, n);
        let mut atb = DVector::<f64>::zeros(n);
        let mut row = vec![0.0; n];
        for (x, v) in phase.iter().zip(nu) {
            basis.normalized(*x, &mut row);
            for i in 0..n {
                atb[i] += row[i] * v;
                for j in 0..n {
                    ata[(i, j)] += row[i] * row[j];
                }
            }
        }
        let lambda = ridge.max(1e-12) * ata.trace() / n as f64;
        for i in 0..n {
            ata[(i, i)] += lambda;
            atb[i] += lambda;
        }
        let chol = ata.cholesky().ok_or("speed learning: the normal equations are not positive definite")?;
        let v = chol.solve(&atb).iter().copied().collect();
        let out = Self { basis, v };
        out.check()?;
        Ok(out)
    }
}

// ------------------------------------------------------------------------------------------------
// 3-D position DMP with a settable state

/// Run-time state of a [`PositionDmp`] (Copy: switching direction and FMU-state round trips do not
/// allocate). `z = τ ẏ/ν_run`; yd, ydd are the streamed outputs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PositionState {
    pub y: [f64; 3],
    pub z: [f64; 3],
    pub yd: [f64; 3],
    pub ydd: [f64; 3],
    pub start: [f64; 3],
    pub goal: [f64; 3],
    pub started: bool,
}

/// The discrete DMP of equations.md §A.2 (ν as in §D.1) in exactly 3 dimensions, with the same RK4
/// step as [`discrete::DiscreteDmp`] but a `Copy` state that can be set mid-motion without
/// allocating (needed by the reversal of §D.1, which starts the other DMP at the current position
/// with the velocity reversed).
#[derive(Debug)]
pub struct PositionDmp<F: ?Sized + Forcing = dyn Forcing> {
    spec: DiscreteSpec,
    state: PositionState,
    s: [f64; 3],
    /// The forcing term at the phases of the current step (step_forcing.rs).
    fs: StepForcing<[f64; 3]>,
    forcing: Box<F>,
}

fn arr3(v: &[f64]) -> [f64; 3] {
    [v[0], v[1], v[2]]
}

impl<F: ?Sized + Forcing> PositionDmp<F> {
    pub fn new(spec: DiscreteSpec, forcing: Box<F>) -> Result<Self, String> {
        spec.check()?;
        if spec.dims() != 3 || forcing.dims() != 3 {
            return Err(format!(
                "position DMP: {} dimensions and a forcing term of {}, 3 are needed",
                spec.dims(),
                forcing.dims()
            ));
        }
        let (start, goal) = (arr3(&spec.start), arr3(&spec.goal));
        let state = PositionState { y: start, z: [0.0; 3], yd: [0.0; 3], ydd: [0.0; 3], start, goal, started: false };
        let mut d = Self { spec, state, s: [1.0; 3], fs: StepForcing::new([0.0; 3]), forcing };
        d.update_scaling();
        let tau = d.spec.params.tau;
        d.advance(&PhaseStep { h: 0.0, tau, x: [1.0; 3], nu: [1.0; 3], nu_dot: 0.0 });
        Ok(d)
    }
    pub fn spec(&self) -> &DiscreteSpec {
        &self.spec
    }
    pub fn forcing(&self) -> &F {
        &self.forcing
    }
    pub fn state(&self) -> &PositionState {
        &self.state
    }
    /// Restores a state (no allocation). Outputs are those stored in the state.
    pub fn set_state(&mut self, s: &PositionState) {
        self.state = *s;
        self.update_scaling();
        self.fs.invalidate();
    }
    pub fn y(&self) -> Vector3<f64> {
        Vector3::from(self.state.y)
    }
    pub fn yd(&self) -> Vector3<f64> {
        Vector3::from(self.state.yd)
    }
    pub fn ydd(&self) -> Vector3<f64> {
        Vector3::from(self.state.ydd)
    }
    /// Run-time goal change (§A.6); with amplitude scaling s = g − y₀ follows.
    pub fn set_goal(&mut self, goal: [f64; 3]) -> Result<(), String> {
        if goal.iter().any(|g| !g.is_finite()) {
            return Err("position DMP: the goal must be finite".into());
        }
        self.state.goal = goal;
        self.update_scaling();
        Ok(())
    }
    /// Start override, only before the first step.
    pub fn set_start(&mut self, start: [f64; 3]) -> Result<(), String> {
        if self.state.started {
            return Err("position DMP: the start can only be overridden before the motion starts (reset first)".into());
        }
        if start.iter().any(|g| !g.is_finite()) {
            return Err("position DMP: the start must be finite".into());
        }
        self.state.start = start;
        self.state.y = start;
        self.state.z = [0.0; 3];
        self.update_scaling();
        Ok(())
    }
    /// The amplitude scaling's start only (the reverse DMP's y₀ is the forward goal; it moves with
    /// goal changes also after the motion started).
    fn set_scaling_start(&mut self, start: [f64; 3]) {
        self.state.start = start;
        self.update_scaling();
    }
    pub fn reset(&mut self) {
        self.state.y = self.state.start;
        self.state.z = [0.0; 3];
        self.state.started = false;
        self.fs.invalidate();
    }
    fn update_scaling(&mut self) {
        for d in 0..3 {
            self.s[d] = match self.spec.scaling {
                Scaling::Amplitude => self.state.goal[d] - self.state.start[d],
                Scaling::None => 1.0,
            };
        }
    }
    /// `ẏ = ν z/τ`, `ÿ = ν²[α_z(β_z(g − y) − z) + s f]/τ² + ν̇ z/τ` (equations.md §D.1).
    fn outputs(&mut self, nu: f64, nu_dot: f64, tau: f64) {
        let p = self.spec.params;
        let st = &mut self.state;
        for d in 0..3 {
            let acc = p.alpha_z * (p.beta_z * (st.goal[d] - st.y[d]) - st.z[d]) + self.s[d] * self.fs.f1[d];
            st.yd[d] = nu * st.z[d] / tau;
            st.ydd[d] = nu * nu * acc / (tau * tau) + nu_dot * st.z[d] / tau;
        }
    }
}

impl<F: ?Sized + Forcing> TransformationSystem for PositionDmp<F> {
    fn advance(&mut self, step: &PhaseStep) {
        let tau = step.tau;
        if step.h == 0.0 {
            self.fs.at(&*self.forcing, step.x[2]);
            self.outputs(step.nu[2], step.nu_dot, tau);
            return;
        }
        self.state.started = true;
        self.fs.step(&*self.forcing, &step.x);
        let p = self.spec.params;
        let h = step.h;
        let [n0, nm, n1] = step.nu;
        let st = &mut self.state;
        for d in 0..3 {
            let (g, s) = (st.goal[d], self.s[d]);
            // equations.md §A.2 with ν (§D.1): (ẏ, ż) = (ν z/τ, ν [α_z(β_z(g − y) − z) + s f]/τ).
            let rhs = |y: f64, z: f64, nu: f64, f: f64| {
                (nu * z / tau, nu * (p.alpha_z * (p.beta_z * (g - y) - z) + s * f) / tau)
            };
            let (y, z) = (st.y[d], st.z[d]);
            let k1 = rhs(y, z, n0, self.fs.f0[d]);
            let k2 = rhs(y + 0.5 * h * k1.0, z + 0.5 * h * k1.1, nm, self.fs.fm[d]);
            let k3 = rhs(y + 0.5 * h * k2.0, z + 0.5 * h * k2.1, nm, self.fs.fm[d]);
            let k4 = rhs(y + h * k3.0, z + h * k3.1, n1, self.fs.f1[d]);
            st.y[d] = y + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            st.z[d] = z + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        }
        self.outputs(n1, step.nu_dot, tau);
    }
}

// ------------------------------------------------------------------------------------------------
// Learning configuration and the pose pair

/// How an SS-DMP is learned (stored in the model so that refinement can re-encode the same way).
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

/// Forward and reverse pose DMPs (equations.md §D.1, seed 004 footnote 2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PosePairModel {
    pub forward: PoseModel,
    /// Learned on the time-reversed demonstration.
    pub reverse: PoseModel,
}

/// A system the [`SpeedScaledPhase`] can run in either direction.
pub trait ReversibleSystem: TransformationSystem {
    /// Switches to the reverse (`true`) or forward DMP, starting it at the current state with the
    /// velocity state reversed (equations.md §D.1). A no-op when already in that direction.
    fn set_reversed(&mut self, reversed: bool);
}

/// Run-time state of a [`PosePair`] (Copy; FMU-state round trips).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PosePairState {
    pub forward_position: PositionState,
    pub forward_orientation: OrientationState,
    pub reverse_position: PositionState,
    pub reverse_orientation: OrientationState,
    pub reversed: bool,
}

/// Position + quaternion DMP, forward and reverse (equations.md §D.1). Start/goal are kept mirrored:
/// the reverse DMP's start is the forward goal and its goal the forward start.
#[derive(Debug)]
pub struct PosePair<F: ?Sized + Forcing = RbfForcing> {
    fwd_p: PositionDmp<F>,
    fwd_q: QuaternionDmp<F>,
    rev_p: PositionDmp<F>,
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
) -> Result<(PositionDmp<RbfForcing>, QuaternionDmp<RbfForcing>), String> {
    if p.len() != t.len() || q.len() != t.len() {
        return Err(format!(
            "Cartesian demonstration: {} times, {} positions, {} orientations",
            t.len(),
            p.len(),
            q.len()
        ));
    }
    let y: Vec<Vec<f64>> = (0..3).map(|i| p.iter().map(|v| v[i]).collect()).collect();
    let (spec, data) = discrete::forcing_targets(&Demonstration::new(t, &y), cfg.params, cfg.scaling)?;
    let fp = RbfForcing::fit(RbfBasis::new(cfg.n_basis, spec.params.alpha_x, cfg.overlap)?, &data, cfg.fit)?;
    let pos = PositionDmp::new(spec, Box::new(fp))?;
    let ori = qd::learn_rbf(&OrientationDemonstration { t, q }, cfg.params, cfg.n_basis, cfg.overlap, cfg.fit)?;
    Ok((pos, ori))
}

impl PosePair<RbfForcing> {
    /// Learns the forward pair on (t, p, q) and the reverse pair on the time-reversed samples
    /// (equations.md §D.1). Quaternions are normalised and made sign-continuous by the learner.
    pub fn learn(t: &[f64], p: &[Vector3<f64>], q: &[Quat], cfg: &SsConfig) -> Result<Self, String> {
        let (fwd_p, fwd_q) = learn_pose(t, p, q, cfg)?;
        let tr = reversed_times(t);
        let pr: Vec<Vector3<f64>> = p.iter().rev().copied().collect();
        let qr: Vec<Quat> = q.iter().rev().copied().collect();
        let (rev_p, rev_q) = learn_pose(&tr, &pr, &qr, cfg).map_err(|e| format!("reversed demonstration: {e}"))?;
        Self::from_parts(fwd_p, fwd_q, rev_p, rev_q)
    }
    pub fn model(&self) -> PosePairModel {
        let m = |p: &PositionDmp<RbfForcing>, q: &QuaternionDmp<RbfForcing>| PoseModel {
            position: p.spec().clone(),
            position_forcing: p.forcing().clone(),
            orientation: *q.spec(),
            orientation_forcing: q.forcing().clone(),
        };
        PosePairModel { forward: m(&self.fwd_p, &self.fwd_q), reverse: m(&self.rev_p, &self.rev_q) }
    }
    pub fn from_model(m: &PosePairModel) -> Result<Self, String> {
        let build = |m: &PoseModel| -> Result<(PositionDmp<RbfForcing>, QuaternionDmp<RbfForcing>), String> {
            m.position_forcing.check()?;
            m.orientation_forcing.check()?;
            Ok((
                PositionDmp::new(m.position.clone(), Box::new(m.position_forcing.clone()))?,
                QuaternionDmp::new(m.orientation, Box::new(m.orientation_forcing.clone()))?,
            ))
        };
        let (fp, fq) = build(&m.forward).map_err(|e| format!("forward pose DMP: {e}"))?;
        let (rp, rq) = build(&m.reverse).map_err(|e| format!("reverse pose DMP: {e}"))?;
        Self::from_parts(fp, fq, rp, rq)
    }
}

impl<F: ?Sized + Forcing> PosePair<F> {
    /// Checks that all four systems share α_x and τ (one canonical system drives them, §D.1).
    pub fn from_parts(
        fwd_p: PositionDmp<F>,
        fwd_q: QuaternionDmp<F>,
        rev_p: PositionDmp<F>,
        rev_q: QuaternionDmp<F>,
    ) -> Result<Self, String> {
        let p = fwd_p.spec().params;
        for (name, o) in [
            ("forward orientation", fwd_q.spec().params),
            ("reverse position", rev_p.spec().params),
            ("reverse orientation", rev_q.spec().params),
        ] {
            if (o.alpha_x - p.alpha_x).abs() > 1e-12 * p.alpha_x || (o.tau - p.tau).abs() > 1e-9 * p.tau {
                return Err(format!(
                    "pose DMP pair: the {name} DMP has α_x = {}, τ = {} but the forward position DMP α_x = {}, τ = {}",
                    o.alpha_x, o.tau, p.alpha_x, p.tau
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
        let (s, g) = (self.fwd_p.state.start, self.fwd_p.state.goal);
        self.rev_p.state.goal = s;
        self.rev_p.set_scaling_start(g);
        let fq = *self.fwd_q.orientation_state();
        let r = self.rev_q.orientation_state_mut();
        r.goal = fq.start;
        r.start = fq.goal;
        self.rev_q.changed();
    }
    pub fn reversed(&self) -> bool {
        self.reversed
    }
    fn active_p(&self) -> &PositionDmp<F> {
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
        self.active_p().y()
    }
    pub fn v(&self) -> Vector3<f64> {
        self.active_p().yd()
    }
    pub fn a(&self) -> Vector3<f64> {
        self.active_p().ydd()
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
        (Vector3::from(self.fwd_p.state.goal), self.fwd_q.orientation_state().goal)
    }
    pub fn start(&self) -> (Vector3<f64>, Quat) {
        (Vector3::from(self.fwd_p.state.start), self.fwd_q.orientation_state().start)
    }
    /// Run-time goal change of the forward motion (§A.6); the reverse DMP's start follows.
    pub fn set_goal(&mut self, p: &Vector3<f64>, q: Quat) -> Result<(), String> {
        self.fwd_p.set_goal([p.x, p.y, p.z])?;
        self.fwd_q.set_goal(q)?;
        self.mirror_ends();
        Ok(())
    }
    /// Start override before the motion starts; the reverse DMP's goal follows.
    pub fn set_start(&mut self, p: &Vector3<f64>, q: Quat) -> Result<(), String> {
        if self.reversed || self.fwd_p.state.started || self.fwd_q.orientation_state().started {
            return Err("pose DMP: the start can only be overridden before the motion starts (reset first)".into());
        }
        self.fwd_p.set_start([p.x, p.y, p.z])?;
        self.fwd_q.set_start(q)?;
        self.mirror_ends();
        Ok(())
    }
    /// Forward, at rest at the start (goals kept).
    pub fn reset(&mut self) {
        self.fwd_p.reset();
        self.fwd_q.reset();
        self.rev_p.reset();
        self.rev_q.reset();
        self.reversed = false;
    }
    pub fn state(&self) -> PosePairState {
        PosePairState {
            forward_position: self.fwd_p.state,
            forward_orientation: *self.fwd_q.orientation_state(),
            reverse_position: self.rev_p.state,
            reverse_orientation: *self.rev_q.orientation_state(),
            reversed: self.reversed,
        }
    }
    pub fn set_state(&mut self, s: &PosePairState) {
        self.fwd_p.set_state(&s.forward_position);
        self.rev_p.set_state(&s.reverse_position);
        self.fwd_q.set_state(&s.forward_orientation);
        self.rev_q.set_state(&s.reverse_orientation);
        self.reversed = s.reversed;
    }
}

impl<F: ?Sized + Forcing> TransformationSystem for PosePair<F> {
    fn advance(&mut self, step: &PhaseStep) {
        if self.reversed {
            self.rev_p.advance(step);
            self.rev_q.advance(step);
        } else {
            self.fwd_p.advance(step);
            self.fwd_q.advance(step);
        }
    }
}

impl<F: ?Sized + Forcing> ReversibleSystem for PosePair<F> {
    /// equations.md §D.1: the other DMP starts at the current pose with the velocity reversed
    /// (`z → −z`, `η → −η`); see the module documentation for why this makes the streamed velocity
    /// and acceleration continuous. Start/goal of the target DMP are the mirrored ones already.
    fn set_reversed(&mut self, reversed: bool) {
        if reversed == self.reversed {
            return;
        }
        let Self { fwd_p, fwd_q, rev_p, rev_q, .. } = self;
        let (src_p, dst_p, src_q, dst_q) =
            if reversed { (&*fwd_p, rev_p, &*fwd_q, rev_q) } else { (&*rev_p, fwd_p, &*rev_q, fwd_q) };
        let sp = src_p.state;
        let d = &mut dst_p.state;
        d.y = sp.y;
        d.z = sp.z.map(|z| -z);
        d.yd = sp.yd;
        d.ydd = sp.ydd;
        d.started = true;
        dst_p.fs.invalidate();
        let sq = *src_q.orientation_state();
        let d = dst_q.orientation_state_mut();
        d.q = sq.q;
        d.eta = sq.eta.map(|e| -e);
        d.omega = sq.omega;
        d.omega_dot = sq.omega_dot;
        d.started = true;
        dst_q.changed();
        self.reversed = reversed;
    }
}

// ------------------------------------------------------------------------------------------------
// The speed-scaled phase

/// Run-time state of a [`SpeedScaledPhase`] (Copy; FMU-state round trips).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PhaseState {
    /// Phase of the running DMP (forward or reverse).
    pub x: f64,
    pub t: f64,
    pub reversed: bool,
    pub nu: f64,
    pub nu_dot: f64,
}

/// One canonical system (§A.1) with the speed profile ν(x) (§D.1) and the direction logic of the
/// reverse execution. See the module documentation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpeedScaledPhase {
    canon: CanonicalSystem,
    pub profile: SpeedProfile,
    /// Largest internal step (default 1 ms, §A.5).
    pub max_step: f64,
    reversed: bool,
    nu: f64,
    nu_dot: f64,
}

impl SpeedScaledPhase {
    pub fn new(params: DmpParams, profile: SpeedProfile) -> Result<Self, String> {
        params.check()?;
        profile.check()?;
        Ok(Self {
            canon: params.canonical(),
            profile,
            max_step: DEFAULT_MAX_STEP,
            reversed: false,
            nu: 1.0,
            nu_dot: 0.0,
        })
    }
    pub fn tau(&self) -> f64 {
        self.canon.tau
    }
    /// The canonical system (its phase is that of the running DMP; its `max_step` is not used —
    /// [`Self::max_step`] is).
    pub fn canonical(&self) -> &CanonicalSystem {
        &self.canon
    }
    /// Mutable access, e.g. for temporal scaling (`tau`, §A.6) by a user of the plain canonical API.
    pub fn canonical_mut(&mut self) -> &mut CanonicalSystem {
        &mut self.canon
    }
    /// Temporal scaling at run time (§A.6; both directions share it).
    pub fn set_tau(&mut self, tau: f64) -> Result<(), String> {
        if !(tau > 0.0) || !tau.is_finite() {
            return Err(format!("τ = {tau} must be finite and > 0"));
        }
        self.canon.tau = tau;
        Ok(())
    }
    pub fn alpha_x(&self) -> f64 {
        self.canon.alpha_x
    }
    /// `x_T = exp(−α_x T/τ) = exp(−α_x)` with τ = T as learned (§D.1).
    pub fn x_end(&self) -> f64 {
        (-self.canon.alpha_x).exp()
    }
    /// The phase of the running DMP.
    pub fn x(&self) -> f64 {
        self.canon.x()
    }
    /// The forward phase `x_f` (`x_T / x_rev` while reversed): what ν(x) and "phase" outputs use.
    pub fn forward_phase(&self) -> f64 {
        if self.reversed {
            self.x_end() / self.canon.x()
        } else {
            self.canon.x()
        }
    }
    /// Wall time since reset.
    pub fn t(&self) -> f64 {
        self.canon.t()
    }
    pub fn reversed(&self) -> bool {
        self.reversed
    }
    /// The total (signed) ν and ν̇ of the last output refresh.
    pub fn nu(&self) -> f64 {
        self.nu
    }
    pub fn nu_dot(&self) -> f64 {
        self.nu_dot
    }
    /// Forward and the forward phase has reached x_T (t ≥ τ at nominal speed).
    pub fn done(&self) -> bool {
        !self.reversed && self.canon.x() <= self.x_end() * (1.0 + 1e-12)
    }
    /// Reversed and back at the start phase.
    pub fn at_start(&self) -> bool {
        self.reversed && self.canon.x() <= self.x_end() * (1.0 + 1e-12)
    }
    pub fn reset(&mut self) {
        self.canon.reset();
        self.reversed = false;
        self.nu = 1.0;
        self.nu_dot = 0.0;
    }
    pub fn state(&self) -> PhaseState {
        PhaseState { x: self.canon.x(), t: self.canon.t(), reversed: self.reversed, nu: self.nu, nu_dot: self.nu_dot }
    }
    pub fn set_state(&mut self, s: &PhaseState) {
        self.canon.set_state(s.x, s.t);
        self.reversed = s.reversed;
        self.nu = s.nu;
        self.nu_dot = s.nu_dot;
    }

    /// Total `(ν, ν̇)` at the current phase for the external factor `ext_nu`, `ext_nu_dot` (§D.1):
    /// `ν = ν_ext ν(x_f)`, `ν̇ = ν̇_ext ν(x_f) + ν_ext ν'(x_f) ẋ_f`, `ẋ_f = −ν α_x x_f/τ`.
    pub fn total_speed(&self, ext_nu: f64, ext_nu_dot: f64) -> (f64, f64) {
        let xf = self.forward_phase();
        let (pv, dpv) = self.profile.eval(xf);
        let nu = ext_nu * pv;
        let xf_dot = -nu * self.canon.alpha_x * xf / self.canon.tau;
        (nu, ext_nu_dot * pv + ext_nu * dpv * xf_dot)
    }

    fn switch(&mut self, reversed: bool, systems: &mut [&mut dyn ReversibleSystem]) {
        // §D.1: x_rev = x_T / x (and back the same way), clamped to the DMP's start x ≤ 1.
        let xm = (self.x_end() / self.canon.x()).min(1.0);
        self.canon.set_state(xm, self.canon.t());
        self.reversed = reversed;
        for s in systems.iter_mut() {
            s.set_reversed(reversed);
        }
    }

    /// Advances the phase and `systems` by `dt` with the external speed `ext` (ν_ext(t₀ + s) =
    /// ext.nu + ext.nu_dot s over the step), switching direction where the total ν changes sign.
    /// Allocation-free.
    pub fn step(&mut self, dt: f64, ext: Speed, systems: &mut [&mut dyn ReversibleSystem]) {
        // The running (ν, ν̇) the systems' outputs were last computed with, at the current phase.
        let mut last = None;
        if dt > 0.0 {
            // (1 − 1e-12): a step that is an integer multiple of max_step is not cut once more by rounding.
            let n = (dt / self.max_step * (1.0 - 1e-12)).ceil().max(1.0) as usize;
            let h = dt / n as f64;
            let (ax, tau) = (self.canon.alpha_x, self.canon.tau);
            for i in 0..n {
                let (nu, nu_dot) = self.total_speed(ext.nu + ext.nu_dot * (i as f64 * h), ext.nu_dot);
                let want = if nu < 0.0 {
                    true
                } else if nu > 0.0 {
                    false
                } else {
                    self.reversed
                };
                if want != self.reversed {
                    self.switch(want, systems);
                }
                let sg = if self.reversed { -1.0 } else { 1.0 };
                let (n0, nd) = (sg * nu, sg * nu_dot);
                let x0 = self.canon.x();
                // Exact phase for the first-order hold ν_run(s) = n0 + nd s (as CanonicalSystem::phase_after).
                let xa = |s: f64| x0 * (-ax * (n0 * s + 0.5 * nd * s * s) / tau).exp();
                let step = PhaseStep {
                    h,
                    tau,
                    x: [x0, xa(0.5 * h), xa(h)],
                    nu: [n0, n0 + 0.5 * nd * h, n0 + nd * h],
                    nu_dot: nd,
                };
                for s in systems.iter_mut() {
                    s.advance(&step);
                }
                self.canon.set_state(step.x[2], self.canon.t() + h);
                last = Some((step.nu[2], nd));
            }
        }
        let end = Speed { nu: ext.nu + ext.nu_dot * dt.max(0.0), nu_dot: ext.nu_dot };
        // The outputs of the last internal step already hold when the exact ν, ν̇ at the end equal
        // the held ones (e.g. constant ν with a flat profile): skip re-evaluating every forcing term.
        let (nu, nu_dot) = self.total_speed(end.nu, end.nu_dot);
        let sg = if self.reversed { -1.0 } else { 1.0 };
        if last == Some((sg * nu, sg * nu_dot)) {
            self.nu = nu;
            self.nu_dot = nu_dot;
        } else {
            self.refresh(end, systems);
        }
    }

    /// Recomputes the systems' outputs at the current phase with the exact total ν, ν̇ (no switch).
    pub fn refresh(&mut self, ext: Speed, systems: &mut [&mut dyn ReversibleSystem]) {
        let (nu, nu_dot) = self.total_speed(ext.nu, ext.nu_dot);
        self.nu = nu;
        self.nu_dot = nu_dot;
        let sg = if self.reversed { -1.0 } else { 1.0 };
        let x = self.canon.x();
        let step = PhaseStep { h: 0.0, tau: self.canon.tau, x: [x; 3], nu: [sg * nu; 3], nu_dot: sg * nu_dot };
        for s in systems.iter_mut() {
            s.advance(&step);
        }
    }
}

// ------------------------------------------------------------------------------------------------
// The speed-scaled Cartesian DMP

/// Model file content of an [`SsCartesianDmp`] (serde).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SsCartesianModel {
    pub config: SsConfig,
    pub pose: PosePairModel,
    pub speed: SpeedProfile,
}

/// Run-time state (Copy; FMU-state round trips).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SsCartesianState {
    pub phase: PhaseState,
    pub pose: PosePairState,
}

/// A sampled run of an [`SsCartesianDmp`] (allocates; offline use).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CartesianRollout {
    pub t: Vec<f64>,
    /// Forward phase x_f.
    pub x: Vec<f64>,
    /// Total signed ν.
    pub nu: Vec<f64>,
    pub reversed: Vec<bool>,
    pub p: Vec<Vector3<f64>>,
    pub v: Vec<Vector3<f64>>,
    pub a: Vec<Vector3<f64>>,
    pub q: Vec<Quat>,
    pub omega: Vec<Vector3<f64>>,
    pub omega_dot: Vec<Vector3<f64>>,
}

/// Speed-scaled Cartesian DMP (equations.md §D.1): position + quaternion DMP on one phase with
/// ν = ν_ext · ν(x), reverse execution for ν < 0.
#[derive(Debug)]
pub struct SsCartesianDmp<F: ?Sized + Forcing = RbfForcing> {
    config: SsConfig,
    phase: SpeedScaledPhase,
    pose: PosePair<F>,
}

impl SsCartesianDmp<RbfForcing> {
    /// Learns forward and reverse pairs from one demonstration (equations.md §A.4, §C.1, §D.1) with
    /// the nominal speed profile ν(x) = 1.
    pub fn learn(t: &[f64], p: &[Vector3<f64>], q: &[Quat], config: SsConfig) -> Result<Self, String> {
        let pose = PosePair::learn(t, p, q, &config)?;
        let params = pose.params();
        let profile = SpeedProfile::nominal(RbfBasis::new(config.n_speed_basis, params.alpha_x, config.overlap)?);
        Ok(Self { config, phase: SpeedScaledPhase::new(params, profile)?, pose })
    }
    pub fn model(&self) -> SsCartesianModel {
        SsCartesianModel { config: self.config, pose: self.pose.model(), speed: self.phase.profile.clone() }
    }
    pub fn from_model(m: &SsCartesianModel) -> Result<Self, String> {
        let pose = PosePair::from_model(&m.pose)?;
        Ok(Self { config: m.config, phase: SpeedScaledPhase::new(pose.params(), m.speed.clone())?, pose })
    }

    /// Speed learning (equations.md §D.4): replaces ν(x) by the least-squares fit of ν recorded at
    /// forward phases during a pass (e.g. the `x` and `nu` of a [`CartesianRollout`] driven by the
    /// guidance speed of §D.2).
    pub fn learn_speed(&mut self, phase: &[f64], nu: &[f64]) -> Result<(), String> {
        let basis = self.phase.profile.basis.clone();
        self.phase.profile = SpeedProfile::fit(basis, phase, nu, self.config.speed_ridge)?;
        Ok(())
    }

    /// The nominal trajectory of the current model (reset, ν_ext = 1, over τ), sampled every `dt`
    /// (the `p_n`, `q_n` of §D.3 at the phases `x`). Leaves the DMP reset.
    pub fn nominal(&mut self, dt: f64) -> CartesianRollout {
        let tau = self.phase.tau();
        let r = self.rollout(dt, tau, |_| Speed::NOMINAL);
        self.reset();
        r
    }

    /// One refinement cycle (equations.md §D.3): the nominal trajectory at the phases of `nominal`
    /// (a [`Self::nominal`] rollout) is moved towards `measured` (same phases) by ζ and re-encoded as
    /// an SS-DMP with this model's configuration and speed profile.
    /// Returns the new SS-DMP and the updated trajectory it encodes.
    pub fn refined(
        &self,
        nominal: &CartesianRollout,
        measured_p: &[Vector3<f64>],
        measured_q: &[Quat],
        zeta: f64,
    ) -> Result<(Self, PoseSamples), String> {
        let (p, q) = refine(&nominal.p, &nominal.q, measured_p, measured_q, zeta)?;
        let mut out = Self::learn(&nominal.t, &p, &q, self.config)?;
        out.phase.profile = self.phase.profile.clone();
        Ok((out, (p, q)))
    }
}

impl<F: ?Sized + Forcing> SsCartesianDmp<F> {
    pub fn from_parts(config: SsConfig, pose: PosePair<F>, profile: SpeedProfile) -> Result<Self, String> {
        Ok(Self { config, phase: SpeedScaledPhase::new(pose.params(), profile)?, pose })
    }
    pub fn config(&self) -> &SsConfig {
        &self.config
    }
    pub fn phase(&self) -> &SpeedScaledPhase {
        &self.phase
    }
    pub fn phase_mut(&mut self) -> &mut SpeedScaledPhase {
        &mut self.phase
    }
    pub fn pose(&self) -> &PosePair<F> {
        &self.pose
    }
    pub fn pose_mut(&mut self) -> &mut PosePair<F> {
        &mut self.pose
    }
    /// One communication step with the external speed factor (allocation-free).
    pub fn step(&mut self, dt: f64, ext: Speed) {
        let Self { phase, pose, .. } = self;
        phase.step(dt, ext, &mut [pose]);
    }
    pub fn reset(&mut self) {
        self.phase.reset();
        self.pose.reset();
        let Self { phase, pose, .. } = self;
        phase.refresh(Speed::NOMINAL, &mut [pose]);
    }
    pub fn state(&self) -> SsCartesianState {
        SsCartesianState { phase: self.phase.state(), pose: self.pose.state() }
    }
    pub fn set_state(&mut self, s: &SsCartesianState) {
        self.phase.set_state(&s.phase);
        self.pose.set_state(&s.pose);
    }
    /// Resets, then samples every `dt` for `duration`; `ext(t)` is the external speed of the step
    /// starting at t (sample 0 is the state after reset, refreshed with `ext(0)`).
    pub fn rollout(&mut self, dt: f64, duration: f64, mut ext: impl FnMut(f64) -> Speed) -> CartesianRollout {
        self.reset();
        let steps = (duration / dt).round() as usize;
        let mut r = CartesianRollout::default();
        {
            let Self { phase, pose, .. } = self;
            phase.refresh(ext(0.0), &mut [pose]);
        }
        for k in 0..=steps {
            if k > 0 {
                self.step(dt, ext((k - 1) as f64 * dt));
            }
            r.t.push(k as f64 * dt);
            r.x.push(self.phase.forward_phase());
            r.nu.push(self.phase.nu());
            r.reversed.push(self.phase.reversed());
            r.p.push(self.pose.p());
            r.v.push(self.pose.v());
            r.a.push(self.pose.a());
            r.q.push(self.pose.q());
            r.omega.push(self.pose.omega());
            r.omega_dot.push(self.pose.omega_dot());
        }
        r
    }
}

// ------------------------------------------------------------------------------------------------
// Refinement (§D.3)

/// Sampled positions and orientations (same length).
pub type PoseSamples = (Vec<Vector3<f64>>, Vec<Quat>);

/// The refinement update of equations.md §D.3 (seed 004 eq. 19–20), sample by sample at common phases:
/// `p_new = p_n + ζ (p − p_n)`, `q_new = exp(ζ log(q * q̄_n)) * q_n` with the w < 0 flip of
/// `q * q̄_n` (shortest rotation; then this is slerp(q_n, q, ζ)), 0 ≤ ζ ≤ 1. The result is made
/// sign-continuous (with ζ = 1 a sample may come out as −q; compare modulo sign).
pub fn refine(
    p_n: &[Vector3<f64>],
    q_n: &[Quat],
    p: &[Vector3<f64>],
    q: &[Quat],
    zeta: f64,
) -> Result<PoseSamples, String> {
    if !(0.0..=1.0).contains(&zeta) {
        return Err(format!("refinement: ζ = {zeta} must be in [0, 1]"));
    }
    let n = p_n.len();
    if q_n.len() != n || p.len() != n || q.len() != n {
        return Err(format!(
            "refinement: nominal has {n} positions and {} orientations, measurement {} and {} (need the same phases)",
            q_n.len(),
            p.len(),
            q.len()
        ));
    }
    let pn: Vec<Vector3<f64>> = p_n.iter().zip(p).map(|(a, b)| a + (b - a) * zeta).collect();
    let mut qn: Vec<Quat> = q_n
        .iter()
        .zip(q)
        .map(|(a, b)| {
            let (a, b) = (a.normalized(), b.normalized());
            (Quat::exp(&((b * a.conj()).shortest().log() * zeta)) * a).normalized()
        })
        .collect();
    if let Some(k) = pn.iter().position(|v| !v.iter().all(|c| c.is_finite())).or(qn.iter().position(|q| !q.is_finite()))
    {
        return Err(format!("refinement: sample {k} is not finite"));
    }
    make_sign_continuous(&mut qn);
    Ok((pn, qn))
}

/// Resamples a recorded trajectory (forward phases `phase`, strictly decreasing) at the phases
/// `at` (e.g. a nominal rollout's), linearly in `ln x` (∝ time at nominal speed) for the position and
/// by slerp for the orientation; phases outside the recorded range take the end samples. For §D.3,
/// whose update needs the measurement "at the same phases".
pub fn resample_at_phases(phase: &[f64], p: &[Vector3<f64>], q: &[Quat], at: &[f64]) -> Result<PoseSamples, String> {
    let n = phase.len();
    if n < 2 || p.len() != n || q.len() != n {
        return Err(format!(
            "resampling: {n} phases, {} positions, {} orientations (need equal, ≥ 2)",
            p.len(),
            q.len()
        ));
    }
    if let Some(k) = phase.windows(2).position(|w| !(w[1] < w[0]) || !(w[1] > 0.0)) {
        return Err(format!("resampling: the recorded phase must decrease strictly and stay > 0 (sample {})", k + 1));
    }
    let mut out_p = Vec::with_capacity(at.len());
    let mut out_q = Vec::with_capacity(at.len());
    let mut j = 0;
    for &x in at {
        if x >= phase[0] {
            out_p.push(p[0]);
            out_q.push(q[0]);
            continue;
        }
        if x <= phase[n - 1] {
            out_p.push(p[n - 1]);
            out_q.push(q[n - 1]);
            continue;
        }
        if !(phase[j] >= x) {
            j = 0;
        }
        while phase[j + 1] > x {
            j += 1;
        }
        let (s0, s1, s) = (-phase[j].ln(), -phase[j + 1].ln(), -x.ln());
        let w = (s - s0) / (s1 - s0);
        out_p.push(p[j] + (p[j + 1] - p[j]) * w);
        let (a, b) = (q[j].normalized(), q[j + 1].normalized());
        out_q.push(Quat::exp(&((b * a.conj()).shortest().log() * w)) * a);
    }
    make_sign_continuous(&mut out_q);
    Ok((out_p, out_q))
}

#[cfg(test)]
mod tests;
