//! ProMP symmetrisation (docs/methods.md §H.3). The trajectory on a grid of T normalised times is
//! `A w` with `A = B ⊗ I₃` (B the T×M basis matrix, [`Basis::matrix`]); `A⁺ = B⁺ ⊗ I₃`.
//!
//! Default, "method 3" **[choice, verified §H.3]**: map the mean trajectory point by point,
//! `μ_sw = A⁺ (symmetric mean trajectory)`, and propagate the whole covariance,
//! `Σ_sw = G Σ_w Gᵀ`, `G = A⁺ J A`, J block-diagonal of the per-time Jacobians `T_R · J_t` (T_R the
//! rotation of the optional change to arm 2's base frame). Block (d, d') of G is
//! `B⁺ diag_t(J_t[d][d']) B`. For a plane `G = H ⊗ B⁺B = H ⊗ I_M`.
//!
//! "Method 2" (thesis): `Σ_sw = sym(A⁺ [Σ_s,t Φ_t⁺]_t)` with the per-time symmetric covariances
//! Σ_s,t. It is **not positive definite in 50–100 % of 8-demo cases (§H.3)**, so it is offered only
//! with an eigenvalue floor.

use super::basis::{normalised_times, Basis};
use super::error::{invalid, PrompError};
use super::model::ProMp;
use super::symmetry::Surface;
use crate::numerics::linalg::{from_eigen, sym_eigen, symmetrised};
use faer::Mat;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// `p' = R p + t`: coordinates of a point in arm 2's base frame from the common (arm-1) frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RigidTransform {
    pub rotation: [[f64; 3]; 3],
    pub translation: [f64; 3],
}

impl RigidTransform {
    pub fn new(rotation: Matrix3<f64>, translation: Vector3<f64>) -> Result<Self, PrompError> {
        let t = Self {
            rotation: [0, 1, 2].map(|i| [0, 1, 2].map(|j| rotation[(i, j)])),
            translation: [translation.x, translation.y, translation.z],
        };
        t.validate()?;
        Ok(t)
    }
    pub fn rotation(&self) -> Matrix3<f64> {
        Matrix3::from_fn(|i, j| self.rotation[i][j])
    }
    pub fn validate(&self) -> Result<(), PrompError> {
        let r = self.rotation();
        if r.iter().chain(&self.translation).any(|v| !v.is_finite()) {
            return Err(invalid!("base change", "{self:?} has non-finite entries"));
        }
        let err = (r.transpose() * r - Matrix3::identity()).abs().max();
        if err > 1e-9 || r.determinant() < 0.0 {
            return Err(invalid!("base change", "rotation {r:?} is not a proper rotation (|RᵀR − I| = {err:e})"));
        }
        Ok(())
    }
    pub fn apply(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation() * p + Vector3::from(self.translation)
    }
}

/// How Σ_sw is computed (§H.3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SymmetrisationMethod {
    /// Method 3: `Σ_sw = A⁺ J A Σ_w Aᵀ Jᵀ A⁺ᵀ` (default).
    Propagate,
    /// Method 2 with the eigenvalues of the symmetrised result raised to at least
    /// `floor_fraction × λ_max` (without the floor it is not PD in most cases).
    PerTime { floor_fraction: f64 },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SymmetriseOptions {
    /// Number T of evenly spaced normalised times of the grid (default 100; at least n_basis).
    pub n_times: usize,
    /// Ridge of A⁺ (see [`Basis::pseudo_inverse`]; default 1e-12).
    pub ridge: f64,
    pub method: SymmetrisationMethod,
    /// Optional change to arm 2's base frame applied after the symmetry map.
    pub base_change: Option<RigidTransform>,
}

impl Default for SymmetriseOptions {
    fn default() -> Self {
        Self { n_times: 100, ridge: 1e-12, method: SymmetrisationMethod::Propagate, base_change: None }
    }
}

