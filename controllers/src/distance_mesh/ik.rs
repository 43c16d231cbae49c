//! Prioritised differential IK (docs/methods.md §J.4; seed eq. 9–12 with the §J.4 **[correction]**):
//!
//! ```text
//! θ̇ = θ̇₁ + θ̇₂,   θ̇₁ = J₁⁺ ṙ₁,   N₁ = I − J₁⁺J₁,   θ̇₂ = (J₂N₁)^#_λ (ṙ₂ − J₂ θ̇₁)
//! ```
//! Level 1 holds the equalities (grasp closure) and, by an active set, the inequalities `row·θ̇ ≥ rhs`
//! (joint-limit and clearance velocity dampers) that the current solution violates; the solve is
//! repeated with them as equalities. J₁⁺ is exact (Gram–Schmidt on the rows, [`PrioritisedIk`]'s
//! `level1`), so `J₁θ̇ = ṙ₁` holds whatever the secondary does. The secondary is the
//! weighted-residual (Gauss–Newton) task, given by its normal equations `G = J₂ᵀJ₂`, `h = J₂ᵀṙ₂`:
//! `(J₂N₁)^#_λ (ṙ₂ − J₂θ̇₁) = (N₁GN₁ + λ²I)⁻¹ N₁(h − Gθ̇₁)`, a 14×14 solve whatever the number of
//! edges. Everything is fixed-size or preallocated: [`PrioritisedIk::solve`] does not allocate.

use super::mesh::Row14;
use nalgebra::SMatrix;

pub type Mat14 = SMatrix<f64, 14, 14>;

/// One primary row: `row · θ̇ = rhs` (equality) or `row · θ̇ ≥ rhs` (inequality).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    pub row: Row14,
    pub rhs: f64,
}

/// The secondary task in normal-equation form: `G = J₂ᵀJ₂`, `h = J₂ᵀṙ₂`, `rr = ṙ₂ᵀṙ₂`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Secondary {
    pub g: Mat14,
    pub h: Row14,
    pub rr: f64,
}

