//! Gaussian mixture regression of one element at phase t (docs/methods.md §J.2):
//!
//! ```text
//! h_s(t) = π_s N(t; μ_t,s, Σ_t,s) / Σ_r π_r N(t; μ_t,r, Σ_t,r)
//! m_s(t) = μ_d,s + Σ_dt,s Σ_t,s⁻¹ (t − μ_t,s),     v_s = Σ_d,s − Σ_dt,s² / Σ_t,s
//! d̂(t) = Σ_s h_s m_s,     σ̂²(t) = Σ_s h_s (v_s + m_s²) − d̂²      (law of total variance, §J.2 [choice])
//! ḋ̂(t) = Σ_s (ḣ_s m_s + h_s Σ_dt,s/Σ_t,s),  ḣ_s = h_s (ℓ_s − Σ_r h_r ℓ_r),  ℓ_s = −(t − μ_t,s)/Σ_t,s
//! ```
//! The largest log-weight is found first (stable normalisation); states below 1e-16 of it are
//! skipped. No allocation.

use super::gmm::State;

/// d̂, dd̂/dt (per unit of phase) and σ̂² at one phase.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Regression {
    pub mean: f64,
    pub rate: f64,
    pub var: f64,
}

/// A state in the form the regression evaluates: `log π − ½ log(2πΣ_t)`, `1/Σ_t`, the slope
/// `Σ_dt/Σ_t` and `v = Σ_d − Σ_dt²/Σ_t` precomputed, so a step costs one `exp` per state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Compiled {
    pub log_norm: f64,
    pub mu_t: f64,
    pub inv_tt: f64,
    pub mu_d: f64,
    pub slope: f64,
    pub v: f64,
}

impl From<&State> for Compiled {
    fn from(s: &State) -> Self {
        let slope = s.s_td / s.s_tt;
        Compiled {
            log_norm: s.weight.ln() - 0.5 * (std::f64::consts::TAU * s.s_tt).ln(),
            mu_t: s.mu_t,
            inv_tt: 1.0 / s.s_tt,
            mu_d: s.mu_d,
            slope,
            v: s.s_dd - s.s_td * slope,
        }
    }
}

/// GMR of one element's states at phase `t` (§J.2).
/// (Learning-time form: compiles the states on the way; the controller keeps them compiled.)
pub fn regress(states: &[State], t: f64) -> Regression {
    let mut buf = [Compiled::default(); 64];
    if states.len() <= buf.len() {
        for (b, s) in buf.iter_mut().zip(states) {
            *b = s.into();
        }
        regress_compiled(&buf[..states.len()], t)
    } else {
        regress_compiled(&states.iter().map(Compiled::from).collect::<Vec<_>>(), t)
    }
}

/// States whose log-weight is this far below the largest contribute below 1e-16 of it: skipped.
const NEGLIGIBLE: f64 = -36.8;

/// GMR over compiled states: the largest log-weight first (a pass without `exp`), then the sums,
/// skipping the negligible states.
pub fn regress_compiled(states: &[Compiled], t: f64) -> Regression {
    let log_weight = |s: &Compiled| {
        let x = t - s.mu_t;
        s.log_norm - 0.5 * x * x * s.inv_tt
    };
    let top = states.iter().map(log_weight).fold(f64::NEG_INFINITY, f64::max);
    let mut acc = [0.0f64; 6]; // Σh, Σh m, Σh (v + m²), Σh ℓ, Σh ℓ m, Σh slope
    for s in states {
        let lm = log_weight(s) - top;
        if lm < NEGLIGIBLE {
            continue;
        }
        let h = lm.exp();
        let x = t - s.mu_t;
        let m = s.mu_d + s.slope * x;
        let l = -x * s.inv_tt;
        acc[0] += h;
        acc[1] += h * m;
        acc[2] += h * (s.v + m * m);
        acc[3] += h * l;
        acc[4] += h * l * m;
        acc[5] += h * s.slope;
    }
    let z = acc[0];
    let (hm, hvm, hl, hlm, hslope) = (acc[1] / z, acc[2] / z, acc[3] / z, acc[4] / z, acc[5] / z);
    // Σ ḣ_s m_s = Σ h ℓ m − (Σ h ℓ)(Σ h m).
    Regression { mean: hm, rate: hlm - hl * hm + hslope, var: (hvm - hm * hm).max(0.0) }
}
