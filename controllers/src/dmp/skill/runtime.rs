//! The run-time skill: position, orientation, stiffness and joint DMPs stepped on one phase
//! (docs/methods.md §A–§C, §G), run backwards by their reversed twins for ν < 0 (§D.1).
//!
//! **Reverse execution (docs/methods.md §D.1).** The skill's phase is a [`SpeedScaledPhase`] with the
//! nominal speed profile ν(x) = 1, so ν = the input ν: ν > 0 runs the forward DMPs, ν = 0 stands
//! still, ν < 0 runs the reversed DMPs at speed |ν|, each part through the one forward/reverse switch
//! [`Reversible`] (see reversible.rs for why the streamed velocity and acceleration are continuous).
//! The reversed DMPs' start is the forward goal and their goal the forward start (kept mirrored also
//! when the forward goal changes).

use super::model::{DiscreteModel, OrientationModel, SkillModel};
use crate::dmp::basis::RbfBasis;
use crate::dmp::canonical::{CanonicalSystem, Speed, TransformationSystem};
use crate::dmp::discrete::{DiscreteDmp, DiscreteState};
use crate::dmp::error::state_mismatch;
use crate::dmp::error::DmpError;
use crate::dmp::orientation::{OrientationState, OrientationSystem};
use crate::dmp::quaternion_dmp::QuaternionDmp;
use crate::dmp::reversible::{Reversal, Reversible};
use crate::dmp::rm_dmp::RmDmp;
use crate::dmp::speed_profile::SpeedProfile;
use crate::dmp::speed_scaled::{PhaseState, ReversibleSystem, SpeedScaledPhase};
use crate::dmp::stiffness::StiffnessEncoding;
use serde::{Deserialize, Serialize};

/// The run-time state of a [`Skill`] (serde; FMU-state round trips). `x`, `t`, `tau` are the
/// canonical system's (x is the phase of the running DMPs: the reversed phase while `reversed`);
/// the part states are the forward DMPs', `reverse` the reversed DMPs' (when the model has them).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SkillState {
    pub x: f64,
    pub t: f64,
    pub tau: f64,
    pub position: Option<DiscreteState>,
    pub orientation: Option<OrientationState>,
    pub stiffness: Option<DiscreteState>,
    pub joints: Option<DiscreteState>,
    /// Running the reversed DMPs (ν < 0, docs/methods.md §D.1).
    #[serde(default)]
    pub reversed: bool,
    /// Total ν, ν̇ of the last output refresh (outputs only).
    #[serde(default = "one")]
    pub nu: f64,
    #[serde(default)]
    pub nu_dot: f64,
    #[serde(default)]
    pub reverse: Option<ReverseState>,
}

fn one() -> f64 {
    1.0
}

/// The reversed DMPs' states (see [`SkillState`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReverseState {
    pub position: Option<DiscreteState>,
    pub orientation: Option<OrientationState>,
    pub stiffness: Option<DiscreteState>,
    pub joints: Option<DiscreteState>,
}

/// The reversed systems of a [`Skill`] (the forward ones are its public fields).
struct ReverseParts {
    position: Option<DiscreteDmp>,
    orientation: Option<Box<dyn OrientationSystem + Send>>,
    stiffness: Option<DiscreteDmp>,
    joints: Option<DiscreteDmp>,
}

/// A skill ready to run: every part driven by one canonical system. `step` does not allocate.
///
/// The public part fields are the **forward** DMPs (set goals and starts there, before or during
/// the motion: the reversed DMPs follow). While running backwards ([`Skill::reversed`]) the
/// streamed outputs are the reversed DMPs': read outputs through [`Skill::active_position`],
/// [`Skill::active_orientation`], [`Skill::active_joints`] and [`Skill::stiffness`].
pub struct Skill {
    phase: SpeedScaledPhase,
    tau_learned: f64,
    pub position: Option<DiscreteDmp>,
    pub orientation: Option<Box<dyn OrientationSystem + Send>>,
    pub stiffness: Option<(DiscreteDmp, StiffnessEncoding)>,
    pub joints: Option<DiscreteDmp>,
    rev: Option<ReverseParts>,
}

