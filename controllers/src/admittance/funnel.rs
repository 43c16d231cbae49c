//! Prescribed-performance funnel and log-barrier terms (docs/methods.md §F.4–F.6), with the explicit
//! handling of the barrier's approach and violation that §F.10 asks for.
//!
//! ```text
//! k_a(t) = (k₀ − k_∞) e^(−a t) + k_∞,   b = 1/μ₁ (e ≥ 0) or 1/μ₂ (e < 0),   ρ = b k_a
//! K_v1 = pow(e, 2γ−1) / (ρ² − e²)^(γ−1),   K_v2 = e / (ρ² − e²),   V₁ = ½ ln(ρ²/(ρ² − e²))
//! ```
//! # Approach and violation [choice]
//! `ρ² − e²` → 0 at the funnel boundary, so K_v2 and V₁ grow without bound and beyond it they are
//! undefined (negative log argument, NaN powers). The barrier terms are therefore evaluated at the
//! clamped error `e_c = sign(e) · min(|e|, (1 − ε) ρ)` (ε = `barrier_eps`, default 0.01):
//! * inside `(1 − ε)ρ` nothing changes (exactly the seed's law);
//! * in the band `(1 − ε)ρ ≤ |e| < ρ` ("near") and beyond `|e| ≥ ρ` ("violation") the barrier
//!   terms stay at their value on the inner edge of the band — the largest restoring action the law
//!   produces (K_v2 ≈ 1/(2ερ) there, far more than any torque limit allows on these arms), always
//!   pointing back into the funnel. This is the documented fallback law: it is continuous in e, it
//!   is finite, and the linear terms (K₁e₁, c ė₁, K₂ s) keep using the true error.
//!
//! Both conditions are reported per joint (flags and counters) so the FMU can log them.

use super::error::ConfigError;

/// `pow(v, p) = sign(v)|v|^p` (odd power, §F.4).
#[inline]
pub fn spow(v: f64, p: f64) -> f64 {
    if v == 0.0 {
        0.0
    } else {
        v.signum() * v.abs().powf(p)
    }
}

/// Funnel parameters (§F.9 defaults: k₀ = 0.2, k_∞ = 0.05, a = 1, μ₁ = μ₂ = 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FunnelParams<const N: usize = 7> {
    pub k0: f64,
    pub k_inf: f64,
    /// Decay rate a [1/s].
    pub a: f64,
    /// μ_{i1}: b = 1/μ₁ for e ≥ 0.
    pub mu1: [f64; N],
    /// μ_{i2}: b = 1/μ₂ for e < 0.
    pub mu2: [f64; N],
    /// ε of the clamp (module notes), in (0, 1). Default 0.01.
    pub barrier_eps: f64,
}

impl<const N: usize> Default for FunnelParams<N> {
    fn default() -> Self {
        FunnelParams { k0: 0.2, k_inf: 0.05, a: 1.0, mu1: [1.0; N], mu2: [1.0; N], barrier_eps: 0.01 }
    }
}

impl<const N: usize> FunnelParams<N> {
    pub fn check(&self) -> Result<(), ConfigError> {
        let pos = |x: f64| x.is_finite() && x > 0.0;
        if !(pos(self.k0) && pos(self.k_inf) && self.a.is_finite() && self.a >= 0.0) {
            return Err(ConfigError::rule("funnel", "k0, k_inf must be > 0 and a >= 0, all finite"));
        }
        if !self.mu1.iter().chain(&self.mu2).all(|&m| pos(m)) {
            return Err(ConfigError::rule("funnel", "mu1, mu2 must be > 0 and finite"));
        }
        if !(self.barrier_eps > 0.0 && self.barrier_eps < 1.0) {
            return Err(ConfigError::rule("funnel", "barrier_eps must be in (0, 1)"));
        }
        Ok(())
    }

    /// (k_a, k̇_a) at time t since the funnel started (t < 0 is treated as 0).
    pub fn k_a(&self, t: f64) -> (f64, f64) {
        let d = (-self.a * t.max(0.0)).exp() * (self.k0 - self.k_inf);
        (d + self.k_inf, -self.a * d)
    }

    /// b_i for the sign of e (asymmetric funnel).
    pub fn b(&self, i: usize, e: f64) -> f64 {
        if e >= 0.0 {
            1.0 / self.mu1[i]
        } else {
            1.0 / self.mu2[i]
        }
    }
}

/// The barrier terms of one joint at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Barrier {
    /// ρ = b k_a.
    pub rho: f64,
    /// ρ̇ = b k̇_a.
    pub rho_dot: f64,
    /// The clamped error e_c used in the barrier terms.
    pub e_c: f64,
    /// ρ² − e_c² (> 0 always).
    pub gap: f64,
    pub k_v1: f64,
    pub k_v2: f64,
    /// ½ ln(ρ²/(ρ² − e_c²)).
    pub v1: f64,
    /// (1 − ε)ρ ≤ |e| < ρ.
    pub near: bool,
    /// |e| ≥ ρ.
    pub violation: bool,
}

/// Barrier terms of joint i for error e with (k_a, k̇_a), γ of §F.5.
pub fn barrier<const N: usize>(p: &FunnelParams<N>, i: usize, e: f64, k_a: f64, k_a_dot: f64, gamma: f64) -> Barrier {
    barrier_widened(p, i, e, k_a, k_a_dot, gamma, (0.0, 0.0))
}

/// The same in the funnel widened by (χ₁, χ̇₁) of the anti-windup system (§F.11):
/// ρ = b k_a + χ₁, ρ̇ = b k̇_a + χ̇₁ (adding the widening 0 leaves ρ and ρ̇ bit-identical).
pub fn barrier_widened<const N: usize>(
    p: &FunnelParams<N>,
    i: usize,
    e: f64,
    k_a: f64,
    k_a_dot: f64,
    gamma: f64,
    (w, w_dot): (f64, f64),
) -> Barrier {
    let b = p.b(i, e);
    let rho = b * k_a + w;
    let lim = (1.0 - p.barrier_eps) * rho;
    let e_c = e.clamp(-lim, lim);
    let gap = rho * rho - e_c * e_c;
    Barrier {
        rho,
        rho_dot: b * k_a_dot + w_dot,
        e_c,
        gap,
        // pow(e, 2γ−1)/(ρ²−e²)^(γ−1) = pow(e, 2γ−1)·(ρ²−e²)^(1−γ)
        k_v1: spow(e_c, 2.0 * gamma - 1.0) * gap.powf(1.0 - gamma),
        k_v2: e_c / gap,
        v1: 0.5 * (rho * rho / gap).ln(),
        near: e.abs() >= lim && e.abs() < rho,
        violation: e.abs() >= rho,
    }
}
