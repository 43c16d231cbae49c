//! Bimanual absolute/relative coordinates (docs/methods.md §E.1), their exact velocity and
//! acceleration maps (§E.2, differentiated once more for accelerations) in both directions, and the
//! [`BimanualDmp`]: absolute and relative speed-scaled pose DMPs (§D.1) on ONE phase and one ν,
//! streaming both arms' poses, velocities and accelerations.
//!
//! Coordinates (§E.1): `p_a = ½(p₁ + p₂)`, `q_r = q̄₁ * q₂` (w ≥ 0 in the forward map),
//! `q_a = q₁ * exp(½ log q_r)` (= slerp(q₁, q₂, ½)), `p_r = R(q_a)ᵀ(p₂ − p₁)`. Inverse: with
//! `q_h = exp(½ log q_r)`, `q₁ = q_a * q̄_h`, `q₂ = q₁ * q_r`, `p₁,₂ = p_a ∓ ½ R(q_a) p_r`. The inverse does
//! not canonicalise q_r, so it is continuous along any sign-continuous q_r (also through θ = π, where the
//! forward map's canonicalisation jumps q_a by π — the §E.1 hazard, flagged by [`AbsRel::near_pi`]).
//!
//! Velocities (§E.2), with `φ = θ n̂` the base-frame rotation vector of `q₂ * q̄₁` for the sign of q_r
//! used (`φ = R_a · 2 log q_r`), `u = tan(θ/4) n̂`, `d = p₂ − p₁ = R_a p_r`, `Δω = ω₂ − ω₁`:
//! `ṗ_a = ½(ṗ₁ + ṗ₂)`, `ω_a = ½(ω₁ + ω₂) − ½ u × Δω`, `ω_r = R_aᵀ Δω`, `ṗ_r = R_aᵀ(ḋ − ω_a × d)`.
//! Accelerations by differentiating once more (`u̇ = g(θ) φ̇ + (g'(θ)/θ)(φ·φ̇) φ`, g(θ) = tan(θ/4)/θ,
//! `φ̇ = dexp⁻¹_φ(ω₂ − R(q₂q̄₁) ω₁)`):
//! `ω̇_a = ½(ω̇₁ + ω̇₂) − ½(u̇ × Δω + u × Δω̇)`, `ω̇_r = R_aᵀ(Δω̇ − ω_a × Δω)`,
//! `p̈_r = R_aᵀ(d̈ − ω̇_a × d − 2 ω_a × ḋ + ω_a × (ω_a × d))`.
//! The relative quaternion DMP streams the base-frame ω of q_r itself (`q̇_r = ½ ω_qr * q_r`,
//! ω_qr = R₁ᵀΔω); [`omega_r_from_qr_rates`] converts it: `ω_r = R_hᵀ ω_qr`,
//! `ω̇_r = R_aᵀ(R₁ ω̇_qr + ½ (u × Δω) × Δω)`, Δω = R₁ ω_qr. All of this is tested against finite
//! differences in `bimanual/tests.rs`.

use super::basis::{RbfBasis, RbfForcing};
use super::canonical::Speed;
use super::forcing::Forcing;
use super::pose_pair::{PosePair, PosePairModel, PosePairState, SsConfig};
use super::speed_profile::SpeedProfile;
use super::speed_scaled::{PhaseState, SpeedInput, SpeedScaledPhase};
use crate::dmp::error::DmpError;
use crate::dmp::error::{invalid, state_mismatch};
use crate::math::quaternion::{dexp_inv, make_sign_continuous, Quat};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// |w(q_r)| below this (relative rotation θ > 2 acos(0.05) ≈ 174°) raises [`AbsRel::near_pi`] (§E.1 hazard).
pub const NEAR_PI_W: f64 = 0.05;

/// One arm's pose in the common base.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmPose {
    pub p: Vector3<f64>,
    pub q: Quat,
}

/// A linear and an angular vector: velocities (ṗ, ω) or accelerations (p̈, ω̇); base frame for arms.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Twist {
    pub linear: Vector3<f64>,
    pub angular: Vector3<f64>,
}

/// Absolute and relative coordinates (docs/methods.md §E.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AbsRel {
    pub p_a: Vector3<f64>,
    pub q_a: Quat,
    pub p_r: Vector3<f64>,
    pub q_r: Quat,
}