impl std::fmt::Debug for Skill {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Skill")
            .field("phase", &self.phase)
            .field("reversible", &self.rev.is_some())
            .finish_non_exhaustive()
    }
}

fn orientation_system(m: OrientationModel, ax: f64) -> Result<Box<dyn OrientationSystem + Send>, DmpError> {
    Ok(match m {
        OrientationModel::Quaternion { spec, forcing } => Box::new(QuaternionDmp::new(spec, forcing.boxed(ax))?),
        OrientationModel::Riemannian { spec, forcing } => Box::new(RmDmp::new(spec, forcing.boxed(ax))?),
    })
}

impl Skill {
    pub fn new(model: SkillModel) -> Result<Skill, DmpError> {
        model.check()?;
        let ax = model.params.alpha_x;
        // ν(x) = 1 (all vⱼ = 1 evaluates to exactly 1 with derivative exactly 0): ν is the input.
        let phase = SpeedScaledPhase::new(model.params, SpeedProfile::nominal(RbfBasis::new(2, ax, 1.0)?))?;
        let discrete = |m: DiscreteModel| DiscreteDmp::new(m.spec, m.forcing.boxed(ax));
        let rev = match model.reverse {
            Some(r) => Some(ReverseParts {
                position: r.position.map(discrete).transpose()?,
                orientation: r.orientation.map(|o| orientation_system(o, ax)).transpose()?,
                stiffness: r.stiffness.map(discrete).transpose()?,
                joints: r.joints.map(discrete).transpose()?,
            }),
            None => None,
        };
        let mut skill = Skill {
            tau_learned: model.params.tau,
            phase,
            position: model.position.map(discrete).transpose()?,
            orientation: model.orientation.map(|o| orientation_system(o, ax)).transpose()?,
            stiffness: model.stiffness.map(|s| discrete(s.dmp).map(|d| (d, s.encoding))).transpose()?,
            joints: model.joints.map(discrete).transpose()?,
            rev,
        };
        skill.mirror_ends();
        Ok(skill)
    }

    /// The model has reversed DMPs: ν < 0 retraces the path (docs/methods.md §D.1). Without them
    /// (version 1 files) ν < 0 runs the forward dynamics backward in time.
    pub fn reversible(&self) -> bool {
        self.rev.is_some()
    }

    /// Running the reversed DMPs (the last step had ν < 0, or ν = 0 after that).
    pub fn reversed(&self) -> bool {
        self.phase.reversed()
    }

    /// The forward phase x_f (`x_T / x_rev` while reversed; §D.1) in its range
    /// ([`SpeedScaledPhase::bounded_phase`]).
    pub fn phase(&self) -> f64 {
        self.phase.bounded_phase()
    }

    /// Wall time since reset.
    pub fn time(&self) -> f64 {
        self.phase.t()
    }

    /// The total ν and ν̇ of the last output refresh (reversible skills; 1 and 0 otherwise).
    pub fn nu(&self) -> (f64, f64) {
        (self.phase.nu(), self.phase.nu_dot())
    }

    /// The demonstration's duration τ.
    pub fn learned_tau(&self) -> f64 {
        self.tau_learned
    }

    /// The canonical system: τ (temporal scaling, §A.6) and `max_step` are set here; its phase is
    /// that of the running DMPs (use [`Self::phase`] for the forward phase).
    pub fn canonical(&self) -> &CanonicalSystem {
        self.phase.canonical()
    }

    pub fn canonical_mut(&mut self) -> &mut CanonicalSystem {
        self.phase.canonical_mut()
    }

    /// The running position DMP (forward or reversed): its y, yd, ydd are the streamed outputs.
    pub fn active_position(&self) -> Option<&DiscreteDmp> {
        match (&self.rev, self.phase.reversed()) {
            (Some(r), true) => r.position.as_ref(),
            _ => self.position.as_ref(),
        }
    }

