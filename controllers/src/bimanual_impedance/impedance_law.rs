//! The bimanual impedance law for two 7-DOF arms (docs/methods.md §E.6, seed 004 eq. 28–32):
//! ```text
//! J_e  = [W_a J_a ; J_r]                               (§E.2 exact J_a, J_r)
//! A    = J_e H⁻¹ J_eᵀ + λI,   J_e⁺ = H⁻¹ J_eᵀ A⁻¹,   N_e = I − J_e⁺ J_e
//! v̇*   = v̇_n + M_d⁻¹ (D ė + K e) + K_f (F_e − F_{e,d})
//! ρ    = H J_e⁺ (W(v̇* − J̇θ̇)) + h + H N_e K_n (θ̇₀ − θ̇) − [J₁ᵀw₁; J₂ᵀw₂]
//! ```
//! Choices, each with its reason:
//! * **Wrench sign.** F_e (§E.3 of the measured tool wrenches w₁, w₂) and the desired F_{e,d} are
//!   wrenches the environment applies **to** the robot (what the F/T sensors read). Seed 004 writes
//!   `K_f(F_d − F) … + J_eᵀF_e` with forces exerted **by** the robot (§E.3 note); flipping both signs gives
//!   the lines above. The last term cancels the measured wrench in the plant `Hθ̈ + h = ρ + Jᵀw`; it uses
//!   the unweighted arm Jacobians (= `J_aᵀF_a + J_rᵀF_r` by §E.3 duality) so that the cancellation
//!   is physical for every W_a (with W_a = I it is the seed's `J_eᵀF_e`).
//! * **Units of K.** With §E.5's κ in N/m and `D = 2ξ√(Km)`, eq. 29's acceleration form needs the
//!   apparent mass: `v̇* = v̇_n + M_d⁻¹(Dė + Ke) + K_f(F − F_d)` with `K_f = g_f M_d⁻¹`. For g_f = 1
//!   (default) the closed loop is the target impedance `M_d ë + D ė + K e = −(F − F_d)`, whose static
//!   stiffness is K (eq. 33's model `K + Σ = κ` assumes exactly this). g_f = 0 makes the robot ignore
//!   measured wrenches (they are cancelled and not fed back).
//! * **W_a.** The whole absolute row of `v̇* − J̇θ̇` is weighted, matching the weighted rows of J_e
//!   (`W_a v̇_a = W_a J_a θ̈ + W_a J̇_a θ̇`); this contains seed 004's weighting of e_e and keeps
//!   w_a → 0 well posed (the absolute rows then ask for nothing).
//! * **θ̇₀** = −k₀ N H⁻¹ ∇c(q), `c = ½ Σᵢ ((qᵢ − mᵢ)/hᵢ)²` (mᵢ mid-range, hᵢ half-range; a continuous
//!   joint, hᵢ = ∞, has no term), N = I − H⁻¹Jᵀ(J H⁻¹ Jᵀ + λ_N I)⁻¹J the dynamically consistent projector
//!   onto the self-motion of the **unweighted** task J = [J_a; J_r]. Why each factor: H⁻¹ is §E.6's
//!   **[correction]** (with the oblique N_e the plain −k₀∇c raised c from 1.320 to 1.463 in 10 s of a
//!   held task; `N_e H⁻¹` is symmetric PSD, so −k₀ H⁻¹∇c descends); N **[choice]** keeps the posture
//!   term out of the task coordinates that W_a releases: with W_a = 0 the absolute coordinates are in
//!   N_e's range and −k₀ H⁻¹∇c alone carried a free pair 51 mm in 2 s (tests/null_space.rs), with N
//!   0.3 mm. `N H⁻¹` is symmetric PSD too, so `dc/dt = ∇cᵀθ̇₀ ≤ 0` still holds, and for W_a = I
//!   (N_e = N up to λ) the torque equals §E.6's. Units of k₀: kg·m²/s (H⁻¹∇c is in 1/(kg·m²)).
//! * **Computation.** `H J_e⁺ = J_eᵀA⁻¹` and `H N_e ξ = Hξ − J_eᵀA⁻¹J_eξ`, so
//!   `ρ = J_eᵀ A⁻¹ (W(v̇* − J̇θ̇) − J_e ξ) + H ξ + h − [J₁ᵀw₁; J₂ᵀw₂]`, ξ = K_n(θ̇₀ − θ̇): one
//!   Cholesky of H (for `H⁻¹J_eᵀ`), one of A (SPD for λ > 0, also at singular J), one of
//!   `J H⁻¹ Jᵀ + λ_N I` for θ̇₀ (when k₀ > 0), no inverse formed.

