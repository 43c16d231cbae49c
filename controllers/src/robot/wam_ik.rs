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

/// `a sin φ + b cos φ + c` (docs/methods.md §I.2, step 4).
#[derive(Clone, Copy, Debug, Default)]
struct Trig {
    a: f64,
    b: f64,
    c: f64,
}

impl Trig {
    fn at(&self, s: f64, c: f64) -> (f64, f64) {
        (self.a * s + self.b * c + self.c, self.a * c - self.b * s)
    }

    /// The roots of `a sin φ + b cos φ + c = 0` in [φ₀, φ₀ + 2π) (none for a constant).
    fn roots(&self, phi0: f64) -> [Option<f64>; 2] {
        self.roots_sin_cos(phi0).map(|r| r.map(|x| x.0))
    }

    /// [`Trig::roots`] with each root's sine and cosine: φ = ψ ± δ with (sin ψ, cos ψ) = (a, b)/r and
    /// cos δ = −c/r, so no further trigonometric call is needed.
    fn roots_sin_cos(&self, phi0: f64) -> [Option<(f64, f64, f64)>; 2] {
        let r = self.a.hypot(self.b);
        if r < 1e-14 || self.c.abs() > r {
            return [None; 2];
        }
        let (sp, cp, cd) = (self.a / r, self.b / r, -self.c / r);
        let sd = (1.0 - cd * cd).max(0.0).sqrt();
        let (psi, d) = (self.a.atan2(self.b), cd.acos());
        [
            Some((wrap_from(psi + d, phi0), sp * cd + cp * sd, cp * cd - sp * sd)),
            Some((wrap_from(psi - d, phi0), sp * cd - cp * sd, cp * cd + sp * sd)),
        ]
    }
}

/// `x` shifted by a multiple of 2π into [φ₀, φ₀ + 2π).
fn wrap_from(x: f64, phi0: f64) -> f64 {
    let t = x - phi0;
    phi0 + t - TAU * (t / TAU).floor()
}

/// Matrix coefficients of `A sin φ + B cos φ + C`.
struct TrigMatrix {
    a: Matrix3<f64>,
    b: Matrix3<f64>,
    c: Matrix3<f64>,
}

impl TrigMatrix {
    fn entry(&self, i: usize, j: usize) -> Trig {
        Trig { a: self.a[(i, j)], b: self.b[(i, j)], c: self.c[(i, j)] }
    }
    fn at(&self, phi: f64) -> Matrix3<f64> {
        let (s, c) = phi.sin_cos();
        self.a * s + self.b * c + self.c
    }
}

/// One ZYZ factor `Rz(θ₁) Ry(θ₂) Rz(θ₃)` of a matrix affine in (sin φ, cos φ): its entries
/// (0,2), (1,2), (2,2), (2,0), (2,1) as functions of φ.
struct Zyz {
    e02: Trig,
    e12: Trig,
    e22: Trig,
    e20: Trig,
    e21: Trig,
}

impl Zyz {
    fn of(m: &TrigMatrix) -> Self {
        Zyz { e02: m.entry(0, 2), e12: m.entry(1, 2), e22: m.entry(2, 2), e20: m.entry(2, 0), e21: m.entry(2, 1) }
    }

    /// The first branch's angles and their derivatives in φ: θ₁ = atan2(m₁₂, m₀₂), θ₂ =
    /// atan2(√(m₀₂² + m₁₂²), m₂₂), θ₃ = atan2(m₂₁, −m₂₀) (the second branch: θ₁ + π, −θ₂, θ₃ + π).
    fn angles(&self, s: f64, c: f64) -> ([f64; 3], [f64; 3]) {
        let ((n1, dn1), (d1, dd1)) = (self.e12.at(s, c), self.e02.at(s, c));
        let ((n3, dn3), (d3, dd3)) = (self.e21.at(s, c), self.e20.at(s, c));
        let (m22, dm22) = self.e22.at(s, c);
        let r1 = n1 * n1 + d1 * d1;
        let sb = r1.sqrt();
        let r3 = n3 * n3 + d3 * d3;
        (
            [n1.atan2(d1), sb.atan2(m22), n3.atan2(-d3)],
            [(dn1 * d1 - n1 * dd1) / r1, -dm22 / sb, (n3 * dd3 - dn3 * d3) / r3],
        )
    }

