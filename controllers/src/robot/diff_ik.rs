//! Differential inverse kinematics with joint position and velocity limits (docs/methods.md §F.2:
//! the admittance controller's command pose (y_r, z_r) and twist become the joint command
//! q_r, q̇_r by differential IK "with joint position and velocity limits (a QP …), or damped least
//! squares where no limit is active, plus a null-space posture task for the redundant DOF").
//!
//! Conventions (docs/methods.md header): the twist is the tool frame's **world-frame** twist, rows
//! (linear velocity of the tool origin; angular velocity ω), matching `Arm::tool_jacobian`.
//!
//! # The QP (`DiffIk::step`)
//! With `S` the row selection (`axes`), `W = diag(task_weights)`, `A = W S J(q)` (unselected rows
//! are zero rows — equivalent to removing them, and keeps every size fixed) and `b = W S v`:
//! ```text
//! minimise   ‖A q̇ − b‖² + λ_p (q̇ − q̇_p)ᵀ N_δ (q̇ − q̇_p) + ε ‖q̇‖²,   q̇_p = k_p (q_rest − q)
//! subject to lo ≤ q̇ ≤ hi,   lo = clamp((lower + margin − q)/dt, −v_max, v_max),
//!                            hi = clamp((upper − margin − q)/dt, −v_max, v_max)
//! ```
//! * The box is exactly the issue's `max(−v_max, (lower+m−q)/dt) ≤ q̇ ≤ min(v_max, (upper−m−q)/dt)`
//!   whenever q is inside the margin band, so `q + q̇ dt` never leaves `[lower+m, upper−m]`. The
//!   clamp only matters when q starts outside the band (e.g. an initial state in the margin): the
//!   box is then never empty and the joint returns toward the band at ≤ v_max.
//! * Posture **[choice]**: a *weighted* (not strict-priority) formulation whose posture term is
//!   confined to the task null space by the damped projector
//!   `N_δ = δ² (AᵀA + δ² I)⁻¹ = I − Aᵀ(AAᵀ + δ²I)⁻¹A` (eigenvalue 1 on null(A), δ²/(σ²+δ²) on a
//!   row-space direction of singular value σ). Without active bounds the task term and the posture
//!   term then act on (almost) orthogonal subspaces, so the posture does not perturb the tracked
//!   rows — the perturbation is ≈ λ_p δ²/(w² σ³)·‖q̇_p‖, ~1e-10 for the defaults — while it moves
//!   the null space with full gain k_p. Why not strict priority: a lexicographic QP needs the
//!   equality `A q̇ = A q̇₁*` in its second stage, which makes it a general QP; keeping box
//!   constraints only is what makes the exact allocation-free solver below possible. Cost of the
//!   choice: when a bound is active the restricted posture term is no longer orthogonal to the task,
//!   so λ_p is kept small relative to w²σ² (defaults: λ_p = 1e-3, w = 1), which bounds that leak.
//! * ε (tiny) makes the Hessian positive definite even with λ_p = 0 and at singular poses, so the
//!   minimiser is unique; together with the velocity box it bounds q̇ near singularities.
//! * When the twist is not achievable within the box, the QP returns the best feasible q̇ in the
//!   weighted least-squares sense; the box always holds (the solver only ever moves inside it).
//!
//! # Solver
//! clarabel (the interior-point solver named by §F.2) allocates on every re-solve, even through its
//! data-update API (`update_P`/`update_q`/`update_b` on a solver built once, presolve off: the
//! updates allocate nothing, each `solve()` allocates; counted by the test
//! `clarabel_resolve_allocates_and_step_does_not`), so it cannot run inside fmi2DoStep. `step`
//! therefore uses [`solve_box_qp`], an exact primal active-set method for strictly convex
//! box-constrained QPs (fixed sizes, no allocation); clarabel is kept as the reference
//! ([`ClarabelBoxQp`], [`DiffIk::step_clarabel`]) for tests and offline use.
//!
//! # DLS (`DiffIk::step_dls`)
//! `q̇ = (AᵀA + λ² I)⁻¹ (Aᵀ b + λ² q̇_p)`, which equals `J_λ⁺ v + (I − J_λ⁺ J) q̇_p` (damped
//! pseudo-inverse plus the null-space posture term), with the variable damping of
//! Nakamura/Maciejewski `λ² = λ₀² + λ_max² (1 − (σ_min/σ_s)²)` for σ_min < σ_s (else λ₀²): exact
//! tracking away from singularities, ‖q̇‖ ≤ ‖b‖/(2λ) + ‖q̇_p‖ near them. No limits on this path.

