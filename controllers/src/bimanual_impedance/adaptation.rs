//! Stiffness adaptation from the encoded environment stiffness (docs/methods.md §E.5, seed 004 eq. 33–34):
//! `K_i(x) = clip(κ_i − Σ_i(x), K_min,i, κ_i)` so that robot + environment stiffness stays at the target
//! κ (eq. 33: `K + Σ = F/x̃ = κ`), and `D_i = 2 ξ √(K_i m_i)` (critical damping of the apparent mass
//! m_i for ξ = 1, §E.5 **[choice]**). The upper clip also keeps K bounded when Σ < 0 would come out of
//! the profile fit.

use super::error::BimanualError;
use serde::{Deserialize, Serialize};

/// Per-axis constants of the 12 task axes `[p_a; o_a; p_r; o_r]` for translations and rotations.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AxisPair {
    pub translation: f64,
    pub rotation: f64,
}

impl AxisPair {
    /// The 12 per-axis values (axes 0–2 and 6–8 translational, 3–5 and 9–11 rotational).
    pub fn expand(&self) -> [f64; 12] {
        std::array::from_fn(|i| if (i / 3) % 2 == 0 { self.translation } else { self.rotation })
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AdaptationParams {
    /// Target stiffness κ [N/m, N·m/rad].
    pub kappa: AxisPair,
    /// Lower stiffness bound K_min [N/m, N·m/rad].
    pub k_min: AxisPair,
    /// Apparent mass m_i [kg, kg·m²] of the target impedance.
    pub mass: AxisPair,
    /// Damping ratio ξ.
    pub xi: f64,
}

impl Default for AdaptationParams {
    /// Seed 004 §V: κ = 1000 N/m, K_min = 100 N/m. Rotations **[choice]**: κ = 300 N·m/rad (the
    /// rotational stiffness seed 004 used during refinement) and K_min = 30 N·m/rad (the seed's 10:1
    /// ratio). Apparent masses **[choice]** 2 kg and 0.05 kg·m², near the LWR-4 pair's task-space inertia
    /// (the law works at acceleration level, so a force the sensors do not see — an unmodelled tool
    /// weight — meets the stiffness K·Λ/M_d: the peg-in-hole validation drifted 100 mm with 10 kg and
    /// 1 kg·m²; much smaller masses made the fixture contact chatter). Closed-loop ω_n = √(κ/m) = 22 and
    /// 77 rad/s, well below a 1 kHz control rate. ξ = 1 (§E.5).
    fn default() -> Self {
        Self {
            kappa: AxisPair { translation: 1000.0, rotation: 300.0 },
            k_min: AxisPair { translation: 100.0, rotation: 30.0 },
            mass: AxisPair { translation: 2.0, rotation: 0.05 },
            xi: 1.0,
        }
    }
}

impl AdaptationParams {
    pub fn check(&self) -> Result<(), BimanualError> {
        for (kind, k, kmin, m) in [
            ("translational", self.kappa.translation, self.k_min.translation, self.mass.translation),
            ("rotational", self.kappa.rotation, self.k_min.rotation, self.mass.rotation),
        ] {
            if !(kmin >= 0.0) || !kmin.is_finite() {
                return Err(BimanualError::KMin { kind, value: kmin });
            }
            if !(k > kmin) || !k.is_finite() {
                return Err(BimanualError::Kappa { kind, kappa: k, k_min: kmin });
            }
            if !(m > 0.0) || !m.is_finite() {
                return Err(BimanualError::AdaptationMass { kind, value: m });
            }
        }
        if !(self.xi > 0.0) || !self.xi.is_finite() {
            return Err(BimanualError::DampingRatio { value: self.xi });
        }
        Ok(())
    }

    /// §E.5 `K_i = clip(κ_i − Σ_i, K_min,i, κ_i)`; a non-finite Σ_i is an error.
    pub fn stiffness(&self, sigma: &[f64; 12]) -> Result<[f64; 12], BimanualError> {
        if let Some(i) = sigma.iter().position(|s| !s.is_finite()) {
            return Err(BimanualError::Sigma { index: i, value: sigma[i] });
        }
        let (kappa, kmin) = (self.kappa.expand(), self.k_min.expand());
        Ok(std::array::from_fn(|i| (kappa[i] - sigma[i]).clamp(kmin[i], kappa[i])))
    }

    /// §E.5 `D_i = 2 ξ √(K_i m_i)`.
    pub fn damping(&self, k: &[f64; 12]) -> [f64; 12] {
        let m = self.mass.expand();
        std::array::from_fn(|i| 2.0 * self.xi * (k[i].max(0.0) * m[i]).sqrt())
    }

    /// The non-adapted gains: K = κ, D from κ.
    pub fn nominal(&self) -> ([f64; 12], [f64; 12]) {
        let k = self.kappa.expand();
        (k, self.damping(&k))
    }
}