/// Absolute and relative rates (§E.2): `abs = (ṗ_a, ω_a)`, `rel = (ṗ_r, ω_r = R_aᵀ(ω₂ − ω₁))`, or
/// their time derivatives.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AbsRelRates {
    pub abs: Twist,
    pub rel: Twist,
}

/// `tan(θ/4)/θ` and `g'(θ)/θ` (series below 1e-3 rad).
fn g_terms(theta: f64) -> (f64, f64) {
    if theta < 1e-3 {
        let t2 = theta * theta;
        (0.25 + t2 / 192.0 + t2 * t2 / 7680.0, 1.0 / 96.0 + t2 / 1920.0)
    } else {
        let q = 0.25 * theta;
        let (tn, c) = (q.tan(), q.cos());
        (tn / theta, (q / (c * c) - tn) / (theta * theta * theta))
    }
}

/// Quantities every map needs: R_a as a quaternion, q₁, φ (base frame), u, d.
struct Geometry {
    q_a: Quat,
    q_1: Quat,
    phi: Vector3<f64>,
    u: Vector3<f64>,
    d: Vector3<f64>,
}

impl Geometry {
    fn new(c: &AbsRel) -> Self {
        let q_a = c.q_a;
        let half = c.q_r.log(); // no w < 0 flip: the inverse map must follow q_r's sign
        let phi_r = half * 2.0;
        let q_h = Quat::exp(&(half * 0.5));
        let q_1 = q_a * q_h.conj();
        let phi = q_a.rotate(&phi_r);
        let (g, _) = g_terms(phi.norm());
        Self { q_a, q_1, phi, u: phi * g, d: q_a.rotate(&c.p_r) }
    }
    fn ra_t(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.q_a.conj().rotate(v)
    }
    /// u̇ for the arm angular velocities ω₁, ω₂.
    fn u_dot(&self, w1: &Vector3<f64>, w2: &Vector3<f64>) -> Vector3<f64> {
        // Base-frame ω of q₂q̄₁ = q₁ q_r q̄₁ is ω₂ − R(q₂q̄₁) ω₁; R(q₂q̄₁) = Exp(φ).
        let rel = w2 - Quat::from_rotation_vector(&self.phi).rotate(w1);
        let phi_dot = dexp_inv(&self.phi, &rel);
        let (g, gp) = g_terms(self.phi.norm());
        phi_dot * g + self.phi * (gp * self.phi.dot(&phi_dot))
    }
}

impl AbsRel {
    /// The relative rotation angle θ ∈ [0, 2π) of q_r (as signed).
    pub fn relative_angle(&self) -> f64 {
        2.0 * self.q_r.vec().norm().atan2(self.q_r.w)
    }
    /// §E.1 hazard: θ near π (|w(q_r)| < [`NEAR_PI_W`]), where the forward map's q_a jumps by π.
    pub fn near_pi(&self) -> bool {
        self.q_r.w.abs() < NEAR_PI_W
    }
}

/// Arm poses → absolute/relative coordinates (docs/methods.md §E.1), q_r canonicalised to w ≥ 0.
pub fn to_abs_rel(a1: &ArmPose, a2: &ArmPose) -> AbsRel {
    let (q1, q2) = (a1.q.normalized(), a2.q.normalized());
    let q_r = (q1.conj() * q2).shortest();
    let q_a = q1 * Quat::exp(&(q_r.log() * 0.5));
    AbsRel { p_a: (a1.p + a2.p) * 0.5, q_a, p_r: q_a.conj().rotate(&(a2.p - a1.p)), q_r }
}

/// The exact inverse of [`to_abs_rel`] (§E.1): q₁ exactly, q₂ up to sign.
pub fn from_abs_rel(c: &AbsRel) -> (ArmPose, ArmPose) {
    let g = Geometry::new(c);
    let q_2 = g.q_1 * c.q_r;
    (ArmPose { p: c.p_a - g.d * 0.5, q: g.q_1 }, ArmPose { p: c.p_a + g.d * 0.5, q: q_2 })
}

/// Arm velocities → absolute/relative velocities (§E.2, exact), at the coordinates `c`.
pub fn abs_rel_velocity(c: &AbsRel, v1: &Twist, v2: &Twist) -> AbsRelRates {
    let g = Geometry::new(c);
    let dw = v2.angular - v1.angular;
    let w_a = (v1.angular + v2.angular) * 0.5 - g.u.cross(&dw) * 0.5;
    let dd = v2.linear - v1.linear;
    AbsRelRates {
        abs: Twist { linear: (v1.linear + v2.linear) * 0.5, angular: w_a },
        rel: Twist { linear: g.ra_t(&(dd - w_a.cross(&g.d))), angular: g.ra_t(&dw) },
    }
}

