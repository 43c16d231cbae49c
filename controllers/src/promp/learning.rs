//! REPS search distribution and the building blocks of the bimanual learning variants
//! (docs/methods.md §H.5–H.6). The experiments drive these from Python / the CLI.
//!
//! - Double Learning: one REPS over `[w₁; w₂]` ([`Reps::double_learning`]).
//! - Symmetric Learning: REPS over w₁; arm 2 executes the reflection of **each sampled** w₁
//!   ([`Reps::symmetric_learning`] + [`Symmetriser::weights`]).
//! - Robust Symmetric Learning: REPS over `[w₁; ρ]`, ρ the surface parameters ([`Surface::params`])
//!   initialised from §H.4, with its own regulariser λ_ρ on the ρ block ([`Reps::robust_symmetric`],
//!   [`split_robust_sample`]); without λ_ρ the ρ block collapses and RSL stalls with the wrong surface.

use super::error::{invalid, PrompError};
use super::gaussian::EigenSampler;
use super::model::ProMp;
use super::promp_symmetry::Symmetriser;
use super::reps::{reps_weights, weighted_update, RepsWeights};
use super::symmetry::{Surface, SurfaceKind};
use crate::numerics::Rng;
use faer::{Mat, MatRef};

/// Default decay of the regulariser `λ·decayⁱ` (§H.5).
pub const DEFAULT_DECAY: f64 = 0.99;
/// Default KL bound ε (§H.5).
pub const DEFAULT_EPSILON: f64 = 0.5;

/// Gaussian search distribution updated by REPS (§H.5).
#[derive(Clone, Debug)]
pub struct Reps {
    mean: Vec<f64>,
    cov: Mat<f64>,
    /// Base regulariser per coordinate (λ on a w block, λ_ρ on a ρ block).
    reg: Vec<f64>,
    pub epsilon: f64,
    pub decay: f64,
    iteration: usize,
}

/// What one [`Reps::update`] did.
#[derive(Clone, Debug, PartialEq)]
pub struct RepsStep {
    pub weights: RepsWeights,
    pub iteration: usize,
    /// λ·decayⁱ factor applied this iteration.
    pub reg_factor: f64,
}

impl Reps {
    /// `blocks`: (length, λ) pairs covering the parameter vector in order.
    pub fn new(mean: Vec<f64>, cov: MatRef<'_, f64>, blocks: &[(usize, f64)]) -> Result<Self, PrompError> {
        let n = mean.len();
        let covered: usize = blocks.iter().map(|b| b.0).sum();
        if covered != n || cov.nrows() != n || cov.ncols() != n {
            return Err(invalid!(
                "REPS",
                "mean {n}, covariance {}x{}, regulariser blocks cover {covered}",
                cov.nrows(),
                cov.ncols()
            ));
        }
        if let Some(&(_, l)) = blocks.iter().find(|b| !(b.1 >= 0.0) || !b.1.is_finite()) {
            return Err(invalid!("REPS", "regulariser lambda = {l} must be finite and >= 0"));
        }
        EigenSampler::new(&mean, cov)?; // validates: finite, symmetric, PSD
        let reg = blocks.iter().flat_map(|&(len, l)| std::iter::repeat_n(l, len)).collect();
        Ok(Self { mean, cov: cov.to_owned(), reg, epsilon: DEFAULT_EPSILON, decay: DEFAULT_DECAY, iteration: 0 })
    }

    /// Double Learning: `[w₁; w₂]`, block-diagonal initial covariance, λ on everything.
    pub fn double_learning(p1: &ProMp, p2: &ProMp, lambda: f64) -> Result<Self, PrompError> {
        let (n1, n2) = (p1.dim(), p2.dim());
        let mean = [p1.mean_weights(), p2.mean_weights()].concat();
        let cov = Mat::from_fn(n1 + n2, n1 + n2, |i, j| match (i < n1, j < n1) {
            (true, true) => p1.cov_weights()[(i, j)],
            (false, false) => p2.cov_weights()[(i - n1, j - n1)],
            _ => 0.0,
        });
        Self::new(mean, cov.as_ref(), &[(n1 + n2, lambda)])
    }

