//! Gaussian-process forcing term learned from several demonstrations (docs/methods.md §B).
//!
//! # Model (§B.2)
//! Squared-exponential kernel on the phase, `k(x, x') = σ_f² exp(−(x − x')² / (2ℓ²))`, noise σ_n,
//! zero prior mean (so f → 0 away from the demonstrations, which keeps the DMP's convergence to the
//! goal intact outside the demonstrated phase range).
//!
//! **Several output dimensions [choice]**: all dimensions share the inputs, the length-scale ℓ and the
//! *relative* hyper-parameters. Every dimension d is first divided by its RMS `s_d` (the stored
//! `scale`), and (σ_f, ℓ, σ_n) are those of the normalised targets, so dimension d has signal and noise
//! standard deviations `s_d σ_f` and `s_d σ_n`. Reason: one Cholesky factor serves every dimension
//! (a 7-dimensional Cartesian skill needs one 500×500 factor, not seven), and the scales of position
//! (m), orientation (rad) and stiffness (N/m) forcing terms differ by orders of magnitude, which the
//! normalisation absorbs. The marginal likelihood (§B.3) is the sum of the per-dimension likelihoods.
//!
//! # Support set (§B.4)
//! Training samples with bit-identical phases are merged first: `n` samples with the same input are
//! *exactly* equivalent to their mean with noise variance σ_n²/n (plus a term of the likelihood that
//! depends only on σ_n and the within-group scatter, kept in the likelihood below). Demonstrations
//! aligned to a common time axis (`align.rs`) share their phases, so 4 × 1000 aligned samples are 1000
//! distinct inputs. If more than `max_support` (default 500) distinct phases remain, the phase axis is
//! cut into equal-width bins (evenly in phase, §B.4; or evenly in ln x — evenly in time — with
//! [`SupportSpacing::LogPhase`]), with the finest bin width that leaves at most `max_support`
//! non-empty bins; each bin becomes one support point (mean phase, mean target, count n → noise
//! σ_n²/n). α is recomputed for the support set; the Cholesky factor of the support set is stored for
//! the posterior variance.
//!
//! # Hyper-parameters (§B.3)
//! Maximum of the log marginal likelihood over (ln ℓ, ln(σ_n/σ_f)) in bounds, by a grid followed by
//! a compass (pattern) search; σ_f is profiled out in closed form (for fixed ℓ and σ_n/σ_f the
//! optimal σ_f² is `Q / (D N)`, see `profiled_lml`). The search runs on the support set, whose
//! likelihood — with the within-bin terms — equals the full-data likelihood when the bins hold
//! identical phases, and approximates it otherwise.
//!
//! # Numerical safeguards
//! Dense algebra by faer: Cholesky `LLᵀ = R + r W` (R = K/σ_f², r = σ_n²/σ_f², W = diag(1/n)) and
//! triangular solves; never an explicit inverse. Noise floor: σ_n/σ_f ≥ [`NOISE_RATIO_FLOOR`]
//! (= 1e-4), and every diagonal term `r/n` is at least `NOISE_RATIO_FLOOR²`; should a factorisation
//! still fail (it does not for any M this crate builds), the floor is raised by factors of 10 and the
//! jitter used is recorded in the model. Construction is deterministic, so a model file rebuilds the
//! bit-identical factor and α.

use super::forcing::{Forcing, ForcingData};
use crate::dmp::error::invalid;
use crate::dmp::error::DmpError;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor as llt;
use faer::{Col, Mat, Par};
use serde::{Deserialize, Serialize};

/// Default upper bound on the run-time support set (§B.4).
pub const DEFAULT_MAX_SUPPORT: usize = 500;
/// Hard lower bound of σ_n/σ_f (the noise floor that keeps `K + σ_n² I` factorisable).
pub const NOISE_RATIO_FLOOR: f64 = 1e-4;

/// Hyper-parameters of the normalised targets (each dimension divided by its RMS `scale[d]`):
/// dimension d has signal std `scale[d]·sigma_f` and noise std `scale[d]·sigma_n`. `length_scale`
/// is in phase units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GprHyper {
    pub sigma_f: f64,
    pub length_scale: f64,
    pub sigma_n: f64,
}