use super::arm::Arm;
use nalgebra::{Cholesky, SMatrix, SVector, SymmetricEigen, Vector6};

/// Why the differential IK refused its settings or a step produced no joint velocity.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DiffIkError {
    /// An input (`what`: "q", "twist") holds NaN or ±Inf.
    #[error("differential IK: `{what}` is not finite")]
    NonFinite { what: &'static str },
    /// The QP Hessian is not positive definite (only with ε = λ_p = 0, or non-finite data).
    #[error("differential IK: QP Hessian not positive definite")]
    NotPositiveDefinite,
    /// The active-set solver hit its iteration cap (not observed; finite termination is guaranteed
    /// for strictly convex box QPs up to round-off).
    #[error("differential IK: active-set QP did not converge")]
    NotConverged,
    /// clarabel (reference path only) did not report `Solved`.
    #[error("differential IK: clarabel returned {status}")]
    Clarabel { status: &'static str },
    /// A setting of [`DiffIkSettings`] is outside its domain (`rule` says which).
    #[error("diff IK: {rule}")]
    Settings { rule: &'static str },
    /// Joint `joint` (1-based) cannot be served with these settings (`rule` says why).
    #[error("diff IK: joint {joint} {rule}")]
    Joint { joint: usize, rule: &'static str },
}

/// Settings of [`DiffIk`]; `DiffIkSettings::new(dt, rest)` gives the documented defaults.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiffIkSettings<const N: usize> {
    /// Time step [s] of the integration `q_next = q + q̇ dt`, used by the position bounds.
    pub dt: f64,
    /// Velocity limit [rad/s] of joints whose description has none (the WAM's). Default 1.5 rad/s.
    pub default_velocity_limit: f64,
    /// Distance [rad] kept from each position limit. Default 1e-3 rad.
    pub position_margin: f64,
    /// Diagonal task weights `W` (linear rows per m/s, angular rows per rad/s). Default all 1.
    pub task_weights: [f64; 6],
    /// λ_p: weight of the null-space posture term. Default 1e-3 (see the module notes).
    pub posture_weight: f64,
    /// k_p [1/s]: the posture velocity is `k_p (q_rest − q)`. Default 1 /s.
    pub posture_gain: f64,
    /// Rest posture q_rest.
    pub rest: [f64; N],
    /// δ of the damped null-space projector `N_δ`. Default 1e-4.
    pub null_space_damping: f64,
    /// ε: Tikhonov regularisation of the QP Hessian. Default 1e-9.
    pub regularization: f64,
    /// λ_max of the DLS path's variable damping. Default 0.05.
    pub dls_damping: f64,
    /// λ₀: damping floor of the DLS path (makes `AᵀA + λ²I` invertible for m < N). Default 1e-6.
    pub dls_damping_floor: f64,
    /// σ_s: smallest singular value of `A` below which the DLS damping grows. Default 0.05.
    pub dls_singular_threshold: f64,
}

impl<const N: usize> DiffIkSettings<N> {
    pub fn new(dt: f64, rest: [f64; N]) -> Self {
        DiffIkSettings {
            dt,
            default_velocity_limit: 1.5,
            position_margin: 1e-3,
            task_weights: [1.0; 6],
            posture_weight: 1e-3,
            posture_gain: 1.0,
            rest,
            null_space_damping: 1e-4,
            regularization: 1e-9,
            dls_damping: 0.05,
            dls_damping_floor: 1e-6,
            dls_singular_threshold: 0.05,
        }
    }
}

/// Which bound of a box QP a variable sits at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    Free,
    Lower,
    Upper,
}

/// Differential IK for one arm: built once, then `step` per control period (no allocation).
#[derive(Clone, Debug)]
pub struct DiffIk<const N: usize> {
    arm: Arm<N>,
    settings: DiffIkSettings<N>,
    v_max: [f64; N],
    lower: [f64; N],
    upper: [f64; N],
    active: [Bound; N],
    iterations: usize,
}

type Mat<const N: usize> = SMatrix<f64, N, N>;
type Vect<const N: usize> = SVector<f64, N>;

/// The QP of one step in the form `min ½ xᵀ H x + gᵀ x, lo ≤ x ≤ hi`.
#[derive(Clone, Copy, Debug)]
pub struct BoxQp<const N: usize> {
    pub h: Mat<N>,
    pub g: Vect<N>,
    pub lo: [f64; N],
    pub hi: [f64; N],
}

fn check_finite(x: &[f64], what: &'static str) -> Result<(), DiffIkError> {
    if x.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(DiffIkError::NonFinite { what })
    }
}

