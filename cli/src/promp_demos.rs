//! End-effector demonstrations for ProMP learning (docs/methods.md §H.1): CSV `t,x,y,z` files read by
//! [`crate::demo`] (errors name file, line and column), resampled to evenly spaced times.
//!
//! Why resample: the ProMP learner places sample i of a demo at normalised time i/(T − 1), which is
//! right only for even sampling; recorded data often has jitter or gaps. Linear interpolation onto
//! the same number of evenly spaced times keeps evenly sampled files unchanged (up to round-off).

use crate::demo;

/// One arm's demonstration: positions at evenly spaced times and its duration (s).
pub struct ArmDemo {
    pub path: String,
    pub positions: Vec<[f64; 3]>,
    pub duration: f64,
}

/// `p` sampled at times `t` (strictly increasing), linearly interpolated at `n` even times.
pub fn resample(t: &[f64], p: &[[f64; 3]], n: usize) -> Vec<[f64; 3]> {
    let (t0, t1) = (t[0], t[t.len() - 1]);
    let mut k = 0;
    (0..n)
        .map(|i| {
            let ti = t0 + (t1 - t0) * i as f64 / (n - 1) as f64;
            while k + 2 < t.len() && t[k + 1] < ti {
                k += 1;
            }
            let a = ((ti - t[k]) / (t[k + 1] - t[k])).clamp(0.0, 1.0);
            std::array::from_fn(|d| p[k][d] + a * (p[k + 1][d] - p[k][d]))
        })
        .collect()
}

/// Reads a `t,x,y,z` demonstration; `samples` = None keeps its sample count.
pub fn read(path: &str, samples: Option<usize>) -> Result<ArmDemo, String> {
    let d = demo::read(path)?;
    let p = d
        .position
        .as_ref()
        .ok_or_else(|| format!("{path}:1: a ProMP demonstration needs the columns t,x,y,z; x,y,z are missing"))?;
    let n = samples.unwrap_or(d.t.len());
    Ok(ArmDemo { path: path.to_string(), positions: resample(&d.t, p, n), duration: d.t[d.t.len() - 1] - d.t[0] })
}

#[cfg(test)]
mod tests {
    #[test]
    fn resampling_keeps_even_samples_and_interpolates_uneven_ones() {
        let t = [0.0, 0.1, 0.3, 0.4];
        let p = [[0.0, 0.0, 0.0], [1.0, 2.0, 3.0], [3.0, 6.0, 9.0], [4.0, 8.0, 12.0]];
        let r = super::resample(&t, &p, 5);
        for (i, q) in r.iter().enumerate() {
            let want = 10.0 * 0.1 * i as f64;
            assert!((q[0] - want).abs() < 1e-12 && (q[2] - 3.0 * want).abs() < 1e-12, "{i}: {q:?}");
        }
        let even = super::resample(&[0.0, 0.5, 1.0], &[[1.0; 3], [2.0; 3], [5.0; 3]], 3);
        assert_eq!(even, vec![[1.0; 3], [2.0; 3], [5.0; 3]]);
    }
}
