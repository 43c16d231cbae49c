//! Discrete DMP in D dimensions sharing one canonical system (docs/methods.md §A): learning from one
//! demonstration into [`ForcingData`] (so that any [`Forcing`] — RBF/LWR or GPR — can be fitted),
//! and an allocation-free RK4 step with run-time goal change, start override and speed ν (§D.1).

use super::basis::{RbfBasis, RbfFit, RbfForcing};
use super::canonical::{CanonicalSystem, DmpParams, PhaseStep, Speed, TransformationSystem};
use super::forcing::{Forcing, ForcingData};
use super::step_forcing::StepForcing;
use crate::dmp::error::DmpError;
use crate::dmp::error::{invalid, state_mismatch};
use serde::{Deserialize, Serialize};

/// With [`Scaling::Amplitude`] a dimension whose `|g − y₀|` is below this fraction of the
/// demonstration's range in that dimension (or below 1e-12) uses `s = 1` instead: `s = g − y₀` would
/// amplify the learned shape by more than 1/ratio under goal changes (docs/methods.md §A.2).
pub const AMPLITUDE_MIN_RATIO: f64 = 0.01;

/// Amplitude scaling `s` of the forcing term (docs/methods.md §A.2 **[choice: a model option]**).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Scaling {
    /// `s = g − y₀` (seed 002, the default): the shape scales with the start–goal distance; per
    /// dimension, `s = 1` where the demonstration's `|g − y₀|` is tiny ([`AMPLITUDE_MIN_RATIO`];
    /// loops, arcs), recorded in [`DiscreteSpec::unit_scaling`].
    Amplitude,
    /// `s = 1` (seed 004 eq. 6).
    None,
}

/// One demonstration, dimension-major: `y[d][k]` is dimension d at time `t[k]`. Velocities and
/// accelerations are computed by central differences unless given (same layout).
#[derive(Clone, Copy, Debug)]
pub struct Demonstration<'a> {
    pub t: &'a [f64],
    pub y: &'a [Vec<f64>],
    pub yd: Option<&'a [Vec<f64>]>,
    pub ydd: Option<&'a [Vec<f64>]>,
}

impl<'a> Demonstration<'a> {
    pub fn new(t: &'a [f64], y: &'a [Vec<f64>]) -> Self {
        Self { t, y, yd: None, ydd: None }
    }
    fn check(&self) -> Result<(), DmpError> {
        crate::math::check_times(self.t, 4).map_err(|e| DmpError::invalid("demonstration", e))?;
        if self.y.is_empty() {
            return Err(invalid!("demonstration", "no dimensions"));
        }
        for (name, v) in [("y", Some(self.y)), ("yd", self.yd), ("ydd", self.ydd)] {
            let Some(v) = v else { continue };
            if v.len() != self.y.len() {
                return Err(invalid!("demonstration", "{name} has {} dimensions, y has {}", v.len(), self.y.len()));
            }
            for (d, c) in v.iter().enumerate() {
                if c.len() != self.t.len() {
                    return Err(invalid!(
                        "demonstration",
                        "{name} dimension {d} has {} samples for {} times",
                        c.len(),
                        self.t.len()
                    ));
                }
                if let Some(k) = c.iter().position(|v| !v.is_finite()) {
                    return Err(invalid!("demonstration", "{name}[{d}][{k}] = {} is not finite", c[k]));
                }
            }
        }
        Ok(())
    }
}

/// Everything of a discrete DMP except its forcing term (serde; part of a model file).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DiscreteSpec {
    pub params: DmpParams,
    pub scaling: Scaling,
    /// y₀ and g of the demonstration (run-time defaults).
    pub start: Vec<f64>,
    pub goal: Vec<f64>,
    /// The dimensions (ascending) that use `s = 1` under [`Scaling::Amplitude`] (docs/methods.md
    /// §A.2); empty (and absent from the file) when every dimension scales.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub unit_scaling: Vec<usize>,
}