impl<const N: usize> DiffIk<N> {
    /// Velocity limits come from the description where present, else `default_velocity_limit`.
    pub fn new(arm: &Arm<N>, settings: DiffIkSettings<N>) -> Result<Self, DiffIkError> {
        let s = &settings;
        let pos = |x: f64| x > 0.0 && x.is_finite();
        if !pos(s.dt) || !pos(s.default_velocity_limit) {
            return Err(DiffIkError::Settings { rule: "dt and default_velocity_limit must be positive and finite" });
        }
        let nonneg = [
            s.position_margin,
            s.posture_weight,
            s.posture_gain,
            s.null_space_damping,
            s.regularization,
            s.dls_damping,
            s.dls_damping_floor,
            s.dls_singular_threshold,
        ];
        if nonneg.iter().chain(&s.task_weights).any(|&x| !(x >= 0.0 && x.is_finite())) {
            return Err(DiffIkError::Settings {
                rule: "weights, gains, dampings and the margin must be ≥ 0 and finite",
            });
        }
        if !(s.regularization > 0.0 || s.posture_weight > 0.0 && s.null_space_damping > 0.0) {
            return Err(DiffIkError::Settings {
                rule: "need regularization > 0 (or a posture term) for a unique solution",
            });
        }
        if !(s.dls_damping_floor > 0.0) {
            return Err(DiffIkError::Settings { rule: "dls_damping_floor must be > 0" });
        }
        check_finite(&s.rest, "rest")?;
        let mut v_max = [0.0; N];
        for (i, l) in arm.links.iter().enumerate() {
            if !(2.0 * s.position_margin < l.upper - l.lower) {
                return Err(DiffIkError::Joint { joint: i + 1, rule: "range is not wider than twice the margin" });
            }
            v_max[i] = l.velocity_limit.unwrap_or(s.default_velocity_limit);
            if !pos(v_max[i]) {
                return Err(DiffIkError::Joint { joint: i + 1, rule: "velocity limit must be positive" });
            }
        }
        Ok(DiffIk {
            arm: arm.clone(),
            settings,
            v_max,
            lower: std::array::from_fn(|i| arm.links[i].lower),
            upper: std::array::from_fn(|i| arm.links[i].upper),
            active: [Bound::Free; N],
            iterations: 0,
        })
    }

    pub fn settings(&self) -> &DiffIkSettings<N> {
        &self.settings
    }
    pub fn arm(&self) -> &Arm<N> {
        &self.arm
    }
    /// Per-joint velocity limits in use [rad/s].
    pub fn velocity_limits(&self) -> &[f64; N] {
        &self.v_max
    }
    /// Which velocity bounds were active in the last `step` (`Free` everywhere = task unconstrained).
    pub fn last_active(&self) -> &[Bound; N] {
        &self.active
    }
    /// Active-set iterations of the last `step`.
    pub fn last_iterations(&self) -> usize {
        self.iterations
    }

    /// `q + q̇ dt` (explicit Euler: the box of `step` is built for exactly this update).
    pub fn integrate(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        std::array::from_fn(|i| q[i] + qd[i] * self.settings.dt)
    }

