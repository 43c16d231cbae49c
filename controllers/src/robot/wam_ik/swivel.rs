//! The swivel-angle search of [`super::WamIk`]: the joint angles as closed-form functions of the
//! swivel angle, the cuts of the circle where joints meet limits or are stationary, and the
//! minimisation of the weighted distance over the in-limit pieces (docs/methods.md §I.2).

use super::*;

/// `a sin φ + b cos φ + c` (docs/methods.md §I.2, step 4).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Trig {
    pub(super) a: f64,
    pub(super) b: f64,
    pub(super) c: f64,
}

impl Trig {
    pub(super) fn at(&self, s: f64, c: f64) -> (f64, f64) {
        (self.a * s + self.b * c + self.c, self.a * c - self.b * s)
    }

    /// The roots of `a sin φ + b cos φ + c = 0` in [φ₀, φ₀ + 2π) (none for a constant).
    pub(super) fn roots(&self, phi0: f64) -> [Option<f64>; 2] {
        self.roots_sin_cos(phi0).map(|r| r.map(|x| x.0))
    }

    /// [`Trig::roots`] with each root's sine and cosine: φ = ψ ± δ with (sin ψ, cos ψ) = (a, b)/r and
    /// cos δ = −c/r, so no further trigonometric call is needed.
    pub(super) fn roots_sin_cos(&self, phi0: f64) -> [Option<(f64, f64, f64)>; 2] {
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
pub(super) fn wrap_from(x: f64, phi0: f64) -> f64 {
    let t = x - phi0;
    phi0 + t - TAU * (t / TAU).floor()
}

/// Matrix coefficients of `A sin φ + B cos φ + C`.
pub(super) struct TrigMatrix {
    pub(super) a: Matrix3<f64>,
    pub(super) b: Matrix3<f64>,
    pub(super) c: Matrix3<f64>,
}

impl TrigMatrix {
    pub(super) fn entry(&self, i: usize, j: usize) -> Trig {
        Trig { a: self.a[(i, j)], b: self.b[(i, j)], c: self.c[(i, j)] }
    }
    pub(super) fn at(&self, phi: f64) -> Matrix3<f64> {
        let (s, c) = phi.sin_cos();
        self.a * s + self.b * c + self.c
    }
}

/// One ZYZ factor `Rz(θ₁) Ry(θ₂) Rz(θ₃)` of a matrix affine in (sin φ, cos φ): its entries
/// (0,2), (1,2), (2,2), (2,0), (2,1) as functions of φ.
pub(super) struct Zyz {
    pub(super) e02: Trig,
    pub(super) e12: Trig,
    pub(super) e22: Trig,
    pub(super) e20: Trig,
    pub(super) e21: Trig,
}

impl Zyz {
    pub(super) fn of(m: &TrigMatrix) -> Self {
        Zyz { e02: m.entry(0, 2), e12: m.entry(1, 2), e22: m.entry(2, 2), e20: m.entry(2, 0), e21: m.entry(2, 1) }
    }

    /// The first branch's angles and their derivatives in φ: θ₁ = atan2(m₁₂, m₀₂), θ₂ =
    /// atan2(√(m₀₂² + m₁₂²), m₂₂), θ₃ = atan2(m₂₁, −m₂₀) (the second branch: θ₁ + π, −θ₂, θ₃ + π).
    pub(super) fn angles(&self, s: f64, c: f64) -> ([f64; 3], [f64; 3]) {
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
    pub(super) fn slope(&self, k: usize, s: f64, c: f64) -> f64 {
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
    pub(super) fn stationary(&self, phi0: f64) -> [Option<f64>; 6] {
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
    pub(super) fn limit_roots(&self, k: usize, branch: usize, limit: f64, phi0: f64) -> [Option<(f64, f64, f64)>; 2] {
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
    pub(super) fn scaled(&self, k: f64) -> Trig {
        Trig { a: k * self.a, b: k * self.b, c: k * self.c }
    }
}

/// A cut of the swivel circle.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Cut {
    pub(super) phi: f64,
    /// After this cut, joint `joint` of branch `branch` is inside (`Some(true)`) or outside
    /// (`Some(false)`) its limits; `None` for a cut that only splits a piece.
    pub(super) event: Option<(u8, u8, bool)>,
}

/// The swivel family of one elbow branch (docs/methods.md §I.2, step 3).
pub(super) struct Swivel {
    pub(super) q4: f64,
    pub(super) shoulder: TrigMatrix,
    pub(super) wrist: TrigMatrix,
    pub(super) zs: Zyz,
    pub(super) zw: Zyz,
    /// The previous configuration's swivel angle.
    pub(super) phi_prev: f64,
}

/// The in-limit value, cost and its derivative of one branch at one swivel angle.
#[derive(Clone, Copy, Debug)]
pub(super) struct Point {
    /// Bit i: joint i (of the six swivel-dependent joints, q₄ excluded) inside its limits.
    pub(super) inside: u8,
    pub(super) cost: f64,
    pub(super) slope: f64,
    /// In-limit joint value minus its previous value (the six swivel-dependent joints).
    pub(super) error: [f64; 6],
}

impl Point {
    const NONE: Point = Point { inside: 0, cost: 0.0, slope: 0.0, error: [0.0; 6] };
}

/// Bits of the six swivel-dependent joints.
pub(super) const ALL_INSIDE: u8 = 0b11_1111;
/// Index among the six swivel-dependent joints → joint index.
pub(super) const JOINT: [usize; 6] = [0, 1, 2, 4, 5, 6];

impl Swivel {
    pub(super) fn new(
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
    pub(super) fn points(&self, ik: &WamIk, phi: f64, previous: &[f64; 7]) -> [Point; BRANCHES] {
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
    pub(super) fn cuts<'a>(
        &self,
        ik: &WamIk,
        phi0: f64,
        previous: &[f64; 7],
        out: &'a mut [Cut; MAX_CUTS],
    ) -> &'a [Cut] {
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
    pub(super) fn search(&self, ik: &WamIk, elbow: usize, previous: &[f64; 7], best: &mut Best) {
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
    pub(super) fn bracketed_minimum(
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
    pub(super) fn finish(&self, ik: &WamIk, cand: &Candidate, previous: &[f64; 7]) -> Option<(f64, [f64; 7])> {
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
pub(super) fn half_turn_about_normal(v: &Vector3<f64>) -> Matrix3<f64> {
    let n = if v.x.abs() < 0.9 { v.cross(&Vector3::x()) } else { v.cross(&Vector3::y()) };
    nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(n), PI).into_inner()
}

/// ZYZ angles of `m` on the branch `flip` (0: θ₂ ≥ 0, 1: θ₂ ≤ 0). When `singular` and θ₂ ≈ 0 or
/// π, only θ₁ ± θ₃ is determined: it is split nearest `hint` under `weights`.
pub(super) fn zyz_of(m: &Matrix3<f64>, flip: f64, singular: bool, hint: [f64; 2], weights: [f64; 2]) -> [f64; 3] {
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
pub(super) struct Candidate {
    pub(super) elbow: usize,
    pub(super) branch: usize,
    pub(super) phi: f64,
    pub(super) singular: bool,
}

/// The few lowest-cost candidates, lowest first.
#[derive(Default)]
pub(super) struct Best {
    pub(super) kept: [Option<(f64, Candidate)>; KEPT],
}

/// Candidates kept in case the best fails the forward-kinematics check.
pub(super) const KEPT: usize = 3;

impl Best {
    pub(super) fn cost(&self) -> f64 {
        self.kept[0].map_or(f64::INFINITY, |x| x.0)
    }

    pub(super) fn offer(&mut self, cost: f64, candidate: Candidate) {
        let mut item = Some((cost, candidate));
        for slot in &mut self.kept {
            if slot.is_none_or(|x| item.is_some_and(|y| y.0 < x.0)) {
                std::mem::swap(slot, &mut item);
            }
        }
    }
}