    /// The running orientation DMP.
    pub fn active_orientation(&self) -> Option<&(dyn OrientationSystem + Send)> {
        match (&self.rev, self.phase.reversed()) {
            (Some(r), true) => r.orientation.as_deref(),
            _ => self.orientation.as_deref(),
        }
    }

    /// The running joint DMP.
    pub fn active_joints(&self) -> Option<&DiscreteDmp> {
        match (&self.rev, self.phase.reversed()) {
            (Some(r), true) => r.joints.as_ref(),
            _ => self.joints.as_ref(),
        }
    }

    fn active_stiffness(&self) -> Option<(&DiscreteDmp, &StiffnessEncoding)> {
        let (fwd, enc) = self.stiffness.as_ref()?;
        match (&self.rev, self.phase.reversed()) {
            (Some(r), true) => r.stiffness.as_ref().map(|r| (r, enc)),
            _ => Some((fwd, enc)),
        }
    }

    /// Keeps the reversed DMPs' start/goal = the forward goal/start (cheap when unchanged).
    fn mirror_ends(&mut self) {
        let Some(r) = self.rev.as_mut() else { return };
        if let (Some(f), Some(r)) = (&self.position, r.position.as_mut()) {
            r.mirror_ends(f);
        }
        if let (Some((f, _)), Some(r)) = (&self.stiffness, r.stiffness.as_mut()) {
            r.mirror_ends(f);
        }
        if let (Some(f), Some(r)) = (&self.joints, r.joints.as_mut()) {
            r.mirror_ends(f);
        }
        if let (Some(f), Some(r)) = (&self.orientation, r.orientation.as_mut()) {
            r.as_mut().mirror_ends(f.as_ref());
        }
    }

    /// Version-1 path: the forward systems on the plain canonical system.
    fn with_systems(&mut self, f: impl FnOnce(&mut CanonicalSystem, &mut [&mut dyn TransformationSystem])) {
        let mut refs: [Option<&mut dyn TransformationSystem>; 4] = [None, None, None, None];
        let mut n = 0;
        if let Some(p) = self.position.as_mut() {
            refs[n] = Some(p);
            n += 1;
        }
        if let Some(o) = self.orientation.as_mut() {
            refs[n] = Some(o.as_mut());
            n += 1;
        }
        if let Some((s, _)) = self.stiffness.as_mut() {
            refs[n] = Some(s);
            n += 1;
        }
        if let Some(j) = self.joints.as_mut() {
            refs[n] = Some(j);
            n += 1;
        }
        let _ = n;
        // At most four systems: a fixed array of references, no allocation.
        let canon = self.phase.canonical_mut();
        match refs {
            [Some(a), Some(b), Some(c), Some(d)] => f(canon, &mut [a, b, c, d]),
            [Some(a), Some(b), Some(c), None] => f(canon, &mut [a, b, c]),
            [Some(a), Some(b), None, None] => f(canon, &mut [a, b]),
            [Some(a), None, None, None] => f(canon, &mut [a]),
            _ => f(canon, &mut []),
        }
    }

    /// Reversible path: forward/reversed pairs on the speed-scaled phase.
    fn with_pairs(&mut self, f: impl FnOnce(&mut SpeedScaledPhase, &mut [&mut dyn ReversibleSystem])) {
        let reversed = self.phase.reversed();
        let r = self.rev.as_mut().expect("with_pairs needs the reversed DMPs");
        let mut p = self.position.as_mut().zip(r.position.as_mut()).map(|(fwd, rev)| Reversible { fwd, rev, reversed });
        let mut o = self.orientation.as_mut().zip(r.orientation.as_mut()).map(|(fwd, rev)| Reversible {
            fwd: fwd.as_mut(),
            rev: rev.as_mut(),
            reversed,
        });
        let mut s =
            self.stiffness.as_mut().zip(r.stiffness.as_mut()).map(|((fwd, _), rev)| Reversible { fwd, rev, reversed });
        let mut j = self.joints.as_mut().zip(r.joints.as_mut()).map(|(fwd, rev)| Reversible { fwd, rev, reversed });
        let mut refs: [Option<&mut dyn ReversibleSystem>; 4] = [None, None, None, None];
        for (n, sys) in [
            p.as_mut().map(|x| x as &mut dyn ReversibleSystem),
            o.as_mut().map(|x| x as _),
            s.as_mut().map(|x| x as _),
            j.as_mut().map(|x| x as _),
        ]
        .into_iter()
        .flatten()
        .enumerate()
        {
            refs[n] = Some(sys);
        }
        let phase = &mut self.phase;
        match refs {
            [Some(a), Some(b), Some(c), Some(d)] => f(phase, &mut [a, b, c, d]),
            [Some(a), Some(b), Some(c), None] => f(phase, &mut [a, b, c]),
            [Some(a), Some(b), None, None] => f(phase, &mut [a, b]),
            [Some(a), None, None, None] => f(phase, &mut [a]),
            _ => f(phase, &mut []),
        }
    }

