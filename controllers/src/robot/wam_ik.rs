//! Analytic inverse kinematics of the Barrett WAM with elbow-redundancy optimisation
//! (seed 000 §1.3, docs/methods.md §I.2).
//!
//! Structure used (checked against the description at construction): a spherical shoulder
//! (joints 1–3 meet at the base origin: a₁ = a₂ = d₁ = d₂ = 0, α₁ = −π/2, α₂ = +π/2, so
//! R₀₂ = Rz(q₁) Ry(q₂)), an elbow (joint 4) and a spherical wrist (joints 5–7 meet at the wrist
//! centre: a₅ = a₆ = a₇ = d₆ = 0, α₅ = −π/2, α₆ = +π/2, so R₄₇ = Rz(q₅) Ry(q₆) Rz(q₇) Rx(α₇)).
//!
//! For a pose: the wrist centre `P_w = o₇ − d₇ z₆` fixes q₄ (two elbow branches); the redundancy
//! is the swivel angle φ about the shoulder–wrist axis ŵ. The shoulder rotation `Rot(ŵ, φ) R_S0 =
//! A_s sin φ + B_s cos φ + C_s` and the wrist rotation `R₄₇ Rx(α₇)ᵀ = A_w sin φ + B_w cos φ + C_w`
//! are affine in (sin φ, cos φ), so every joint angle is a closed-form function of φ (tangent type
//! for q₁, q₃, q₅, q₇, cosine type for q₂, q₆; Shimizu et al., IEEE T-RO 24(5), 2008). The swivel
//! angles where a joint meets a limit, and where a joint angle is stationary, are roots of
//! `x sin φ + y cos φ + z = 0`: they cut the circle into pieces on which every joint is monotone
//! and the set of in-limit branches is constant (so are the swivel angles where a joint passes its
//! previous value, and cuts spaced by the swing width around nearly singular shoulders and wrists).
//! The weighted distance to the previous configuration (`W = diag(2.5, 2, 2, 1.5, 1, 1, 1)`) is
//! minimised over the in-limit pieces: at their ends and, where its derivative changes sign inside,
//! by a bracketed root of the derivative; a lower bound per piece skips those that cannot win.
//! Singular shoulders and wrists (q₂ or q₆ = 0) get the weighted split of the determined sum
//! q₁ + q₃ (q₅ + q₇). Every returned solution is verified by forward kinematics. No allocation.

use super::arm::{Arm, Dh, Frame};
use super::error::RobotError;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

mod swivel;
use swivel::*;

/// The seed's branch-selection weights (seed 000 §1.3, docs/methods.md §I.2).
pub const BRANCH_WEIGHTS: [f64; 7] = [2.5, 2.0, 2.0, 1.5, 1.0, 1.0, 1.0];

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IkError {
    /// The wrist centre is outside the annulus the elbow can reach.
    #[error("unreachable: wrist centre at {wrist_distance:.4} m from the shoulder, reachable {min:.4}..{max:.4} m")]
    Unreachable { wrist_distance: f64, min: f64, max: f64 },
    /// Solutions exist, but each needs a joint outside its limits.
    #[error("every solution needs a joint outside its limits")]
    OutsideJointLimits,
    /// The pose contains NaN or infinity.
    #[error("the target pose is not finite")]
    NotFinite,
}

/// Accuracy every returned solution is checked to (position [m] and rotation [rad]).
pub const FK_TOLERANCE: f64 = 1e-9;

#[derive(Debug)]
pub struct WamIk {
    arm: Arm<7>,
    /// The arm's DH parameters (the closed form needs the DH statement of the WAM's structure).
    dh: [Dh; 7],
    /// |P_w|² = k + a cos q₄ + b sin q₄.
    k: f64,
    a: f64,
    b: f64,
    /// Joint limits (lower, upper), each range narrower than a full turn.
    limits: [(f64, f64); 7],
}

fn close(x: f64, y: f64) -> bool {
    (x - y).abs() < 1e-12
}

