//! The GPR factorisation and the log marginal likelihood with its hyper-parameter search (docs/methods.md
//! §B.2, §B.3).

use super::*;

/// Work space of repeated factorisations of one support set.
pub(super) struct Factor {
    pub(super) phase: Vec<f64>,
    pub(super) inv_count: Vec<f64>,
    /// `[m][d]`-column matrix of the normalised targets ȳ_d / s_d.
    pub(super) y: Mat<f64>,
    /// Strict lower part of R at ℓ = `kern_ell`.
    pub(super) kern: Mat<f64>,
    pub(super) kern_ell: f64,
    pub(super) l: Mat<f64>,
    pub(super) rhs: Mat<f64>,
    pub(super) mem: MemBuffer,
}

impl Factor {
    pub(super) fn new(phase: &[f64], count: &[f64], mean: &[Vec<f64>], scale: &[f64]) -> Self {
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
    pub(super) fn factor(&mut self, length_scale: f64, r: f64, floor: f64) -> Option<f64> {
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
    pub(super) fn quad(&self) -> f64 {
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
pub(super) fn lml(red: &Reduced, dims: usize, sigma_f2: f64, r: f64, half_log_det: f64, quad: f64) -> f64 {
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
pub(super) fn profiled_lml(red: &Reduced, dims: usize, r: f64, half_log_det: f64, quad: f64) -> (f64, f64) {
    let sigma_f2 = ((quad + red.ss_norm / r) / (dims as f64 * red.n_total as f64)).max(f64::MIN_POSITIVE);
    (lml(red, dims, sigma_f2, r, half_log_det, quad), sigma_f2)
}

/// The sum of −N ln s_d that turns the likelihood of the normalised targets into that of the data.
pub(super) fn jacobian(scale: &[f64], n: usize) -> f64 {
    -(n as f64) * scale.iter().map(|s| s.ln()).sum::<f64>()
}

pub(super) fn floor_diag() -> f64 {
    NOISE_RATIO_FLOOR * NOISE_RATIO_FLOOR
}

pub(super) fn sorted_order(data: &ForcingData) -> Vec<usize> {
    let mut order: Vec<usize> = (0..data.phase.len()).collect();
    order.sort_by(|&a, &b| data.phase[a].total_cmp(&data.phase[b]));
    order
}

pub(super) fn check_data(data: &ForcingData, opts: &GprOptions) -> Result<(), DmpError> {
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
pub(super) fn search_hyper(red: &Reduced, scale: &[f64], opts: &GprOptions) -> Result<GprHyper, DmpError> {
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