    /// The derivative in φ of the first branch's angle `k` (see [`Zyz::angles`]).
    fn slope(&self, k: usize, s: f64, c: f64) -> f64 {
        let (n, d) = match k {
            0 => (self.e12.at(s, c), self.e02.at(s, c)),
            1 => {
                let (m02, m12) = (self.e02.at(s, c).0, self.e12.at(s, c).0);
                return -self.e22.at(s, c).1 / m02.hypot(m12);
            }
            _ => (self.e21.at(s, c), self.e20.at(s, c)),
        };
        let sign = if k == 0 { 1.0 } else { -1.0 };
        sign * (n.1 * d.0 - n.0 * d.1) / (n.0 * n.0 + d.0 * d.0)
    }

    /// Stationary points of the three angles (docs/methods.md §I.2, step 5: for atan2(N, D) the numerator of the
    /// derivative, N′D − ND′, is itself of the form x sin φ + y cos φ + z; for the cosine type,
    /// m₂₂′ = 0).
    fn stationary(&self, phi0: f64) -> [Option<f64>; 6] {
        let tangent =
            |n: &Trig, d: &Trig| Trig { a: n.c * d.b - n.b * d.c, b: n.a * d.c - n.c * d.a, c: n.a * d.b - n.b * d.a };
        let [a, b] = tangent(&self.e12, &self.e02).roots(phi0);
        let [c, d] = tangent(&self.e21, &self.e20).roots(phi0);
        let e = &self.e22;
        let (e, f) = if e.a.hypot(e.b) < 1e-14 {
            (None, None)
        } else {
            let p = e.a.atan2(e.b);
            (Some(wrap_from(p, phi0)), Some(wrap_from(p + PI, phi0)))
        };
        [a, b, c, d, e, f]
    }

    /// The swivel angles where the angle `k` (0, 1, 2) of branch `branch` (0, 1) reaches `limit`
    /// (modulo 2π), each with the sign of the angle's derivative there (docs/methods.md §I.2, step 5).
    fn limit_roots(&self, k: usize, branch: usize, limit: f64, phi0: f64) -> [Option<(f64, f64, f64)>; 2] {
        if k == 1 {
            // ±acos(m₂₂) = limit: m₂₂ = cos(limit), on the branch whose sign the limit has.
            let l = wrap_from(limit, -PI);
            if (branch == 0 && l < 0.0) || (branch == 1 && l > 0.0) {
                return [None; 2];
            }
            return Trig { c: self.e22.c - l.cos(), ..self.e22 }.roots_sin_cos(phi0);
        }
        // atan2(N, D) ≡ L ⇔ N cos L − D sin L = 0 and N sin L + D cos L > 0 (second branch: L − π).
        let (n, d) = if k == 0 { (self.e12, self.e02) } else { (self.e21, self.e20.scaled(-1.0)) };
        let l = limit - PI * branch as f64;
        let (sl, cl) = l.sin_cos();
        let eq = Trig { a: n.a * cl - d.a * sl, b: n.b * cl - d.b * sl, c: n.c * cl - d.c * sl };
        eq.roots_sin_cos(phi0).map(|r| r.filter(|&(_, s, c)| n.at(s, c).0 * sl + d.at(s, c).0 * cl > 0.0))
    }
}

impl Trig {
    fn scaled(&self, k: f64) -> Trig {
        Trig { a: k * self.a, b: k * self.b, c: k * self.c }
    }
}

/// A cut of the swivel circle.
#[derive(Clone, Copy, Debug, Default)]
struct Cut {
    phi: f64,
    /// After this cut, joint `joint` of branch `branch` is inside (`Some(true)`) or outside
    /// (`Some(false)`) its limits; `None` for a cut that only splits a piece.
    event: Option<(u8, u8, bool)>,
}

/// The swivel family of one elbow branch (docs/methods.md §I.2, step 3).
struct Swivel {
    q4: f64,
    shoulder: TrigMatrix,
    wrist: TrigMatrix,
    zs: Zyz,
    zw: Zyz,
    /// The previous configuration's swivel angle.
    phi_prev: f64,
}

/// The in-limit value, cost and its derivative of one branch at one swivel angle.
#[derive(Clone, Copy, Debug)]
struct Point {
    /// Bit i: joint i (of the six swivel-dependent joints, q₄ excluded) inside its limits.
    inside: u8,
    cost: f64,
    slope: f64,
    /// In-limit joint value minus its previous value (the six swivel-dependent joints).
    error: [f64; 6],
}