    /// Velocity box at q (see the module notes); `lo ≤ hi` always.
    pub fn bounds(&self, q: &[f64; N]) -> ([f64; N], [f64; N]) {
        let (m, dt) = (self.settings.position_margin, self.settings.dt);
        let lo = std::array::from_fn(|i| ((self.lower[i] + m - q[i]) / dt).clamp(-self.v_max[i], self.v_max[i]));
        let hi = std::array::from_fn(|i| ((self.upper[i] - m - q[i]) / dt).clamp(-self.v_max[i], self.v_max[i]));
        (lo, hi)
    }

    /// `A = W S J`, `b = W S v` (unselected rows zero).
    fn task(&self, q: &[f64; N], twist: &Vector6<f64>, axes: [bool; 6]) -> (SMatrix<f64, 6, N>, Vector6<f64>) {
        let mut a = self.arm.tool_jacobian(q);
        let mut b = *twist;
        for r in 0..6 {
            let w = if axes[r] { self.settings.task_weights[r] } else { 0.0 };
            a.row_mut(r).scale_mut(w);
            b[r] *= w;
        }
        (a, b)
    }

    fn posture_velocity(&self, q: &[f64; N]) -> Vect<N> {
        Vect::<N>::from_fn(|i, _| self.settings.posture_gain * (self.settings.rest[i] - q[i]))
    }

    /// The QP that `step` solves at (q, twist, axes) — exposed for the clarabel reference and tests.
    pub fn qp(&self, q: &[f64; N], twist: &Vector6<f64>, axes: [bool; 6]) -> Result<BoxQp<N>, DiffIkError> {
        check_finite(q, "q")?;
        check_finite(twist.as_slice(), "twist")?;
        let s = &self.settings;
        let (a, b) = self.task(q, twist, axes);
        let ata = a.transpose() * a;
        let mut h = ata + Mat::<N>::identity() * s.regularization;
        let mut g = -(a.transpose() * b);
        if s.posture_weight > 0.0 && s.null_space_damping > 0.0 {
            // N_δ = δ² (AᵀA + δ²I)⁻¹: the damped null-space projector of the task (module notes).
            let d2 = s.null_space_damping * s.null_space_damping;
            let chol = Cholesky::new(ata + Mat::<N>::identity() * d2).ok_or(DiffIkError::NotPositiveDefinite)?;
            let mut proj = chol.inverse() * d2;
            proj = (proj + proj.transpose()) * 0.5; // exact symmetry for the Cholesky of H
            h += proj * s.posture_weight;
            g -= proj * self.posture_velocity(q) * s.posture_weight;
        }
        let (lo, hi) = self.bounds(q);
        Ok(BoxQp { h, g, lo, hi })
    }

    /// Joint velocities of the limit-aware QP (module notes). Allocation-free.
    pub fn step(&mut self, q: &[f64; N], twist: &Vector6<f64>, axes: [bool; 6]) -> Result<[f64; N], DiffIkError> {
        let qp = self.qp(q, twist, axes)?;
        let sol = solve_box_qp(&qp.h, &qp.g, &qp.lo, &qp.hi)?;
        self.active = sol.active;
        self.iterations = sol.iterations;
        Ok(sol.x.into())
    }

    /// The same QP solved by clarabel from scratch, polished on clarabel's active set (reference
    /// path: allocates; not for fmi2DoStep).
    pub fn step_clarabel(&self, q: &[f64; N], twist: &Vector6<f64>, axes: [bool; 6]) -> Result<[f64; N], DiffIkError> {
        let qp = self.qp(q, twist, axes)?;
        ClarabelBoxQp::new(&qp)?.solve_polished(&qp)
    }

