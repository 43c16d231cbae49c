//! sEMG envelope → stiffness (docs/methods.md §G, seed 002 §3.1, eqs. 18–22), implemented as written:
//!
//! 1. Envelope per channel (eq. 18, rectified moving average **[choice of §G]**):
//!    `l_t = (1/W) Σ_{i=0}^{W−1} |EMG_{t−i}|`. The low-pass filter is this causal boxcar FIR of length
//!    W: `|H(f)| = |sin(πfW/f_s) / (W sin(πf/f_s))|`, −3 dB at ≈ 0.443 f_s/W (2.2 Hz for the default
//!    W = 40 at the MYO's f_s = 200 Hz), group delay (W−1)/2 samples. **[choice]** For the first W−1
//!    samples, where fewer than W samples exist, the average is over the t+1 available ones (zero
//!    padding would make every recording start relaxed).
//! 2. `κ_t = (1/D) Σ_channels |l_t|` (eq. 19).
//! 3. `κ̄_t = κ_t / κ_max ∈ [0, 1]` (eq. 20). κ_max is a calibration value (e.g. from a maximal
//!    voluntary contraction) if given, else the maximum of κ over the recording; with a given κ_max,
//!    κ̄ is saturated at 1.
//! 4. `c_κ = (1 − e^(−η κ̄)) / (1 + e^(−η κ̄))` (eq. 20; = tanh(ηκ̄/2), so c_κ ∈ [0, tanh(η/2)]: k_max is
//!    approached, not reached: 1 − 6.1e−7 of the range at η = 15).
//! 5. `k_i = c_κ (k_max,i − k_min,i) + k_min,i` for each of the 6 Cartesian axes (eq. 21; first three
//!    N/m, last three N·m/rad), and `K = S_k k` with the diagonal `S_k = diag(selection)` (eq. 22):
//!    as written, an axis with selection 0 gets K = 0 — a caller who wants a constant stiffness on an
//!    unmodulated axis sets k_min = k_max there and selection 1.
//!
//! 6. **[choice]** The profile a skill learns (`prefilter`, default on): c_κ smoothed by a zero-phase
//!    Gaussian of σ = √(ln 2) W / (2π · 0.443) ≈ 0.30 W samples (12 at W = 40), whose −3 dB frequency is
//!    the boxcar's; edges replicated. Why: the boxcar's side lobes (−13 dB) pass the rectified noise
//!    above its bandwidth, the forcing target τ²ÿ amplifies it by (2πf)², and the GPR's maximum
//!    likelihood (§B.3) then calls the forcing term noise (σ_n/σ_f = 8.2) and shrinks the stiffness
//!    plateau to its zero prior (docs/methods.md §G). The Gaussian has no side lobes and leaves the
//!    band below the envelope's bandwidth as it is. `c` stays the eq. 20 value; `k` uses the smoothed one.
//!
//! Defaults: the seed 002 §5.2 values (k ∈ [200, 500] N/m, [10, 20] N·m/rad, η = 15), all axes
//! selected, W = 40 samples **[choice: the seed does not give W]**, the pre-filter on.
use crate::dmp::error::invalid;
use crate::dmp::error::DmpError;

/// Parameters of §G.
#[derive(Clone, Debug, PartialEq)]
pub struct SemgParams {
    /// Moving-average window W in samples (≥ 1).
    pub window: usize,
    /// η of eq. 20 (> 0).
    pub eta: f64,
    /// Calibration κ_max (> 0); `None`: the maximum of κ over the recording.
    pub kappa_max: Option<f64>,
    /// Per-axis k_min, k_max (0 ≤ k_min ≤ k_max): x, y, z in N/m, then rx, ry, rz in N·m/rad.
    pub k_min: [f64; 6],
    pub k_max: [f64; 6],
    /// The diagonal of S_k (finite, ≥ 0; usually 0 or 1).
    pub selection: [f64; 6],
    /// Smooth c_κ for learning (step 6 of the module docs; default true).
    pub prefilter: bool,
}

impl Default for SemgParams {
    fn default() -> Self {
        Self {
            window: 40,
            eta: 15.0,
            kappa_max: None,
            k_min: [200.0, 200.0, 200.0, 10.0, 10.0, 10.0],
            k_max: [500.0, 500.0, 500.0, 20.0, 20.0, 20.0],
            selection: [1.0; 6],
            prefilter: true,
        }
    }
}