/// Method-2 diagnostics (`floored` is 0 for method 3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SymmetriseReport {
    /// Eigenvalues raised to the floor.
    pub floored: usize,
    /// Smallest eigenvalue of Σ_sw before the floor (method 2) or of the result (method 3).
    pub min_eigenvalue: f64,
}

/// Precomputed grid, B and A⁺ for one basis: cheap repeated symmetrisation (KL refinement, §H.4;
/// Symmetric Learning maps every sampled rollout, §H.6).
#[derive(Clone, Debug)]
pub struct Symmetriser {
    basis: Basis,
    opts: SymmetriseOptions,
    times: Vec<f64>,
    b: Mat<f64>,
    pinv: Mat<f64>,
}

impl Symmetriser {
    pub fn new(basis: Basis, opts: SymmetriseOptions) -> Result<Self, PrompError> {
        if opts.n_times < basis.n_basis {
            return Err(invalid!("ProMP symmetrisation", "n_times = {} < n_basis = {}", opts.n_times, basis.n_basis));
        }
        if let Some(t) = &opts.base_change {
            t.validate()?;
        }
        if let SymmetrisationMethod::PerTime { floor_fraction } = opts.method {
            if !(floor_fraction > 0.0 && floor_fraction < 1.0) {
                return Err(invalid!(
                    "ProMP symmetrisation",
                    "method-2 floor_fraction = {floor_fraction} must be in (0, 1)"
                ));
            }
        }
        let times = normalised_times(opts.n_times);
        let b = basis.matrix(&times)?;
        let pinv = basis.pseudo_inverse(&times, opts.ridge)?;
        Ok(Self { basis, opts, times, b, pinv })
    }

    /// Symmetric point and Jacobian (with the base change) at one position.
    fn map(&self, surface: &Surface, p: &Vector3<f64>) -> Result<(Vector3<f64>, Matrix3<f64>), PrompError> {
        let (q, j) = (surface.reflect_point(p)?, surface.jacobian(p)?);
        Ok(match &self.opts.base_change {
            Some(t) => (t.apply(&q), t.rotation() * j),
            None => (q, j),
        })
    }

    fn trajectory(&self, w: &[f64]) -> Vec<Vector3<f64>> {
        let m = self.basis.n_basis;
        (0..self.times.len())
            .map(|t| Vector3::from_fn(|d, _| (0..m).map(|i| self.b[(t, i)] * w[d * m + i]).sum()))
            .collect()
    }

    /// `A⁺ (point-wise symmetric trajectory of A w)` (§H.3 mean; §H.6 arm 2 of each SL rollout).
    pub fn weights(&self, w: &[f64], surface: &Surface) -> Result<Vec<f64>, PrompError> {
        if w.len() != self.basis.dim() {
            return Err(invalid!(
                "ProMP symmetrisation",
                "weight vector has {} entries, {} expected",
                w.len(),
                self.basis.dim()
            ));
        }
        let traj = self.trajectory(w);
        let sym: Vec<Vector3<f64>> =
            traj.iter().map(|p| self.map(surface, p).map(|x| x.0)).collect::<Result<_, _>>()?;
        Ok(self.project(&sym))
    }

    fn project(&self, traj: &[Vector3<f64>]) -> Vec<f64> {
        let m = self.basis.n_basis;
        let mut w = vec![0.0; 3 * m];
        for d in 0..3 {
            for i in 0..m {
                w[d * m + i] = (0..traj.len()).map(|t| self.pinv[(i, t)] * traj[t][d]).sum();
            }
        }
        w
    }

