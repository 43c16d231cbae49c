//! Time alignment of several demonstrations (docs/methods.md §B.1 **[choice]**: multi-dimensional DTW of
//! every demonstration to the medoid demonstration, then resampling to a common length; GTW is not
//! implemented).
//!
//! # Method
//! 1. **DTW** ([`dtw`]): local cost `Σ_d w_d (a_d − b_d)²`, steps (1,0), (0,1), (1,1) with equal
//!    weight, both ends anchored. Default weights `w_d = 1/var_d`, the variance of dimension d over all
//!    samples of all demonstrations (0 for a constant dimension), so metres, radians and N/m count
//!    alike. Orientation should be passed as a sign-continuous quaternion (conventions of
//!    docs/methods.md) or a rotation vector; DTW treats every dimension as Euclidean.
//! 2. **Medoid**: the demonstration with the least sum of DTW costs to all others (ties: lowest index).
//! 3. **Warp of demonstration i onto the medoid r** (r has n_r samples):
//!    (a) `u_i(b)` = mean of the indices a of demonstration i that the DTW path pairs with medoid sample
//!    b (fractional sample index of i, non-decreasing in b), except the anchors `u_i(0) = 0`,
//!    `u_i(n_r−1) = n_i−1` (the path may pair several samples of i with the first or last medoid
//!    sample; their mean would move the start);
//!    (b) runs of medoid samples paired with one and the same sample of i (horizontal path steps)
//!    become one knot at the run's centre, u_i linear between knots; then smoothed by local
//!    quadratic regression with Gaussian weights of standard deviation `warp_smoothing · (n_r − 1)`
//!    medoid samples (default 0.02; window ±4σ; beyond the ends the sequence is continued by odd
//!    reflection about the anchors, so the smoothed warp passes through them), and made
//!    non-decreasing. This removes the one-sample staircase of the discrete path, whose steps would
//!    otherwise become spikes in ÿ and so in f_target, without flattening a curved warp;
//!    (c) turned into demonstration time `s_i(b) = t_i(u_i(b))` (linear interpolation of i's time stamps).
//! 4. **Common time axis**: `t[j] = j · T_r / (L − 1)`, j = 0..L−1, uniform, starting at 0, with
//!    `T_r` the medoid's duration and L = `len` (default n_r). Common time t[j] is medoid time
//!    `t_r(0) + t[j]`, i.e. fractional medoid index β_j (linear interpolation in r's time stamps), and
//!    demonstration time `σ_i(j) = s_i(β_j)` (linear interpolation of s_i); for the medoid itself
//!    `σ_r(j) = t_r(0) + t[j]`.
//! 5. **Values**: `y_i,d(σ_i(j))` from a natural cubic spline of demonstration i through its own samples
//!    (C², so that ẏ and ÿ of the aligned curves are smooth).
//!
//! Every aligned demonstration is thus sampled on the same uniform grid of duration T_r: compute
//! f_target (§A.4) of all of them with the common τ = T_r and the grid's Δt = T_r/(L−1), and stack them
//! (same phases for every demonstration, which the GPR merges exactly, see gpr.rs).
use crate::dmp::error::invalid;
use crate::dmp::error::DmpError;

/// One demonstration: time stamps `t` (strictly increasing) and values `y[d][k]` at `t[k]`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Demo {
    pub t: Vec<f64>,
    pub y: Vec<Vec<f64>>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct AlignOptions {
    /// Per-dimension DTW weights (`None`: 1/variance, see the module docs).
    pub weights: Option<Vec<f64>>,
    /// Std of the Gaussian weights of the warp smoothing, as a fraction of the medoid's length
    /// (default 0.02; 0 keeps the piecewise-linear path warp).
    pub warp_smoothing: f64,
    /// Number of samples of the common grid (default: the medoid's).
    pub len: Option<usize>,
}