impl SemgParams {
    /// W from a window length in seconds at sampling rate `fs` (rounded, at least 1).
    pub fn window_from_seconds(seconds: f64, fs: f64) -> Result<usize, DmpError> {
        if !(seconds > 0.0) || !(fs > 0.0) || !seconds.is_finite() || !fs.is_finite() {
            return Err(invalid!("sEMG", "window {seconds} s at {fs} Hz: both must be positive and finite"));
        }
        Ok(((seconds * fs).round() as usize).max(1))
    }

    pub fn check(&self) -> Result<(), DmpError> {
        if self.window == 0 {
            return Err(invalid!("sEMG", "window W = 0 (at least 1 sample)"));
        }
        if !(self.eta > 0.0) || !self.eta.is_finite() {
            return Err(invalid!("sEMG", "eta = {} must be positive and finite", self.eta));
        }
        if let Some(k) = self.kappa_max {
            if !(k > 0.0) || !k.is_finite() {
                return Err(invalid!("sEMG", "kappa_max = {k} must be positive and finite"));
            }
        }
        for i in 0..6 {
            let (lo, hi) = (self.k_min[i], self.k_max[i]);
            if !(lo >= 0.0) || !lo.is_finite() || !(hi >= lo) || !hi.is_finite() {
                return Err(invalid!(
                    "sEMG",
                    "axis {i}: need 0 <= k_min <= k_max (finite), got k_min = {lo}, k_max = {hi}"
                ));
            }
            if !(self.selection[i] >= 0.0) || !self.selection[i].is_finite() {
                return Err(invalid!("sEMG", "selection[{i}] = {} must be finite and non-negative", self.selection[i]));
            }
        }
        Ok(())
    }
}

/// Result of [`stiffness`]: per sample t, the activation κ_t (eq. 19), κ̄_t, c_κ,t and `K[t]` (the
/// diagonal of K = S_k k, eq. 22).
#[derive(Clone, Debug, PartialEq)]
pub struct SemgStiffness {
    pub kappa: Vec<f64>,
    pub kappa_max: f64,
    pub kappa_bar: Vec<f64>,
    pub c: Vec<f64>,
    pub k: Vec<[f64; 6]>,
}

fn check_channels<C: AsRef<[f64]>>(channels: &[C]) -> Result<usize, DmpError> {
    let first = channels.first().ok_or(invalid!("sEMG", "no channels"))?.as_ref();
    let n = first.len();
    if n == 0 {
        return Err(invalid!("sEMG", "channel 0 is empty"));
    }
    for (c, ch) in channels.iter().enumerate() {
        let ch = ch.as_ref();
        if ch.len() != n {
            return Err(invalid!("sEMG", "channel {c} has {} samples, channel 0 has {n}", ch.len()));
        }
        if let Some(k) = ch.iter().position(|v| !v.is_finite()) {
            return Err(invalid!("sEMG", "channel {c}, sample {k}: {} is not finite", ch[k]));
        }
    }
    Ok(n)
}

/// Envelope of one raw channel (eq. 18, step 1 of the module docs).
pub fn envelope(raw: &[f64], window: usize) -> Result<Vec<f64>, DmpError> {
    check_channels(&[raw])?;
    if window == 0 {
        return Err(invalid!("sEMG", "window W = 0 (at least 1 sample)"));
    }
    let mut out = Vec::with_capacity(raw.len());
    let mut sum = 0.0;
    for t in 0..raw.len() {
        sum += raw[t].abs();
        if t >= window {
            sum -= raw[t - window].abs();
        }
        // Re-sum exactly every window to keep the running sum from drifting.
        if t % 4096 == 4095 {
            sum = raw[t + 1 - window.min(t + 1)..=t].iter().map(|v| v.abs()).sum();
        }
        out.push(sum / window.min(t + 1) as f64);
    }
    Ok(out)
}

/// −3 dB frequency of the W-sample boxcar in units of f_s/W (§G step 1).
pub const BOXCAR_CUTOFF: f64 = 0.443;

