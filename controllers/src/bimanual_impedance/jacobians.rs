//! Exact absolute/relative Jacobians of two 7-DOF arms (docs/methods.md §E.2) and `J̇_e θ̇`.
//!
//! With `θ n̂ = 2 log(q₂ * q̄₁)` (base frame), `u = t n̂`, `t = tan(θ/4)`, `d = p₂ − p₁`, `R_a = R(q_a)`:
//! ```text
//! A₁ = ½(I + [u]×),  A₂ = ½(I − [u]×)
//! J_a = [ ½J₁,p                  ½J₂,p                ;  A₁J₁,ω     A₂J₂,ω    ]
//! J_r = [ R_aᵀ(−J₁,p + [d]×A₁J₁,ω)   R_aᵀ(J₂,p + [d]×A₂J₂,ω) ;  −R_aᵀJ₁,ω   R_aᵀJ₂,ω ]
//! ```
//! (`Λ = S(d)ᵀ = −[d]×`, so `−ΛA` of §E.2 is `+[d]×A`; arm 2's sign is the §E.2 **[correction]** of
//! seed 004 eq. 27.) `J̇_e θ̇` is the §E.2 acceleration map with zero joint accelerations: arm
//! accelerations `J̇ᵢq̇ᵢ` fed to [`abs_rel_acceleration`] give exactly `J̇_a θ̇` and `J̇_r θ̇`.

use crate::dmp::bimanual::{abs_rel_acceleration, to_abs_rel, AbsRel, ArmPose, Twist};
use crate::math::quaternion::Quat;
use crate::robot::{Frame, Rig};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

pub type Vec12 = SVector<f64, 12>;
pub type Vec14 = SVector<f64, 14>;
pub type Mat6x7 = SMatrix<f64, 6, 7>;
pub type Mat6x14 = SMatrix<f64, 6, 14>;
pub type Mat12x14 = SMatrix<f64, 12, 14>;

/// A tool frame as the [`ArmPose`] of §E.1.
pub fn arm_pose(f: &Frame) -> ArmPose {
    ArmPose { p: f.p, q: Quat::from_rotation_matrix(&f.r) }
}

/// `tan(θ/4)/θ` (series below 1e-3 rad: the closed form is 0/0 at θ = 0).
fn tan_quarter_over(theta: f64) -> f64 {
    if theta < 1e-3 {
        let t2 = theta * theta;
        0.25 + t2 / 192.0 + t2 * t2 / 7680.0
    } else {
        (0.25 * theta).tan() / theta
    }
}

/// The quantities of §E.2–§E.6 at one pair of arm poses.
#[derive(Clone, Copy, Debug)]
pub struct PairGeometry {
    /// §E.1 coordinates (q_r canonicalised to w ≥ 0).
    pub coords: AbsRel,
    /// `R_a = R(q_a)`.
    pub r_a: Matrix3<f64>,
    /// `R_h = R(exp(½ log q_r)) = R₁ᵀR_a` (§E.6 frame change of the relative orientation error).
    pub r_h: Matrix3<f64>,
    /// `u = tan(θ/4) n̂`, `θ n̂ = 2 log(q₂ * q̄₁)` in the base frame (§E.2).
    pub u: Vector3<f64>,
    /// `d = p₂ − p₁` (base frame).
    pub d: Vector3<f64>,
}

impl PairGeometry {
    pub fn new(a1: &ArmPose, a2: &ArmPose) -> Self {
        let coords = to_abs_rel(a1, a2);
        let log_r = coords.q_r.log(); // ½ θ n̂ in arm-1 coordinates (half-angle log)
        let q_h = Quat::exp(&(log_r * 0.5)); // half of the relative rotation
                                             // §E.2: θ n̂ = 2 log(q₂ q̄₁) = R_a · 2 log(q_r) (q₂q̄₁ = q₁ q_r q̄₁ and R₁ = R_a R_hᵀ, R_h φ_r = φ_r).
        let phi = coords.q_a.rotate(&(log_r * 2.0));
        let u = phi * tan_quarter_over(phi.norm());
        Self { coords, r_a: coords.q_a.rotation_matrix(), r_h: q_h.rotation_matrix(), u, d: a2.p - a1.p }
    }
}

