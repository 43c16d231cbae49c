//! Positivity-preserving encoding of stiffness profiles for a DMP (issue 4: "stiffness DMPs that keep
//! K positive"; the profiles come from §G or from `k_*` columns).
//!
//! **[choice] Shifted log map.** A DMP (or GPR forcing term) learns `y = ln((K − K_min)/K_unit)` and the
//! stream is `K = K_min + K_unit·e^y`, with `K_min > 0` a floor *strictly below* every demonstrated K and
//! K_unit = 1 (the stiffness unit: N/m or N·m/rad). Any real y decodes to K > K_min > 0, whatever the
//! DMP does (overshoot, generalisation to a new goal, a bad forcing term), so the impedance controller
//! downstream never sees a non-positive stiffness. Why the log and not a clamp or softplus: a clamp is
//! not differentiable (K̇ jumps), and the log makes the DMP's error relative (an error ε in y is a
//! factor e^ε on K − K_min), which suits stiffness ranges that span factors (200–500 N/m, 10–20
//! N·m/rad) better than an absolute error. Why the shift: every smooth bijection ℝ → (K_min, ∞) sends
//! K_min to −∞, and §G gives exactly k_min at rest, so K_min must lie below the data; the default
//! [`StiffnessEncoding::for_profiles`] takes half of the smallest demonstrated value.
//!
//! Derivatives for streaming K̇, K̈ from the DMP's (y, ẏ, ÿ): `dK/dy = e^y = K − K_min`,
//! `K̇ = e^y ẏ`, `K̈ = e^y (ÿ + ẏ²)` ([`StiffnessEncoding::decode_rates`]).
//!
//! Extremes: y is clamped to at most [`Y_MAX`] = 700 (K finite), and a NaN y decodes to K_min
//! (the compliant floor, never NaN) — a NaN there is a bug upstream, but the stream stays a stiffness.
use crate::dmp::error::invalid;
use crate::dmp::error::DmpError;

/// Largest y decoded as is (e^700 ≈ 1e304; larger y are clamped so that K stays finite).
pub const Y_MAX: f64 = 700.0;

#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StiffnessEncoding {
    /// The floor K_min > 0 (same unit as K).
    pub k_min: f64,
}

impl StiffnessEncoding {
    pub fn new(k_min: f64) -> Result<Self, DmpError> {
        if !(k_min > 0.0) || !k_min.is_finite() {
            return Err(invalid!("stiffness encoding", "K_min = {k_min} must be positive and finite"));
        }
        Ok(Self { k_min })
    }

    /// K_min = `fraction` × the smallest value of all profiles (`fraction` in (0, 1); 0.5 is a good
    /// default). Errors on empty, non-finite or non-positive profiles.
    pub fn for_profiles(profiles: &[&[f64]], fraction: f64) -> Result<Self, DmpError> {
        if !(fraction > 0.0 && fraction < 1.0) {
            return Err(invalid!("stiffness encoding", "fraction = {fraction} must be in (0, 1)"));
        }
        let mut min = f64::INFINITY;
        for (p, prof) in profiles.iter().enumerate() {
            if prof.is_empty() {
                return Err(invalid!("stiffness encoding", "profile {p} is empty"));
            }
            for (k, &v) in prof.iter().enumerate() {
                if !(v > 0.0) || !v.is_finite() {
                    return Err(invalid!(
                        "stiffness encoding",
                        "profile {p}, sample {k}: K = {v} must be positive and finite"
                    ));
                }
                min = min.min(v);
            }
        }
        if profiles.is_empty() {
            return Err(invalid!("stiffness encoding", "no profiles"));
        }
        Self::new(fraction * min)
    }

    /// y = ln(K − K_min); K must be finite and > K_min.
    pub fn encode(&self, k: f64) -> Result<f64, DmpError> {
        if !(k > self.k_min) || !k.is_finite() {
            return Err(invalid!(
                "stiffness encoding",
                "K = {k} is not above the floor K_min = {} (choose a lower K_min)",
                self.k_min
            ));
        }
        Ok((k - self.k_min).ln())
    }

    /// [`encode`](Self::encode) of a whole profile; the error names the sample.
    pub fn encode_profile(&self, k: &[f64]) -> Result<Vec<f64>, DmpError> {
        k.iter().enumerate().map(|(i, &v)| self.encode(v).map_err(|e| e.context(format!("sample {i}")))).collect()
    }