    /// Symmetric Learning: REPS over w₁ only.
    pub fn symmetric_learning(p1: &ProMp, lambda: f64) -> Result<Self, PrompError> {
        Self::new(p1.mean_weights().to_vec(), p1.cov_weights(), &[(p1.dim(), lambda)])
    }

    /// Robust Symmetric Learning: `[w₁; ρ]`, ρ ~ N(ρ₀, Σ_ρ) (e.g. §H.4 surface statistics), λ on w₁,
    /// λ_ρ on ρ.
    pub fn robust_symmetric(
        p1: &ProMp,
        rho: &[f64],
        cov_rho: &[Vec<f64>],
        lambda: f64,
        lambda_rho: f64,
    ) -> Result<Self, PrompError> {
        let (n1, nr) = (p1.dim(), rho.len());
        if cov_rho.len() != nr || cov_rho.iter().any(|r| r.len() != nr) {
            return Err(invalid!("REPS (RSL)", "surface covariance must be {nr}x{nr}"));
        }
        let mean = [p1.mean_weights(), rho].concat();
        let cov = Mat::from_fn(n1 + nr, n1 + nr, |i, j| match (i < n1, j < n1) {
            (true, true) => p1.cov_weights()[(i, j)],
            (false, false) => cov_rho[i - n1][j - n1],
            _ => 0.0,
        });
        Self::new(mean, cov.as_ref(), &[(n1, lambda), (nr, lambda_rho)])
    }

    pub fn mean(&self) -> &[f64] {
        &self.mean
    }
    pub fn cov(&self) -> MatRef<'_, f64> {
        self.cov.as_ref()
    }
    pub fn iteration(&self) -> usize {
        self.iteration
    }

    /// K samples from the current distribution (eigen-decomposition: works when singular).
    pub fn sample(&self, rng: &mut Rng, k: usize) -> Result<Vec<Vec<f64>>, PrompError> {
        let s = EigenSampler::new(&self.mean, self.cov.as_ref())?;
        Ok((0..k).map(|_| s.sample(rng)).collect())
    }

    /// REPS weights for `returns` (one per sample), then the normalised weighted ML update with
    /// `reg · decayⁱ` (§H.5); i counts updates from 0.
    pub fn update(&mut self, samples: &[Vec<f64>], returns: &[f64]) -> Result<RepsStep, PrompError> {
        if samples.len() != returns.len() {
            return Err(invalid!("REPS", "{} samples but {} returns", samples.len(), returns.len()));
        }
        let weights = reps_weights(returns, self.epsilon)?;
        let factor = self.decay.powi(self.iteration as i32);
        let reg: Vec<f64> = self.reg.iter().map(|l| l * factor).collect();
        let (mean, cov) = weighted_update(samples, &weights.weights, &reg)?;
        self.mean = mean;
        self.cov = cov;
        let step = RepsStep { weights, iteration: self.iteration, reg_factor: factor };
        self.iteration += 1;
        Ok(step)
    }
}

/// Splits an RSL sample `[w₁; ρ]` into arm 1's weights, the surface, and arm 2's weights (the
/// reflection of w₁ about that surface, §H.6).
pub fn split_robust_sample(
    sample: &[f64],
    kind: SurfaceKind,
    sym: &Symmetriser,
) -> Result<(Vec<f64>, Surface, Vec<f64>), PrompError> {
    let nr = kind.n_params();
    if sample.len() < nr {
        return Err(PrompError::ShortRslSample { len: sample.len(), needed: nr });
    }
    let (w1, rho) = sample.split_at(sample.len() - nr);
    let surface = Surface::from_params(kind, rho)?;
    let w2 = sym.weights(w1, &surface)?;
    Ok((w1.to_vec(), surface, w2))
}