impl Point {
    const NONE: Point = Point { inside: 0, cost: 0.0, slope: 0.0, error: [0.0; 6] };
}

/// Bits of the six swivel-dependent joints.
const ALL_INSIDE: u8 = 0b11_1111;
/// Index among the six swivel-dependent joints → joint index.
const JOINT: [usize; 6] = [0, 1, 2, 4, 5, 6];

impl Swivel {
    fn new(
        ik: &WamIk,
        q4: f64,
        pw: &Vector3<f64>,
        axis: &Vector3<f64>,
        r07: &Matrix3<f64>,
        previous: &[f64; 7],
    ) -> Self {
        let l = &ik.dh;
        // Any shoulder rotation R_S0 that carries the wrist vector v(q₄) onto P_w; Rot(ŵ, φ) R_S0
        // then spans all of them (docs/methods.md §I.2, step 3).
        let v = ik.v(q4);
        let rs0 = nalgebra::Rotation3::rotation_between(&v, pw)
            .map_or_else(|| half_turn_about_normal(&v), |r| r.into_inner());
        let w = skew(axis);
        let shoulder = TrigMatrix { a: w * rs0, b: -(w * w) * rs0, c: axis * axis.transpose() * rs0 };
        // R₄₇ Rx(α₇)ᵀ = Eᵀ R_sᵀ R₀₇ Rx(α₇)ᵀ with E = Rx(α₃) Rz(q₄) Rx(α₄).
        let e = rx(l[2].alpha) * rz(q4) * rx(l[3].alpha);
        let wrist = TrigMatrix {
            a: e.transpose() * shoulder.a.transpose() * r07,
            b: e.transpose() * shoulder.b.transpose() * r07,
            c: e.transpose() * shoulder.c.transpose() * r07,
        };
        // The swivel of the previous configuration: the rotation about ŵ nearest R_s(prev) R_S0ᵀ.
        let r = rz(previous[0]) * ry(previous[1]) * rz(previous[2]) * rs0.transpose();
        let sk = Vector3::new(r[(2, 1)] - r[(1, 2)], r[(0, 2)] - r[(2, 0)], r[(1, 0)] - r[(0, 1)]);
        let phi_prev = axis.dot(&sk).atan2(r.trace() - axis.dot(&(r * axis)));
        Swivel { q4, zs: Zyz::of(&shoulder), zw: Zyz::of(&wrist), shoulder, wrist, phi_prev }
    }

    /// The four branches (shoulder × wrist) at swivel `phi`: the shoulder's and the wrist's two
    /// branches each once, combined.
    fn points(&self, ik: &WamIk, phi: f64, previous: &[f64; 7]) -> [Point; BRANCHES] {
        let (s, c) = phi.sin_cos();
        let half = |z: &Zyz, joints: [usize; 3]| {
            let (t, dt) = z.angles(s, c);
            [0.0, 1.0].map(|flip| {
                let sign = 1.0 - 2.0 * flip;
                let q = [t[0] + PI * flip, sign * t[1], t[2] + PI * flip];
                let dq = [dt[0], sign * dt[1], dt[2]];
                let mut p = Point::NONE;
                for k in 0..3 {
                    let i = joints[k];
                    if let Some(x) = ik.in_limits(i, q[k]) {
                        let e = x - previous[i];
                        p.inside |= 1 << k;
                        p.error[k] = e;
                        p.cost += BRANCH_WEIGHTS[i] * e * e;
                        p.slope += 2.0 * BRANCH_WEIGHTS[i] * e * dq[k];
                    }
                }
                p
            })
        };
        let (sh, wr) = (half(&self.zs, [0, 1, 2]), half(&self.zw, [4, 5, 6]));
        std::array::from_fn(|b| {
            let (p, w) = (&sh[b >> 1], &wr[b & 1]);
            Point {
                inside: p.inside | (w.inside << 3),
                cost: p.cost + w.cost,
                slope: p.slope + w.slope,
                error: [p.error[0], p.error[1], p.error[2], w.error[0], w.error[1], w.error[2]],
            }
        })
    }