impl DiscreteSpec {
    pub fn dims(&self) -> usize {
        self.start.len()
    }
    /// The amplitude factor s of dimension `d` for the given start and goal (docs/methods.md §A.2).
    pub fn scale(&self, d: usize, start: f64, goal: f64) -> f64 {
        match self.scaling {
            Scaling::Amplitude if !self.unit_scaling.contains(&d) => goal - start,
            _ => 1.0,
        }
    }
    pub fn check(&self) -> Result<(), DmpError> {
        self.params.check()?;
        if self.start.is_empty() || self.start.len() != self.goal.len() {
            return Err(invalid!(
                "discrete DMP",
                "start has {} and goal {} dimensions",
                self.start.len(),
                self.goal.len()
            ));
        }
        if self.start.iter().chain(&self.goal).any(|v| !v.is_finite()) {
            return Err(invalid!("discrete DMP", "start and goal must be finite"));
        }
        if self.unit_scaling.windows(2).any(|w| w[0] >= w[1]) || self.unit_scaling.iter().any(|&d| d >= self.dims()) {
            return Err(invalid!(
                "discrete DMP",
                "unit_scaling {:?} must list distinct dimensions below {} in ascending order",
                self.unit_scaling,
                self.dims()
            ));
        }
        Ok(())
    }
}

/// The dimensions of `demo` in which amplitude scaling would be singular (docs/methods.md §A.2):
/// `|g − y₀| < AMPLITUDE_MIN_RATIO` × the dimension's span, or `|g − y₀| ≤ 1e-12`.
pub fn singular_amplitude_dims(demo: &Demonstration) -> Vec<usize> {
    let n = demo.t.len();
    demo.y
        .iter()
        .enumerate()
        .filter(|(_, y)| {
            let (lo, hi) = y.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
            let amp = (y[n - 1] - y[0]).abs();
            !(amp >= AMPLITUDE_MIN_RATIO * (hi - lo)) || !(amp > 1e-12)
        })
        .map(|(d, _)| d)
        .collect()
}

/// The forcing-term targets of one demonstration (docs/methods.md §A.4), t measured from `t[0]`,
/// τ = T = duration, g = last sample, y₀ = first sample, phase `x = exp(−α_x t/τ)`:
/// `f_target = (τ² ÿ − α_z(β_z(g − y) − τ ẏ)) / s`. `params.tau` is replaced by T.
/// With [`Scaling::Amplitude`] the dimensions of [`singular_amplitude_dims`] use s = 1.
pub fn forcing_targets(
    demo: &Demonstration,
    params: DmpParams,
    scaling: Scaling,
) -> Result<(DiscreteSpec, ForcingData), DmpError> {
    demo.check()?;
    let unit = if scaling == Scaling::Amplitude { singular_amplitude_dims(demo) } else { Vec::new() };
    forcing_targets_with(demo, params, scaling, unit)
}

/// [`forcing_targets`] with the unit-scaled dimensions given (several demonstrations of one skill
/// must agree on them; ignored unless `scaling` is [`Scaling::Amplitude`]).
pub fn forcing_targets_with(
    demo: &Demonstration,
    params: DmpParams,
    scaling: Scaling,
    mut unit_scaling: Vec<usize>,
) -> Result<(DiscreteSpec, ForcingData), DmpError> {
    demo.check()?;
    let t = demo.t;
    let n = t.len();
    let tau = t[n - 1] - t[0];
    let params = DmpParams { tau, ..params };
    params.check()?;
    let start: Vec<f64> = demo.y.iter().map(|y| y[0]).collect();
    let goal: Vec<f64> = demo.y.iter().map(|y| y[n - 1]).collect();
    if scaling != Scaling::Amplitude {
        unit_scaling.clear();
    }
    unit_scaling.sort_unstable();
    unit_scaling.dedup();
    let spec = DiscreteSpec { params, scaling, start, goal, unit_scaling };
    spec.check()?;
    let s: Vec<f64> = (0..spec.dims()).map(|d| spec.scale(d, spec.start[d], spec.goal[d])).collect();
    if let Some(d) = (0..spec.dims()).find(|&d| !(s[d].abs() > 1e-12)) {
        return Err(DmpError::SingularAmplitude { dim: d, amplitude: s[d] });
    }
    let phase: Vec<f64> = t.iter().map(|tk| (-params.alpha_x * (tk - t[0]) / tau).exp()).collect();
    let (az, bz) = (params.alpha_z, params.beta_z);
    let goal = &spec.goal;
    let target = demo
        .y
        .iter()
        .enumerate()
        .map(|(d, y)| {
            let yd = demo.yd.map(|v| v[d].clone()).unwrap_or_else(|| crate::math::gradient(t, y));
            let ydd = demo.ydd.map(|v| v[d].clone()).unwrap_or_else(|| crate::math::second_derivative(t, y));
            (0..n).map(|k| (tau * tau * ydd[k] - az * (bz * (goal[d] - y[k]) - tau * yd[k])) / s[d]).collect()
        })
        .collect();
    let data = ForcingData { phase, target };
    data.check()?;
    Ok((spec, data))
}

