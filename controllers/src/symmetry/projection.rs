//! The projection onto the G-symmetric parameters and the middle points between subgroups
//! (docs/methods.md §K.3–K.4).
//!
//! `φ_G(θ) = (1/|G|) Σ_{g∈G} g·θ` (the group average, Reynolds operator): idempotent, its linear
//! part orthogonal, its image the fixed points `{θ : g·θ = θ ∀g ∈ G}`. For G < G′ the middle point
//! `φ_{G,G′,μ} = (1 − μ) φ_{G′} + μ φ_G`, μ ∈ [0, 1] (seed eq. 4 with `μ = (λ − λ₀)/(1 − λ₀)`): it
//! keeps the G-symmetric part and scales the G′-breaking part by μ — a soft prior, not a projection
//! for 0 < μ < 1. With G = {e}: `F_μ = φ_{G′} + μ(I − φ_{G′})` (§K.7).

use super::action::Action;
use super::dihedral::Element;
use super::error::{invalid, SymmetryError};
use super::subgroups::Subgroup;

/// `φ_G` for one action.
#[derive(Clone, Debug)]
pub struct Projection<'a> {
    action: &'a Action,
    elements: Vec<Element>,
}

impl<'a> Projection<'a> {
    pub fn new(action: &'a Action, sub: &Subgroup) -> Result<Self, SymmetryError> {
        for &g in &sub.elements {
            action.group().check(g)?;
        }
        Ok(Self { action, elements: sub.elements.clone() })
    }

    /// `out = φ_G(θ)`.
    pub fn apply_into(&self, theta: &[f64], out: &mut [f64]) -> Result<(), SymmetryError> {
        self.action.check(theta)?;
        if out.len() != theta.len() {
            return Err(invalid!("projection", "output has {} entries, {} expected", out.len(), theta.len()));
        }
        out.fill(0.0);
        let w = 1.0 / self.elements.len() as f64;
        for &g in &self.elements {
            self.action.accumulate(g, theta, w, out);
        }
        Ok(())
    }

    pub fn apply(&self, theta: &[f64]) -> Result<Vec<f64>, SymmetryError> {
        let mut out = vec![0.0; theta.len()];
        self.apply_into(theta, &mut out)?;
        Ok(out)
    }
}

/// `φ_{G,G′,μ} = (1 − μ) φ_{G′} + μ φ_G` for adjacent (or any nested) G < G′.
#[derive(Clone, Debug)]
pub struct MiddlePoint<'a> {
    lower: Projection<'a>,
    upper: Projection<'a>,
    mu: f64,
}

impl<'a> MiddlePoint<'a> {
    pub fn new(action: &'a Action, lower: &Subgroup, upper: &Subgroup, mu: f64) -> Result<Self, SymmetryError> {
        if !(0.0..=1.0).contains(&mu) {
            return Err(invalid!("middle point", "mu = {mu} must be in [0, 1]"));
        }
        if !(lower.is_proper_subgroup_of(upper) || lower == upper) {
            return Err(invalid!("middle point", "{} is not a subgroup of {}", lower.name(), upper.name()));
        }
        Ok(Self { lower: Projection::new(action, lower)?, upper: Projection::new(action, upper)?, mu })
    }
    pub fn mu(&self) -> f64 {
        self.mu
    }

    pub fn apply(&self, theta: &[f64]) -> Result<Vec<f64>, SymmetryError> {
        let hi = self.upper.apply(theta)?;
        if self.mu == 0.0 {
            return Ok(hi);
        }
        let lo = self.lower.apply(theta)?;
        if self.mu == 1.0 {
            return Ok(lo);
        }
        Ok(hi.iter().zip(&lo).map(|(h, l)| h + self.mu * (l - h)).collect())
    }
}
