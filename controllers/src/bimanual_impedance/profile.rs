//! Phase-dependent profiles (docs/methods.md §E.4 **[choice, verified]**: Σ estimated during the
//! refinement pass is encoded as RBFs of the phase and used during autonomous execution).
//!
//! `y_d(x) = Σⱼ w_{d,j} Ψⱼ(x) / Σⱼ Ψⱼ(x)`, the normalised Gaussian form of §D.1's ν(x) (basis of
//! §A.3 over x ∈ (0, 1]), one weight row per dimension. Weights by regularised least squares
//! `min ‖Φw_d − y_d‖² + λ‖w_d‖²`, λ = `ridge` · trace(ΦᵀΦ)/N **[choice: the ridge pulls unvisited basis
//! functions to 0 — no environment stiffness, no wrench — where the pass recorded nothing]**.

use super::error::BimanualError;
use crate::dmp::basis::RbfBasis;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// One RBF profile of `dims` quantities over the phase.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PhaseProfile {
    pub basis: RbfBasis,
    /// `weights[d][j]`.
    pub weights: Vec<Vec<f64>>,
}

impl PhaseProfile {
    pub fn dims(&self) -> usize {
        self.weights.len()
    }
    pub fn check(&self) -> Result<(), BimanualError> {
        self.basis.check().map_err(|e| BimanualError::ProfileBasis { message: e.to_string() })?;
        if self.weights.is_empty() {
            return Err(BimanualError::ProfileEmpty);
        }
        for (d, w) in self.weights.iter().enumerate() {
            if w.len() != self.basis.len() {
                return Err(BimanualError::ProfileWeightCount { dim: d, weights: w.len(), basis: self.basis.len() });
            }
            if let Some(j) = w.iter().position(|v| !v.is_finite()) {
                return Err(BimanualError::ProfileWeight { dim: d, index: j, value: w[j] });
            }
        }
        Ok(())
    }

    /// Regularised least-squares fit of `values[k]` (one row of `dims` numbers per sample) recorded at
    /// phases `phase[k]` ∈ (0, 1] (offline: allocates).
    pub fn fit<const D: usize>(
        basis: RbfBasis,
        phase: &[f64],
        values: &[[f64; D]],
        ridge: f64,
    ) -> Result<Self, BimanualError> {
        basis.check().map_err(|e| BimanualError::ProfileBasis { message: e.to_string() })?;
        if phase.len() != values.len() || phase.is_empty() {
            return Err(BimanualError::ProfileSampleCount { phases: phase.len(), samples: values.len() });
        }
        if let Some(k) = phase.iter().position(|x| !(*x > 0.0 && *x <= 1.0)) {
            return Err(BimanualError::ProfilePhase { k, phase: phase[k] });
        }
        if let Some(k) = values.iter().position(|v| v.iter().any(|y| !y.is_finite())) {
            return Err(BimanualError::ProfileSample { k, sample: values[k].to_vec() });
        }
        if !(ridge > 0.0) || !ridge.is_finite() {
            return Err(BimanualError::ProfileRidge { ridge });
        }
        let n = basis.len();
        let (mut ata, mut atb) = (DMatrix::<f64>::zeros(n, n), DMatrix::<f64>::zeros(n, D));
        let mut row = vec![0.0; n];
        for (x, v) in phase.iter().zip(values) {
            basis.normalized(*x, &mut row);
            for i in 0..n {
                for d in 0..D {
                    atb[(i, d)] += row[i] * v[d];
                }
                for j in 0..n {
                    ata[(i, j)] += row[i] * row[j];
                }
            }
        }
        let lambda = ridge * ata.trace() / n as f64;
        for i in 0..n {
            ata[(i, i)] += lambda;
        }
        let chol = ata.cholesky().ok_or(BimanualError::ProfileNormalEquations { ridge })?;
        let w = chol.solve(&atb);
        let weights = (0..D).map(|d| DVector::from(w.column(d)).iter().copied().collect()).collect();
        let p = Self { basis, weights };
        p.check()?;
        Ok(p)
    }

    /// `y_d(x)` for every dimension into `out` (`out.len() == dims()`; allocation-free).
    pub fn eval_into(&self, x: f64, out: &mut [f64]) {
        let w = &self.weights;
        out.iter_mut().for_each(|o| *o = 0.0);
        let s = self.basis.for_each_scaled(x, |j, p| {
            for (o, wd) in out.iter_mut().zip(w) {
                *o += p * wd[j];
            }
        });
        out.iter_mut().for_each(|o| *o /= s);
    }
}

/// The §E.4 profile the impedance controller uses: Σ(x) for the 12 task axes, optionally the
/// measured task wrenches F_e(x) recorded in the same pass (e.g. as desired wrenches).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StiffnessProfile {
    pub sigma: PhaseProfile,
    #[serde(default)]
    pub wrench: Option<PhaseProfile>,
}

impl StiffnessProfile {
    pub fn check(&self) -> Result<(), BimanualError> {
        for (name, p) in [("sigma", Some(&self.sigma)), ("wrench", self.wrench.as_ref())] {
            let Some(p) = p else { continue };
            p.check().map_err(|e| BimanualError::InProfile { name, source: Box::new(e) })?;
            if p.dims() != 12 {
                return Err(BimanualError::ProfileDims { name, dims: p.dims() });
            }
        }
        Ok(())
    }
    /// Parses and validates (`origin` names the text in errors).
    pub fn from_json(text: &str, origin: &str) -> Result<Self, BimanualError> {
        let p: Self = serde_json::from_str(text).map_err(|e| BimanualError::Json {
            origin: origin.to_string(),
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })?;
        p.check().map_err(|e| BimanualError::InFile { origin: origin.to_string(), source: Box::new(e) })?;
        Ok(p)
    }
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a profile serialises")
    }
    /// Σ(x), allocation-free.
    pub fn sigma_at(&self, x: f64) -> [f64; 12] {
        let mut out = [0.0; 12];
        self.sigma.eval_into(x, &mut out);
        out
    }
    /// F_e(x) if recorded, allocation-free.
    pub fn wrench_at(&self, x: f64) -> Option<[f64; 12]> {
        self.wrench.as_ref().map(|p| {
            let mut out = [0.0; 12];
            p.eval_into(x, &mut out);
            out
        })
    }
}