fn rz(t: f64) -> Matrix3<f64> {
    let (s, c) = t.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

fn ry(t: f64) -> Matrix3<f64> {
    let (s, c) = t.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

fn rx(t: f64) -> Matrix3<f64> {
    let (s, c) = t.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

fn skew(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// Rotation angle of `r` (robust near 0 and π).
fn rotation_angle(r: &Matrix3<f64>) -> f64 {
    let s = Vector3::new(r[(2, 1)] - r[(1, 2)], r[(0, 2)] - r[(2, 0)], r[(1, 0)] - r[(0, 1)]).norm() * 0.5;
    let c = (r.trace() - 1.0) * 0.5;
    s.atan2(c)
}

/// Slack a joint may exceed its limit by at an interval end (a root of the limit equation is exact
/// to rounding); the returned joint is clamped onto the limit.
const LIMIT_SLACK: f64 = 1e-10;

/// Below this sin q₂ (sin q₆) the shoulder (wrist) is treated as singular: only q₁ ± q₃ (q₅ ± q₇)
/// is determined (docs/methods.md §I.2, step 6).
const SINGULAR: f64 = 1e-11;

/// Most cuts per elbow branch: limits (4 tangent joints × 2 branches × 2 limits × 2 roots, 2
/// cosine joints × 2 limits × 2 roots), the previous joint values (the same count, one "limit"
/// each), stationary points (6 × 2), the cuts around nearly singular shoulders and wrists (2 × 2 ×
/// 2 × NEAR_SINGULAR_CUTS.len()), the previous swivel and the ends of the circle.
const MAX_CUTS: usize = 40 + 20 + 12 + 8 * NEAR_SINGULAR_CUTS.len() + 1 + 2;

/// Near a stationary point φ* of m₂₂ with a small sin θ₂ (below NEAR_SINGULAR), θ₁ and θ₃ swing by
/// ~π within |φ − φ*| ≲ w = sin θ₂(φ*) / √r (r = √(a² + b²) of m₂₂: 1 − m₂₂ ≈ 1 − m₂₂(φ*) + r(φ − φ*)²/2),
/// and the cost can hold a narrow minimum there between two extrema: cuts at φ* ± k w
/// (docs/methods.md §I.2, step 5).
const NEAR_SINGULAR_CUTS: [f64; 5] = [0.25, 0.5, 1.0, 2.0, 4.0];
const NEAR_SINGULAR: f64 = 0.2;

/// Pieces longer than this [rad] are halved before their minimum is sought (docs/methods.md §I.2, step 6).
const MAX_PIECE: f64 = 0.5;
/// Room for the halved pieces of one piece (depth-first: ~log₂(2π / MAX_PIECE) + 1 deep).
const HALVINGS: usize = 16;

/// Elbow (2) × shoulder (2) × wrist (2) solution branches; per elbow, 4.
const BRANCHES: usize = 4;

impl WamIk {
    pub fn new(arm: &Arm<7>) -> Result<Self, RobotError> {
        let dh: Vec<Dh> = arm.links.iter().filter_map(|l| l.dh()).collect();
        let Ok(dh) = <[Dh; 7]>::try_from(dh) else {
            return Err(RobotError::NotWam { robot: arm.name.clone(), rule: "a DH statement of every joint" });
        };
        let l = &dh;
        let checks = [
            (
                close(l[0].a, 0.0) && close(l[0].d, 0.0) && close(l[1].a, 0.0) && close(l[1].d, 0.0),
                "a₁ = d₁ = a₂ = d₂ = 0",
            ),
            (close(l[0].alpha, -FRAC_PI_2) && close(l[1].alpha, FRAC_PI_2), "α₁ = −π/2, α₂ = π/2"),
            (
                close(l[4].a, 0.0) && close(l[5].a, 0.0) && close(l[6].a, 0.0) && close(l[5].d, 0.0),
                "a₅ = a₆ = a₇ = d₆ = 0",
            ),
            (close(l[4].alpha, -FRAC_PI_2) && close(l[5].alpha, FRAC_PI_2), "α₅ = −π/2, α₆ = π/2"),
            (l.iter().all(|x| close(x.theta_offset, 0.0)), "θ offsets 0"),
            (arm.links.iter().all(|x| x.upper - x.lower < TAU), "every joint range narrower than a full turn"),
        ];
        for (ok, rule) in checks {
            if !ok {
                return Err(RobotError::NotWam { robot: arm.name.clone(), rule });
            }
        }
        let limits = std::array::from_fn(|i| (arm.links[i].lower, arm.links[i].upper));
        let ik = WamIk { arm: arm.clone(), dh, k: 0.0, a: 0.0, b: 0.0, limits };
        let n2 = |q4: f64| ik.v(q4).norm_squared();
        let (f0, fpi, fhalf) = (n2(0.0), n2(PI), n2(FRAC_PI_2));
        Ok(WamIk { k: 0.5 * (f0 + fpi), a: 0.5 * (f0 - fpi), b: fhalf - 0.5 * (f0 + fpi), ..ik })
    }

    /// The wrist centre in the frame "frame 2 rotated by q₃": `(a₃, 0, d₃) + Rx(α₃) W₃(q₄)`.
    fn v(&self, q4: f64) -> Vector3<f64> {
        let l = &self.dh;
        let w3 = Frame::dh(q4, l[3].d, l[3].a, l[3].alpha).apply(&Vector3::new(0.0, 0.0, l[4].d));
        Vector3::new(l[2].a, 0.0, l[2].d) + rx(l[2].alpha) * w3
    }

    pub fn arm(&self) -> &Arm<7> {
        &self.arm
    }

    /// The in-limit representative of joint `i`'s angle `x` (modulo 2π), or `None` (docs/methods.md
    /// §I.2, step 5): unique, as every range is narrower than a full turn.
    fn in_limits(&self, i: usize, x: f64) -> Option<f64> {
        let (lo, hi) = self.limits[i];
        let mut t = x - lo + LIMIT_SLACK;
        // Angles here are within a few turns of the range: shifting is cheaper than `floor` (a
        // libm call without SSE4.1), which is kept for anything farther.
        if t.abs() > 4.0 * TAU {
            t -= TAU * (t / TAU).floor();
        }
        while t < 0.0 {
            t += TAU;
        }
        while t >= TAU {
            t -= TAU;
        }
        let t = t - LIMIT_SLACK;
        (t <= hi - lo + LIMIT_SLACK).then(|| (lo + t).clamp(lo, hi))
    }

    /// The solution nearest `previous` under [`BRANCH_WEIGHTS`], for the tool pose `target`
    /// (world frame).
    pub fn solve(&self, target: &Frame, previous: &[f64; 7]) -> Result<[f64; 7], IkError> {
        if !(target.r.iter().chain(target.p.iter()).all(|x| x.is_finite())) {
            return Err(IkError::NotFinite);
        }
        // Pose of frame 7 in the base frame.
        let in_base = Frame { r: self.arm.base.r.transpose(), p: -(self.arm.base.r.transpose() * self.arm.base.p) }
            .compose(target)
            .compose(&Frame { r: self.arm.tool.r.transpose(), p: -(self.arm.tool.r.transpose() * self.arm.tool.p) });
        let r07 = in_base.r * rx(self.dh[6].alpha).transpose();
        let pw = in_base.p - r07.column(2) * self.dh[6].d;
        // |P_w|² = k + a cos q₄ + b sin q₄ = k + ρ cos(q₄ − elbow_phase).
        let rho = self.a.hypot(self.b);
        let elbow_phase = self.b.atan2(self.a);
        let n2 = pw.norm_squared();
        let c = (n2 - self.k) / rho;
        if c.abs() > 1.0 + 1e-12 {
            return Err(IkError::Unreachable {
                wrist_distance: n2.sqrt(),
                min: (self.k - rho).max(0.0).sqrt(),
                max: (self.k + rho).sqrt(),
            });
        }
        let acos = c.clamp(-1.0, 1.0).acos();
        let axis = pw.normalize();
        let mut best = Best::default();
        // The elbow nearer the previous q₄ first: its solution bounds the other elbow's cost.
        let elbows = [elbow_phase + acos, elbow_phase - acos].map(|q4| {
            let q4 = self.in_limits(3, q4);
            (q4.map_or(f64::INFINITY, |q| BRANCH_WEIGHTS[3] * (q - previous[3]).powi(2)), q4)
        });
        let order = if elbows[1].0 < elbows[0].0 { [1, 0] } else { [0, 1] };
        let mut swivels: [Option<Swivel>; 2] = [None, None];
        for e in order {
            let (cost4, Some(q4)) = elbows[e] else { continue };
            if cost4 >= best.cost() {
                continue;
            }
            let swivel = Swivel::new(self, q4, &pw, &axis, &r07, previous);
            swivel.search(self, e, previous, &mut best);
            swivels[e] = Some(swivel);
        }
        best.kept
            .iter()
            .flatten()
            .filter_map(|(_, c)| swivels[c.elbow].as_ref()?.finish(self, c, previous))
            .map(|(_, q)| q)
            .find(|q| self.verify(q, target))
            .ok_or(IkError::OutsideJointLimits)
    }

    /// Forward kinematics reproduces `target` to [`FK_TOLERANCE`].
    pub fn verify(&self, q: &[f64; 7], target: &Frame) -> bool {
        let t = self.arm.tool_pose(q);
        (t.p - target.p).norm() <= FK_TOLERANCE && rotation_angle(&(t.r.transpose() * target.r)).abs() <= FK_TOLERANCE
    }
}