    /// The symmetric ProMP of `p` about `surface` (§H.3).
    pub fn promp(&self, p: &ProMp, surface: &Surface) -> Result<(ProMp, SymmetriseReport), PrompError> {
        if p.basis() != self.basis {
            return Err(invalid!(
                "ProMP symmetrisation",
                "model basis {:?} differs from the symmetriser's {:?}",
                p.basis(),
                self.basis
            ));
        }
        let traj = self.trajectory(p.mean_weights());
        let maps: Vec<(Vector3<f64>, Matrix3<f64>)> =
            traj.iter().map(|x| self.map(surface, x)).collect::<Result<_, _>>()?;
        let mean = self.project(&maps.iter().map(|x| x.0).collect::<Vec<_>>());
        let (m, nt) = (self.basis.n_basis, self.times.len());
        let (cov, report) = match self.opts.method {
            SymmetrisationMethod::Propagate => {
                let mut g = Mat::zeros(3 * m, 3 * m);
                for d in 0..3 {
                    for e in 0..3 {
                        let scaled = Mat::from_fn(m, nt, |i, t| self.pinv[(i, t)] * maps[t].1[(d, e)]);
                        let blk = &scaled * &self.b;
                        for i in 0..m {
                            for j in 0..m {
                                g[(d * m + i, e * m + j)] = blk[(i, j)];
                            }
                        }
                    }
                }
                let cov = symmetrised((&g * p.cov_weights() * g.transpose()).as_ref());
                let (vals, _) = sym_eigen(cov.as_ref(), "symmetric ProMP covariance")?;
                (cov, SymmetriseReport { floored: 0, min_eigenvalue: vals[0] })
            }
            SymmetrisationMethod::PerTime { floor_fraction } => self.per_time(p, &maps, floor_fraction)?,
        };
        let sym = ProMp::from_parts(self.basis, mean, cov.as_ref())
            .map_err(|e| e.context(format!("ProMP symmetrisation about {surface:?}")))?;
        Ok((sym, report))
    }

    /// Method 2: `Σ_sw[(d,i),(e,j)] = Σ_t B⁺[i][t] Σ_s,t[d][e] b_j(t)/‖b(t)‖²`, symmetrised, floored.
    fn per_time(
        &self,
        p: &ProMp,
        maps: &[(Vector3<f64>, Matrix3<f64>)],
        floor_fraction: f64,
    ) -> Result<(Mat<f64>, SymmetriseReport), PrompError> {
        let (m, nt) = (self.basis.n_basis, self.times.len());
        let mut cov = Mat::zeros(3 * m, 3 * m);
        let mut sigma_s = Vec::with_capacity(nt);
        for (t, &s) in self.times.iter().enumerate() {
            let j = maps[t].1;
            sigma_s.push(j * p.cov_at(s)? * j.transpose());
        }
        for d in 0..3 {
            for e in 0..3 {
                let x = Mat::from_fn(nt, m, |t, j| {
                    let bt: f64 = (0..m).map(|i| self.b[(t, i)].powi(2)).sum();
                    sigma_s[t][(d, e)] * self.b[(t, j)] / bt
                });
                let blk = &self.pinv * &x;
                for i in 0..m {
                    for j in 0..m {
                        cov[(d * m + i, e * m + j)] = blk[(i, j)];
                    }
                }
            }
        }
        let cov = symmetrised(cov.as_ref());
        let (mut vals, u) = sym_eigen(cov.as_ref(), "method-2 symmetric covariance")?;
        let min = vals[0];
        let floor = floor_fraction * vals.last().copied().unwrap_or(0.0).max(0.0);
        if !(floor > 0.0) {
            return Err(invalid!("ProMP symmetrisation (method 2)", "largest eigenvalue {floor:e} is not positive"));
        }
        let floored = vals.iter().filter(|&&v| v < floor).count();
        vals.iter_mut().for_each(|v| *v = v.max(floor));
        Ok((from_eigen(&vals, u.as_ref()), SymmetriseReport { floored, min_eigenvalue: min }))
    }
}

/// One-shot [`Symmetriser::promp`].
pub fn symmetrise_promp(
    p: &ProMp,
    surface: &Surface,
    opts: SymmetriseOptions,
) -> Result<(ProMp, SymmetriseReport), PrompError> {
    Symmetriser::new(p.basis(), opts)?.promp(p, surface)
}