/// Absolute/relative velocities → arm velocities (the inverse of [`abs_rel_velocity`]):
/// `Δω = R_a ω_r`, `ω₁,₂ = ω_a + ½ u × Δω ∓ ½ Δω`, `ḋ = R_a ṗ_r + ω_a × d`, `ṗ₁,₂ = ṗ_a ∓ ½ ḋ`.
pub fn arm_velocities(c: &AbsRel, r: &AbsRelRates) -> (Twist, Twist) {
    let g = Geometry::new(c);
    arm_velocities_g(&g, r)
}

fn arm_velocities_g(g: &Geometry, r: &AbsRelRates) -> (Twist, Twist) {
    let dw = g.q_a.rotate(&r.rel.angular);
    let sw = r.abs.angular * 2.0 + g.u.cross(&dw);
    let dd = g.q_a.rotate(&r.rel.linear) + r.abs.angular.cross(&g.d);
    (
        Twist { linear: r.abs.linear - dd * 0.5, angular: (sw - dw) * 0.5 },
        Twist { linear: r.abs.linear + dd * 0.5, angular: (sw + dw) * 0.5 },
    )
}

/// Arm velocities and accelerations → absolute/relative accelerations (§E.2 differentiated).
pub fn abs_rel_acceleration(c: &AbsRel, v1: &Twist, v2: &Twist, a1: &Twist, a2: &Twist) -> AbsRelRates {
    let g = Geometry::new(c);
    let dw = v2.angular - v1.angular;
    let dwd = a2.angular - a1.angular;
    let w_a = (v1.angular + v2.angular) * 0.5 - g.u.cross(&dw) * 0.5;
    let ud = g.u_dot(&v1.angular, &v2.angular);
    let wd_a = (a1.angular + a2.angular) * 0.5 - (ud.cross(&dw) + g.u.cross(&dwd)) * 0.5;
    let (dd, ddd) = (v2.linear - v1.linear, a2.linear - a1.linear);
    let prr = ddd - wd_a.cross(&g.d) - w_a.cross(&dd) * 2.0 + w_a.cross(&w_a.cross(&g.d));
    AbsRelRates {
        abs: Twist { linear: (a1.linear + a2.linear) * 0.5, angular: wd_a },
        rel: Twist { linear: g.ra_t(&prr), angular: g.ra_t(&(dwd - w_a.cross(&dw))) },
    }
}

/// Absolute/relative velocities `r` and accelerations `acc` → arm accelerations (the inverse of
/// [`abs_rel_acceleration`]): `Δω̇ = R_a ω̇_r + ω_a × Δω`, `ω̇₁ + ω̇₂ = 2ω̇_a + u̇ × Δω + u × Δω̇`,
/// `d̈ = R_a p̈_r + ω̇_a × d + 2ω_a × ḋ − ω_a × (ω_a × d)`, `p̈₁,₂ = p̈_a ∓ ½ d̈`.
pub fn arm_accelerations(c: &AbsRel, r: &AbsRelRates, acc: &AbsRelRates) -> (Twist, Twist) {
    let g = Geometry::new(c);
    arm_accelerations_g(&g, r, acc)
}

fn arm_accelerations_g(g: &Geometry, r: &AbsRelRates, acc: &AbsRelRates) -> (Twist, Twist) {
    let (v1, v2) = arm_velocities_g(g, r);
    let w_a = r.abs.angular;
    let dw = v2.angular - v1.angular;
    let dwd = g.q_a.rotate(&acc.rel.angular) + w_a.cross(&dw);
    let ud = g.u_dot(&v1.angular, &v2.angular);
    let swd = acc.abs.angular * 2.0 + ud.cross(&dw) + g.u.cross(&dwd);
    let dd = v2.linear - v1.linear;
    let ddd = g.q_a.rotate(&acc.rel.linear) + acc.abs.angular.cross(&g.d) + w_a.cross(&dd) * 2.0
        - w_a.cross(&w_a.cross(&g.d));
    (
        Twist { linear: acc.abs.linear - ddd * 0.5, angular: (swd - dwd) * 0.5 },
        Twist { linear: acc.abs.linear + ddd * 0.5, angular: (swd + dwd) * 0.5 },
    )
}