    /// Damped least squares without limits (module notes), with the null-space posture term when
    /// `posture` is true. Allocation-free.
    pub fn step_dls(
        &self,
        q: &[f64; N],
        twist: &Vector6<f64>,
        axes: [bool; 6],
        posture: bool,
    ) -> Result<[f64; N], DiffIkError> {
        check_finite(q, "q")?;
        check_finite(twist.as_slice(), "twist")?;
        let s = &self.settings;
        let (a, b) = self.task(q, twist, axes);
        // σ_min of the selected rows: unselected (zero) rows/columns of AAᵀ are replaced by
        // 4σ_s² on the diagonal, an eigenvalue that never triggers damping.
        let mut aat = a * a.transpose();
        let sigma_s2 = s.dls_singular_threshold * s.dls_singular_threshold;
        for r in 0..6 {
            if !axes[r] || s.task_weights[r] == 0.0 {
                aat.row_mut(r).fill(0.0);
                aat.column_mut(r).fill(0.0);
                aat[(r, r)] = 4.0 * sigma_s2;
            }
        }
        let sigma_min2 = SymmetricEigen::new(aat).eigenvalues.min().max(0.0);
        let mut lambda2 = s.dls_damping_floor * s.dls_damping_floor;
        if sigma_min2 < sigma_s2 {
            lambda2 += s.dls_damping * s.dls_damping * (1.0 - sigma_min2 / sigma_s2);
        }
        let m = a.transpose() * a + Mat::<N>::identity() * lambda2;
        let chol = Cholesky::new(m).ok_or(DiffIkError::NotPositiveDefinite)?;
        let mut rhs = a.transpose() * b;
        if posture {
            rhs += self.posture_velocity(q) * lambda2;
        }
        let qd = chol.solve(&rhs);
        check_finite(qd.as_slice(), "result")?;
        Ok(qd.into())
    }
}

/// Result of [`solve_box_qp`].
#[derive(Clone, Copy, Debug)]
pub struct BoxQpSolution<const N: usize> {
    pub x: Vect<N>,
    pub active: [Bound; N],
    pub iterations: usize,
}

/// Exact solution of `min ½ xᵀHx + gᵀx s.t. lo ≤ x ≤ hi` for symmetric positive definite H
/// (primal active-set method, Nocedal & Wright Alg. 16.3, specialised to bounds). Fixed sizes and
/// no allocation.
///
/// Every iterate stays inside the box (the start is the clamped unconstrained minimiser, and steps
/// are cut at the first bound they reach), so even the error paths never see an infeasible x. For
/// strictly convex H the objective decreases strictly between distinct working sets, so the method
/// terminates; the final x solves the KKT system of its active set to round-off. Requires lo ≤ hi
/// (lo = hi fixes a variable).
pub fn solve_box_qp<const N: usize>(
    h: &Mat<N>,
    g: &Vect<N>,
    lo: &[f64; N],
    hi: &[f64; N],
) -> Result<BoxQpSolution<N>, DiffIkError> {
    let fixed = |i: usize| lo[i] >= hi[i];
    // Start: the unconstrained minimiser, clamped.
    let chol = Cholesky::new(*h).ok_or(DiffIkError::NotPositiveDefinite)?;
    let mut x = chol.solve(&(-g));
    if !x.iter().all(|v| v.is_finite()) {
        return Err(DiffIkError::NotPositiveDefinite);
    }
    let mut state = [Bound::Free; N];
    for i in 0..N {
        if fixed(i) || x[i] <= lo[i] {
            x[i] = lo[i];
            state[i] = Bound::Lower;
        } else if x[i] >= hi[i] {
            x[i] = hi[i];
            state[i] = Bound::Upper;
        }
    }
    if state.iter().all(|s| *s == Bound::Free) {
        return Ok(BoxQpSolution { x, active: state, iterations: 0 });
    }
    // Scale of the gradient for the multiplier test: releasing a bound whose multiplier is round-off
    // would only re-add it after a zero step.
    let scale = 1.0 + g.amax() + h.amax() * x.amax();
    let tol = 1e-13 * scale;
    let max_iter = 4 * N + 20;
    for it in 1..=max_iter {
        let y = solve_on_working_set(h, g, &x, &state).ok_or(DiffIkError::NotPositiveDefinite)?;
        // Ratio test: the longest step toward y that stays in the box.
        let mut alpha = 1.0;
        let mut blocking = None;
        for i in 0..N {
            if state[i] != Bound::Free {
                continue;
            }
            let d = y[i] - x[i];
            if y[i] < lo[i] && d < 0.0 {
                let t = (lo[i] - x[i]) / d;
                if t < alpha {
                    alpha = t;
                    blocking = Some((i, Bound::Lower));
                }
            } else if y[i] > hi[i] && d > 0.0 {
                let t = (hi[i] - x[i]) / d;
                if t < alpha {
                    alpha = t;
                    blocking = Some((i, Bound::Upper));
                }
            }
        }
        let alpha = alpha.max(0.0);
        for i in 0..N {
            if state[i] == Bound::Free {
                x[i] = (x[i] + alpha * (y[i] - x[i])).clamp(lo[i], hi[i]);
            }
        }
        if let Some((i, b)) = blocking {
            x[i] = if b == Bound::Lower { lo[i] } else { hi[i] };
            state[i] = b;
            continue;
        }
        // x minimises on its working set: check the multipliers (gradient signs at the bounds).
        let grad = h * x + g;
        let mut worst = None;
        let mut worst_mu = -tol;
        for i in 0..N {
            let mu = match state[i] {
                _ if fixed(i) => continue,
                Bound::Free => continue,
                Bound::Lower => grad[i],  // ∂f/∂xᵢ ≥ 0 at a lower bound
                Bound::Upper => -grad[i], // ∂f/∂xᵢ ≤ 0 at an upper bound
            };
            if mu < worst_mu {
                worst_mu = mu;
                worst = Some(i);
            }
        }
        match worst {
            None => return Ok(BoxQpSolution { x, active: state, iterations: it }),
            Some(i) => state[i] = Bound::Free,
        }
    }
    Err(DiffIkError::NotConverged)
}