/// σ (samples) of the step-6 Gaussian whose −3 dB frequency (`√(ln 2)/(2πσ)` · f_s) is the W-sample
/// boxcar's (`BOXCAR_CUTOFF` · f_s/W).
pub fn prefilter_sigma(window: usize) -> f64 {
    std::f64::consts::LN_2.sqrt() * window as f64 / (2.0 * std::f64::consts::PI * BOXCAR_CUTOFF)
}

/// Zero-phase Gaussian smoothing of `x` with standard deviation `sigma` samples (kernel cut at ±4σ,
/// weights normalised, edges replicated): §G step 6. `sigma` < 0.5 returns `x` unchanged.
pub fn gaussian_smooth(x: &[f64], sigma: f64) -> Vec<f64> {
    if !(sigma >= 0.5) || x.is_empty() {
        return x.to_vec();
    }
    let half = (4.0 * sigma).ceil() as usize;
    let w: Vec<f64> = (0..=half).map(|i| (-0.5 * (i as f64 / sigma).powi(2)).exp()).collect();
    let norm = w[0] + 2.0 * w[1..].iter().sum::<f64>();
    let last = x.len() - 1;
    (0..x.len())
        .map(|t| {
            let mut acc = w[0] * x[t];
            for (i, wi) in w.iter().enumerate().skip(1) {
                acc += wi * (x[t.saturating_sub(i)] + x[(t + i).min(last)]);
            }
            acc / norm
        })
        .collect()
}

/// The stiffness index of eq. 20: `c = (1 − e^(−ηκ̄)) / (1 + e^(−ηκ̄))`.
pub fn stiffness_index(kappa_bar: f64, eta: f64) -> f64 {
    let e = (-eta * kappa_bar).exp();
    (1.0 - e) / (1.0 + e)
}