    /// K = K_min + e^min(y, Y_MAX) (≥ K_min for every y, equal only where e^y is below the rounding of
    /// K_min; NaN → K_min). No allocation.
    #[inline]
    pub fn decode(&self, y: f64) -> f64 {
        if y.is_nan() {
            return self.k_min;
        }
        self.k_min + y.min(Y_MAX).exp()
    }

    /// dK/dy = e^y at y.
    #[inline]
    pub fn dk_dy(&self, y: f64) -> f64 {
        if y.is_nan() {
            0.0
        } else {
            y.min(Y_MAX).exp()
        }
    }

    /// (K, K̇, K̈) from the DMP's (y, ẏ, ÿ): `K̇ = e^y ẏ`, `K̈ = e^y (ÿ + ẏ²)`. No allocation.
    #[inline]
    pub fn decode_rates(&self, y: f64, yd: f64, ydd: f64) -> (f64, f64, f64) {
        let e = self.dk_dy(y);
        (self.decode(y), e * yd, e * (ydd + yd * yd))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn any_y_decodes_to_at_least_k_min() {
        let enc = StiffnessEncoding::new(100.0).unwrap();
        let mut y = -1e300;
        while y < 1e300 {
            for s in [y, -y] {
                let k = enc.decode(s);
                assert!(k >= enc.k_min && k > 0.0 && k.is_finite(), "y = {s}: K = {k}");
            }
            y = if y.abs() < 1e-3 {
                1e-3
            } else if y < 0.0 {
                y / 7.0
            } else {
                y * 7.0
            };
        }
        for s in [f64::NEG_INFINITY, f64::INFINITY, f64::NAN, f64::MIN, f64::MAX, 0.0, -0.0, Y_MAX, Y_MAX + 1.0] {
            let k = enc.decode(s);
            assert!(k >= enc.k_min && k.is_finite(), "y = {s}: K = {k}");
        }
        // Strictly above the floor wherever e^y is above the rounding of K_min.
        assert!(enc.decode(-30.0) > enc.k_min);
    }

    #[test]
    fn round_trip_and_derivatives() {
        let prof = [200.0, 250.0, 499.9, 320.0];
        let enc = StiffnessEncoding::for_profiles(&[&prof, &[210.0, 400.0]], 0.5).unwrap();
        assert_eq!(enc.k_min, 100.0);
        let y = enc.encode_profile(&prof).unwrap();
        for (k, yi) in prof.iter().zip(&y) {
            assert!((enc.decode(*yi) - k).abs() < 1e-12 * k);
        }
        // Derivatives against central differences of decode.
        let (y0, yd, ydd) = (1.3, 0.7, -2.1);
        let h = 1e-5;
        let (k, kd, kdd) = enc.decode_rates(y0, yd, ydd);
        let path = |t: f64| enc.decode(y0 + yd * t + 0.5 * ydd * t * t);
        assert!((k - path(0.0)).abs() < 1e-12);
        assert!((kd - (path(h) - path(-h)) / (2.0 * h)).abs() < 1e-6 * kd.abs());
        assert!((kdd - (path(h) - 2.0 * path(0.0) + path(-h)) / (h * h)).abs() < 1e-3 * kdd.abs().max(1.0));
        assert!((enc.dk_dy(y0) - (k - enc.k_min)).abs() < 1e-12);
    }

    #[test]
    fn errors_name_what_is_wrong() {
        assert!(StiffnessEncoding::new(0.0).unwrap_err().to_string().contains("K_min = 0"));
        let enc = StiffnessEncoding::new(10.0).unwrap();
        let e = enc.encode_profile(&[20.0, 10.0]).unwrap_err().to_string();
        assert!(e.contains("sample 1") && e.contains("not above the floor"), "{e}");
        let e = StiffnessEncoding::for_profiles(&[&[1.0], &[2.0, -1.0]], 0.5).unwrap_err().to_string();
        assert!(e.contains("profile 1, sample 1"), "{e}");
        assert!(StiffnessEncoding::for_profiles(&[], 0.5).unwrap_err().to_string().contains("no profiles"));
        assert!(StiffnessEncoding::for_profiles(&[&[1.0]], 1.0).unwrap_err().to_string().contains("fraction"));
    }
}