/// The relative quaternion DMP's own rates (base-frame ω of q_r, `q̇_r = ½ ω_qr * q_r`, and its
/// derivative) → the §E.2 `(ω_r, ω̇_r)`: `ω_r = R_hᵀ ω_qr`, `ω̇_r = R_aᵀ(R₁ ω̇_qr + ½(u × Δω) × Δω)`.
pub fn omega_r_from_qr_rates(
    c: &AbsRel,
    omega_qr: &Vector3<f64>,
    omega_qr_dot: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let g = Geometry::new(c);
    omega_r_g(&g, omega_qr, omega_qr_dot)
}

fn omega_r_g(g: &Geometry, omega_qr: &Vector3<f64>, omega_qr_dot: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let dw = g.q_1.rotate(omega_qr);
    let wr = g.ra_t(&dw);
    let wrd = g.ra_t(&(g.q_1.rotate(omega_qr_dot) + g.u.cross(&dw).cross(&dw) * 0.5));
    (wr, wrd)
}

// ------------------------------------------------------------------------------------------------
// BimanualDmp

/// Model file content of a [`BimanualDmp`] (serde).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BimanualModel {
    pub config: SsConfig,
    pub absolute: PosePairModel,
    pub relative: PosePairModel,
    pub speed: SpeedProfile,
    /// Constant tool offset o: arm 2's orientation enters the coordinates as `q₂ * o` (§E.1: keeps θ
    /// away from π for grippers facing each other). Identity by default.
    pub offset: Quat,
}

/// What learning found about the relative rotation (§E.1 hazard).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BimanualLearnReport {
    /// Largest relative rotation angle θ of the demonstration (rad).
    pub max_relative_angle: f64,
    /// θ came within `2 acos(NEAR_PI_W)` of π somewhere: consider a tool offset.
    pub near_pi: bool,
}

/// Both arms' streamed reference (base frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmReference {
    pub pose: ArmPose,
    pub velocity: Twist,
    pub acceleration: Twist,
}

/// Run-time state (FMU-state round trips). Outputs are recomputed from it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BimanualState {
    pub phase: PhaseState,
    pub absolute: PosePairState,
    pub relative: PosePairState,
}

/// Absolute and relative SS-DMPs on one phase and one ν (docs/methods.md §D.1, §E.1), streaming both
/// arms (the inverse maps of this module). Allocation-free step.
#[derive(Debug)]
pub struct BimanualDmp<F: ?Sized + Forcing = RbfForcing> {
    config: SsConfig,
    phase: SpeedScaledPhase,
    abs: PosePair<F>,
    rel: PosePair<F>,
    offset: Quat,
    coords: AbsRel,
    rates: AbsRelRates,
    accel: AbsRelRates,
    arms: [ArmReference; 2],
}

