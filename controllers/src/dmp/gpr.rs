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

// ---- training-set reduction (§B.4) -----------------------------------------------------------------

/// Groups of training samples merged into one input: the data of the likelihood and the support set.
struct Reduced {
    phase: Vec<f64>,
    count: Vec<f64>,
    /// `[d][m]`, physical units.
    mean: Vec<Vec<f64>>,
    /// Within-group scatter Σ (y − ȳ)² / s_d², summed over groups and dimensions.
    ss_norm: f64,
    n_total: usize,
}

/// Merges the consecutive samples (in `order`, sorted by phase) whose `key` is equal.
fn reduce(data: &ForcingData, order: &[usize], scale: &[f64], key: impl Fn(f64) -> u64) -> Reduced {
    let dims = data.dims();
    let mut r = Reduced { phase: vec![], count: vec![], mean: vec![vec![]; dims], ss_norm: 0.0, n_total: order.len() };
    let mut start = 0;
    while start < order.len() {
        let k0 = key(data.phase[order[start]]);
        let mut end = start + 1;
        while end < order.len() && key(data.phase[order[end]]) == k0 {
            end += 1;
        }
        let idx = &order[start..end];
        let n = idx.len() as f64;
        r.phase.push(idx.iter().map(|&i| data.phase[i]).sum::<f64>() / n);
        r.count.push(n);
        for ((t, s), mean) in data.target.iter().zip(scale).zip(r.mean.iter_mut()) {
            let m = idx.iter().map(|&i| t[i]).sum::<f64>() / n;
            r.ss_norm += idx.iter().map(|&i| (t[i] - m).powi(2)).sum::<f64>() / (s * s);
            mean.push(m);
        }
        start = end;
    }
    r
}

fn bin_key(spacing: SupportSpacing, u_min: f64, width: f64, bins: usize) -> impl Fn(f64) -> u64 {
    move |x: f64| {
        let u = match spacing {
            SupportSpacing::Phase => x,
            SupportSpacing::LogPhase => x.ln(),
        };
        (((u - u_min) / width).floor().max(0.0) as u64).min(bins as u64 - 1)
    }
}

fn count_runs(data: &ForcingData, order: &[usize], key: &impl Fn(f64) -> u64) -> usize {
    let mut c = 0;
    let mut last = None;
    for &i in order {
        let k = key(data.phase[i]);
        if last != Some(k) {
            c += 1;
            last = Some(k);
        }
    }
    c
}