use super::adaptation::AxisPair;
use super::error::BimanualError;
use super::jacobians::{PairGeometry, PairKinematics, Vec12, Vec14};
use super::orientation_error::task_error;
use super::wrenches::abs_rel_wrench;
use crate::dmp::bimanual::{AbsRel, AbsRelRates, Twist};
use crate::math::quaternion::Quat;
use crate::robot::Rig;
use nalgebra::{Cholesky, Const, SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// The nominal absolute/relative motion (§E.1–§E.2 conventions: ω_r = R_aᵀ(ω₂ − ω₁), as streamed by
/// `BimanualDmp::coordinates`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nominal {
    pub pose: AbsRel,
    pub velocity: AbsRelRates,
    pub acceleration: AbsRelRates,
}

impl Nominal {
    /// Holding a pose (zero velocity and acceleration).
    pub fn hold(pose: AbsRel) -> Self {
        Self { pose, velocity: AbsRelRates::default(), acceleration: AbsRelRates::default() }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LawParams {
    /// λ > 0 of `J_e H⁻¹ J_eᵀ + λI` (units of inverse mass; eigenvalues of `J H⁻¹ Jᵀ` are ~0.1–100).
    pub lambda: f64,
    /// Null-space gain K_n [1/s].
    pub k_n: f64,
    /// Force-feedback gain g_f (K_f = g_f M_d⁻¹).
    pub force_gain: f64,
    /// k₀ of θ̇₀ = −k₀ N H⁻¹ ∇c(q) [kg·m²/s] (module doc).
    pub joint_limit_gain: f64,
    /// Apparent mass M_d [kg, kg·m²] (shared with §E.5's damping).
    pub mass: AxisPair,
}

impl Default for LawParams {
    /// λ = 1e-3 (≪ the smallest non-singular eigenvalue of J H⁻¹ Jᵀ of rig_lwr2 in its workspace, so
    /// the task is met to < 1 % there), K_n = 5/s, g_f = 1, k₀ = 0.5 kg·m²/s, masses of §E.5's default.
    fn default() -> Self {
        Self {
            lambda: 1e-3,
            k_n: 5.0,
            force_gain: 1.0,
            joint_limit_gain: 0.5,
            mass: AxisPair { translation: 2.0, rotation: 0.05 },
        }
    }
}

impl LawParams {
    pub fn check(&self) -> Result<(), BimanualError> {
        let pos = |name: &'static str, value: f64, strict: bool| -> Result<(), BimanualError> {
            if !value.is_finite() || !(value > 0.0 || (!strict && value == 0.0)) {
                return Err(BimanualError::Param { name, value, rule: if strict { "> 0" } else { "≥ 0" } });
            }
            Ok(())
        };
        pos("λ (lambda)", self.lambda, true)?;
        pos("K_n", self.k_n, false)?;
        pos("force gain g_f", self.force_gain, false)?;
        pos("joint-limit gain k₀", self.joint_limit_gain, false)?;
        pos("translational apparent mass", self.mass.translation, true)?;
        pos("rotational apparent mass", self.mass.rotation, true)
    }
}

/// Per-step inputs of the law. Wrenches `[f; m]` in the base frame, applied to the tools.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LawInput {
    pub q: [f64; 14],
    pub qd: [f64; 14],
    pub wrench: [[f64; 6]; 2],
    pub nominal: Nominal,
    /// Desired F_{e,d} = [F_a; M_a; F_r; M_r] (applied to the robot, §E.3 coordinates).
    pub desired_wrench: [f64; 12],
    /// Diagonal of W_a (≥ 0).
    pub w_a: [f64; 6],
    /// Diagonals of K [N/m, N·m/rad] and D [N·s/m, N·m·s/rad] (≥ 0).
    pub k: [f64; 12],
    pub d: [f64; 12],
}

#[derive(Clone, Copy, Debug)]
pub struct LawOutput {
    /// Joint torques ρ (arm 1 joints 1–7, arm 2 joints 1–7) [N·m].
    pub tau: [f64; 14],
    /// e_e (§E.6, unweighted) and ė = v_n − v.
    pub error: [f64; 12],
    pub error_rate: [f64; 12],
    /// v̇* (unweighted).
    pub accel_command: [f64; 12],
    /// Measured F_e (§E.3).
    pub wrench: Vec12,
    /// Actual geometry and `[v_a; v_r]`.
    pub geometry: PairGeometry,
    pub velocity: [f64; 12],
}

fn finite(name: &'static str, v: &[f64]) -> Result<(), BimanualError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(BimanualError::NotFinite { name, index, value: v[index] }),
        None => Ok(()),
    }
}

