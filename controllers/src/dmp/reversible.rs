//! Reverse execution (docs/methods.md §D.1, seed 004 footnote 2): every DMP has a twin learned on the
//! time-reversed demonstration, whose start is the forward goal and whose goal the forward start.
//! Only one of the two runs. Where the sign of ν changes, the other one takes over at the current
//! state with **the velocity state reversed** (`z → −z`, `η → −η`; for the RM-DMP η is moved to the
//! twin's tangent space at its z₀). Velocity continuity follows: the streamed velocity is
//! `ẏ = ν_run z/τ` with ν_run = ±ν the speed of the running system, so before the switch it is
//! `ν z_fwd/τ` and after it `(−ν)(−z_fwd)/τ` — the same function of the (continuous) total ν. The
//! streamed acceleration is continuous too: `ÿ = ν_run²[…]/τ² + ν̇_run z/τ` and at ν = 0 both sides
//! equal `ν̇ z_fwd/τ`. (If ν itself jumps, e.g. from +1 to −1, the velocity reverses, as it must.)
//!
//! [`Reversible`] is the one forward/reverse switch: the skill's position, orientation, stiffness and
//! joint parts and the pose pairs of the bimanual DMP all run through it; the phase logic (mirrored
//! phase, when to switch) is [`super::speed_scaled::SpeedScaledPhase`]'s.

use super::canonical::{PhaseStep, TransformationSystem};
use super::discrete::DiscreteDmp;
use super::forcing::Forcing;
use super::orientation::{OrientationDmp, OrientationRhs, OrientationSystem};
use super::speed_scaled::ReversibleSystem;

/// A DMP that can hand over to its time-reversed twin (docs/methods.md §D.1). Nothing here allocates.
pub trait Reversal: TransformationSystem {
    /// Makes this (reversed) DMP's start `fwd`'s goal and its goal `fwd`'s start; touches nothing
    /// when they already are.
    fn mirror_ends(&mut self, fwd: &Self);
    /// Continues the motion of `src` (the twin running the other way): this DMP takes its current
    /// state with the velocity state reversed; its own start and goal are kept.
    fn take_over(&mut self, src: &Self);
}

/// A forward DMP and its reversed twin, running one of them (docs/methods.md §D.1): a view on two
/// DMPs owned elsewhere, built for each step.
pub struct Reversible<'a, T: ?Sized> {
    pub fwd: &'a mut T,
    pub rev: &'a mut T,
    pub reversed: bool,
}

impl<T: ?Sized + Reversal> TransformationSystem for Reversible<'_, T> {
    fn advance(&mut self, step: &PhaseStep) {
        if self.reversed {
            self.rev.advance(step)
        } else {
            self.fwd.advance(step)
        }
    }
}

impl<T: ?Sized + Reversal> ReversibleSystem for Reversible<'_, T> {
    fn set_reversed(&mut self, reversed: bool) {
        if reversed == self.reversed {
            return;
        }
        if reversed {
            self.rev.mirror_ends(self.fwd);
            self.rev.take_over(self.fwd);
        } else {
            self.fwd.take_over(self.rev);
        }
        self.reversed = reversed;
    }
}

impl<F: ?Sized + Forcing> Reversal for DiscreteDmp<F> {
    fn mirror_ends(&mut self, fwd: &Self) {
        self.set_ends(fwd.goal(), fwd.start());
    }
    fn take_over(&mut self, src: &Self) {
        self.take_reversed_state(src.state());
    }
}

/// Reverse start = forward goal, reverse goal = forward start.
fn mirror_orientation(rev: &mut (impl OrientationSystem + ?Sized), fwd: &(impl OrientationSystem + ?Sized)) {
    let (f, r) = (fwd.orientation_state(), rev.orientation_state_mut());
    if r.start == f.goal && r.goal == f.start {
        return;
    }
    r.start = f.goal;
    r.goal = f.start;
    rev.changed();
}

/// `dst` continues `src`'s motion at the same q with η reversed ([`OrientationSystem::reversed_eta`]).
fn take_over_orientation(dst: &mut (impl OrientationSystem + ?Sized), src: &(impl OrientationSystem + ?Sized)) {
    let s = *src.orientation_state();
    let eta = dst.reversed_eta(&s);
    let d = dst.orientation_state_mut();
    d.q = s.q;
    d.eta = eta.into();
    d.omega = s.omega;
    d.omega_dot = s.omega_dot;
    d.started = true;
    dst.changed();
}

impl<R: OrientationRhs, F: ?Sized + Forcing> Reversal for OrientationDmp<R, F> {
    fn mirror_ends(&mut self, fwd: &Self) {
        mirror_orientation(self, fwd);
    }
    fn take_over(&mut self, src: &Self) {
        take_over_orientation(self, src);
    }
}

/// A skill's orientation part is a quaternion DMP or an RM-DMP chosen by the model file.
impl Reversal for dyn OrientationSystem + Send {
    fn mirror_ends(&mut self, fwd: &Self) {
        mirror_orientation(self, fwd);
    }
    fn take_over(&mut self, src: &Self) {
        take_over_orientation(self, src);
    }
}