impl GprHyper {
    fn check(&self) -> Result<(), DmpError> {
        for (name, v) in [("sigma_f", self.sigma_f), ("length_scale", self.length_scale), ("sigma_n", self.sigma_n)] {
            if !(v > 0.0) || !v.is_finite() {
                return Err(invalid!("GPR hyper-parameters", "{name} = {v} must be positive and finite"));
            }
        }
        let ratio = self.sigma_n / self.sigma_f;
        if ratio < NOISE_RATIO_FLOOR {
            return Err(invalid!(
                "GPR hyper-parameters",
                "sigma_n/sigma_f = {ratio:e} is below the noise floor {NOISE_RATIO_FLOOR:e} \
                 (K + sigma_n^2 I would not be safely factorisable)"
            ));
        }
        Ok(())
    }
}

/// How the support-set bins are laid out when there are more distinct phases than `max_support`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SupportSpacing {
    /// Equal-width bins in the phase x (docs/methods.md §B.4, the default).
    Phase,
    /// Equal-width bins in ln x, i.e. evenly in time (finer near the end of the motion; needs x > 0).
    LogPhase,
}

/// Options of [`GprForcing::fit`].
#[derive(Clone, Debug, PartialEq)]
pub struct GprOptions {
    /// At most this many support points in the run-time model (§B.4; default 500, at least 2).
    pub max_support: usize,
    pub spacing: SupportSpacing,
    /// `None`: by maximum marginal likelihood (§B.3). `Some`: fixed (normalised units, see [`GprHyper`]).
    pub hyper: Option<GprHyper>,
    /// Lower bound of σ_n/σ_f in the search (≥ [`NOISE_RATIO_FLOOR`]; default the floor).
    pub min_noise_ratio: f64,
    /// Upper bound of σ_n/σ_f in the search (default 10).
    pub max_noise_ratio: f64,
    /// Search bounds of ℓ (phase units). Default: [median support spacing, 2 × phase range].
    pub length_scale_bounds: Option<(f64, f64)>,
}

impl Default for GprOptions {
    fn default() -> Self {
        Self {
            max_support: DEFAULT_MAX_SUPPORT,
            spacing: SupportSpacing::Phase,
            hyper: None,
            min_noise_ratio: NOISE_RATIO_FLOOR,
            max_noise_ratio: 10.0,
            length_scale_bounds: None,
        }
    }
}

/// The support set of a model: `phase[m]` (ascending), the number of training samples `count[m]`
/// merged into it (its noise variance is σ_n²/count) and the mean targets `target[d][m]`
/// (physical units).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GprSupport {
    pub phase: Vec<f64>,
    pub count: Vec<f64>,
    pub target: Vec<Vec<f64>>,
}

/// A GPR forcing term (docs/methods.md §B). Serialises its hyper-parameters, scales and support set; α
/// and the Cholesky factor are rebuilt (deterministically) when a model file is read.
#[derive(Clone)]
pub struct GprForcing {
    hyper: GprHyper,
    scale: Vec<f64>,
    support: GprSupport,
    log_likelihood: f64,
    jitter: f64,
    // derived:
    dims: usize,
    inv_two_l2: f64,
    /// Row-major M × D: `beta[m·D + d] = scale[d] · ((R + rW)⁻¹ ȳ_d / scale[d])[m]`, so
    /// `μ_d(x) = Σ_m exp(−(x − x_m)²/(2ℓ²)) beta[m·D + d]` (σ_f² cancels in the mean).
    beta: Vec<f64>,
    /// Lower Cholesky factor L, `L Lᵀ = R + r W` (normalised kernel; upper part unused).
    chol: Mat<f64>,
}

impl std::fmt::Debug for GprForcing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GprForcing")
            .field("dims", &self.dims)
            .field("support_len", &self.support.phase.len())
            .field("hyper", &self.hyper)
            .field("scale", &self.scale)
            .field("log_likelihood", &self.log_likelihood)
            .field("jitter", &self.jitter)
            .finish_non_exhaustive()
    }
}

