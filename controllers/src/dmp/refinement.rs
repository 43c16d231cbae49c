//! Kinesthetic refinement (docs/methods.md §D.3, seed 004 eq. 19–20): one pass of a person guiding the
//! robot moves the nominal trajectory (the demonstration table the skill is learned from) towards the
//! executed one, per arm ("regarding the nominal trajectory of each robot independently"):
//!
//! ```text
//! p_{n,l+1}(t_j) = p_{n,l}(t_j) + ζ (p(t_j) − p_dmp(t_j))
//! q_{n,l+1}(t_j) = exp(ζ log(q(t_j) * q̄_dmp(t_j))) * q_{n,l}(t_j)
//! ```
//!
//! at the table's sample times t_j (demonstration time; phase x_j = exp(−α_x t_j/τ)) inside the time
//! span the pass visited, with p, q the executed poses and p_dmp, q_dmp the streamed nominal at the same
//! phase, both interpolated linearly in demonstration time. The deviation is measured against what
//! was commanded, so the DMP's reproduction error is not folded into the table. **[choices]**
//! * Only samples with |ν| ≥ ν_min count (the turning points, where the DMP stands nearly still while
//!   the robot's transient settles, say nothing about where the operator wants the path), and only
//!   those marked valid.
//! * Optionally the position deviation's component along the path tangent is dropped (the tangent is
//!   the streamed nominal's own direction of motion in the pass, sign-aligned with the middle sample).
//! * log canonicalises w ≥ 0 (quaternions compared modulo sign); the rotation deviation is
//!   interpolated as a vector (small angles); the updated table is normalised and made
//!   sign-continuous.
//!
//! The kinesthetic refinement experiment calls it through `skillfmu refine`;
//! `tests/python/test_d3_update.py` checks it against an independent numpy transcription.

use super::bimanual::ArmPose;
use super::error::DmpError;
use crate::math::quaternion::{make_sign_continuous, Quat};
use nalgebra::Vector3;

/// |ν| below this marks a sample of a pass as a turning point that §D.3 ignores.
pub const NU_UPDATE_MIN: f64 = 0.2;

/// A nominal trajectory as demonstration samples: `arms[a][j]` is arm a's pose at `t[j]`.
#[derive(Clone, Debug, PartialEq)]
pub struct PoseTable {
    pub t: Vec<f64>,
    pub arms: Vec<Vec<ArmPose>>,
}

/// One pass of a refinement, per sample k: its demonstration time `te[k]`, what each arm did
/// (`executed[a][k]`) and what the DMP streamed (`commanded[a][k]`); optionally the total ν (for the
/// |ν| ≥ ν_min window), a validity mask and the world direction of the streamed path (for
/// [`Refinement::orthogonal`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Pass {
    pub te: Vec<f64>,
    pub executed: Vec<Vec<ArmPose>>,
    pub commanded: Vec<Vec<ArmPose>>,
    pub nu: Option<Vec<f64>>,
    /// Used only with `nu`.
    pub valid: Option<Vec<bool>>,
    pub tangent: Option<Vec<Vector3<f64>>>,
}

/// The options of one §D.3 update.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Refinement {
    /// ζ ∈ [0, 1] (seed 004 §V: 0.8).
    pub zeta: f64,
    /// Drop the position deviation along the path tangent.
    pub orthogonal: bool,
    /// Samples with |ν| below this are ignored ([`NU_UPDATE_MIN`]).
    pub nu_min: f64,
}

impl Pass {
    fn check(&self, arms: usize, orthogonal: bool) -> Result<(), DmpError> {
        let n = self.te.len();
        let len = |what: String, found: usize| {
            if found == n {
                Ok(())
            } else {
                Err(DmpError::Length { what, expected: n, found })
            }
        };
        for (name, v) in [("executed", &self.executed), ("commanded", &self.commanded)] {
            if v.len() != arms {
                return Err(DmpError::Length {
                    what: format!("pass: arms of the {name} poses"),
                    expected: arms,
                    found: v.len(),
                });
            }
            for (a, poses) in v.iter().enumerate() {
                len(format!("pass: {name} poses of arm {}", a + 1), poses.len())?;
                if let Some(k) = poses.iter().position(|p| !p.p.iter().all(|v| v.is_finite()) || !p.q.is_finite()) {
                    return Err(DmpError::NotFinite {
                        what: format!("pass: {name} pose of arm {} at sample {k}", a + 1),
                        value: f64::NAN,
                    });
                }
            }
        }
        if let Some(k) = self.te.iter().position(|t| !t.is_finite()) {
            return Err(DmpError::NotFinite { what: format!("pass: te[{k}]"), value: self.te[k] });
        }
        if let Some(nu) = &self.nu {
            len("pass: ν values".into(), nu.len())?;
            if let Some(k) = nu.iter().position(|v| !v.is_finite()) {
                return Err(DmpError::NotFinite { what: format!("pass: nu[{k}]"), value: nu[k] });
            }
        }
        if let Some(valid) = &self.valid {
            len("pass: validity flags".into(), valid.len())?;
        }
        match (&self.tangent, orthogonal) {
            (Some(tg), _) => {
                len("pass: tangent vectors".into(), tg.len())?;
                if let Some(k) = tg.iter().position(|v| !(v.norm() > 0.0) || !v.norm().is_finite()) {
                    return Err(DmpError::invalid(format!("pass: tangent[{k}]"), "is zero or not finite"));
                }
            }
            (None, true) => return Err(DmpError::invalid("pass", "the orthogonal update needs the path tangent")),
            (None, false) => {}
        }
        Ok(())
    }
}