impl BimanualDmp<RbfForcing> {
    /// Learns from two time-synchronous arm demonstrations (same `t`). Refuses a demonstration whose
    /// relative rotation passes through θ = π (q_a would jump by π there; use a tool `offset`).
    pub fn learn(
        t: &[f64],
        arm1: &[ArmPose],
        arm2: &[ArmPose],
        config: SsConfig,
        offset: Quat,
    ) -> Result<(Self, BimanualLearnReport), DmpError> {
        if arm1.len() != t.len() || arm2.len() != t.len() {
            return Err(invalid!(
                "bimanual demonstration",
                "{} times, {} arm-1 and {} arm-2 poses",
                t.len(),
                arm1.len(),
                arm2.len()
            ));
        }
        if !offset.is_finite() || !((offset.norm() - 1.0).abs() < 1e-6) {
            return Err(invalid!("bimanual demonstration", "the tool offset {offset:?} is not a unit quaternion"));
        }
        let mut q1: Vec<Quat> = arm1.iter().map(|a| a.q.normalized()).collect();
        let mut q2: Vec<Quat> = arm2.iter().map(|a| a.q.normalized() * offset).collect();
        make_sign_continuous(&mut q1);
        make_sign_continuous(&mut q2);
        let c: Vec<AbsRel> = (0..t.len())
            .map(|k| to_abs_rel(&ArmPose { p: arm1[k].p, q: q1[k] }, &ArmPose { p: arm2[k].p, q: q2[k] }))
            .collect();
        let mut max_theta = 0.0f64;
        let mut near = false;
        for k in 0..c.len() {
            max_theta = max_theta.max(c[k].relative_angle());
            near |= c[k].near_pi();
            // Along the sign-continuous q₁, q₂ the raw relative rotation q̄₁q₂ changes hemisphere exactly
            // when θ passes π: there the canonical q_r (and q_a) jump.
            if k > 0 && (q1[k].conj() * q2[k]).w * (q1[k - 1].conj() * q2[k - 1]).w < 0.0 {
                return Err(invalid!("bimanual demonstration", "the relative rotation passes through 180° at sample {k} (t = {}); the absolute orientation would jump by π there (docs/methods.md §E.1) — learn with a constant tool offset that keeps the relative angle below 180°",
                    t[k]
                ));
            }
        }
        let mut q_a: Vec<Quat> = c.iter().map(|c| c.q_a).collect();
        make_sign_continuous(&mut q_a);
        let p_a: Vec<Vector3<f64>> = c.iter().map(|c| c.p_a).collect();
        let p_r: Vec<Vector3<f64>> = c.iter().map(|c| c.p_r).collect();
        let q_r: Vec<Quat> = c.iter().map(|c| c.q_r).collect();
        let abs = PosePair::learn(t, &p_a, &q_a, &config).map_err(|e| invalid!("absolute coordinates", "{e}"))?;
        let rel = PosePair::learn(t, &p_r, &q_r, &config).map_err(|e| invalid!("relative coordinates", "{e}"))?;
        let params = abs.params();
        let profile = SpeedProfile::nominal(RbfBasis::new(config.n_speed_basis, params.alpha_x, config.overlap)?);
        let dmp = Self::from_parts(config, abs, rel, profile, offset)?;
        Ok((dmp, BimanualLearnReport { max_relative_angle: max_theta, near_pi: near }))
    }
    pub fn model(&self) -> BimanualModel {
        BimanualModel {
            config: self.config,
            absolute: self.abs.model(),
            relative: self.rel.model(),
            speed: self.phase.profile.clone(),
            offset: self.offset,
        }
    }
    pub fn from_model(m: &BimanualModel) -> Result<Self, DmpError> {
        let abs = PosePair::from_model(&m.absolute).map_err(|e| invalid!("absolute coordinates", "{e}"))?;
        let rel = PosePair::from_model(&m.relative).map_err(|e| invalid!("relative coordinates", "{e}"))?;
        Self::from_parts(m.config, abs, rel, m.speed.clone(), m.offset)
    }
    /// Speed learning (§D.4) for the shared ν(x).
    pub fn learn_speed(&mut self, phase: &[f64], nu: &[f64]) -> Result<(), DmpError> {
        let basis = self.phase.profile.basis.clone();
        self.phase.profile = SpeedProfile::fit(basis, phase, nu, self.config.speed_ridge)?;
        Ok(())
    }
}

