//! The GPR training-set reduction (docs/methods.md §B.4): samples binned along the phase, the support
//! set and the per-dimension scales.

use super::*;

/// Groups of training samples merged into one input: the data of the likelihood and the support set.
pub(super) struct Reduced {
    pub(super) phase: Vec<f64>,
    pub(super) count: Vec<f64>,
    /// `[d][m]`, physical units.
    pub(super) mean: Vec<Vec<f64>>,
    /// Within-group scatter Σ (y − ȳ)² / s_d², summed over groups and dimensions.
    pub(super) ss_norm: f64,
    pub(super) n_total: usize,
}

/// Merges the consecutive samples (in `order`, sorted by phase) whose `key` is equal.
pub(super) fn reduce(data: &ForcingData, order: &[usize], scale: &[f64], key: impl Fn(f64) -> u64) -> Reduced {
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

pub(super) fn bin_key(spacing: SupportSpacing, u_min: f64, width: f64, bins: usize) -> impl Fn(f64) -> u64 {
    move |x: f64| {
        let u = match spacing {
            SupportSpacing::Phase => x,
            SupportSpacing::LogPhase => x.ln(),
        };
        (((u - u_min) / width).floor().max(0.0) as u64).min(bins as u64 - 1)
    }
}

pub(super) fn count_runs(data: &ForcingData, order: &[usize], key: &impl Fn(f64) -> u64) -> usize {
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
pub(super) fn support_set(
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

pub(super) fn rms_scales(data: &ForcingData) -> Vec<f64> {
    let rms: Vec<f64> =
        data.target.iter().map(|t| (t.iter().map(|v| v * v).sum::<f64>() / t.len() as f64).sqrt()).collect();
    let largest = rms.iter().copied().fold(0.0, f64::max);
    rms.iter().map(|&s| if largest > 0.0 { s.max(SCALE_FLOOR * largest) } else { 1.0 }).collect()
}
