//! Gaussian mixture regression of one element at phase t (docs/methods.md §J.2):
//!
//! ```text
//! h_s(t) = π_s N(t; μ_t,s, Σ_t,s) / Σ_r π_r N(t; μ_t,r, Σ_t,r)
//! m_s(t) = μ_d,s + Σ_dt,s Σ_t,s⁻¹ (t − μ_t,s),     v_s = Σ_d,s − Σ_dt,s² / Σ_t,s
//! d̂(t) = Σ_s h_s m_s,     σ̂²(t) = Σ_s h_s (v_s + m_s²) − d̂²      (law of total variance, §J.2 [choice])
//! ḋ̂(t) = Σ_s (ḣ_s m_s + h_s Σ_dt,s/Σ_t,s),  ḣ_s = h_s (ℓ_s − Σ_r h_r ℓ_r),  ℓ_s = −(t − μ_t,s)/Σ_t,s
//! ```
//! Two passes over the states (the largest log-weight first, for a stable normalisation); no allocation.

use super::gmm::State;

/// d̂, dd̂/dt (per unit of phase) and σ̂² at one phase.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Regression {
    pub mean: f64,
    pub rate: f64,
    pub var: f64,
}

fn log_marginal(s: &State, t: f64) -> f64 {
    let x = t - s.mu_t;
    s.weight.ln() - 0.5 * (std::f64::consts::TAU * s.s_tt).ln() - 0.5 * x * x / s.s_tt
}

/// GMR of one element's states at phase `t` (§J.2).
pub fn regress(states: &[State], t: f64) -> Regression {
    let top = states.iter().map(|s| log_marginal(s, t)).fold(f64::NEG_INFINITY, f64::max);
    let (mut z, mut hm, mut hvm, mut hl, mut hlm, mut hslope) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for s in states {
        let h = (log_marginal(s, t) - top).exp();
        let slope = s.s_td / s.s_tt;
        let m = s.mu_d + slope * (t - s.mu_t);
        let v = s.s_dd - s.s_td * slope;
        let l = -(t - s.mu_t) / s.s_tt;
        z += h;
        hm += h * m;
        hvm += h * (v + m * m);
        hl += h * l;
        hlm += h * l * m;
        hslope += h * slope;
    }
    let (hm, hvm, hl, hlm, hslope) = (hm / z, hvm / z, hl / z, hlm / z, hslope / z);
    // Σ ḣ_s m_s = Σ h ℓ m − (Σ h ℓ)(Σ h m).
    Regression { mean: hm, rate: hlm - hl * hm + hslope, var: (hvm - hm * hm).max(0.0) }
}