/// The run-time state of a discrete DMP (FMU-state round trips: [`DiscreteDmp::state`] /
/// [`DiscreteDmp::set_state`]). `z = τ ẏ / ν` is the integrated state; yd, ydd are outputs.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct DiscreteState {
    pub y: Vec<f64>,
    pub z: Vec<f64>,
    pub yd: Vec<f64>,
    pub ydd: Vec<f64>,
    pub start: Vec<f64>,
    pub goal: Vec<f64>,
    /// Set by the first non-empty step; a start override is refused afterwards.
    pub started: bool,
}

impl DiscreteState {
    /// Every vector has `d` entries.
    pub fn has_dims(&self, d: usize) -> bool {
        [self.y.len(), self.z.len(), self.yd.len(), self.ydd.len(), self.start.len(), self.goal.len()]
            .iter()
            .all(|&n| n == d)
    }
}

/// `clone_from` field by field (the derived one would be `*self = source.clone()`, which
/// allocates): [`DiscreteDmp::set_state`] with a state of the same dimensions allocates nothing, as
/// the reversal of docs/methods.md §D.1 in a run-time skill needs.
impl Clone for DiscreteState {
    fn clone(&self) -> Self {
        Self {
            y: self.y.clone(),
            z: self.z.clone(),
            yd: self.yd.clone(),
            ydd: self.ydd.clone(),
            start: self.start.clone(),
            goal: self.goal.clone(),
            started: self.started,
        }
    }
    fn clone_from(&mut self, s: &Self) {
        self.y.clone_from(&s.y);
        self.z.clone_from(&s.z);
        self.yd.clone_from(&s.yd);
        self.ydd.clone_from(&s.ydd);
        self.start.clone_from(&s.start);
        self.goal.clone_from(&s.goal);
        self.started = s.started;
    }
}

/// A sampled rollout, dimension-major like [`Demonstration`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Rollout {
    pub t: Vec<f64>,
    pub x: Vec<f64>,
    pub y: Vec<Vec<f64>>,
    pub yd: Vec<Vec<f64>>,
    pub ydd: Vec<Vec<f64>>,
}

/// Discrete DMP (docs/methods.md §A.2, ν as in §D.1), per dimension:
/// `τ ż = ν [α_z(β_z(g − y) − z) + s f(x)]`, `τ ẏ = ν z`; RK4 per internal step of the canonical system.
/// `F` is any [`Forcing`]: `DiscreteDmp<RbfForcing>` (static) or `DiscreteDmp` = `DiscreteDmp<dyn Forcing>`
/// (a GPR or anything else boxed).
#[derive(Debug)]
pub struct DiscreteDmp<F: ?Sized + Forcing = dyn Forcing> {
    spec: DiscreteSpec,
    state: DiscreteState,
    /// Current amplitude factors s (g − y₀ or 1).
    s: Vec<f64>,
    /// The forcing term at the phases of the current step (step_forcing.rs).
    fs: StepForcing<Vec<f64>>,
    forcing: Box<F>,
}

/// Learns a discrete DMP with an RBF forcing term from one demonstration (docs/methods.md §A.3–A.4).
pub fn learn_rbf(
    demo: &Demonstration,
    params: DmpParams,
    scaling: Scaling,
    n_basis: usize,
    overlap: f64,
    fit: RbfFit,
) -> Result<DiscreteDmp<RbfForcing>, DmpError> {
    let (spec, data) = forcing_targets(demo, params, scaling)?;
    let forcing = RbfForcing::fit(RbfBasis::new(n_basis, spec.params.alpha_x, overlap)?, &data, fit)?;
    DiscreteDmp::new(spec, Box::new(forcing))
}

