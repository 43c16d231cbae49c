//! The RBF weights of a discrete DMP fitted in trajectory space (docs/methods.md §A.4, "rollout
//! least squares"): the weights that make the DMP's own rollout from rest closest to the
//! demonstrations, with the forcing term's value at x = 1 fixed so that the rollout starts with
//! the demonstration's acceleration.
//!
//! The transformation system of §A.2 is linear in (y, z) and in the weights, so the rollout is
//! `y(t) = y_free(t) + s Σᵢ wᵢ rᵢ(t)`: `y_free` runs from y₀ at rest with f = 0 towards g, and `rᵢ` is
//! the response from rest to the i-th normalised basis function `x ψᵢ/Σψ` alone (g = 0). Both are
//! integrated as the DMP integrates (RK4 with the forcing at the exact phases, internal steps ≤
//! `max_step`, docs/methods.md §A.5), sampled at the demonstration's times, and the weights solve
//! `min Σ_k ‖s R w − (y_demo − y_free)‖² + λ‖w‖²` subject to
//! `f(1) = τ² ÿ_demo(0) − α_z β_z (g − y₀)` (divided by s; the mean over demonstrations).

use super::basis::{ridge_solve, RbfBasis, RbfForcing};
use super::discrete::DiscreteSpec;
use crate::dmp::error::{invalid, DmpError};
use nalgebra::{DMatrix, DVector};

/// One demonstration of a linear part (dimension-major `y[d][k]` at `t[k]`) and the spec that
/// [`super::discrete::forcing_targets_with`] made of it (its start, goal, τ and scaling).
pub struct RolloutDemo<'a> {
    pub t: &'a [f64],
    pub y: &'a [Vec<f64>],
    pub spec: &'a DiscreteSpec,
}

/// Samples, at every `t[k]`, the positions of `channels` independent transformation systems of
/// §A.2 (ν = 1) started at `y0[c]` at rest, with goals `goal[c]` and forcing `force(x, out)` (all
/// channels at once), integrated by RK4 steps ≤ `max_step` between samples. Row k = sample k.
fn sample_responses(
    t: &[f64],
    spec: &DiscreteSpec,
    y0: &[f64],
    goal: &[f64],
    max_step: f64,
    mut force: impl FnMut(f64, &mut [f64]),
) -> DMatrix<f64> {
    let p = spec.params;
    let (tau, az, bz) = (p.tau, p.alpha_z, p.beta_z);
    let n = y0.len();
    let phase = |s: f64| (-p.alpha_x * s / tau).exp();
    let (mut y, mut z) = (y0.to_vec(), vec![0.0; n]);
    let mut f = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
    let mut out = DMatrix::zeros(t.len(), n);
    for (c, v) in y.iter().enumerate() {
        out[(0, c)] = *v;
    }
    let rhs = |y: f64, z: f64, g: f64, f: f64| (z / tau, (az * (bz * (g - y) - z) + f) / tau);
    for k in 1..t.len() {
        let (a, b) = (t[k - 1] - t[0], t[k] - t[0]);
        let m = ((b - a) / max_step).ceil().max(1.0) as usize;
        let h = (b - a) / m as f64;
        for j in 0..m {
            let s0 = a + j as f64 * h;
            for (i, fi) in f.iter_mut().enumerate() {
                force(phase(s0 + 0.5 * h * i as f64), fi);
            }
            for c in 0..n {
                let (yc, zc, g) = (y[c], z[c], goal[c]);
                let k1 = rhs(yc, zc, g, f[0][c]);
                let k2 = rhs(yc + 0.5 * h * k1.0, zc + 0.5 * h * k1.1, g, f[1][c]);
                let k3 = rhs(yc + 0.5 * h * k2.0, zc + 0.5 * h * k2.1, g, f[1][c]);
                let k4 = rhs(yc + h * k3.0, zc + h * k3.1, g, f[2][c]);
                y[c] = yc + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
                z[c] = zc + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            }
        }
        for (c, v) in y.iter().enumerate() {
            out[(k, c)] = *v;
        }
    }
    out
}

