//! RBF network approximating `f = M₀⁻¹Δ` (docs/methods.md §F.7–F.8), one weight vector per joint,
//! σ-modified adaptation exactly as seed 002 eq. 47: `dŴᵢ/dt = −Γᵢ (θ(Z) sᵢ + σ Ŵᵢ)`.
//!
//! # Input and nodes [choice]
//! * Z = [q; q̇] (§F.8 allows it; α and α̇ add nothing the controller does not already see in q̇
//!   and would inject the α̇ filter's noise into θ), evaluated by default at the reference
//!   Z_r = [q_r; q̇_r] (`at_reference`; at the measured state the learned network is a static
//!   feedback that made a held pose a limit cycle, §F.8). Components are scaled by the node widths:
//!   `Z_n = [q / w_q; q̇ / w_v]`, `θ_j = exp(−½ ‖Z_n − c_j‖²)` (unnormalised Gaussians).
//!   Defaults w_q = 0.05 rad, w_v = 0.25 rad/s: on the §F.10 circle (joint excursions ≈ 0.1 rad,
//!   speeds ≈ 0.06 rad/s) the nodes then resolve the path in q, and the velocity dimension only
//!   separates genuinely different motions.
//! * Centres are placed **online along the reference** (not a grid: a grid over the joint range is
//!   flat along a 5 cm circle, §F.8): at every step the reference point `Z_r = [q_r; q̇_r]` becomes a
//!   new node when it is farther than `spacing` (default 1.0, in width units) from every existing
//!   node and fewer than `capacity` (L, default 64) nodes exist. The first pass of a periodic
//!   reference thus lays a chain of nodes ~1 width apart (≈ 15–20 on the circle), later passes reuse
//!   them. Storage for all L nodes is allocated at construction; placement only fills it.
//! * New nodes start with zero weights; Γ = 0 disables adaptation (Ŵ stays 0, the network output
//!   is 0 — controller (b) of the issue).
//! * Integration of eq. 47: explicit Euler with the controller step (Γσ dt ≪ 1 and Γ‖θ‖² dt ≪ 1 for
//!   the defaults).

// Index loops over the joints keep the per-joint formulas readable next to docs/methods.md.
#![allow(clippy::needless_range_loop)]

use super::error::ConfigError;
use super::state::{Reader, StateError, Writer};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RbfParams<const N: usize = 7> {
    /// L: maximal number of nodes. Default 64.
    pub capacity: usize,
    /// w_q [rad]. Default 0.05.
    pub width_q: f64,
    /// w_v [rad/s]. Default 0.25.
    pub width_qd: f64,
    /// Distance (in widths) from every node beyond which a reference point becomes a node. Default 1.0.
    pub spacing: f64,
    /// Γᵢ per joint (eq. 47). Default 100 (see ftc.rs for the choice). 0 disables adaptation.
    pub gain: [f64; N],
    /// σ of the σ-modification. Default 1e-4 (§F.8: keep the leakage Γσ small).
    pub sigma: f64,
    /// Where θ(Z) is evaluated: true (default) at the reference Z_r = [q_r; q̇_r], false at the
    /// measured Z = [q; q̇] (docs/methods.md §F.8, "Network input").
    pub at_reference: bool,
}

impl<const N: usize> Default for RbfParams<N> {
    fn default() -> Self {
        RbfParams {
            capacity: 64,
            width_q: 0.05,
            width_qd: 0.25,
            spacing: 1.0,
            gain: [100.0; N],
            sigma: 1e-4,
            at_reference: true,
        }
    }
}

impl<const N: usize> RbfParams<N> {
    pub fn check(&self) -> Result<(), ConfigError> {
        let pos = |x: f64| x.is_finite() && x > 0.0;
        if self.capacity == 0 || self.capacity > 4096 {
            return Err(ConfigError::rule("rbf", "capacity must be in 1..=4096"));
        }
        if !(pos(self.width_q) && pos(self.width_qd) && pos(self.spacing)) {
            return Err(ConfigError::rule("rbf", "widths and spacing must be > 0 and finite"));
        }
        if !(self.gain.iter().all(|&g| g.is_finite() && g >= 0.0) && self.sigma.is_finite() && self.sigma >= 0.0) {
            return Err(ConfigError::rule("rbf", "gain (Γ) and sigma must be >= 0 and finite"));
        }
        Ok(())
    }
}

#[derive(Clone, Debug)]
pub struct RbfNet<const N: usize = 7> {
    params: RbfParams<N>,
    count: usize,
    /// L centres Z = [q; q̇] (scaled), 2N numbers each, one after the other.
    centres: Vec<f64>,
    weights: Vec<[f64; N]>,
    theta: Vec<f64>,
    /// Test-only: flips the sign of the θ sᵢ term of eq. 47 (the sign error of an earlier
    /// docs/methods.md), to show that the closed-loop tests detect it.
    flip_sign: bool,
}