    /// Every cut of the circle [φ₀, φ₀ + 2π), sorted (docs/methods.md §I.2, step 5).
    fn cuts<'a>(&self, ik: &WamIk, phi0: f64, previous: &[f64; 7], out: &'a mut [Cut; MAX_CUTS]) -> &'a [Cut] {
        let mut n = 0;
        let mut push = |phi: Option<f64>, event| {
            if let Some(phi) = phi {
                out[n] = Cut { phi, event };
                n += 1;
            }
        };
        push(Some(phi0), None);
        for (z, joints) in [(&self.zs, [0usize, 1, 2]), (&self.zw, [4, 5, 6])] {
            let stationary = z.stationary(phi0);
            for x in stationary {
                push(x, None);
            }
            for phi in stationary[4..].iter().flatten() {
                let (s, c) = phi.sin_cos();
                let sb = z.e02.at(s, c).0.hypot(z.e12.at(s, c).0);
                if sb < NEAR_SINGULAR {
                    let w = sb / z.e22.a.hypot(z.e22.b).sqrt();
                    for k in NEAR_SINGULAR_CUTS {
                        push(Some(wrap_from(phi + k * w, phi0)), None);
                        push(Some(wrap_from(phi - k * w, phi0)), None);
                    }
                }
            }
            for (k, &i) in joints.iter().enumerate() {
                let (lo, hi) = ik.limits[i];
                let joint = if i < 3 { k } else { 3 + k } as u8;
                for b in 0..2 {
                    // Where the joint passes its previous value: around a nearly singular shoulder
                    // or wrist two such cuts bracket the narrow minimum of the cost.
                    for root in z.limit_roots(k, b, previous[i], phi0) {
                        push(root.map(|x| x.0), None);
                    }
                    for (limit, is_lower) in [(lo, true), (hi, false)] {
                        for (phi, s, c) in z.limit_roots(k, b, limit, phi0).into_iter().flatten() {
                            let slope = z.slope(k, s, c) * if k == 1 && b == 1 { -1.0 } else { 1.0 };
                            if slope != 0.0 && slope.is_finite() {
                                push(Some(phi), Some((b as u8, joint, (slope > 0.0) == is_lower)));
                            }
                        }
                    }
                }
            }
        }
        push(Some(wrap_from(self.phi_prev, phi0)), None);
        push(Some(phi0 + TAU), None);
        let cuts = &mut out[..n];
        cuts.sort_unstable_by(|x, y| x.phi.total_cmp(&y.phi));
        cuts
    }

    /// Minimises the weighted distance to `previous` over this elbow's in-limit swivel pieces.
    fn search(&self, ik: &WamIk, elbow: usize, previous: &[f64; 7], best: &mut Best) {
        let phi0 = wrap_from(self.phi_prev + PI, -PI);
        let mut store = [Cut::default(); MAX_CUTS];
        let cuts = self.cuts(ik, phi0, previous, &mut store);
        // Which joints of which branch are inside, just after the current cut (piece_inside[k]: on
        // the piece from cut k − 1 to cut k).
        let start = self.points(ik, phi0, previous);
        let mut inside: [u8; BRANCHES] = std::array::from_fn(|b| start[b].inside);
        let q4_cost = BRANCH_WEIGHTS[3] * (self.q4 - previous[3]).powi(2);
        // First pass: every cut is a candidate where its branch is inside; the pieces' states kept.
        let mut at = [[Point::NONE; BRANCHES]; MAX_CUTS];
        let mut piece_inside = [[false; BRANCHES]; MAX_CUTS];
        for (k, cut) in cuts.iter().enumerate() {
            at[k] = if k == 0 { start } else { self.points(ik, cut.phi, previous) };
            for b in 0..BRANCHES {
                piece_inside[k][b] = inside[b] == ALL_INSIDE;
                if at[k][b].inside == ALL_INSIDE {
                    best.offer(q4_cost + at[k][b].cost, Candidate { elbow, branch: b, phi: cut.phi, singular: false });
                }
            }
            if let Some((branch, joint, enters)) = cut.event {
                for (b, set) in inside.iter_mut().enumerate() {
                    // Shoulder joints follow the shoulder branch (b / 2), wrist joints the wrist one.
                    let this = if joint < 3 { b >> 1 } else { b & 1 };
                    if this as u8 == branch {
                        if enters {
                            *set |= 1 << joint;
                        } else {
                            *set &= !(1 << joint);
                        }
                    }
                }
            }
        }
        // Second pass, per piece (cut k − 1, cut k) inside the limits, unless its lower bound cannot
        // beat the best so far: on a piece every joint is monotone and does not cross its previous
        // value (both are cuts), so each term's least value is at an end (docs/methods.md §I.2,
        // step 6). A piece longer than MAX_PIECE is halved (it may hold several extrema); a shorter one
        // whose cost slope goes from − to + holds a minimum (a bracketed root of the slope).
        let bound = |l: &Point, p: &Point| {
            q4_cost
                + (0..6)
                    .map(|j| {
                        let (x, y) = (l.error[j], p.error[j]);
                        if x * y <= 0.0 {
                            0.0
                        } else {
                            BRANCH_WEIGHTS[JOINT[j]] * (x * x).min(y * y)
                        }
                    })
                    .sum::<f64>()
        };
        let mut stack = [(0.0, Point::NONE, 0.0, Point::NONE); HALVINGS];
        for k in 1..cuts.len() {
            for b in 0..BRANCHES {
                if !piece_inside[k][b] {
                    continue;
                }
                stack[0] = (cuts[k - 1].phi, at[k - 1][b], cuts[k].phi, at[k][b]);
                let mut n = 1;
                while n > 0 {
                    n -= 1;
                    let (x0, l, x1, p) = stack[n];
                    if bound(&l, &p) >= best.cost() {
                        continue;
                    }
                    if x1 - x0 > MAX_PIECE && n + 2 <= HALVINGS {
                        let xm = 0.5 * (x0 + x1);
                        let m = self.points(ik, xm, previous)[b];
                        if m.inside == ALL_INSIDE {
                            best.offer(q4_cost + m.cost, Candidate { elbow, branch: b, phi: xm, singular: false });
                        }
                        stack[n] = (x0, l, xm, m);
                        stack[n + 1] = (xm, m, x1, p);
                        n += 2;
                    } else if l.slope < 0.0 && p.slope > 0.0 {
                        let phi = self.bracketed_minimum(ik, b, x0, x1, l.slope, p.slope, previous);
                        let there = self.points(ik, phi, previous)[b];
                        if there.inside == ALL_INSIDE {
                            best.offer(q4_cost + there.cost, Candidate { elbow, branch: b, phi, singular: false });
                        }
                    }
                }
            }
        }
        // Singular shoulder or wrist: at a stationary point of m₂₂ where sin θ₂ vanishes.
        for z in [&self.zs, &self.zw] {
            for phi in z.stationary(phi0)[4..].iter().flatten() {
                let (s, c) = phi.sin_cos();
                let (m02, m12) = (z.e02.at(s, c).0, z.e12.at(s, c).0);
                if m02.hypot(m12) < SINGULAR {
                    for b in 0..BRANCHES {
                        let candidate = Candidate { elbow, branch: b, phi: *phi, singular: true };
                        if let Some((cost, _)) = self.finish(ik, &candidate, previous) {
                            best.offer(cost, candidate);
                        }
                    }
                }
            }
        }
    }

    /// The root of branch `b`'s cost slope in (x0, x1), where it goes from `s0 < 0` to `s1 > 0`
    /// (Illinois regula falsi to 1e-13 rad).
    #[allow(clippy::too_many_arguments)]
    fn bracketed_minimum(
        &self,
        ik: &WamIk,
        b: usize,
        mut x0: f64,
        mut x1: f64,
        mut s0: f64,
        mut s1: f64,
        previous: &[f64; 7],
    ) -> f64 {
        let mut side = 0;
        for _ in 0..60 {
            if x1 - x0 < 1e-13 {
                break;
            }
            let mut x = (x0 * s1 - x1 * s0) / (s1 - s0);
            if !(x > x0 && x < x1) {
                x = 0.5 * (x0 + x1);
            }
            let s = self.points(ik, x, previous)[b].slope;
            if !s.is_finite() || s == 0.0 {
                return x;
            }
            if s < 0.0 {
                (x0, s0) = (x, s);
                if side == -1 {
                    s1 *= 0.5;
                }
                side = -1;
            } else {
                (x1, s1) = (x, s);
                if side == 1 {
                    s0 *= 0.5;
                }
                side = 1;
            }
        }
        0.5 * (x0 + x1)
    }

    /// The joint vector of a candidate, from the rotations themselves (θ₃ and θ₇ from the 2 × 2
    /// block of Rz(−θ₁) R, exact also near a singular shoulder or wrist), with its cost; `None`
    /// outside the limits.
    fn finish(&self, ik: &WamIk, cand: &Candidate, previous: &[f64; 7]) -> Option<(f64, [f64; 7])> {
        let rs = self.shoulder.at(cand.phi);
        let rw = self.wrist.at(cand.phi);
        let (fs, fw) = ((cand.branch >> 1) as f64, (cand.branch & 1) as f64);
        let [q1, q2, q3] =
            zyz_of(&rs, fs, cand.singular, [previous[0], previous[2]], [BRANCH_WEIGHTS[0], BRANCH_WEIGHTS[2]]);
        let [q5, q6, q7] =
            zyz_of(&rw, fw, cand.singular, [previous[4], previous[6]], [BRANCH_WEIGHTS[4], BRANCH_WEIGHTS[6]]);
        let raw = [q1, q2, q3, self.q4, q5, q6, q7];
        let mut q = [0.0; 7];
        let mut cost = 0.0;
        for i in 0..7 {
            q[i] = ik.in_limits(i, raw[i])?;
            cost += BRANCH_WEIGHTS[i] * (q[i] - previous[i]).powi(2);
        }
        Some((cost, q))
    }
}

