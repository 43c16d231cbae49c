//! One 2-D Gaussian mixture over (t, d) per mesh element, by EM (docs/methods.md §J.2 **[choice]**:
//! a GMM replaces the seed's HMM; one GMM per element, not states shared by all elements).
//!
//! * Initialisation: k-means++ on the standardised (t, d), then Lloyd iterations; each cluster's
//!   weight, mean and covariance start EM.
//! * M-step in closed form (a weighted line fit of d on t is the weighted mean and covariance),
//!   then the floors `Σ_t,s ≥ time_floor` (time normalised to [0, 1]) and
//!   `v_s = Σ_d,s − Σ_dt,s²/Σ_t,s ≥ σ_f²` (raises Σ_d,s).
//! * Stop at a relative log-likelihood change below `tol` or after `max_iter` iterations.

use super::error::MeshError;
use crate::numerics::Rng;
use serde::{Deserialize, Serialize};

/// One state: weight π and the 2×2 blocks of seed eq. (1).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct State {
    pub weight: f64,
    pub mu_t: f64,
    pub mu_d: f64,
    pub s_tt: f64,
    pub s_td: f64,
    pub s_dd: f64,
}

impl State {
    /// `log(π N([t, d]; μ, Σ))`.
    fn log_joint(&self, t: f64, d: f64) -> f64 {
        let det = self.s_tt * self.s_dd - self.s_td * self.s_td;
        let (x, y) = (t - self.mu_t, d - self.mu_d);
        let q = (self.s_dd * x * x - 2.0 * self.s_td * x * y + self.s_tt * y * y) / det;
        self.weight.ln() - (std::f64::consts::TAU).ln() - 0.5 * det.ln() - 0.5 * q
    }