/// Equality-constrained minimiser y on the free set: `H_FF y_F = −g_F − H_FW x_W`, `y_W = x_W`,
/// solved as an N×N Cholesky with the fixed rows/columns replaced by the identity (no allocation).
fn solve_on_working_set<const N: usize>(h: &Mat<N>, g: &Vect<N>, x: &Vect<N>, state: &[Bound; N]) -> Option<Vect<N>> {
    let mut hr = *h;
    let mut rhs = -g;
    for j in 0..N {
        if state[j] != Bound::Free {
            for i in 0..N {
                rhs[i] -= h[(i, j)] * x[j];
            }
        }
    }
    for j in 0..N {
        if state[j] != Bound::Free {
            hr.row_mut(j).fill(0.0);
            hr.column_mut(j).fill(0.0);
            hr[(j, j)] = 1.0;
            rhs[j] = x[j];
        }
    }
    let y = Cholesky::new(hr)?.solve(&rhs);
    y.iter().all(|v| v.is_finite()).then_some(y)
}

/// clarabel reference for a [`BoxQp`]: `P = H` (dense upper triangle), `q = g`,
/// `A = [I; −I]`, `b = [hi; −lo]` in the nonnegative cone. Built once; [`ClarabelBoxQp::update`]
/// uses clarabel's data-update API (presolve off, structural zeros kept, so updates are allowed).
pub struct ClarabelBoxQp<const N: usize> {
    solver: clarabel::solver::DefaultSolver<f64>,
    p_vals: Vec<f64>,
    q_vals: Vec<f64>,
    b_vals: Vec<f64>,
}

impl<const N: usize> ClarabelBoxQp<N> {
    fn settings() -> clarabel::solver::DefaultSettings<f64> {
        clarabel::solver::DefaultSettings {
            verbose: false,
            presolve_enable: false,
            input_sparse_dropzeros: false,
            tol_gap_abs: 1e-13,
            tol_gap_rel: 1e-13,
            tol_feas: 1e-13,
            tol_ktratio: 1e-10,
            max_iter: 200,
            // the default 1e-8 static KKT regularisation limited the raw accuracy to ~2e-7
            static_regularization_constant: 1e-12,
            ..Default::default()
        }
    }

    fn fill(&mut self, qp: &BoxQp<N>) {
        let mut k = 0;
        for j in 0..N {
            for i in 0..=j {
                self.p_vals[k] = qp.h[(i, j)];
                k += 1;
            }
        }
        for i in 0..N {
            self.q_vals[i] = qp.g[i];
            self.b_vals[i] = qp.hi[i];
            self.b_vals[N + i] = -qp.lo[i];
        }
    }