impl<F: ?Sized + Forcing> BimanualDmp<F> {
    pub fn from_parts(
        config: SsConfig,
        abs: PosePair<F>,
        rel: PosePair<F>,
        profile: SpeedProfile,
        offset: Quat,
    ) -> Result<Self, DmpError> {
        let (pa, pr) = (abs.params(), rel.params());
        if (pa.alpha_x - pr.alpha_x).abs() > 1e-12 * pa.alpha_x || (pa.tau - pr.tau).abs() > 1e-9 * pa.tau {
            return Err(invalid!(
                "bimanual DMP",
                "absolute (α_x = {}, τ = {}) and relative (α_x = {}, τ = {}) DMPs must share one phase",
                pa.alpha_x,
                pa.tau,
                pr.alpha_x,
                pr.tau
            ));
        }
        let zero = ArmReference {
            pose: ArmPose { p: Vector3::zeros(), q: Quat::IDENTITY },
            velocity: Twist::default(),
            acceleration: Twist::default(),
        };
        let mut d = Self {
            config,
            phase: SpeedScaledPhase::new(pa, profile)?,
            abs,
            rel,
            offset: offset.normalized(),
            coords: AbsRel { p_a: Vector3::zeros(), q_a: Quat::IDENTITY, p_r: Vector3::zeros(), q_r: Quat::IDENTITY },
            rates: AbsRelRates::default(),
            accel: AbsRelRates::default(),
            arms: [zero; 2],
        };
        d.reset();
        Ok(d)
    }
    pub fn phase(&self) -> &SpeedScaledPhase {
        &self.phase
    }
    pub fn phase_mut(&mut self) -> &mut SpeedScaledPhase {
        &mut self.phase
    }
    pub fn absolute(&self) -> &PosePair<F> {
        &self.abs
    }
    pub fn relative(&self) -> &PosePair<F> {
        &self.rel
    }
    /// Goal changes etc. of the absolute motion (outputs follow at the next step).
    pub fn absolute_mut(&mut self) -> &mut PosePair<F> {
        &mut self.abs
    }
    pub fn relative_mut(&mut self) -> &mut PosePair<F> {
        &mut self.rel
    }
    /// Current abs/rel coordinates, their §E.2 velocities and accelerations.
    pub fn coordinates(&self) -> (&AbsRel, &AbsRelRates, &AbsRelRates) {
        (&self.coords, &self.rates, &self.accel)
    }
    /// Arm 1 (index 0) and arm 2 (index 1): pose, velocity, acceleration (base frame).
    pub fn arms(&self) -> &[ArmReference; 2] {
        &self.arms
    }
    /// §E.1 hazard flag for the current relative orientation.
    pub fn near_pi(&self) -> bool {
        self.coords.near_pi()
    }
    pub fn reset(&mut self) {
        self.phase.reset();
        self.abs.reset();
        self.rel.reset();
        let Self { phase, abs, rel, .. } = self;
        phase.refresh(Speed::NOMINAL, &mut [abs, rel]);
        self.update_arms();
    }
    /// One communication step with the external speed factor (allocation-free).
    pub fn step(&mut self, dt: f64, ext: Speed) {
        let Self { phase, abs, rel, .. } = self;
        phase.step(dt, ext, &mut [abs, rel]);
        self.update_arms();
    }
    /// One communication step with the sampled speed input `u` through the filter `input` of time
    /// constant `t_c` (docs/methods.md §D.1; allocation-free).
    pub fn step_input(&mut self, dt: f64, u: f64, t_c: f64, input: &mut SpeedInput) {
        let Self { phase, abs, rel, .. } = self;
        phase.step_input(dt, u, t_c, input, &mut [abs, rel]);
        self.update_arms();
    }
    pub fn state(&self) -> BimanualState {
        BimanualState { phase: self.phase.state(), absolute: self.abs.state(), relative: self.rel.state() }
    }
    /// Restores a state of a DMP of the same dimensions (no allocation).
    pub fn set_state(&mut self, s: &BimanualState) -> Result<(), DmpError> {
        let fits = |p: &PosePairState| p.forward_position.has_dims(3) && p.reverse_position.has_dims(3);
        if !fits(&s.absolute) || !fits(&s.relative) {
            return Err(state_mismatch!("bimanual DMP", "a position state does not have 3 dimensions"));
        }
        // The pairs' direction is the phase's (one canonical system): a state that disagrees is not one
        // this DMP wrote.
        if s.absolute.reversed != s.phase.reversed || s.relative.reversed != s.phase.reversed {
            return Err(state_mismatch!("bimanual DMP", "the pose pairs' direction differs from the phase's"));
        }
        self.phase.set_state(&s.phase);
        self.abs.set_state(&s.absolute)?;
        self.rel.set_state(&s.relative)?;
        self.update_arms();
        Ok(())
    }

    fn update_arms(&mut self) {
        self.coords = AbsRel { p_a: self.abs.p(), q_a: self.abs.q(), p_r: self.rel.p(), q_r: self.rel.q() };
        let g = Geometry::new(&self.coords);
        let (wr, wrd) = omega_r_g(&g, &self.rel.omega(), &self.rel.omega_dot());
        self.rates = AbsRelRates {
            abs: Twist { linear: self.abs.v(), angular: self.abs.omega() },
            rel: Twist { linear: self.rel.v(), angular: wr },
        };
        self.accel = AbsRelRates {
            abs: Twist { linear: self.abs.a(), angular: self.abs.omega_dot() },
            rel: Twist { linear: self.rel.a(), angular: wrd },
        };
        let q_2 = g.q_1 * self.coords.q_r;
        let (v1, v2) = arm_velocities_g(&g, &self.rates);
        let (a1, a2) = arm_accelerations_g(&g, &self.rates, &self.accel);
        // The offset is constant: base-frame ω of q₂ * o equals that of q₂.
        self.arms[0] =
            ArmReference { pose: ArmPose { p: self.coords.p_a - g.d * 0.5, q: g.q_1 }, velocity: v1, acceleration: a1 };
        self.arms[1] = ArmReference {
            pose: ArmPose { p: self.coords.p_a + g.d * 0.5, q: q_2 * self.offset.conj() },
            velocity: v2,
            acceleration: a2,
        };
    }
}

#[cfg(test)]
mod tests;