impl Secondary {
    pub fn zeros() -> Self {
        Self { g: Mat14::zeros(), h: Row14::zeros(), rr: 0.0 }
    }
    /// `‖ṙ₂ − J₂θ̇‖²`.
    pub fn residual(&self, qd: &Row14) -> f64 {
        (self.rr - 2.0 * qd.dot(&self.h) + qd.dot(&(self.g * qd))).max(0.0)
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkSettings {
    /// Damping of the secondary only (§J.4: λ = 0.01).
    pub lambda: f64,
    /// A primary row whose component outside the span of the rows before it is below this fraction
    /// of its norm is dependent (skipped).
    pub rank_tol: f64,
    /// Active-set rounds (each adds every violated inequality).
    pub max_rounds: usize,
}

impl Default for IkSettings {
    fn default() -> Self {
        Self { lambda: 0.01, rank_tol: 1e-6, max_rounds: 6 }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkResult {
    pub qd: Row14,
    /// `max |row·θ̇ − rhs|` over the equalities and the active inequalities, and the largest violation
    /// of the inactive inequalities (0 when none is violated).
    pub primary_residual: f64,
    /// `‖ṙ₂ − J₂θ̇‖²`.
    pub secondary_residual: f64,
    /// Active inequalities at the end, and the rounds used.
    pub active: usize,
    pub rounds: usize,
}

/// Workspace of the solver: the rows of one step (capacity fixed at construction).
#[derive(Clone, Debug)]
pub struct PrioritisedIk {
    pub settings: IkSettings,
    pub equalities: Vec<Row>,
    pub inequalities: Vec<Row>,
    active: Vec<bool>,
}

impl PrioritisedIk {
    /// Room for `equalities` and `inequalities` rows per step.
    pub fn new(settings: IkSettings, equalities: usize, inequalities: usize) -> Self {
        Self {
            settings,
            equalities: Vec::with_capacity(equalities),
            inequalities: Vec::with_capacity(inequalities),
            active: Vec::with_capacity(inequalities),
        }
    }

    pub fn clear(&mut self) {
        self.equalities.clear();
        self.inequalities.clear();
    }

    /// Pushes a row if there is room (the capacity is the model's maximum, so there always is).
    pub fn push_equality(&mut self, r: Row) {
        if self.equalities.len() < self.equalities.capacity() {
            self.equalities.push(r);
        }
    }
    pub fn push_inequality(&mut self, r: Row) {
        if self.inequalities.len() < self.inequalities.capacity() {
            self.inequalities.push(r);
        }
    }

    /// Level 1 by Gram–Schmidt on its rows (twice, for orthogonality to rounding): an orthonormal
    /// basis `Q` of the rows' span gives `N₁ = I − QQᵀ` and the minimum-norm `θ̇₁ = Q y` with
    /// `row_k·θ̇₁ = rhs_k` for every kept row. A row within `rank_tol` (relative) of the span of the
    /// rows before it is dependent and skipped; equalities come first, so they win over inequalities.
    fn level1(&self) -> (Row14, Mat14) {
        let mut q = [Row14::zeros(); 14];
        let mut y = [0.0f64; 14];
        let mut count = 0;
        let rows = self
            .equalities
            .iter()
            .chain(self.inequalities.iter().zip(&self.active).filter(|(_, &a)| a).map(|(r, _)| r));
        for r in rows {
            if count == 14 {
                break;
            }
            let mut v = r.row;
            let mut c = [0.0f64; 14];
            for _ in 0..2 {
                for k in 0..count {
                    let ck = q[k].dot(&v);
                    c[k] += ck;
                    v -= q[k] * ck;
                }
            }
            let norm = v.norm();
            if !(norm > self.settings.rank_tol * r.row.norm()) {
                continue;
            }
            // row = Σ_k c_k q_k + norm q_new, so row·θ̇₁ = Σ_k c_k y_k + norm y_new.
            let known: f64 = (0..count).map(|k| c[k] * y[k]).sum();
            q[count] = v / norm;
            y[count] = (r.rhs - known) / norm;
            count += 1;
        }
        let mut qd1 = Row14::zeros();
        let mut n1 = Mat14::identity();
        for k in 0..count {
            qd1 += q[k] * y[k];
            n1.ger(-1.0, &q[k], &q[k], 1.0);
        }
        (qd1, n1)
    }

    /// One solve of the hierarchy (module docs).
    pub fn solve(&mut self, sec: &Secondary) -> IkResult {
        self.active.clear();
        self.active.resize(self.inequalities.len(), false);
        let lambda2 = self.settings.lambda * self.settings.lambda;
        let mut qd = Row14::zeros();
        let mut rounds = 0;
        for round in 1..=self.settings.max_rounds.max(1) {
            rounds = round;
            let (qd1, n1) = self.level1();
            let a = n1 * sec.g * n1 + Mat14::identity() * lambda2;
            let rhs = n1 * (sec.h - sec.g * qd1);
            let qd2 = match a.cholesky() {
                Some(c) => c.solve(&rhs),
                None => Row14::zeros(),
            };
            qd = qd1 + n1 * qd2;
            let mut added = false;
            for (r, act) in self.inequalities.iter().zip(self.active.iter_mut()) {
                if !*act && r.row.dot(&qd) < r.rhs - 1e-10 * (1.0 + r.rhs.abs()) {
                    *act = true;
                    added = true;
                }
            }
            if !added {
                break;
            }
        }
        let mut residual = 0.0f64;
        for r in &self.equalities {
            residual = residual.max((r.row.dot(&qd) - r.rhs).abs());
        }
        for (r, &act) in self.inequalities.iter().zip(&self.active) {
            let e = r.row.dot(&qd) - r.rhs;
            residual = residual.max(if act { e.abs() } else { (-e).max(0.0) });
        }
        IkResult {
            qd,
            primary_residual: residual,
            secondary_residual: sec.residual(&qd),
            active: self.active.iter().filter(|&&a| a).count(),
            rounds,
        }
    }
}