/// Fits the weights of `basis` to `demos` (all with the same dimensions) in trajectory space
/// (module doc), ridge `ridge` as in §A.4 (λ = max(ridge, 1e-12) · tr(AᵀA)/N per dimension).
pub fn fit(basis: RbfBasis, demos: &[RolloutDemo], ridge: f64, max_step: f64) -> Result<RbfForcing, DmpError> {
    basis.check()?;
    let Some(first) = demos.first() else {
        return Err(invalid!("rollout least squares", "no demonstrations"));
    };
    if !(max_step > 0.0 && max_step.is_finite()) {
        return Err(invalid!("rollout least squares", "max_step = {max_step} must be finite and > 0"));
    }
    let (nb, dims) = (basis.len(), first.spec.dims());
    let mut ata = vec![DMatrix::zeros(nb, nb); dims];
    let mut rhs = vec![DVector::zeros(nb); dims];
    let mut pin = vec![0.0; dims];
    let mut row = vec![0.0; nb];
    for (k, d) in demos.iter().enumerate() {
        let spec = d.spec;
        if spec.dims() != dims || d.y.len() != dims || d.y.iter().any(|y| y.len() != d.t.len()) || d.t.len() < 4 {
            return Err(invalid!(
                "rollout least squares",
                "demonstration {}: {} dimensions of {} samples do not match the part's {dims} dimensions",
                k + 1,
                d.y.len(),
                d.t.len()
            ));
        }
        let basis_force = |x: f64, out: &mut [f64]| {
            basis.normalized(x, &mut row);
            for (o, r) in out.iter_mut().zip(&row) {
                *o = x * r;
            }
        };
        let r = sample_responses(d.t, spec, &vec![0.0; nb], &vec![0.0; nb], max_step, basis_force);
        let free = sample_responses(d.t, spec, &spec.start, &spec.goal, max_step, |_, out| out.fill(0.0));
        let rtr = r.transpose() * &r;
        let p = spec.params;
        for dim in 0..dims {
            let s = spec.scale(dim, spec.start[dim], spec.goal[dim]);
            let e = DVector::from_iterator(d.t.len(), (0..d.t.len()).map(|j| d.y[dim][j] - free[(j, dim)]));
            ata[dim] += &rtr * (s * s);
            rhs[dim] += r.transpose() * e * s;
            let ydd0 = crate::math::second_derivative(d.t, &d.y[dim])[0];
            let f1 = p.tau * p.tau * ydd0 - p.alpha_z * p.beta_z * (spec.goal[dim] - spec.start[dim]);
            pin[dim] += f1 / s / demos.len() as f64;
        }
    }
    let mut c = vec![0.0; nb];
    basis.normalized(1.0, &mut c);
    let weights = (0..dims)
        .map(|dim| ridge_solve(&ata[dim], &rhs[dim..=dim], ridge, Some((&c, &pin[dim..=dim]))).map(|mut w| w.remove(0)))
        .collect::<Result<Vec<_>, _>>()?;
    let out = RbfForcing { basis, weights };
    out.check()?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dmp::basis::RbfFit;
    use crate::dmp::canonical::DmpParams;
    use crate::dmp::discrete::{forcing_targets, Demonstration, DiscreteDmp, Scaling};

    /// 1.5 s at 2 ms: dimension 0 starts at rest, dimension 1 starts moving (0.4 m/s).
    fn demo() -> (Vec<f64>, Vec<Vec<f64>>) {
        let t: Vec<f64> = (0..=750).map(|k| k as f64 * 2e-3).collect();
        let s = |t: f64| t / 1.5;
        let mj = |s: f64| s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
        let y0 = t.iter().map(|&t| 0.3 * mj(s(t)) + 0.05 * (std::f64::consts::TAU * mj(s(t))).sin()).collect();
        let y1 = t.iter().map(|&t| 0.6 * s(t) * (1.0 - s(t)) + 0.2 * mj(s(t))).collect();
        (t, vec![y0, y1])
    }

    fn rms_and_start_step(forcing: RbfForcing, d: &Demonstration) -> (f64, f64) {
        let (spec, _) = forcing_targets(d, DmpParams::default(), Scaling::Amplitude).unwrap();
        let mut dmp = DiscreteDmp::new(spec, Box::new(forcing)).unwrap();
        let r = dmp.rollout(2e-3, 1.5);
        let mut sq = 0.0;
        for (yd, yr) in d.y.iter().zip(&r.y) {
            sq += yd.iter().zip(yr).map(|(a, b)| (a - b).powi(2)).sum::<f64>();
        }
        let step =
            (0..2).map(|i| (r.ydd[i][0] - crate::math::second_derivative(d.t, &d.y[i])[0]).powi(2)).sum::<f64>().sqrt();
        ((sq / d.t.len() as f64).sqrt(), step)
    }

    #[test]
    fn beats_the_forcing_fit_and_starts_with_the_demonstrated_acceleration() {
        let (t, y) = demo();
        let d = Demonstration::new(&t, &y);
        let (spec, data) = forcing_targets(&d, DmpParams::default(), Scaling::Amplitude).unwrap();
        let basis = RbfBasis::new(30, spec.params.alpha_x, 1.0).unwrap();
        let rd = [RolloutDemo { t: &t, y: &y, spec: &spec }];
        let rollout = fit(basis.clone(), &rd, 1e-12, 1e-3).unwrap();
        let ls = RbfForcing::fit(basis.clone(), &data, RbfFit::LeastSquares { ridge: 1e-12 }).unwrap();
        let pinned = RbfForcing::fit(basis, &data, RbfFit::PinnedLeastSquares { ridge: 1e-12 }).unwrap();
        let (r_traj, s_traj) = rms_and_start_step(rollout, &d);
        let (r_ls, s_ls) = rms_and_start_step(ls, &d);
        let (r_pin, s_pin) = rms_and_start_step(pinned, &d);
        eprintln!(
            "RMS / start-up step: rollout LS {r_traj:.2e} m / {s_traj:.1e} m/s², forcing LS {r_ls:.2e} / {s_ls:.1e}, \
             pinned forcing LS {r_pin:.2e} / {s_pin:.1e}"
        );
        // The moving start (dimension 1) costs the forcing fits most of their error (it starts at rest).
        assert!(r_traj < 0.3 * r_ls, "{r_traj} vs {r_ls}"); // measured 1.62e-3 vs 6.78e-3 m (0.24)
        assert!(s_traj < 1e-9, "{s_traj}"); // measured 1.4e-15 m/s² (forcing LS 6.7 m/s²)
                                            // Pinned f(1) = f_target(1): dimension 0 (at rest) has no step, dimension 1 (rolled out from
                                            // rest) keeps exactly α_z ẏ(0)/τ of it.
        let expected = spec.params.alpha_z * crate::math::gradient(&t, &y[1])[0] / spec.params.tau;
        assert!((s_pin - expected).abs() < 1e-9 * expected, "{s_pin} vs {expected}");
    }
}