/// Scratch buffer of [`GprForcing::variance`] (allocated once, by [`GprForcing::scratch`]).
#[derive(Clone, Debug)]
pub struct GprScratch {
    v: Col<f64>,
}

mod likelihood;
mod support;
use likelihood::*;
pub use support::SCALE_FLOOR;
use support::*;

// ---- the model -----------------------------------------------------------------------------------

#[derive(Serialize)]
struct GprFileRef<'a> {
    hyper: &'a GprHyper,
    scale: &'a [f64],
    log_likelihood: f64,
    support: &'a GprSupport,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GprFile {
    hyper: GprHyper,
    scale: Vec<f64>,
    log_likelihood: f64,
    support: GprSupport,
}

impl Serialize for GprForcing {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        GprFileRef {
            hyper: &self.hyper,
            scale: &self.scale,
            log_likelihood: self.log_likelihood,
            support: &self.support,
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for GprForcing {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let f = GprFile::deserialize(d)?;
        GprForcing::from_parts(f.hyper, f.scale, f.support, f.log_likelihood).map_err(serde::de::Error::custom)
    }
}

impl GprForcing {
    /// The run-time model (§B.2–§B.4): support set of at most `opts.max_support` points,
    /// hyper-parameters by marginal likelihood unless fixed in `opts`.
    pub fn fit(data: &ForcingData, opts: &GprOptions) -> Result<Self, DmpError> {
        Self::fit_impl(data, opts, false)
    }

    /// The offline full-data model (§B.4): every distinct training phase is a support point (exact
    /// duplicates merged, which is exact); hyper-parameters as in [`fit`](Self::fit) (searched on the
    /// bounded support set, then used on the full set). Cost O(N³) in the number N of distinct phases.
    pub fn fit_full(data: &ForcingData, opts: &GprOptions) -> Result<Self, DmpError> {
        Self::fit_impl(data, opts, true)
    }

    fn fit_impl(data: &ForcingData, opts: &GprOptions, full: bool) -> Result<Self, DmpError> {
        check_data(data, opts)?;
        let order = sorted_order(data);
        let scale = rms_scales(data);
        let red = support_set(data, &order, &scale, Some(opts.max_support), opts.spacing);
        if red.phase.len() < 2 {
            return Err(invalid!(
                "forcing data",
                "all {} samples have the same phase {}; a GPR needs at least 2 distinct phases",
                data.phase.len(),
                data.phase[0]
            ));
        }
        let hyper = match opts.hyper {
            Some(h) => h,
            None => search_hyper(&red, &scale, opts)?,
        };
        let red = if full { support_set(data, &order, &scale, None, opts.spacing) } else { red };
        let support = GprSupport { phase: red.phase.clone(), count: red.count.clone(), target: red.mean.clone() };
        let mut model = Self::from_parts(hyper, scale, support, f64::NAN)?;
        let r = (hyper.sigma_n / hyper.sigma_f).powi(2);
        let hld: f64 = (0..model.support_len()).map(|i| model.chol[(i, i)].ln()).sum();
        let quad: f64 = {
            let m = model.support_len();
            let mut q = 0.0;
            for i in 0..m {
                for d in 0..model.dims {
                    q += red.mean[d][i] / model.scale[d] * model.beta[i * model.dims + d] / model.scale[d];
                }
            }
            q
        };
        model.log_likelihood =
            lml(&red, model.dims, hyper.sigma_f.powi(2), r, hld, quad) + jacobian(&model.scale, red.n_total);
        Ok(model)
    }