    pub fn new(qp: &BoxQp<N>) -> Result<Self, DiffIkError> {
        use clarabel::algebra::CscMatrix;
        use clarabel::solver::{DefaultSolver, SupportedConeT};
        let mut p_vals = Vec::with_capacity(N * (N + 1) / 2);
        for j in 0..N {
            for i in 0..=j {
                p_vals.push(qp.h[(i, j)]);
            }
        }
        let q_vals: Vec<f64> = qp.g.iter().copied().collect();
        let b_vals: Vec<f64> = qp.hi.iter().copied().chain(qp.lo.iter().map(|v| -v)).collect();
        // Dense upper triangle, column by column (structural zeros kept for the updates).
        let colptr: Vec<usize> = (0..=N).map(|j| j * (j + 1) / 2).collect();
        let rowval: Vec<usize> = (0..N).flat_map(|j| 0..=j).collect();
        let p = CscMatrix::new(N, N, colptr, rowval, p_vals.clone());
        let a = CscMatrix::new(
            2 * N,
            N,
            (0..=N).map(|j| 2 * j).collect(),
            (0..N).flat_map(|j| [j, N + j]).collect(),
            (0..N).flat_map(|_| [1.0, -1.0]).collect(),
        );
        let cones = [SupportedConeT::NonnegativeConeT(2 * N)];
        let solver = DefaultSolver::new(&p, &q_vals, &a, &b_vals, &cones, Self::settings())
            .map_err(|_| DiffIkError::Clarabel { status: "a setup error" })?;
        Ok(ClarabelBoxQp { solver, p_vals, q_vals, b_vals })
    }

    /// Overwrite H, g and the box in place (clarabel's data-update API).
    pub fn update(&mut self, qp: &BoxQp<N>) -> Result<(), DiffIkError> {
        self.fill(qp);
        let err = |_| DiffIkError::Clarabel { status: "a data-update error" };
        self.solver.update_P(&self.p_vals).map_err(err)?;
        self.solver.update_q(&self.q_vals).map_err(err)?;
        self.solver.update_b(&self.b_vals).map_err(err)?;
        Ok(())
    }

    /// The raw interior-point solution.
    pub fn solve(&mut self) -> Result<[f64; N], DiffIkError> {
        use clarabel::solver::{IPSolver, SolverStatus};
        self.solver.solve();
        match self.solver.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {}
            _ => return Err(DiffIkError::Clarabel { status: "a status other than Solved" }),
        }
        Ok(std::array::from_fn(|i| self.solver.solution.x[i]))
    }

    /// `solve`, then a polishing step (as in OSQP): the active set is read off clarabel's
    /// complementary pairs (a bound is active where its dual z exceeds its slack s), and the
    /// equality-constrained QP on that set is solved exactly. An interior-point point is only
    /// accurate to ~√(barrier) on weakly active bounds (measured: ≤ 4e-8 here); the polished point
    /// is exact to round-off when clarabel identified the active set. It is returned only if it is
    /// feasible and its multipliers have the right signs, else the raw IPM point is returned.
    pub fn solve_polished(&mut self, qp: &BoxQp<N>) -> Result<[f64; N], DiffIkError> {
        let raw = self.solve()?;
        let sol = &self.solver.solution;
        let mut state = [Bound::Free; N];
        let mut x = Vect::<N>::from(raw);
        for i in 0..N {
            if qp.lo[i] >= qp.hi[i] || sol.z[N + i] > sol.s[N + i] {
                state[i] = Bound::Lower;
                x[i] = qp.lo[i];
            } else if sol.z[i] > sol.s[i] {
                state[i] = Bound::Upper;
                x[i] = qp.hi[i];
            }
        }
        let y = match solve_on_working_set(&qp.h, &qp.g, &x, &state) {
            Some(y) => y,
            None => return Ok(raw),
        };
        let grad = qp.h * y + qp.g;
        let tol = 1e-9 * (1.0 + qp.g.amax());
        let ok = (0..N).all(|i| match state[i] {
            Bound::Free => y[i] >= qp.lo[i] && y[i] <= qp.hi[i],
            _ if qp.lo[i] >= qp.hi[i] => true,
            Bound::Lower => grad[i] >= -tol,
            Bound::Upper => grad[i] <= tol,
        });
        Ok(if ok { y.into() } else { raw })
    }
}

#[cfg(test)]
mod tests;