fn check_input(u: &LawInput) -> Result<(), BimanualError> {
    finite("q", &u.q)?;
    finite("qd", &u.qd)?;
    finite("arm1 wrench", &u.wrench[0])?;
    finite("arm2 wrench", &u.wrench[1])?;
    let n = &u.nominal;
    let (p, v, a) = (&n.pose, &n.velocity, &n.acceleration);
    finite("nominal p_a", p.p_a.as_slice())?;
    finite("nominal p_r", p.p_r.as_slice())?;
    for (name, q) in [("nominal q_a", p.q_a), ("nominal q_r", p.q_r)] {
        if !q.is_finite() || !((q.norm() - 1.0).abs() < 1e-6) {
            return Err(BimanualError::NotUnitQuaternion { name, value: q.to_array() });
        }
    }
    for (name, t) in [
        ("nominal abs velocity", v.abs),
        ("nominal rel velocity", v.rel),
        ("nominal abs acceleration", a.abs),
        ("nominal rel acceleration", a.rel),
    ] {
        finite(name, t.linear.as_slice())?;
        finite(name, t.angular.as_slice())?;
    }
    finite("desired wrench", &u.desired_wrench)?;
    for (name, v) in [("W_a", &u.w_a[..]), ("K", &u.k[..]), ("D", &u.d[..])] {
        finite(name, v)?;
        if let Some(i) = v.iter().position(|x| *x < 0.0) {
            return Err(BimanualError::Negative { name, index: i, value: v[i] });
        }
    }
    Ok(())
}

fn rates(r: &AbsRelRates) -> Vec12 {
    let p: [&Twist; 2] = [&r.abs, &r.rel];
    Vec12::from_fn(|i, _| {
        let t = p[i / 6];
        if i % 6 < 3 {
            t.linear[i % 3]
        } else {
            t.angular[i % 3]
        }
    })
}

/// Regularisation of the self-motion projector of θ̇₀, relative to the mean eigenvalue of J H⁻¹ Jᵀ: small
/// enough that θ̇₀ moves the task coordinates by ≤ ~1e-9 of its size in well-conditioned poses (with the
/// law's λ = 1e-3 instead, a free pair drifted 2.8 mm in 10 s); N H⁻¹ ≼ H⁻¹ keeps θ̇₀ bounded at any λ_N.
pub const NULL_SPACE_RIDGE: f64 = 1e-9;

/// §E.6 law on a rig (owned; fixed-size buffers only, allocation-free evaluation).
#[derive(Clone, Debug)]
pub struct ImpedanceLaw {
    rig: Rig,
    params: LawParams,
    offset: Quat,
    mid: [f64; 14],
    half: [f64; 14],
}