/// `np.interp(x, xp, fp)`: linear in `xp` (non-decreasing), the end values outside.
fn interp(x: f64, xp: &[f64], fp: &[f64]) -> f64 {
    let n = xp.len();
    if x < xp[0] {
        return fp[0];
    }
    if x > xp[n - 1] {
        return fp[n - 1];
    }
    // The last j with xp[j] ≤ x.
    let j = xp.partition_point(|v| *v <= x) - 1;
    if j == n - 1 || xp[j] == x {
        return fp[j];
    }
    (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j]) * (x - xp[j]) + fp[j]
}

/// The vectors `v` (pass order) at the table times `tj`, interpolated in the sorted demonstration times.
fn interp3(tj: &[f64], te: &[f64], order: &[usize], v: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    let cols: [Vec<f64>; 3] = std::array::from_fn(|i| order.iter().map(|&k| v[k][i]).collect());
    tj.iter()
        .map(|&t| Vector3::new(interp(t, te, &cols[0]), interp(t, te, &cols[1]), interp(t, te, &cols[2])))
        .collect()
}

/// Applies docs/methods.md §D.3 with one pass (see the module documentation) to `table`. Returns the new
/// table and which of its samples were updated.
pub fn d3_update(table: &PoseTable, pass: &Pass, opts: &Refinement) -> Result<(PoseTable, Vec<bool>), DmpError> {
    if !(0.0..=1.0).contains(&opts.zeta) {
        return Err(DmpError::OutOfRange { name: "zeta", value: opts.zeta, allowed: "in [0, 1]" });
    }
    if !(opts.nu_min >= 0.0) || !opts.nu_min.is_finite() {
        return Err(DmpError::OutOfRange { name: "nu_min", value: opts.nu_min, allowed: "finite and ≥ 0" });
    }
    for (a, poses) in table.arms.iter().enumerate() {
        if poses.len() != table.t.len() {
            return Err(DmpError::Length {
                what: format!("table: poses of arm {}", a + 1),
                expected: table.t.len(),
                found: poses.len(),
            });
        }
    }
    pass.check(table.arms.len(), opts.orthogonal)?;
    let mut new = table.clone();
    let none = vec![false; table.t.len()];
    // The samples of the pass that count (ν window and validity).
    let keep: Vec<usize> = match &pass.nu {
        Some(nu) => (0..pass.te.len())
            .filter(|&k| nu[k].abs() >= opts.nu_min && pass.valid.as_ref().is_none_or(|v| v[k]))
            .collect(),
        None => (0..pass.te.len()).collect(),
    };
    if keep.is_empty() {
        return Ok((new, none));
    }
    let mut order = keep.clone();
    order.sort_by(|&a, &b| pass.te[a].total_cmp(&pass.te[b]));
    let te: Vec<f64> = order.iter().map(|&k| pass.te[k]).collect();
    let (lo, hi) = (te[0], te[te.len() - 1]);
    let mask: Vec<bool> = table.t.iter().map(|&t| t >= lo && t <= hi).collect();
    if !mask.iter().any(|&m| m) {
        return Ok((new, mask));
    }
    let rows: Vec<usize> = (0..table.t.len()).filter(|&j| mask[j]).collect();
    let tj: Vec<f64> = rows.iter().map(|&j| table.t[j]).collect();
    let tangent = if opts.orthogonal {
        let tg = pass.tangent.as_ref().expect("checked: orthogonal needs the tangent");
        let kept: Vec<Vector3<f64>> = keep.iter().map(|&k| tg[k] / tg[k].norm()).collect();
        let mid = kept[kept.len() / 2];
        let aligned: Vec<Vector3<f64>> = kept.iter().map(|v| if v.dot(&mid) < 0.0 { -v } else { *v }).collect();
        // `order` indexes the pass; the aligned tangents are indexed by position in `keep`.
        let at: Vec<usize> =
            order.iter().map(|k| keep.binary_search(k).expect("order is a permutation of keep")).collect();
        let u = interp3(&tj, &te, &at, &aligned);
        Some(u.into_iter().map(|v| v / v.norm()).collect::<Vec<_>>())
    } else {
        None
    };
    for (a, arm) in new.arms.iter_mut().enumerate() {
        let (ex, cmd) = (&pass.executed[a], &pass.commanded[a]);
        let dp: Vec<Vector3<f64>> = (0..pass.te.len()).map(|k| ex[k].p - cmd[k].p).collect();
        let mut dpos = interp3(&tj, &te, &order, &dp);
        if let Some(u) = &tangent {
            for (d, u) in dpos.iter_mut().zip(u) {
                *d -= u * d.dot(u);
            }
        }
        let dq: Vec<Vector3<f64>> = (0..pass.te.len()).map(|k| (ex[k].q * cmd[k].q.conj()).shortest().log()).collect();
        let dlog = interp3(&tj, &te, &order, &dq);
        for (i, &j) in rows.iter().enumerate() {
            arm[j].p += dpos[i] * opts.zeta;
            arm[j].q = Quat::exp(&(dlog[i] * opts.zeta)) * arm[j].q;
        }
        let mut q: Vec<Quat> = arm.iter().map(|p| p.q.normalized()).collect();
        make_sign_continuous(&mut q);
        for (p, q) in arm.iter_mut().zip(q) {
            p.q = q;
        }
    }
    Ok((new, mask))
}

#[cfg(test)]
mod tests;