impl<F: ?Sized + Forcing> DiscreteDmp<F> {
    /// Checks the spec and that `forcing.dims() == spec.dims()`; the state starts at rest at y₀.
    pub fn new(spec: DiscreteSpec, forcing: Box<F>) -> Result<Self, DmpError> {
        spec.check()?;
        let d = spec.dims();
        if forcing.dims() != d {
            return Err(invalid!("discrete DMP", "the forcing term has {} dimensions, the DMP {d}", forcing.dims()));
        }
        let state = DiscreteState {
            y: spec.start.clone(),
            z: vec![0.0; d],
            yd: vec![0.0; d],
            ydd: vec![0.0; d],
            start: spec.start.clone(),
            goal: spec.goal.clone(),
            started: false,
        };
        let mut dmp = Self { spec, state, s: vec![1.0; d], fs: StepForcing::new(vec![0.0; d]), forcing };
        dmp.update_scaling();
        dmp.outputs(1.0, 1.0, 0.0, dmp.spec.params.tau);
        Ok(dmp)
    }
    pub fn dims(&self) -> usize {
        self.spec.dims()
    }
    pub fn spec(&self) -> &DiscreteSpec {
        &self.spec
    }
    pub fn forcing(&self) -> &F {
        &self.forcing
    }
    /// A canonical system with the learned α_x and τ (share it with other systems of the skill).
    pub fn canonical(&self) -> CanonicalSystem {
        self.spec.params.canonical()
    }
    pub fn y(&self) -> &[f64] {
        &self.state.y
    }
    pub fn yd(&self) -> &[f64] {
        &self.state.yd
    }
    pub fn ydd(&self) -> &[f64] {
        &self.state.ydd
    }
    pub fn goal(&self) -> &[f64] {
        &self.state.goal
    }
    pub fn start(&self) -> &[f64] {
        &self.state.start
    }
    pub fn started(&self) -> bool {
        self.state.started
    }
    pub fn state(&self) -> &DiscreteState {
        &self.state
    }
    /// Restores a state taken with [`Self::state`] (no allocation).
    pub fn set_state(&mut self, s: &DiscreteState) -> Result<(), DmpError> {
        let d = self.dims();
        if !s.has_dims(d) {
            return Err(state_mismatch!("discrete DMP", "dimensions do not match the model's {d}"));
        }
        self.state.clone_from(s);
        self.update_scaling();
        self.fs.invalidate();
        Ok(())
    }

    /// Run-time goal change (allowed at any time; docs/methods.md §A.6). With amplitude scaling s = g − y₀
    /// follows the new goal. Outputs are refreshed by the next step (or `CanonicalSystem::refresh`).
    pub fn set_goal(&mut self, goal: &[f64]) -> Result<(), DmpError> {
        if goal.len() != self.dims() || goal.iter().any(|g| !g.is_finite()) {
            return Err(invalid!("discrete DMP", "goal must be {} finite values", self.dims()));
        }
        self.state.goal.copy_from_slice(goal);
        self.update_scaling();
        Ok(())
    }
    /// Start override: sets y₀ and the state (at rest) — only before the first step (after `reset`).
    pub fn set_start(&mut self, start: &[f64]) -> Result<(), DmpError> {
        if self.state.started {
            return Err(DmpError::AlreadyStarted { what: "discrete DMP" });
        }
        if start.len() != self.dims() || start.iter().any(|g| !g.is_finite()) {
            return Err(invalid!("discrete DMP", "start must be {} finite values", self.dims()));
        }
        self.state.start.copy_from_slice(start);
        self.state.y.copy_from_slice(start);
        self.state.z.iter_mut().for_each(|z| *z = 0.0);
        self.update_scaling();
        Ok(())
    }
    /// Sets start and goal (the amplitude scaling follows; the state stays). For a reversed twin
    /// (docs/methods.md §D.1), whose start moves with the forward goal also after the motion started.
    /// Touches nothing when they are unchanged.
    pub(crate) fn set_ends(&mut self, start: &[f64], goal: &[f64]) {
        if self.state.start == start && self.state.goal == goal {
            return;
        }
        self.state.start.copy_from_slice(start);
        self.state.goal.copy_from_slice(goal);
        self.update_scaling();
        self.fs.invalidate();
    }
    /// Continues from `src` (its twin's state) with the velocity state reversed, `z → −z`
    /// (docs/methods.md §D.1); start and goal are kept. No allocation.
    pub(crate) fn take_reversed_state(&mut self, src: &DiscreteState) {
        let st = &mut self.state;
        st.y.copy_from_slice(&src.y);
        for (z, s) in st.z.iter_mut().zip(&src.z) {
            *z = -*s;
        }
        st.yd.copy_from_slice(&src.yd);
        st.ydd.copy_from_slice(&src.ydd);
        st.started = true;
        self.update_scaling();
        self.fs.invalidate();
    }
    /// Back to rest at the current start, keeping the current goal.
    pub fn reset(&mut self) {
        self.state.y.clone_from(&self.state.start);
        self.state.z.iter_mut().for_each(|z| *z = 0.0);
        self.state.started = false;
        self.fs.invalidate();
    }