    /// Advances every part by `dt` (internal steps of at most `canonical().max_step`) at the speed
    /// ν (first-order hold over the step). With reversed DMPs: ν < 0 runs them, switching where the
    /// sign of ν changes (docs/methods.md §D.1).
    pub fn step(&mut self, dt: f64, speed: Speed) {
        if self.rev.is_none() {
            self.with_systems(|canon, systems| canon.step(dt, speed, systems));
            return;
        }
        self.phase.max_step = self.phase.canonical().max_step;
        if self.phase.reversed() {
            self.mirror_ends(); // a goal change of the forward DMPs moves the reversed DMPs' start
        }
        self.with_pairs(|phase, systems| phase.step(dt, speed, systems));
    }

    /// Recomputes the outputs after a goal change or start override.
    pub fn refresh(&mut self, speed: Speed) {
        if self.rev.is_none() {
            self.with_systems(|canon, systems| canon.refresh(speed, systems));
            return;
        }
        self.mirror_ends();
        self.with_pairs(|phase, systems| phase.refresh(speed, systems));
    }

    /// Stiffness K and its first two time derivatives per axis (of the running DMP).
    pub fn stiffness(&self) -> Option<([f64; 6], [f64; 6], [f64; 6])> {
        let (dmp, enc) = self.active_stiffness()?;
        let (mut k, mut kd, mut kdd) = ([0.0; 6], [0.0; 6], [0.0; 6]);
        for i in 0..6 {
            (k[i], kd[i], kdd[i]) = enc.decode_rates(dmp.y()[i], dmp.yd()[i], dmp.ydd()[i]);
        }
        Some((k, kd, kdd))
    }

    /// Everything that evolves at run time (for FMU-state round trips).
    pub fn state(&self) -> SkillState {
        let c = self.phase.canonical();
        SkillState {
            x: c.x(),
            t: c.t(),
            tau: c.tau,
            position: self.position.as_ref().map(|p| p.state().clone()),
            orientation: self.orientation.as_ref().map(|o| *o.orientation_state()),
            stiffness: self.stiffness.as_ref().map(|(s, _)| s.state().clone()),
            joints: self.joints.as_ref().map(|j| j.state().clone()),
            reversed: self.phase.reversed(),
            nu: self.phase.nu(),
            nu_dot: self.phase.nu_dot(),
            reverse: self.rev.as_ref().map(|r| ReverseState {
                position: r.position.as_ref().map(|p| p.state().clone()),
                orientation: r.orientation.as_ref().map(|o| *o.orientation_state()),
                stiffness: r.stiffness.as_ref().map(|p| p.state().clone()),
                joints: r.joints.as_ref().map(|p| p.state().clone()),
            }),
        }
    }