/// The support set of at most `max` points: exact duplicates merged, then, if still more than `max`,
/// the finest even grid (in x or ln x) with at most `max` non-empty bins (§B.4).
fn support_set(
    data: &ForcingData,
    order: &[usize],
    scale: &[f64],
    max: Option<usize>,
    spacing: SupportSpacing,
) -> Reduced {
    let exact = |x: f64| x.to_bits();
    let distinct = count_runs(data, order, &exact);
    let max = match max {
        Some(m) if distinct > m => m,
        _ => return reduce(data, order, scale, exact),
    };
    let u = |x: f64| match spacing {
        SupportSpacing::Phase => x,
        SupportSpacing::LogPhase => x.ln(),
    };
    let (u_min, u_max) = (u(data.phase[order[0]]), u(data.phase[*order.last().unwrap()]));
    let width = |bins: usize| (u_max - u_min) / bins as f64;
    let nonempty = |bins: usize| count_runs(data, order, &bin_key(spacing, u_min, width(bins), bins));
    // lo: a bin count with ≤ max non-empty bins; hi: one with more.
    let mut lo = max;
    let mut hi = max;
    while nonempty(hi) <= max {
        lo = hi;
        hi *= 2;
    }
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if nonempty(mid) <= max {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    reduce(data, order, scale, bin_key(spacing, u_min, width(lo), lo))
}

/// Relative floor of the per-dimension scales: a dimension whose targets are ~0 (a constant
/// stiffness axis, a rotation axis component that stays zero) would otherwise be normalised into
/// pure round-off noise, and that noise would dominate the shared hyper-parameters (the fit then
/// chose a smooth, noisy model that under-fitted every other dimension by ~3 %).
pub const SCALE_FLOOR: f64 = 1e-3;

fn rms_scales(data: &ForcingData) -> Vec<f64> {
    let rms: Vec<f64> =
        data.target.iter().map(|t| (t.iter().map(|v| v * v).sum::<f64>() / t.len() as f64).sqrt()).collect();
    let largest = rms.iter().copied().fold(0.0, f64::max);
    rms.iter().map(|&s| if largest > 0.0 { s.max(SCALE_FLOOR * largest) } else { 1.0 }).collect()
}

// ---- factorisation and likelihood (§B.2, §B.3) -----------------------------------------------------

/// Work space of repeated factorisations of one support set.
struct Factor {
    phase: Vec<f64>,
    inv_count: Vec<f64>,
    /// `[m][d]`-column matrix of the normalised targets ȳ_d / s_d.
    y: Mat<f64>,
    /// Strict lower part of R at ℓ = `kern_ell`.
    kern: Mat<f64>,
    kern_ell: f64,
    l: Mat<f64>,
    rhs: Mat<f64>,
    mem: MemBuffer,
}

impl Factor {
    fn new(phase: &[f64], count: &[f64], mean: &[Vec<f64>], scale: &[f64]) -> Self {
        let m = phase.len();
        let dims = mean.len();
        Self {
            phase: phase.to_vec(),
            inv_count: count.iter().map(|n| 1.0 / n).collect(),
            y: Mat::from_fn(m, dims, |i, d| mean[d][i] / scale[d]),
            kern: Mat::zeros(m, m),
            kern_ell: f64::NAN,
            l: Mat::zeros(m, m),
            rhs: Mat::zeros(m, dims),
            mem: MemBuffer::new(llt::cholesky_in_place_scratch::<f64>(m, Par::Seq, Default::default())),
        }
    }

    /// Factorises `R + r W` (with the diagonal floored at `floor`) into `self.l` and solves for α into
    /// `self.rhs`. Returns Σ log Lᵢᵢ, or `None` if the matrix is not numerically positive definite.
    /// R of the last ℓ is cached (the search varies r at fixed ℓ).
    fn factor(&mut self, length_scale: f64, r: f64, floor: f64) -> Option<f64> {
        let m = self.phase.len();
        if self.kern_ell != length_scale {
            let c = 0.5 / (length_scale * length_scale);
            for j in 0..m {
                let xj = self.phase[j];
                let col = self.kern.col_as_slice_mut(j);
                for (i, v) in col.iter_mut().enumerate().skip(j + 1) {
                    let dx = self.phase[i] - xj;
                    *v = (-c * dx * dx).exp();
                }
            }
            self.kern_ell = length_scale;
        }
        for j in 0..m {
            let (src, dst) = (self.kern.col_as_slice(j), self.l.col_as_slice_mut(j));
            dst[j + 1..].copy_from_slice(&src[j + 1..]);
            dst[j] = 1.0 + (r * self.inv_count[j]).max(floor);
        }
        llt::cholesky_in_place(
            self.l.as_mut(),
            Default::default(),
            Par::Seq,
            MemStack::new(&mut self.mem),
            Default::default(),
        )
        .ok()?;
        self.rhs.copy_from(&self.y);
        faer::linalg::cholesky::llt::solve::solve_in_place(
            self.l.as_ref(),
            self.rhs.as_mut(),
            Par::Seq,
            MemStack::new(&mut []),
        );
        let mut log_det_half = 0.0;
        for i in 0..m {
            let lii = self.l[(i, i)];
            if !(lii > 0.0) || !lii.is_finite() {
                return None;
            }
            log_det_half += lii.ln();
        }
        Some(log_det_half)
    }

    /// Σ_d ȳ_dᵀ (R + rW)⁻¹ ȳ_d after `factor`.
    fn quad(&self) -> f64 {
        let mut q = 0.0;
        for d in 0..self.y.ncols() {
            q += self.y.col_as_slice(d).iter().zip(self.rhs.col_as_slice(d)).map(|(a, b)| a * b).sum::<f64>();
        }
        q
    }
}

/// Log marginal likelihood (§B.3) of the normalised targets, summed over dimensions, of the
/// reduced data at (σ_f², r = σ_n²/σ_f²), given `half_log_det = Σ log Lᵢᵢ` of `R + rW` and
/// `quad = Σ_d ȳ_dᵀ(R + rW)⁻¹ȳ_d`. With B groups of nᵦ samples (N in all) and within-group scatter SS:
/// `log p = −(quad + SS/r)/(2σ_f²) − (DN/2) ln(2πσ_f²) − D Σ ln Lᵢᵢ − D(N−B)/2 ln r − (D/2) Σ ln nᵦ`,
/// which for B = N, nᵦ = 1 is `Σ_d (−½ fᵀα − Σ ln Lᵢᵢ − (N/2) ln 2π)` of §B.3 with K = σ_f²(R + rI).
fn lml(red: &Reduced, dims: usize, sigma_f2: f64, r: f64, half_log_det: f64, quad: f64) -> f64 {
    let d = dims as f64;
    let n = red.n_total as f64;
    let b = red.phase.len() as f64;
    let log_counts: f64 = red.count.iter().map(|c| c.ln()).sum();
    -(quad + red.ss_norm / r) / (2.0 * sigma_f2)
        - 0.5 * d * n * (2.0 * std::f64::consts::PI * sigma_f2).ln()
        - d * half_log_det
        - 0.5 * d * (n - b) * r.ln()
        - 0.5 * d * log_counts
}

/// σ_f² that maximises the likelihood for fixed ℓ and r (closed form) and the likelihood there.
fn profiled_lml(red: &Reduced, dims: usize, r: f64, half_log_det: f64, quad: f64) -> (f64, f64) {
    let sigma_f2 = ((quad + red.ss_norm / r) / (dims as f64 * red.n_total as f64)).max(f64::MIN_POSITIVE);
    (lml(red, dims, sigma_f2, r, half_log_det, quad), sigma_f2)
}

/// The sum of −N ln s_d that turns the likelihood of the normalised targets into that of the data.
fn jacobian(scale: &[f64], n: usize) -> f64 {
    -(n as f64) * scale.iter().map(|s| s.ln()).sum::<f64>()
}

fn floor_diag() -> f64 {
    NOISE_RATIO_FLOOR * NOISE_RATIO_FLOOR
}

fn sorted_order(data: &ForcingData) -> Vec<usize> {
    let mut order: Vec<usize> = (0..data.phase.len()).collect();
    order.sort_by(|&a, &b| data.phase[a].total_cmp(&data.phase[b]));
    order
}

fn check_data(data: &ForcingData, opts: &GprOptions) -> Result<(), DmpError> {
    data.check()?;
    if data.dims() == 0 {
        return Err(invalid!("forcing data", "no dimensions (target is empty)"));
    }
    if opts.max_support < 2 {
        return Err(invalid!("GPR options", "max_support = {} must be at least 2", opts.max_support));
    }
    if !(opts.min_noise_ratio >= NOISE_RATIO_FLOOR)
        || !(opts.max_noise_ratio > opts.min_noise_ratio)
        || !opts.max_noise_ratio.is_finite()
    {
        return Err(invalid!(
            "GPR options",
            "noise-ratio bounds [{}, {}] must satisfy {NOISE_RATIO_FLOOR:e} <= min < max < inf",
            opts.min_noise_ratio,
            opts.max_noise_ratio
        ));
    }
    if let Some((lo, hi)) = opts.length_scale_bounds {
        if !(lo > 0.0) || !(hi > lo) || !hi.is_finite() {
            return Err(invalid!("GPR options", "length-scale bounds [{lo}, {hi}] must satisfy 0 < lo < hi < inf"));
        }
    }
    if let Some(h) = &opts.hyper {
        h.check()?;
    }
    if opts.spacing == SupportSpacing::LogPhase {
        if let Some(k) = data.phase.iter().position(|&x| !(x > 0.0)) {
            return Err(invalid!(
                "forcing data",
                "phase[{k}] = {} is not positive (support spacing LogPhase needs x > 0)",
                data.phase[k]
            ));
        }
    }
    Ok(())
}

/// Maximises the profiled likelihood over (ln ℓ, ln r) in bounds (§B.3): a 7 × 7 grid, then a
/// compass search from the best grid point down to steps of 0.02 in the log-parameters (≈ 90
/// factorisations of the support set in all).
fn search_hyper(red: &Reduced, scale: &[f64], opts: &GprOptions) -> Result<GprHyper, DmpError> {
    let dims = scale.len();
    let (x0, x1) = (red.phase[0], *red.phase.last().unwrap());
    let range = x1 - x0;
    let (l_lo, l_hi) = opts.length_scale_bounds.unwrap_or_else(|| {
        let mut gaps: Vec<f64> = red.phase.windows(2).map(|w| w[1] - w[0]).collect();
        gaps.sort_by(f64::total_cmp);
        (gaps[gaps.len() / 2].max(range * 1e-6), 2.0 * range)
    });
    let bounds = [(l_lo.ln(), l_hi.ln()), (2.0 * opts.min_noise_ratio.ln(), 2.0 * opts.max_noise_ratio.ln())];
    let mut f = Factor::new(&red.phase, &red.count, &red.mean, scale);
    let mut eval = |p: [f64; 2]| -> Option<(f64, f64)> {
        let (ell, r) = (p[0].exp(), p[1].exp());
        let hld = f.factor(ell, r, floor_diag())?;
        let q = f.quad();
        Some(profiled_lml(red, dims, r, hld, q))
    };
    const G: usize = 7;
    let at = |i: usize, k: usize| bounds[k].0 + (bounds[k].1 - bounds[k].0) * i as f64 / (G - 1) as f64;
    let mut best: Option<([f64; 2], f64, f64)> = None;
    for i in 0..G {
        for j in 0..G {
            let p = [at(i, 0), at(j, 1)];
            if let Some((v, s2)) = eval(p) {
                if best.is_none_or(|b| v > b.1) {
                    best = Some((p, v, s2));
                }
            }
        }
    }
    let (mut p, mut v, mut s2) =
        best.ok_or(invalid!("GPR", "no hyper-parameters in the search bounds gave a factorisable kernel matrix"))?;
    let mut step =
        [(bounds[0].1 - bounds[0].0) / (G - 1) as f64 / 2.0, (bounds[1].1 - bounds[1].0) / (G - 1) as f64 / 2.0];
    while step[0] > 0.02 || step[1] > 0.02 {
        let mut moved = false;
        for (k, sign) in [(0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0)] {
            let mut q = p;
            q[k] = (q[k] + sign * step[k]).clamp(bounds[k].0, bounds[k].1);
            if q == p {
                continue;
            }
            if let Some((vq, s2q)) = eval(q) {
                if vq > v {
                    (p, v, s2) = (q, vq, s2q);
                    moved = true;
                }
            }
        }
        if !moved {
            step = [step[0] / 2.0, step[1] / 2.0];
        }
    }
    let sigma_f = s2.sqrt();
    Ok(GprHyper {
        sigma_f,
        length_scale: p[0].exp(),
        sigma_n: (sigma_f * p[1].exp().sqrt()).max(sigma_f * NOISE_RATIO_FLOOR),
    })
}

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