impl Default for AlignOptions {
    fn default() -> Self {
        Self { weights: None, warp_smoothing: 0.02, len: None }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Alignment {
    /// Index of the medoid demonstration.
    pub medoid: usize,
    /// Pairwise DTW costs `cost[i][j]` (symmetric, zero diagonal).
    pub cost: Vec<Vec<f64>>,
    /// Common uniform time axis, `t[0] = 0`, `t[L−1] = T_r`.
    pub t: Vec<f64>,
    /// `y[i][d][j]`: demonstration i, dimension d, at common time `t[j]`.
    pub y: Vec<Vec<Vec<f64>>>,
    /// `warp[i][j]`: the time of demonstration i (its own clock) resampled to common time `t[j]`.
    pub warp: Vec<Vec<f64>>,
}

impl Alignment {
    /// The duration T_r of the common axis (the τ of every aligned demonstration).
    pub fn duration(&self) -> f64 {
        *self.t.last().unwrap()
    }
    /// Aligned demonstration i as a [`Demo`] on the common axis.
    pub fn demo(&self, i: usize) -> Demo {
        Demo { t: self.t.clone(), y: self.y[i].clone() }
    }
}

fn check_demos(demos: &[Demo]) -> Result<usize, DmpError> {
    let first = demos.first().ok_or(invalid!("align", "no demonstrations"))?;
    let dims = first.y.len();
    if dims == 0 {
        return Err(invalid!("align", "demonstration 0 has no dimensions"));
    }
    for (i, d) in demos.iter().enumerate() {
        if d.y.len() != dims {
            return Err(invalid!(
                "align",
                "demonstration {i} has {} dimensions, demonstration 0 has {dims}",
                d.y.len()
            ));
        }
        if d.t.len() < 2 {
            return Err(invalid!("align", "demonstration {i} has {} samples (at least 2 needed)", d.t.len()));
        }
        if let Some(k) = d.t.iter().position(|t| !t.is_finite()) {
            return Err(invalid!("align", "demonstration {i}: t[{k}] = {} is not finite", d.t[k]));
        }
        if let Some(k) = d.t.windows(2).position(|w| !(w[1] > w[0])) {
            return Err(invalid!(
                "align",
                "demonstration {i}: time stamps not strictly increasing at sample {} (t = {} then {})",
                k + 1,
                d.t[k],
                d.t[k + 1]
            ));
        }
        for (dim, y) in d.y.iter().enumerate() {
            if y.len() != d.t.len() {
                return Err(invalid!(
                    "align",
                    "demonstration {i}: dimension {dim} has {} values for {} time stamps",
                    y.len(),
                    d.t.len()
                ));
            }
            if let Some(k) = y.iter().position(|v| !v.is_finite()) {
                return Err(invalid!("align", "demonstration {i}: y[{dim}][{k}] = {} is not finite", y[k]));
            }
        }
    }
    Ok(dims)
}

/// Default DTW weights: 1/variance of each dimension over all samples of all demonstrations.
pub fn default_weights(demos: &[Demo]) -> Vec<f64> {
    let dims = demos.first().map_or(0, |d| d.y.len());
    (0..dims)
        .map(|d| {
            let n: usize = demos.iter().map(|x| x.y[d].len()).sum();
            let mean = demos.iter().flat_map(|x| &x.y[d]).sum::<f64>() / n as f64;
            let var = demos.iter().flat_map(|x| &x.y[d]).map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
            if var > 0.0 {
                1.0 / var
            } else {
                0.0
            }
        })
        .collect()
}

fn local(a: &Demo, ia: usize, b: &Demo, ib: usize, w: &[f64]) -> f64 {
    w.iter().enumerate().map(|(d, wd)| wd * (a.y[d][ia] - b.y[d][ib]).powi(2)).sum()
}

/// DTW cost only (two rows of memory).
fn dtw_cost(a: &Demo, b: &Demo, w: &[f64]) -> f64 {
    let m = b.t.len();
    let mut prev = vec![f64::INFINITY; m];
    let mut cur = vec![0.0; m];
    for i in 0..a.t.len() {
        for j in 0..m {
            let c = local(a, i, b, j, w);
            let best = if i == 0 && j == 0 {
                0.0
            } else {
                let diag = if i > 0 && j > 0 { prev[j - 1] } else { f64::INFINITY };
                let up = prev[j];
                let left = if j > 0 { cur[j - 1] } else { f64::INFINITY };
                diag.min(up).min(left)
            };
            cur[j] = c + best;
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[m - 1]
}

/// DTW (module docs, step 1) of `a` against `b` with per-dimension weights `w`: the total cost and the
/// warping path `(index in a, index in b)` from (0, 0) to (n_a − 1, n_b − 1).
pub fn dtw(a: &Demo, b: &Demo, w: &[f64]) -> Result<(f64, Vec<(usize, usize)>), DmpError> {
    check_demos(&[a.clone(), b.clone()])?;
    if w.len() != a.y.len() {
        return Err(invalid!("align", "{} DTW weights for {} dimensions", w.len(), a.y.len()));
    }
    if let Some(d) = w.iter().position(|&v| !(v >= 0.0) || !v.is_finite()) {
        return Err(invalid!("align", "DTW weight {d} = {} must be finite and non-negative", w[d]));
    }
    Ok(dtw_path(a, b, w))
}

fn dtw_path(a: &Demo, b: &Demo, w: &[f64]) -> (f64, Vec<(usize, usize)>) {
    let (n, m) = (a.t.len(), b.t.len());
    let mut acc = vec![0.0; n * m];
    for i in 0..n {
        for j in 0..m {
            let best = if i == 0 && j == 0 {
                0.0
            } else {
                let diag = if i > 0 && j > 0 { acc[(i - 1) * m + j - 1] } else { f64::INFINITY };
                let up = if i > 0 { acc[(i - 1) * m + j] } else { f64::INFINITY };
                let left = if j > 0 { acc[i * m + j - 1] } else { f64::INFINITY };
                diag.min(up).min(left)
            };
            acc[i * m + j] = local(a, i, b, j, w) + best;
        }
    }
    let mut path = vec![(n - 1, m - 1)];
    let (mut i, mut j) = (n - 1, m - 1);
    while i > 0 || j > 0 {
        (i, j) = if i == 0 {
            (0, j - 1)
        } else if j == 0 {
            (i - 1, 0)
        } else {
            // Ties prefer the diagonal, then the step in a.
            let (d, u, l) = (acc[(i - 1) * m + j - 1], acc[(i - 1) * m + j], acc[i * m + j - 1]);
            if d <= u && d <= l {
                (i - 1, j - 1)
            } else if u <= l {
                (i - 1, j)
            } else {
                (i, j - 1)
            }
        };
        path.push((i, j));
    }
    path.reverse();
    (acc[n * m - 1], path)
}

/// Step 3a–b of the module docs: the smoothed fractional index of `a` for every sample of `b`.
fn warp_indices(path: &[(usize, usize)], n_a: usize, n_b: usize, smoothing: f64) -> Vec<f64> {
    let mut sum = vec![0.0; n_b];
    let mut cnt = vec![0.0; n_b];
    for &(ia, ib) in path {
        sum[ib] += ia as f64;
        cnt[ib] += 1.0;
    }
    let mut u: Vec<f64> = sum.iter().zip(&cnt).map(|(s, c)| s / c).collect();
    // The anchors: the first (last) samples correspond, even where the path pairs several samples of
    // `a` with the first (last) sample of `b`.
    u[0] = 0.0;
    u[n_b - 1] = (n_a - 1) as f64;
    // Runs of b paired with the same sample of `a` (horizontal steps of the path) become one knot at
    // the run's centre; u is linear between knots (no staircase).
    let mut knots: Vec<(f64, f64)> = vec![(0.0, 0.0)];
    let mut start = 1;
    while start < n_b - 1 {
        let mut end = start + 1;
        while end < n_b - 1 && u[end] == u[start] {
            end += 1;
        }
        knots.push((0.5 * (start + end - 1) as f64, u[start]));
        start = end;
    }
    knots.push(((n_b - 1) as f64, (n_a - 1) as f64));
    let mut k = 0;
    for (b, ub) in u.iter_mut().enumerate() {
        let b = b as f64;
        while k + 2 < knots.len() && knots[k + 1].0 <= b {
            k += 1;
        }
        let ((b0, u0), (b1, u1)) = (knots[k], knots[k + 1]);
        *ub = u0 + (u1 - u0) * ((b - b0) / (b1 - b0)).clamp(0.0, 1.0);
    }
    let sigma = smoothing * (n_b - 1) as f64;
    if !(sigma >= 0.5) {
        return u;
    }
    // Local quadratic regression with Gaussian weights (reproduces a quadratic warp exactly, so the
    // smoothing does not flatten a curved warp). Beyond the ends the sequence is extended by odd
    // reflection about the anchors, which makes the fit pass through them exactly.
    let half = (4.0 * sigma).ceil() as isize;
    let last = (n_b - 1) as isize;
    let mut out: Vec<f64> = (0..n_b as isize)
        .map(|j| {
            let (mut s, mut t) = ([0.0; 5], [0.0; 3]);
            for k in j - half..=j + half {
                let uk = ext_pos(&u, k, last);
                let dk = (k - j) as f64;
                let w = (-dk * dk / (2.0 * sigma * sigma)).exp();
                let mut p = w;
                for (q, sq) in s.iter_mut().enumerate() {
                    *sq += p;
                    if q < 3 {
                        t[q] += p * uk;
                    }
                    p *= dk;
                }
            }
            // Solve [s0 s1 s2; s1 s2 s3; s2 s3 s4] c = t for c0 (Cramer's rule).
            let det3 = |m: [[f64; 3]; 3]| {
                m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                    + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
            };
            let a = [[s[0], s[1], s[2]], [s[1], s[2], s[3]], [s[2], s[3], s[4]]];
            let a0 = [[t[0], s[1], s[2]], [t[1], s[2], s[3]], [t[2], s[3], s[4]]];
            det3(a0) / det3(a)
        })
        .collect();
    out[0] = 0.0;
    out[n_b - 1] = (n_a - 1) as f64;
    for j in 1..n_b {
        out[j] = out[j].clamp(out[j - 1], (n_a - 1) as f64);
    }
    out
}

/// Odd-reflected value at any index (recursive for kernels longer than the sequence).
fn ext_pos(u: &[f64], k: isize, last: isize) -> f64 {
    if k < 0 {
        2.0 * u[0] - ext_pos(u, -k, last)
    } else if k > last {
        2.0 * u[last as usize] - ext_pos(u, 2 * last - k, last)
    } else {
        u[k as usize]
    }
}

/// Linear interpolation of the sequence `v` at fractional index `u ∈ [0, len−1]`.
fn at_index(v: &[f64], u: f64) -> f64 {
    let k = (u.floor().max(0.0) as usize).min(v.len() - 2);
    let f = u - k as f64;
    v[k] + f * (v[k + 1] - v[k])
}

/// Fractional index of time `t` in the increasing time stamps `ts` (clamped to the ends).
fn index_of_time(ts: &[f64], t: f64) -> f64 {
    if t <= ts[0] {
        return 0.0;
    }
    let n = ts.len();
    if t >= ts[n - 1] {
        return (n - 1) as f64;
    }
    let k = ts.partition_point(|&s| s <= t) - 1;
    k as f64 + (t - ts[k]) / (ts[k + 1] - ts[k])
}

/// Natural cubic spline through (t_k, y_k).
struct Spline<'a> {
    t: &'a [f64],
    y: &'a [f64],
    m: Vec<f64>,
}

impl<'a> Spline<'a> {
    fn new(t: &'a [f64], y: &'a [f64]) -> Self {
        let n = t.len();
        let mut m = vec![0.0; n];
        if n > 2 {
            // Tridiagonal system for the second derivatives (Thomas algorithm), m_0 = m_{n−1} = 0.
            let mut c = vec![0.0; n];
            let mut d = vec![0.0; n];
            for i in 1..n - 1 {
                let (h0, h1) = (t[i] - t[i - 1], t[i + 1] - t[i]);
                let a = h0;
                let b = 2.0 * (h0 + h1);
                let cc = h1;
                let r = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
                let denom = b - a * c[i - 1];
                c[i] = cc / denom;
                d[i] = (r - a * d[i - 1]) / denom;
            }
            for i in (1..n - 1).rev() {
                m[i] = d[i] - c[i] * m[i + 1];
            }
        }
        Self { t, y, m }
    }

    fn eval(&self, s: f64) -> f64 {
        let (t, y, m) = (self.t, self.y, &self.m);
        let n = t.len();
        let k = (t.partition_point(|&v| v <= s).max(1) - 1).min(n - 2);
        let h = t[k + 1] - t[k];
        let (a, b) = ((t[k + 1] - s) / h, (s - t[k]) / h);
        a * y[k] + b * y[k + 1] + ((a * a * a - a) * m[k] + (b * b * b - b) * m[k + 1]) * h * h / 6.0
    }
}

/// DTW to the medoid and resampling to a common uniform grid (module docs, steps 1–5).
pub fn align_to_medoid(demos: &[Demo], opts: &AlignOptions) -> Result<Alignment, DmpError> {
    let dims = check_demos(demos)?;
    let w = match &opts.weights {
        Some(w) => {
            if w.len() != dims {
                return Err(invalid!("align", "{} DTW weights for {dims} dimensions", w.len()));
            }
            if let Some(d) = w.iter().position(|&v| !(v >= 0.0) || !v.is_finite()) {
                return Err(invalid!("align", "DTW weight {d} = {} must be finite and non-negative", w[d]));
            }
            w.clone()
        }
        None => default_weights(demos),
    };
    if !(opts.warp_smoothing >= 0.0) || !opts.warp_smoothing.is_finite() {
        return Err(invalid!("align", "warp_smoothing = {} must be finite and non-negative", opts.warp_smoothing));
    }
    let p = demos.len();
    let mut cost = vec![vec![0.0; p]; p];
    for i in 0..p {
        for j in i + 1..p {
            let c = dtw_cost(&demos[i], &demos[j], &w);
            cost[i][j] = c;
            cost[j][i] = c;
        }
    }
    let totals: Vec<f64> = cost.iter().map(|row| row.iter().sum()).collect();
    let medoid = (0..p).fold(0, |best, i| if totals[i] < totals[best] { i } else { best });
    let r = &demos[medoid];
    let n_r = r.t.len();
    let len = opts.len.unwrap_or(n_r);
    if len < 2 {
        return Err(invalid!("align", "common length {len} must be at least 2"));
    }
    let t_r = r.t[n_r - 1] - r.t[0];
    let t: Vec<f64> = (0..len).map(|j| t_r * j as f64 / (len - 1) as f64).collect();
    let beta: Vec<f64> = t.iter().map(|&tc| index_of_time(&r.t, r.t[0] + tc)).collect();
    let mut y = Vec::with_capacity(p);
    let mut warp = Vec::with_capacity(p);
    for (i, demo) in demos.iter().enumerate() {
        let sigma: Vec<f64> = if i == medoid {
            t.iter().map(|&tc| r.t[0] + tc).collect()
        } else {
            let (_, path) = dtw_path(demo, r, &w);
            let u = warp_indices(&path, demo.t.len(), n_r, opts.warp_smoothing);
            let s: Vec<f64> = u.iter().map(|&ui| at_index(&demo.t, ui)).collect();
            beta.iter().map(|&b| at_index(&s, b)).collect()
        };
        y.push(
            demo.y
                .iter()
                .map(|yd| {
                    let sp = Spline::new(&demo.t, yd);
                    sigma.iter().map(|&s| sp.eval(s)).collect()
                })
                .collect(),
        );
        warp.push(sigma);
    }
    Ok(Alignment { medoid, cost, t, y, warp })
}

#[cfg(test)]
mod tests;
