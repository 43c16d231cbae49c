//! Prioritised differential IK (docs/methods.md §J.4; seed eq. 9–12 with the §J.4 **[correction]**):
//!
//! ```text
//! θ̇ = θ̇₁ + θ̇₂,   θ̇₁ = J₁⁺ ṙ₁,   N₁ = I − J₁⁺J₁,   θ̇₂ = (J₂N₁)^#_λ (ṙ₂ − J₂ θ̇₁)
//! ```
//! Level 1 holds the equalities (grasp closure) and, by an active set, the inequalities `row·θ̇ ≥ rhs`
//! (joint-limit and clearance velocity dampers) that the current solution violates; the solve is
//! repeated with them as equalities. J₁⁺ is exact (eigen-decomposition of J₁ᵀJ₁, rank cut-off
//! `rank_tol · max(λ_max, 1)`), so `J₁θ̇ = ṙ₁` holds whatever the secondary does. The secondary is the
//! weighted-residual (Gauss–Newton) task, given by its normal equations `G = J₂ᵀJ₂`, `h = J₂ᵀṙ₂`:
//! `(J₂N₁)^#_λ (ṙ₂ − J₂θ̇₁) = (N₁GN₁ + λ²I)⁻¹ N₁(h − Gθ̇₁)`, a 14×14 solve whatever the number of
//! edges. Everything is fixed-size or preallocated: [`PrioritisedIk::solve`] does not allocate.

use super::mesh::Row14;
use nalgebra::{SMatrix, SymmetricEigen};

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
    /// Relative eigenvalue cut-off of J₁ᵀJ₁ for the exact pseudo-inverse.
    pub rank_tol: f64,
    /// Active-set rounds (each adds every violated inequality).
    pub max_rounds: usize,
}

impl Default for IkSettings {
    fn default() -> Self {
        Self { lambda: 0.01, rank_tol: 1e-12, max_rounds: 6 }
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

    fn level1(&self) -> (Mat14, Row14) {
        let mut m = Mat14::zeros();
        let mut b = Row14::zeros();
        let rows = self.equalities.iter().chain(self.inequalities.iter().zip(&self.active).filter(|(_, &a)| a).map(|(r, _)| r));
        for r in rows {
            m.ger(1.0, &r.row, &r.row, 1.0);
            b += r.row * r.rhs;
        }
        (m, b)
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
            let (m, b) = self.level1();
            let eig = SymmetricEigen::new(m);
            let top = eig.eigenvalues.iter().fold(1.0f64, |a, &v| a.max(v));
            let mut qd1 = Row14::zeros();
            let mut n1 = Mat14::identity();
            for k in 0..14 {
                let lk = eig.eigenvalues[k];
                if lk > self.settings.rank_tol * top {
                    let v = eig.eigenvectors.column(k);
                    qd1 += v * (v.dot(&b) / lk);
                    n1.ger(-1.0, &v, &v, 1.0);
                }
            }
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