impl<const N: usize> RbfNet<N> {
    pub fn new(params: RbfParams<N>) -> Result<Self, ConfigError> {
        params.check()?;
        let l = params.capacity;
        Ok(RbfNet {
            params,
            count: 0,
            centres: vec![0.0; l * 2 * N],
            weights: vec![[0.0; N]; l],
            theta: vec![0.0; l],
            flip_sign: false,
        })
    }

    pub fn params(&self) -> &RbfParams<N> {
        &self.params
    }
    /// Nodes placed so far.
    pub fn count(&self) -> usize {
        self.count
    }
    /// The placed centres, 2N numbers each.
    pub fn centres(&self) -> std::slice::Chunks<'_, f64> {
        self.centres[..self.count * 2 * N].chunks(2 * N)
    }
    fn centre(&self, j: usize) -> &[f64] {
        &self.centres[j * 2 * N..(j + 1) * 2 * N]
    }
    pub fn weights(&self) -> &[[f64; N]] {
        &self.weights[..self.count]
    }
    pub fn reset(&mut self) {
        self.count = 0;
    }
    #[cfg(test)]
    pub(crate) fn set_flip_sign(&mut self, f: bool) {
        self.flip_sign = f;
    }

    /// Z = [q / w_q; q̇ / w_v] as its two halves.
    fn scaled(&self, q: &[f64; N], qd: &[f64; N]) -> [[f64; N]; 2] {
        [q.map(|x| x / self.params.width_q), qd.map(|x| x / self.params.width_qd)]
    }

    /// |z − c|² summed in the order of the components of Z.
    fn distance2(z: &[[f64; N]; 2], c: &[f64]) -> f64 {
        (0..2 * N).map(|k| (z[k / N][k % N] - c[k]) * (z[k / N][k % N] - c[k])).sum()
    }

    /// Network output `Ŵᵢᵀθ(Z)` per joint at Z = [q; q̇]; leaves θ in the internal buffer for `adapt`.
    pub fn eval(&mut self, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        let z = self.scaled(q, qd);
        let mut out = [0.0; N];
        for j in 0..self.count {
            let d2 = Self::distance2(&z, self.centre(j));
            let th = (-0.5 * d2).exp();
            self.theta[j] = th;
            for i in 0..N {
                out[i] += self.weights[j][i] * th;
            }
        }
        out
    }

    /// One Euler step of eq. 47 with the θ of the last `eval`.
    pub fn adapt(&mut self, s: &[f64; N], dt: f64) {
        let sign = if self.flip_sign { -1.0 } else { 1.0 };
        for j in 0..self.count {
            let th = self.theta[j];
            for i in 0..N {
                let w = &mut self.weights[j][i];
                *w -= dt * self.params.gain[i] * (sign * th * s[i] + self.params.sigma * *w);
            }
        }
    }

    /// Online node placement at the reference point (module notes). Returns true if a node was added.
    pub fn place(&mut self, q_r: &[f64; N], qd_r: &[f64; N]) -> bool {
        if self.count >= self.params.capacity {
            return false;
        }
        let z = self.scaled(q_r, qd_r);
        let s2 = self.params.spacing * self.params.spacing;
        let far = (0..self.count).all(|j| Self::distance2(&z, self.centre(j)) > s2);
        if far {
            let at = self.count * 2 * N;
            self.centres[at..at + N].copy_from_slice(&z[0]);
            self.centres[at + N..at + 2 * N].copy_from_slice(&z[1]);
            self.weights[self.count] = [0.0; N];
            self.count += 1;
        }
        far
    }

    /// ‖Ŵᵢ‖ per joint.
    pub fn weight_norms(&self) -> [f64; N] {
        let mut n = [0.0; N];
        for w in &self.weights[..self.count] {
            for i in 0..N {
                n[i] += w[i] * w[i];
            }
        }
        n.map(f64::sqrt)
    }

    /// count, then all L centres and weights (unused slots included: fixed length).
    pub fn state_len(&self) -> usize {
        1 + self.params.capacity * (2 * N + N)
    }

    pub fn save(&self, w: &mut Writer) -> Result<(), StateError> {
        w.put1(self.count as f64)?;
        for j in 0..self.params.capacity {
            w.put(&self.centres[j * 2 * N..(j + 1) * 2 * N])?;
            w.put(&self.weights[j])?;
        }
        Ok(())
    }

    /// Loads into place; on error the network may be partly overwritten (the caller validates the
    /// whole state first, see `AdmittanceFtc::load`).
    pub fn load(&mut self, r: &mut Reader) -> Result<(), StateError> {
        let count = r.get_count()? as usize;
        if count > self.params.capacity {
            return Err(StateError::Invalid { what: "RBF node count exceeds capacity" });
        }
        for j in 0..self.params.capacity {
            r.get(&mut self.centres[j * 2 * N..(j + 1) * 2 * N])?;
            r.get(&mut self.weights[j])?;
        }
        self.count = count;
        Ok(())
    }
}