impl ImpedanceLaw {
    /// `offset`: arm 2's constant tool offset in §E.1 (`q₂ * o`, see `PairKinematics::new`).
    pub fn new(rig: Rig, params: LawParams, offset: Quat) -> Result<Self, BimanualError> {
        params.check()?;
        if !offset.is_finite() || !((offset.norm() - 1.0).abs() < 1e-6) {
            return Err(BimanualError::ToolOffset { value: offset.to_array() });
        }
        let link = |i: usize| &rig.arms[i / 7].links[i % 7];
        // A continuous joint (infinite range) has no limit to keep away from: half = ∞ zeroes its term.
        let mid = std::array::from_fn(|i| {
            let (lo, hi) = (link(i).lower, link(i).upper);
            if lo.is_finite() && hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                0.0
            }
        });
        let half: [f64; 14] = std::array::from_fn(|i| 0.5 * (link(i).upper - link(i).lower));
        if let Some(i) = half.iter().position(|h| !(*h > 0.0)) {
            return Err(BimanualError::JointRange { joint: i, half_width: half[i] });
        }
        Ok(Self { rig, params, offset: offset.normalized(), mid, half })
    }
    pub fn rig(&self) -> &Rig {
        &self.rig
    }
    pub fn params(&self) -> &LawParams {
        &self.params
    }
    pub fn offset(&self) -> Quat {
        self.offset
    }

    /// ∇c(q) of the joint-limit cost (module doc).
    pub fn joint_limit_gradient(&self, q: &[f64; 14]) -> Vec14 {
        Vec14::from_fn(|i, _| (q[i] - self.mid[i]) / (self.half[i] * self.half[i]))
    }

    /// θ̇₀ = −k₀ N H⁻¹ ∇c (module doc), N = I − H⁻¹Jᵀ(J H⁻¹ Jᵀ + λ_N I)⁻¹J of the unweighted task
    /// J = [J_a; J_r], λ_N = [`NULL_SPACE_RIDGE`] × the mean eigenvalue of J H⁻¹ Jᵀ.
    fn joint_limit_velocity(&self, q: &[f64; 14], kin: &PairKinematics, chol_h: &Cholesky<f64, Const<14>>) -> Vec14 {
        let k0 = self.params.joint_limit_gain;
        if k0 == 0.0 {
            return Vec14::zeros();
        }
        let g = chol_h.solve(&self.joint_limit_gradient(q)); // H⁻¹∇c
        let xj: SMatrix<f64, 14, 12> = chol_h.solve(&kin.jacobian.transpose()); // H⁻¹Jᵀ
        let mut aj = kin.jacobian * xj;
        let ridge = NULL_SPACE_RIDGE * aj.trace() / 12.0;
        aj += SMatrix::<f64, 12, 12>::identity() * ridge.max(f64::MIN_POSITIVE);
        match Cholesky::new(aj) {
            Some(c) => (g - xj * c.solve(&(kin.jacobian * g))) * -k0,
            None => Vec14::zeros(), // J H⁻¹ Jᵀ + λ_N I is SPD for λ_N > 0; kept only against NaN inputs
        }
    }

    /// ρ and the task quantities (allocation-free; `Err` for non-finite or invalid inputs, or a
    /// non-finite result).
    pub fn compute(&self, u: &LawInput) -> Result<LawOutput, BimanualError> {
        check_input(u)?;
        let p = &self.params;
        let kin = PairKinematics::new(&self.rig, &u.q, &u.qd, &self.offset);
        let g = kin.geometry;
        let (w1, w2) = (SVector::<f64, 6>::from(u.wrench[0]), SVector::<f64, 6>::from(u.wrench[1]));
        let f_e = abs_rel_wrench(&g, &w1, &w2); // §E.3
        let e = task_error(&u.nominal.pose, &g); // §E.6 (seed eq. 31)
        let e_dot = rates(&u.nominal.velocity) - kin.velocity;
        let acc_n = rates(&u.nominal.acceleration);
        let m = p.mass.expand();
        // §E.6 v̇* (units choice in the module doc).
        let acc = Vec12::from_fn(|i, _| {
            acc_n[i] + (u.d[i] * e_dot[i] + u.k[i] * e[i]) / m[i] + p.force_gain * (f_e[i] - u.desired_wrench[i]) / m[i]
        });
        let wrow = Vec12::from_fn(|i, _| if i < 6 { u.w_a[i] } else { 1.0 });
        let mut j_e = kin.jacobian; // §E.6 J_e = [W_a J_a; J_r]
        for i in 0..6 {
            j_e.row_mut(i).scale_mut(u.w_a[i]);
        }
        let b = wrow.component_mul(&(acc - kin.bias));
        let h_mat = self.rig.mass_matrix(&u.q);
        let h = Vec14::from(self.rig.rnea(&u.q, &u.qd, &[0.0; 14])); // C θ̇ + G
        let chol_h = Cholesky::new(h_mat).ok_or(BimanualError::JointInertia { q: u.q })?;
        let x: SMatrix<f64, 14, 12> = chol_h.solve(&j_e.transpose()); // H⁻¹ J_eᵀ
        let a = j_e * x + SMatrix::<f64, 12, 12>::identity() * p.lambda; // §E.6 (seed eq. 32)
        let chol_a = Cholesky::new(a).ok_or(BimanualError::TaskInertia { lambda: p.lambda })?;
        let qd = Vec14::from(u.qd);
        let theta0 = self.joint_limit_velocity(&u.q, &kin, &chol_h);
        let xi = (theta0 - qd) * p.k_n; // seed eq. 30
        let tau_task = j_e.transpose() * chol_a.solve(&(b - j_e * xi));
        let mut tau_f = Vec14::zeros(); // −[J₁ᵀw₁; J₂ᵀw₂] (sign and weighting: module doc)
        tau_f.fixed_rows_mut::<7>(0).copy_from(&-(kin.arm_jacobians[0].transpose() * w1));
        tau_f.fixed_rows_mut::<7>(7).copy_from(&-(kin.arm_jacobians[1].transpose() * w2));
        let tau = tau_task + h_mat * xi + h + tau_f;
        if let Some(i) = tau.iter().position(|t| !t.is_finite()) {
            return Err(BimanualError::Torque { joint: i, value: tau[i] });
        }
        Ok(LawOutput {
            tau: tau.into(),
            error: e.into(),
            error_rate: e_dot.into(),
            accel_command: acc.into(),
            wrench: f_e,
            geometry: g,
            velocity: kin.velocity.into(),
        })
    }
}