/// §E.2 exact `[J_a; J_r]` (12×14: rows ṗ_a, ω_a, ṗ_r, ω_r; columns arm 1 q₁..q₇, arm 2 q₁..q₇) from
/// the arms' 6×7 geometric Jacobians (linear rows first, base frame).
pub fn abs_rel_jacobian(g: &PairGeometry, j1: &Mat6x7, j2: &Mat6x7) -> Mat12x14 {
    let ux = g.u.cross_matrix();
    let i3 = Matrix3::identity();
    let a = [(i3 + ux) * 0.5, (i3 - ux) * 0.5]; // §E.2 A₁, A₂
    let dx = g.d.cross_matrix();
    let rat = g.r_a.transpose();
    let mut out = Mat12x14::zeros();
    for (k, j) in [j1, j2].into_iter().enumerate() {
        let (jp, jw) = (j.fixed_view::<3, 7>(0, 0), j.fixed_view::<3, 7>(3, 0));
        let sign = if k == 0 { -1.0 } else { 1.0 };
        let c = 7 * k;
        let aw = a[k] * jw; // Aₖ Jₖ,ω
        out.fixed_view_mut::<3, 7>(0, c).copy_from(&(jp * 0.5)); // §E.2 ṗ_a
        out.fixed_view_mut::<3, 7>(3, c).copy_from(&aw); // §E.2 ω_a
        out.fixed_view_mut::<3, 7>(6, c).copy_from(&(rat * (jp * sign + dx * aw))); // §E.2 ṗ_r (corrected sign)
        out.fixed_view_mut::<3, 7>(9, c).copy_from(&(rat * jw * sign)); // §E.2 ω_r = R_aᵀ(ω₂ − ω₁)
    }
    out
}

fn twist(v: &SVector<f64, 6>) -> Twist {
    Twist { linear: Vector3::new(v[0], v[1], v[2]), angular: Vector3::new(v[3], v[4], v[5]) }
}

/// `J̇_e θ̇` for the unweighted `[J_a; J_r]` (§E.2 acceleration map with q̈ = 0): `v1`, `v2` the arm
/// twists `Jᵢq̇ᵢ`, `b1`, `b2` the arm biases `J̇ᵢq̇ᵢ`.
pub fn abs_rel_bias(
    c: &AbsRel,
    v1: &SVector<f64, 6>,
    v2: &SVector<f64, 6>,
    b1: &SVector<f64, 6>,
    b2: &SVector<f64, 6>,
) -> Vec12 {
    let r = abs_rel_acceleration(c, &twist(v1), &twist(v2), &twist(b1), &twist(b2));
    let mut out = Vec12::zeros();
    for (k, v) in [r.abs.linear, r.abs.angular, r.rel.linear, r.rel.angular].iter().enumerate() {
        out.fixed_rows_mut::<3>(3 * k).copy_from(v);
    }
    out
}

/// Everything the law needs from the rig's kinematics at (q, q̇), allocation-free.
#[derive(Clone, Copy, Debug)]
pub struct PairKinematics {
    pub geometry: PairGeometry,
    /// The arms' tool Jacobians (6×7, base frame).
    pub arm_jacobians: [Mat6x7; 2],
    /// Unweighted `[J_a; J_r]` (§E.2).
    pub jacobian: Mat12x14,
    /// `[v_a; v_r] = J θ̇`.
    pub velocity: Vec12,
    /// `J̇ θ̇`.
    pub bias: Vec12,
}

impl PairKinematics {
    /// `offset` o: arm 2's orientation enters §E.1 as `q₂ * o` (as in `BimanualDmp`: a constant tool
    /// offset keeps the relative angle away from π for mirrored arms). A constant right factor changes
    /// neither ω₂ (base frame) nor the Jacobians' columns, only the pose geometry.
    pub fn new(rig: &Rig, q: &[f64; 14], qd: &[f64; 14], offset: &Quat) -> Self {
        let qs: [[f64; 7]; 2] = [std::array::from_fn(|i| q[i]), std::array::from_fn(|i| q[7 + i])];
        let qds: [[f64; 7]; 2] = [std::array::from_fn(|i| qd[i]), std::array::from_fn(|i| qd[7 + i])];
        let mut poses = [0, 1].map(|k| arm_pose(&rig.arms[k].tool_pose(&qs[k])));
        poses[1].q = poses[1].q * *offset;
        let geometry = PairGeometry::new(&poses[0], &poses[1]);
        let arm_jacobians = [0, 1].map(|k| rig.arms[k].tool_jacobian(&qs[k]));
        let jacobian = abs_rel_jacobian(&geometry, &arm_jacobians[0], &arm_jacobians[1]);
        let velocity = jacobian * Vec14::from(*qd);
        let v = [0, 1].map(|k| arm_jacobians[k] * SVector::<f64, 7>::from(qds[k]));
        let b = [0, 1].map(|k| rig.arms[k].tool_jdot_qdot(&qs[k], &qds[k]));
        let bias = abs_rel_bias(&geometry.coords, &v[0], &v[1], &b[0], &b[1]);
        Self { geometry, arm_jacobians, jacobian, velocity, bias }
    }
}