    /// Builds a model from its parts (also what reading a model file does): validates them, factorises
    /// `R + rW` and computes α. Errors name the offending field.
    pub fn from_parts(
        hyper: GprHyper,
        scale: Vec<f64>,
        support: GprSupport,
        log_likelihood: f64,
    ) -> Result<Self, DmpError> {
        hyper.check()?;
        let m = support.phase.len();
        let dims = support.target.len();
        if m == 0 {
            return Err(invalid!("GPR model", "empty support set"));
        }
        if dims == 0 {
            return Err(invalid!("GPR model", "no output dimensions"));
        }
        if scale.len() != dims {
            return Err(invalid!("GPR model", "{} scales for {dims} dimensions", scale.len()));
        }
        if let Some(d) = scale.iter().position(|&s| !(s > 0.0) || !s.is_finite()) {
            return Err(invalid!("GPR model", "scale[{d}] = {} must be positive and finite", scale[d]));
        }
        if support.count.len() != m {
            return Err(invalid!("GPR model", "{} support counts for {m} support phases", support.count.len()));
        }
        if let Some(k) = support.phase.iter().position(|x| !x.is_finite()) {
            return Err(invalid!("GPR model", "support phase[{k}] = {} is not finite", support.phase[k]));
        }
        if let Some(k) = support.count.iter().position(|c| !(*c >= 1.0) || !c.is_finite()) {
            return Err(invalid!(
                "GPR model",
                "support count[{k}] = {} must be a finite number >= 1",
                support.count[k]
            ));
        }
        for (d, t) in support.target.iter().enumerate() {
            if t.len() != m {
                return Err(invalid!(
                    "GPR model",
                    "support target dimension {d} has {} values for {m} phases",
                    t.len()
                ));
            }
            if let Some(k) = t.iter().position(|v| !v.is_finite()) {
                return Err(invalid!("GPR model", "support target[{d}][{k}] = {} is not finite", t[k]));
            }
        }
        let r = (hyper.sigma_n / hyper.sigma_f).powi(2);
        let mut f = Factor::new(&support.phase, &support.count, &support.target, &scale);
        let mut jitter = floor_diag();
        while f.factor(hyper.length_scale, r, jitter).is_none() {
            jitter *= 10.0;
            if jitter > 1e-2 {
                return Err(invalid!("GPR model", "the kernel matrix of {m} support points is not positive definite even with a diagonal jitter of 1e-2"));
            }
        }
        let mut beta = vec![0.0; m * dims];
        for d in 0..dims {
            for (i, a) in f.rhs.col_as_slice(d).iter().enumerate() {
                beta[i * dims + d] = scale[d] * a;
            }
        }
        Ok(Self {
            inv_two_l2: 0.5 / (hyper.length_scale * hyper.length_scale),
            hyper,
            scale,
            support,
            log_likelihood,
            jitter,
            dims,
            beta,
            chol: f.l,
        })
    }

    pub fn hyper(&self) -> GprHyper {
        self.hyper
    }
    /// RMS of each dimension's training targets (the normalisation of §B, see the module docs).
    pub fn scale(&self) -> &[f64] {
        &self.scale
    }
    pub fn support(&self) -> &GprSupport {
        &self.support
    }
    pub fn support_len(&self) -> usize {
        self.support.phase.len()
    }
    /// Log marginal likelihood of the training data at the fitted hyper-parameters (§B.3, physical
    /// units; for [`fit`](Self::fit) computed on the support set with the within-bin terms).
    pub fn log_likelihood(&self) -> f64 {
        self.log_likelihood
    }
    /// Diagonal floor used in the factorisation (normally `NOISE_RATIO_FLOOR²`).
    pub fn jitter(&self) -> f64 {
        self.jitter
    }

    pub fn scratch(&self) -> GprScratch {
        GprScratch { v: Col::zeros(self.support_len()) }
    }