    fn update_scaling(&mut self) {
        for d in 0..self.s.len() {
            self.s[d] = self.spec.scale(d, self.state.start[d], self.state.goal[d]);
        }
    }

    /// yd, ydd at the current state with f = `f1` (docs/methods.md §D.1):
    /// `ẏ = ν z/τ`, `ÿ = ν² [α_z(β_z(g − y) − z) + s f]/τ² + ν̇ z/τ` (ν̇ z/τ = (ν̇/ν) ẏ, defined at ν = 0).
    fn outputs(&mut self, _x: f64, nu: f64, nu_dot: f64, tau: f64) {
        let p = self.spec.params;
        let st = &mut self.state;
        for d in 0..st.y.len() {
            let acc = p.alpha_z * (p.beta_z * (st.goal[d] - st.y[d]) - st.z[d]) + self.s[d] * self.fs.f1[d];
            st.yd[d] = nu * st.z[d] / tau;
            st.ydd[d] = nu * nu * acc / (tau * tau) + nu_dot * st.z[d] / tau;
        }
    }

    /// Resets, then samples a rollout every `dt` for `duration` with this DMP's own canonical system
    /// and ν = 1 (includes t = 0).
    pub fn rollout(&mut self, dt: f64, duration: f64) -> Rollout {
        let mut canon = self.canonical();
        self.rollout_with(&mut canon, dt, duration, Speed::NOMINAL)
    }

    /// Resets `self` and `canon`, then samples every `dt` for `duration` at a constant speed.
    pub fn rollout_with(&mut self, canon: &mut CanonicalSystem, dt: f64, duration: f64, speed: Speed) -> Rollout {
        self.reset();
        canon.reset();
        let steps = (duration / dt).round() as usize;
        let d = self.dims();
        let mut r = Rollout {
            t: Vec::with_capacity(steps + 1),
            x: Vec::with_capacity(steps + 1),
            y: vec![Vec::with_capacity(steps + 1); d],
            yd: vec![Vec::with_capacity(steps + 1); d],
            ydd: vec![Vec::with_capacity(steps + 1); d],
        };
        canon.refresh(speed, &mut [self]);
        for k in 0..=steps {
            if k > 0 {
                canon.step(dt, speed, &mut [self]);
            }
            r.t.push(k as f64 * dt);
            r.x.push(canon.x());
            for i in 0..d {
                r.y[i].push(self.state.y[i]);
                r.yd[i].push(self.state.yd[i]);
                r.ydd[i].push(self.state.ydd[i]);
            }
        }
        r
    }
}

impl<F: ?Sized + Forcing> TransformationSystem for DiscreteDmp<F> {
    fn advance(&mut self, step: &PhaseStep) {
        let tau = step.tau;
        if step.h == 0.0 {
            self.fs.at(&*self.forcing, step.x[2]);
            self.outputs(step.x[2], step.nu[2], step.nu_dot, tau);
            return;
        }
        self.state.started = true;
        self.fs.step(&*self.forcing, &step.x);
        let p = self.spec.params;
        let h = step.h;
        let [n0, nm, n1] = step.nu;
        let st = &mut self.state;
        for d in 0..st.y.len() {
            let (g, s) = (st.goal[d], self.s[d]);
            // docs/methods.md §A.2 with ν (§D.1): (ẏ, ż) = (ν z/τ, ν [α_z(β_z(g − y) − z) + s f]/τ).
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
        self.outputs(step.x[2], n1, step.nu_dot, tau);
    }
}

impl DiscreteDmp<RbfForcing> {
    /// The same DMP with its forcing term behind `dyn Forcing`.
    pub fn into_dyn(self) -> DiscreteDmp {
        let Self { spec, state, s, fs, forcing } = self;
        DiscreteDmp { spec, state, s, fs, forcing }
    }
}
