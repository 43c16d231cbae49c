//! The phase-dependent speed profile `ν(x) = Σ vⱼΨⱼ(x)/ΣΨⱼ(x)` of a speed-scaled DMP
//! (docs/methods.md §D.1) and its learning from a recorded pass (§D.4).

use super::basis::RbfBasis;
use crate::dmp::error::invalid;
use crate::dmp::error::DmpError;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// `ν(x) = Σ vⱼ Ψⱼ(x) / Σ Ψⱼ(x)` (docs/methods.md §D.1: the RBF form of §A.3 without the factor x).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpeedProfile {
    pub basis: RbfBasis,
    pub v: Vec<f64>,
}

impl SpeedProfile {
    /// All vⱼ = 1 (§D.1: the initial profile).
    pub fn nominal(basis: RbfBasis) -> Self {
        let n = basis.len();
        Self { basis, v: vec![1.0; n] }
    }
    pub fn check(&self) -> Result<(), DmpError> {
        self.basis.check()?;
        if self.v.len() != self.basis.len() {
            return Err(invalid!("speed profile", "{} weights for {} basis functions", self.v.len(), self.basis.len()));
        }
        if let Some(j) = self.v.iter().position(|v| !v.is_finite()) {
            return Err(invalid!("speed profile", "v[{j}] = {} is not finite", self.v[j]));
        }
        Ok(())
    }
    /// `(ν(x), dν/dx)`. With `Ψⱼ' = −2hⱼ(x − cⱼ)Ψⱼ`: `ν' = (ΣΨⱼ'vⱼ − ν ΣΨⱼ')/ΣΨⱼ`. No allocation.
    #[inline]
    pub fn eval(&self, x: f64) -> (f64, f64) {
        let (c, h, v) = (&self.basis.centres, &self.basis.widths, &self.v);
        let (mut a, mut da, mut ds) = (0.0, 0.0, 0.0);
        let s = self.basis.for_each_scaled(x, |i, p| {
            let dp = -2.0 * h[i] * (x - c[i]) * p;
            a += p * v[i];
            da += dp * v[i];
            ds += dp;
        });
        let nu = a / s;
        (nu, (da - nu * ds) / s)
    }

    /// Speed learning (docs/methods.md §D.4): the vⱼ from ν recorded at phases `phase` by least squares
    /// on the normalised basis, `min ‖Φv − ν‖² + λ‖v − 1‖²`, λ = `ridge` · trace(ΦᵀΦ)/N **[choice: the
    /// ridge pulls towards the nominal speed 1, so basis functions the pass never visited keep ν = 1]**.
    /// Phases are forward phases (a pass that went back and forth gives several ν per phase; least
    /// squares averages them).
    pub fn fit(basis: RbfBasis, phase: &[f64], nu: &[f64], ridge: f64) -> Result<Self, DmpError> {
        basis.check()?;
        if phase.len() != nu.len() || phase.is_empty() {
            return Err(invalid!("speed learning", "{} phases and {} speeds (need equal, ≥ 1)", phase.len(), nu.len()));
        }
        if let Some(k) = phase.iter().zip(nu).position(|(x, v)| !x.is_finite() || !v.is_finite()) {
            return Err(invalid!("speed learning", "sample {k} (x = {}, ν = {}) is not finite", phase[k], nu[k]));
        }
        if !(ridge >= 0.0) {
            return Err(invalid!("speed learning", "ridge = {ridge} must be ≥ 0"));
        }
        let n = basis.len();
        let mut ata = DMatrix::<f64>::zeros(n, n);
        let mut atb = DVector::<f64>::zeros(n);
        let mut row = vec![0.0; n];
        for (x, v) in phase.iter().zip(nu) {
            basis.normalized(*x, &mut row);
            for i in 0..n {
                atb[i] += row[i] * v;
                for j in 0..n {
                    ata[(i, j)] += row[i] * row[j];
                }
            }
        }
        let lambda = ridge.max(1e-12) * ata.trace() / n as f64;
        for i in 0..n {
            ata[(i, i)] += lambda;
            atb[i] += lambda;
        }
        let chol =
            ata.cholesky().ok_or(invalid!("speed learning", "the normal equations are not positive definite"))?;
        let v = chol.solve(&atb).iter().copied().collect();
        let out = Self { basis, v };
        out.check()?;
        Ok(out)
    }
}