    /// Restores a [`SkillState`] of the same model; checks everything before changing anything.
    pub fn set_state(&mut self, s: &SkillState) -> Result<(), DmpError> {
        let parts =
            (self.position.is_some(), self.orientation.is_some(), self.stiffness.is_some(), self.joints.is_some());
        if parts != (s.position.is_some(), s.orientation.is_some(), s.stiffness.is_some(), s.joints.is_some()) {
            return Err(state_mismatch!("skill", "its parts do not match the model's"));
        }
        if self.rev.is_some() != s.reverse.is_some() || (s.reversed && self.rev.is_none()) {
            return Err(state_mismatch!(
                "skill",
                "reversed DMP states present/absent but the model has/lacks reversed DMPs"
            ));
        }
        if let Some(r) = &s.reverse {
            if parts != (r.position.is_some(), r.orientation.is_some(), r.stiffness.is_some(), r.joints.is_some()) {
                return Err(state_mismatch!("skill", "the reversed parts do not match the model's"));
            }
        }
        if !(s.x.is_finite()
            && s.x > 0.0
            && s.tau.is_finite()
            && s.tau > 0.0
            && s.t.is_finite()
            && s.nu.is_finite()
            && s.nu_dot.is_finite())
        {
            return Err(state_mismatch!("skill", "phase, time, τ or ν out of range"));
        }
        // Each part's set_state checks its own sizes; check them all first so a bad state changes nothing.
        let fits = |d: Option<&DiscreteDmp>, st: &Option<DiscreteState>| match (d, st) {
            (Some(d), Some(st)) => st.has_dims(d.dims()),
            _ => true,
        };
        let rs = s.reverse.as_ref();
        if !fits(self.position.as_ref(), &s.position)
            || !fits(self.joints.as_ref(), &s.joints)
            || !fits(self.stiffness.as_ref().map(|(d, _)| d), &s.stiffness)
            || rs.is_some_and(|r| {
                !fits(self.position.as_ref(), &r.position)
                    || !fits(self.joints.as_ref(), &r.joints)
                    || !fits(self.stiffness.as_ref().map(|(d, _)| d), &r.stiffness)
            })
        {
            return Err(state_mismatch!("skill", "dimensions do not match the model's"));
        }
        if let (Some(p), Some(st)) = (self.position.as_mut(), &s.position) {
            p.set_state(st)?;
        }
        if let (Some((p, _)), Some(st)) = (self.stiffness.as_mut(), &s.stiffness) {
            p.set_state(st)?;
        }
        if let (Some(p), Some(st)) = (self.joints.as_mut(), &s.joints) {
            p.set_state(st)?;
        }
        if let (Some(o), Some(st)) = (self.orientation.as_mut(), &s.orientation) {
            *o.orientation_state_mut() = *st;
            o.changed();
        }
        if let (Some(r), Some(rs)) = (self.rev.as_mut(), rs) {
            if let (Some(p), Some(st)) = (r.position.as_mut(), &rs.position) {
                p.set_state(st)?;
            }
            if let (Some(p), Some(st)) = (r.stiffness.as_mut(), &rs.stiffness) {
                p.set_state(st)?;
            }
            if let (Some(p), Some(st)) = (r.joints.as_mut(), &rs.joints) {
                p.set_state(st)?;
            }
            if let (Some(o), Some(st)) = (r.orientation.as_mut(), &rs.orientation) {
                *o.orientation_state_mut() = *st;
                o.changed();
            }
        }
        self.phase.canonical_mut().tau = s.tau;
        self.phase.set_state(&PhaseState { x: s.x, t: s.t, reversed: s.reversed, nu: s.nu, nu_dot: s.nu_dot });
        Ok(())
    }

    /// Back to the start (phase 1, forward, every part at its start, goals kept).
    pub fn reset(&mut self) {
        let tau = self.phase.canonical().tau;
        self.phase.reset();
        self.phase.canonical_mut().tau = tau;
        if let Some(p) = self.position.as_mut() {
            p.reset();
        }
        if let Some(o) = self.orientation.as_mut() {
            o.reset();
        }
        if let Some((s, _)) = self.stiffness.as_mut() {
            s.reset();
        }
        if let Some(j) = self.joints.as_mut() {
            j.reset();
        }
        if let Some(r) = self.rev.as_mut() {
            for d in [r.position.as_mut(), r.stiffness.as_mut(), r.joints.as_mut()].into_iter().flatten() {
                d.reset();
            }
            if let Some(o) = r.orientation.as_mut() {
                o.reset();
            }
        }
        self.mirror_ends();
    }
}