/// Raw sEMG channels (`channels[c][t]`, equal lengths) → stiffness per sample (eqs. 18–22).
pub fn stiffness<C: AsRef<[f64]>>(channels: &[C], p: &SemgParams) -> Result<SemgStiffness, DmpError> {
    let n = check_channels(channels)?;
    p.check()?;
    let d = channels.len() as f64;
    let mut kappa = vec![0.0; n];
    for ch in channels {
        for (k, l) in kappa.iter_mut().zip(envelope(ch.as_ref(), p.window)?) {
            *k += l.abs() / d;
        }
    }
    let kappa_max = match p.kappa_max {
        Some(k) => k,
        None => {
            let m = kappa.iter().fold(0.0f64, |m, &k| m.max(k));
            if !(m > 0.0) {
                return Err(invalid!("sEMG", "every channel is zero, so kappa_max = 0 and the normalised activation is undefined (give kappa_max)"));
            }
            m
        }
    };
    let kappa_bar: Vec<f64> = kappa.iter().map(|k| (k / kappa_max).clamp(0.0, 1.0)).collect();
    let c: Vec<f64> = kappa_bar.iter().map(|&kb| stiffness_index(kb, p.eta)).collect();
    let learned = if p.prefilter { gaussian_smooth(&c, prefilter_sigma(p.window)) } else { c.clone() };
    let k = learned
        .iter()
        .map(|&ci| std::array::from_fn(|i| p.selection[i] * (ci * (p.k_max[i] - p.k_min[i]) + p.k_min[i])))
        .collect();
    Ok(SemgStiffness { kappa, kappa_max, kappa_bar, c, k })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn envelope_is_the_rectified_causal_moving_average() {
        let raw = [1.0, -3.0, 2.0, -2.0, 0.0, 4.0];
        let e = envelope(&raw, 3).unwrap();
        // t = 0: |1|/1; t = 1: (1+3)/2; t = 2: (1+3+2)/3; t = 3: (3+2+2)/3; t = 4: (2+2+0)/3; t = 5: (2+0+4)/3.
        let want = [1.0, 2.0, 2.0, 7.0 / 3.0, 4.0 / 3.0, 2.0];
        for (a, b) in e.iter().zip(want) {
            assert!((a - b).abs() < 1e-15, "{e:?}");
        }
        assert_eq!(envelope(&raw, 1).unwrap(), raw.map(f64::abs).to_vec());
        // A long window averages everything seen so far.
        let e = envelope(&raw, 100).unwrap();
        assert!((e[5] - 12.0 / 6.0).abs() < 1e-15);
        // Long signals: the running sum does not drift.
        let long: Vec<f64> = (0..100_000).map(|k| ((k * 7919) % 1000) as f64 * 1e-3 - 0.5).collect();
        let e = envelope(&long, 50).unwrap();
        let exact: f64 = long[99_950..].iter().map(|v| v.abs()).sum::<f64>() / 50.0;
        assert!((e[99_999] - exact).abs() < 1e-13);
    }

    /// Hand-computed: 2 channels, W = 2, κ_max = 2 given, η = 2, one axis range [100, 300].
    #[test]
    fn stiffness_matches_hand_computation() {
        let ch = [vec![2.0, -2.0, 0.0], vec![0.0, 2.0, 4.0]];
        let p = SemgParams {
            window: 2,
            eta: 2.0,
            kappa_max: Some(2.0),
            k_min: [100.0; 6],
            k_max: [300.0; 6],
            selection: [1.0, 0.0, 1.0, 1.0, 1.0, 0.5],
            prefilter: false,
        };
        let s = stiffness(&ch, &p).unwrap();
        // l(ch0) = [2, 2, 1], l(ch1) = [0, 1, 3] → κ = [1, 1.5, 2] → κ̄ = [0.5, 0.75, 1].
        assert_eq!(s.kappa, vec![1.0, 1.5, 2.0]);
        assert_eq!(s.kappa_bar, vec![0.5, 0.75, 1.0]);
        for (t, kb) in [0.5f64, 0.75, 1.0].into_iter().enumerate() {
            let c = (1.0 - (-2.0 * kb).exp()) / (1.0 + (-2.0 * kb).exp());
            assert!((s.c[t] - c).abs() < 1e-15 && (s.c[t] - kb.tanh()).abs() < 1e-15);
            let k = 100.0 + 200.0 * c;
            assert!((s.k[t][0] - k).abs() < 1e-12);
            assert_eq!(s.k[t][1], 0.0);
            assert!((s.k[t][5] - 0.5 * k).abs() < 1e-12);
        }
        // c at κ̄ = 0.5, η = 2 is tanh(0.5) = 0.46211715726: k = 192.42343145.
        assert!((s.k[0][0] - 192.423_431_452_4).abs() < 1e-9, "{}", s.k[0][0]);
    }

    /// Limits: rest (κ̄ = 0) gives k_min exactly; the strongest activation of the recording gives
    /// κ̄ = 1 and k within 1e-6 of k_max at η = 15; κ above a given κ_max saturates; k is monotone in κ.
    #[test]
    fn limiting_cases() {
        let p = SemgParams { prefilter: false, ..SemgParams::default() };
        let mut ch = vec![vec![0.0; 200]; 8];
        for c in ch.iter_mut() {
            for (t, v) in c.iter_mut().enumerate().skip(100) {
                *v = if t % 2 == 0 { 1.0 } else { -1.0 } * (t - 99) as f64;
            }
        }
        let s = stiffness(&ch, &p).unwrap();
        assert_eq!(s.k[0], p.k_min);
        assert_eq!(s.kappa_bar[199], 1.0);
        for i in 0..6 {
            assert!(p.k_max[i] - s.k[199][i] < 1e-6 * (p.k_max[i] - p.k_min[i]) * 1.1);
            assert!(s.k[199][i] < p.k_max[i]);
        }
        assert!(s.k.windows(2).all(|w| w[1][0] >= w[0][0]));
        let sat = stiffness(&ch, &SemgParams { kappa_max: Some(10.0), ..p.clone() }).unwrap();
        assert_eq!(sat.kappa_bar[199], 1.0);
        assert!(sat.kappa[199] > 10.0);
        assert!((stiffness_index(1.0, 15.0) - (7.5f64).tanh()).abs() < 1e-15);
        assert_eq!(stiffness_index(0.0, 15.0), 0.0);
    }

    /// Step 6: σ = 11.96 samples at W = 40 (−3 dB at the boxcar's 2.2 Hz at 200 Hz); the smoother keeps
    /// constants and a linear ramp away from the edges and attenuates a sine at the boxcar's first
    /// side lobe (1.43 f_s/W = 7.15 Hz, which the boxcar passes at −13 dB) to 2.7 %, while a 0.5 Hz
    /// sine keeps 98.3 % of its amplitude; with the pre-filter the stiffness of a rest-then-activation recording
    /// is still k_min at rest and monotone, and the plateau keeps its level.
    #[test]
    fn prefilter_keeps_the_band_and_removes_the_side_lobes() {
        let sigma = prefilter_sigma(40);
        assert!((sigma - 11.964).abs() < 1e-3, "{sigma}");
        let f_3db = std::f64::consts::LN_2.sqrt() / (2.0 * std::f64::consts::PI * sigma) * 200.0;
        assert!((f_3db - 0.443 * 200.0 / 40.0).abs() < 1e-12);
        let c = gaussian_smooth(&[0.7; 100], sigma);
        assert!(c.iter().all(|v| (v - 0.7).abs() < 1e-15), "{c:?}");
        let ramp: Vec<f64> = (0..200).map(|t| t as f64).collect();
        let s = gaussian_smooth(&ramp, sigma);
        assert!((60..140).all(|t| (s[t] - ramp[t]).abs() < 1e-10));
        let sine =
            |f: f64| (0..2000).map(|t| (2.0 * std::f64::consts::PI * f * t as f64 / 200.0).sin()).collect::<Vec<_>>();
        let amp = |x: &[f64]| x[500..1500].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let (lobe, band) = (amp(&gaussian_smooth(&sine(7.15), sigma)), amp(&gaussian_smooth(&sine(0.5), sigma)));
        assert!(lobe < 0.03, "{lobe}"); // measured 0.0270 (Gaussian: exp(−(2π · 7.15/200 · σ)²/2) = 0.0265)
        assert!(band > 0.98, "{band}"); // measured 0.9825
        assert_eq!(gaussian_smooth(&[1.0, 2.0], 0.1), vec![1.0, 2.0]);

        let p = SemgParams::default();
        let mut ch = vec![vec![0.0; 400]; 8];
        for c in ch.iter_mut() {
            for (t, v) in c.iter_mut().enumerate().skip(100) {
                *v = if t % 2 == 0 { 1.0 } else { -1.0 };
            }
        }
        let s = stiffness(&ch, &p).unwrap();
        assert_eq!(s.k[0], p.k_min);
        assert!(s.k.windows(2).all(|w| w[1][0] >= w[0][0]));
        assert!(p.k_max[0] - s.k[399][0] < 1e-6 * (p.k_max[0] - p.k_min[0]));
    }

    #[test]
    fn errors_name_what_is_wrong() {
        let p = SemgParams::default();
        let none: [Vec<f64>; 0] = [];
        assert!(stiffness(&none, &p).unwrap_err().to_string().contains("no channels"));
        assert!(stiffness(&[Vec::<f64>::new()], &p).unwrap_err().to_string().contains("channel 0 is empty"));
        let e = stiffness(&[vec![1.0, 2.0], vec![1.0]], &p).unwrap_err().to_string();
        assert!(e.contains("channel 1 has 1 samples, channel 0 has 2"), "{e}");
        let e = stiffness(&[vec![1.0, 2.0], vec![1.0, f64::NAN]], &p).unwrap_err().to_string();
        assert!(e.contains("channel 1, sample 1"), "{e}");
        let e = stiffness(&[vec![0.0; 5]], &p).unwrap_err().to_string();
        assert!(e.contains("kappa_max = 0"), "{e}");
        let e = stiffness(&[vec![1.0; 5]], &SemgParams { window: 0, ..p.clone() }).unwrap_err().to_string();
        assert!(e.contains("window"), "{e}");
        let e = stiffness(&[vec![1.0; 5]], &SemgParams { eta: -1.0, ..p.clone() }).unwrap_err().to_string();
        assert!(e.contains("eta"), "{e}");
        let mut q = p.clone();
        q.k_min[4] = 30.0;
        let e = stiffness(&[vec![1.0; 5]], &q).unwrap_err().to_string();
        assert!(e.contains("axis 4"), "{e}");
        let e = stiffness(&[vec![1.0; 5]], &SemgParams { kappa_max: Some(0.0), ..p.clone() }).unwrap_err().to_string();
        assert!(e.contains("kappa_max"), "{e}");
        assert_eq!(SemgParams::window_from_seconds(0.2, 200.0).unwrap(), 40);
        assert!(SemgParams::window_from_seconds(0.0, 200.0).is_err());
    }
}