/// A half turn about an axis normal to `v` (maps v to −v; used when v and P_w are antiparallel).
fn half_turn_about_normal(v: &Vector3<f64>) -> Matrix3<f64> {
    let n = if v.x.abs() < 0.9 { v.cross(&Vector3::x()) } else { v.cross(&Vector3::y()) };
    nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(n), PI).into_inner()
}

/// ZYZ angles of `m` on the branch `flip` (0: θ₂ ≥ 0, 1: θ₂ ≤ 0). When `singular` and θ₂ ≈ 0 or
/// π, only θ₁ ± θ₃ is determined: it is split nearest `hint` under `weights`.
fn zyz_of(m: &Matrix3<f64>, flip: f64, singular: bool, hint: [f64; 2], weights: [f64; 2]) -> [f64; 3] {
    let sb = m[(0, 2)].hypot(m[(1, 2)]);
    let sign = 1.0 - 2.0 * flip;
    let t2 = sign * sb.atan2(m[(2, 2)]);
    let t1 = if singular && sb < SINGULAR {
        // θ₂ = 0: Rz(θ₁ + θ₃); θ₂ = π: Rz(θ₁ − θ₃) Ry(π) (its first column is −(cos, sin, 0)(θ₁ − θ₃)).
        let (k, total) =
            if m[(2, 2)] > 0.0 { (1.0, m[(1, 0)].atan2(m[(0, 0)])) } else { (-1.0, (-m[(1, 0)]).atan2(-m[(0, 0)])) };
        let miss = wrap_from(total - hint[0] - k * hint[1], -PI);
        hint[0] + miss * weights[1] / (weights[0] + weights[1])
    } else {
        m[(1, 2)].atan2(m[(0, 2)]) + PI * flip
    };
    // Row 1 of Rz(−θ₁) m is (sin θ₃, cos θ₃, 0) for any θ₂.
    let (s1, c1) = t1.sin_cos();
    let t3 = (c1 * m[(1, 0)] - s1 * m[(0, 0)]).atan2(c1 * m[(1, 1)] - s1 * m[(0, 1)]);
    [t1, t2, t3]
}

/// A solution found by the search: elbow, branch (shoulder × 2 + wrist) and swivel angle.
#[derive(Clone, Copy, Debug)]
struct Candidate {
    elbow: usize,
    branch: usize,
    phi: f64,
    singular: bool,
}

/// The few lowest-cost candidates, lowest first.
#[derive(Default)]
struct Best {
    kept: [Option<(f64, Candidate)>; KEPT],
}

/// Candidates kept in case the best fails the forward-kinematics check.
const KEPT: usize = 3;

impl Best {
    fn cost(&self) -> f64 {
        self.kept[0].map_or(f64::INFINITY, |x| x.0)
    }

    fn offer(&mut self, cost: f64, candidate: Candidate) {
        let mut item = Some((cost, candidate));
        for slot in &mut self.kept {
            if slot.is_none_or(|x| item.is_some_and(|y| y.0 < x.0)) {
                std::mem::swap(slot, &mut item);
            }
        }
    }
}