    /// Posterior variance of the latent forcing term per dimension (§B.2),
    /// `σ*²_d(x) = s_d² (σ_f² − k(x,X)(K + σ_n²W)⁻¹k(X,x)) = s_d² σ_f² (1 − ‖L⁻¹ρ(x)‖²)`
    /// with ρ_m = exp(−(x − x_m)²/(2ℓ²)) and `LLᵀ = R + rW`; one triangular solve, O(M²), no
    /// allocation.
    /// (Add `(s_d σ_n)²` for the variance of a new noisy observation.)
    pub fn variance(&self, x: f64, scratch: &mut GprScratch, out: &mut [f64]) {
        assert_eq!(out.len(), self.dims, "GprForcing::variance: out has the wrong length");
        assert_eq!(scratch.v.nrows(), self.support_len(), "GprForcing::variance: scratch of another model");
        for (v, xm) in scratch.v.iter_mut().zip(&self.support.phase) {
            let dx = x - xm;
            *v = (-self.inv_two_l2 * dx * dx).exp();
        }
        faer::linalg::triangular_solve::solve_lower_triangular_in_place(
            self.chol.as_ref(),
            scratch.v.as_mat_mut(),
            Par::Seq,
        );
        let explained: f64 = scratch.v.iter().map(|v| v * v).sum();
        let base = self.hyper.sigma_f * self.hyper.sigma_f * (1.0 - explained).max(0.0);
        for (o, s) in out.iter_mut().zip(&self.scale) {
            *o = s * s * base;
        }
    }

    /// [`variance`](Self::variance), allocating (for offline use).
    pub fn variance_vec(&self, x: f64) -> Vec<f64> {
        let mut out = vec![0.0; self.dims];
        self.variance(x, &mut self.scratch(), &mut out);
        out
    }
}

impl Forcing for GprForcing {
    fn dims(&self) -> usize {
        self.dims
    }

    /// Posterior mean (§B.2) `μ_d(x) = k(x, X) α_d`: O(M·D), no allocation.
    fn eval(&self, x: f64, out: &mut [f64]) {
        debug_assert_eq!(out.len(), self.dims);
        match self.dims {
            1 => self.eval_n::<1>(x, out),
            2 => self.eval_n::<2>(x, out),
            3 => self.eval_n::<3>(x, out),
            4 => self.eval_n::<4>(x, out),
            5 => self.eval_n::<5>(x, out),
            6 => self.eval_n::<6>(x, out),
            7 => self.eval_n::<7>(x, out),
            8 => self.eval_n::<8>(x, out),
            _ => {
                out.fill(0.0);
                for (xm, b) in self.support.phase.iter().zip(self.beta.chunks_exact(self.dims)) {
                    let dx = x - xm;
                    let k = (-self.inv_two_l2 * dx * dx).exp();
                    for (o, bd) in out.iter_mut().zip(b) {
                        *o += k * bd;
                    }
                }
            }
        }
    }
}

impl GprForcing {
    /// The mean for a compile-time number of dimensions (accumulators in registers).
    #[inline]
    fn eval_n<const N: usize>(&self, x: f64, out: &mut [f64]) {
        let mut acc = [0.0; N];
        let c = self.inv_two_l2;
        for (xm, b) in self.support.phase.iter().zip(self.beta.chunks_exact(N)) {
            let dx = x - xm;
            let k = (-c * dx * dx).exp();
            for d in 0..N {
                acc[d] += k * b[d];
            }
        }
        out[..N].copy_from_slice(&acc);
    }
}

/// Exact log marginal likelihood (§B.3, physical units, summed over dimensions) of `data` under the
/// model of this module with hyper-parameters `hyper` (normalised units, with the RMS scales of
/// `data`): no support-set reduction beyond merging bit-identical phases. O(N³); for tests and offline
/// model selection.
pub fn log_marginal_likelihood(data: &ForcingData, hyper: &GprHyper) -> Result<f64, DmpError> {
    check_data(data, &GprOptions::default())?;
    hyper.check()?;
    let order = sorted_order(data);
    let scale = rms_scales(data);
    let red = support_set(data, &order, &scale, None, SupportSpacing::Phase);
    let r = (hyper.sigma_n / hyper.sigma_f).powi(2);
    let mut f = Factor::new(&red.phase, &red.count, &red.mean, &scale);
    let hld = f
        .factor(hyper.length_scale, r, floor_diag())
        .ok_or(invalid!("GPR", "kernel matrix not positive definite at these hyper-parameters"))?;
    Ok(lml(&red, scale.len(), hyper.sigma_f.powi(2), r, hld, f.quad()) + jacobian(&scale, red.n_total))
}

#[cfg(test)]
mod tests;