    /// Applies the §J.2 floors.
    fn floor(&mut self, time_floor: f64, var_floor: f64) {
        self.s_tt = self.s_tt.max(time_floor);
        let v = self.s_dd - self.s_td * self.s_td / self.s_tt;
        if !(v >= var_floor) {
            self.s_dd = var_floor + self.s_td * self.s_td / self.s_tt;
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GmmOptions {
    pub states: usize,
    /// σ_f [m]: floor of the conditional std of d given t (§J.2; at least the sensor noise).
    pub sigma_floor: f64,
    /// Floor of Σ_t,s (time normalised to [0, 1]).
    pub time_floor: f64,
    pub tol: f64,
    pub max_iter: usize,
    pub seed: u64,
}

impl Default for GmmOptions {
    /// §J.2: σ_f = 5 mm, Σ_t ≥ 1e-4, tolerance 1e-8, 300 iterations; K = 10 (the toy's K on 6 demos).
    fn default() -> Self {
        Self { states: 10, sigma_floor: 5e-3, time_floor: 1e-4, tol: 1e-8, max_iter: 300, seed: 1 }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitReport {
    pub iterations: usize,
    pub log_likelihood: f64,
    /// Whether the log-likelihood never decreased (by more than 1e-9 relative).
    pub monotone: bool,
}

/// Names the element in errors.
#[derive(Clone, Copy, Debug)]
pub struct Element<'a> {
    pub edge: usize,
    pub points: &'a str,
}

fn kmeans(t: &[f64], d: &[f64], k: usize, rng: &mut Rng) -> Vec<usize> {
    let n = t.len();
    let mean = |x: &[f64]| x.iter().sum::<f64>() / n as f64;
    let std = |x: &[f64], m: f64| {
        let s = (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / n as f64).sqrt();
        if s > 0.0 {
            s
        } else {
            1.0
        }
    };
    let (mt, md) = (mean(t), mean(d));
    let (st, sd) = (std(t, mt), std(d, md));
    let z: Vec<[f64; 2]> = t.iter().zip(d).map(|(a, b)| [(a - mt) / st, (b - md) / sd]).collect();
    let dist2 = |a: &[f64; 2], b: &[f64; 2]| (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
    // k-means++ seeding (Arthur & Vassilvitskii 2007): next centre ∝ squared distance to the nearest.
    let mut centres = vec![z[(rng.uniform() * n as f64) as usize % n]];
    let mut near: Vec<f64> = z.iter().map(|p| dist2(p, &centres[0])).collect();
    while centres.len() < k {
        let total: f64 = near.iter().sum();
        let mut pick = n - 1;
        if total > 0.0 {
            let mut u = rng.uniform() * total;
            for (i, w) in near.iter().enumerate() {
                u -= w;
                if u <= 0.0 {
                    pick = i;
                    break;
                }
            }
        }
        centres.push(z[pick]);
        for (w, p) in near.iter_mut().zip(&z) {
            *w = w.min(dist2(p, &z[pick]));
        }
    }
    let mut label = vec![0usize; n];
    for _ in 0..100 {
        let mut changed = false;
        for (i, p) in z.iter().enumerate() {
            let best = (0..k).min_by(|&a, &b| dist2(p, &centres[a]).total_cmp(&dist2(p, &centres[b]))).unwrap_or(0);
            changed |= best != label[i];
            label[i] = best;
        }
        for (c, centre) in centres.iter_mut().enumerate() {
            let (mut s, mut m) = ([0.0; 2], 0usize);
            for (p, _) in z.iter().zip(&label).filter(|(_, &l)| l == c) {
                s[0] += p[0];
                s[1] += p[1];
                m += 1;
            }
            if m > 0 {
                *centre = [s[0] / m as f64, s[1] / m as f64];
            }
        }
        if !changed {
            break;
        }
    }
    label
}

/// Weighted mean and covariance of (t, d) under responsibilities `r` (the closed-form M-step).
fn moments(t: &[f64], d: &[f64], r: impl Fn(usize) -> f64, n_total: usize) -> (f64, State) {
    let mut m = 0.0;
    let (mut st, mut sd) = (0.0, 0.0);
    for i in 0..t.len() {
        let w = r(i);
        m += w;
        st += w * t[i];
        sd += w * d[i];
    }
    let (mu_t, mu_d) = (st / m, sd / m);
    let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
    for i in 0..t.len() {
        let w = r(i);
        let (x, y) = (t[i] - mu_t, d[i] - mu_d);
        a += w * x * x;
        b += w * x * y;
        c += w * y * y;
    }
    (m, State { weight: m / n_total as f64, mu_t, mu_d, s_tt: a / m, s_td: b / m, s_dd: c / m })
}

/// EM fit of one element's samples `(t[i], d[i])` (§J.2).
pub fn fit(t: &[f64], d: &[f64], o: &GmmOptions, el: Element) -> Result<(Vec<State>, FitReport), MeshError> {
    let n = t.len();
    let k = o.states;
    let mut times: Vec<f64> = t.to_vec();
    times.sort_by(f64::total_cmp);
    times.dedup();
    if k == 0 || k > times.len() {
        return Err(MeshError::GmmTooManyStates {
            edge: el.edge,
            points: el.points.into(),
            states: k,
            distinct: times.len(),
        });
    }
    let var_floor = o.sigma_floor * o.sigma_floor;
    let collapsed = |state: usize, mass: f64| MeshError::GmmCollapsed {
        edge: el.edge,
        points: el.points.into(),
        state,
        mass,
        samples: n,
    };
    // A state must hold at least this responsibility mass (a millionth of one sample's).
    let min_mass = 1e-6;
    let mut rng = Rng::new(o.seed ^ (el.edge as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let label = kmeans(t, d, k, &mut rng);
    let mut states = Vec::with_capacity(k);
    for s in 0..k {
        let (m, mut st) = moments(t, d, |i| if label[i] == s { 1.0 } else { 0.0 }, n);
        if !(m >= 1.0) {
            return Err(collapsed(s, m));
        }
        st.floor(o.time_floor, var_floor);
        states.push(st);
    }
    let mut resp = vec![0.0; n * k];
    let mut prev = f64::NEG_INFINITY;
    let mut report = FitReport { iterations: 0, log_likelihood: prev, monotone: true };
    for it in 1..=o.max_iter {
        // E-step (log-sum-exp per sample).
        let mut ll = 0.0;
        for i in 0..n {
            let row = &mut resp[i * k..(i + 1) * k];
            let mut top = f64::NEG_INFINITY;
            for (s, st) in states.iter().enumerate() {
                row[s] = st.log_joint(t[i], d[i]);
                top = top.max(row[s]);
            }
            let mut z = 0.0;
            for v in row.iter_mut() {
                *v = (*v - top).exp();
                z += *v;
            }
            for v in row.iter_mut() {
                *v /= z;
            }
            ll += top + z.ln();
        }
        if !ll.is_finite() {
            return Err(MeshError::GmmNotFinite { edge: el.edge, points: el.points.into(), iterations: it });
        }
        if ll < prev - 1e-9 * prev.abs() {
            report.monotone = false;
        }
        report.iterations = it;
        report.log_likelihood = ll;
        let converged = prev.is_finite() && (ll - prev).abs() <= o.tol * ll.abs();
        prev = ll;
        if converged {
            break;
        }
        // M-step.
        for (s, st) in states.iter_mut().enumerate() {
            let (m, mut next) = moments(t, d, |i| resp[i * k + s], n);
            if !(m >= min_mass) {
                return Err(collapsed(s, m));
            }
            next.floor(o.time_floor, var_floor);
            *st = next;
        }
    }
    Ok((states, report))
}
