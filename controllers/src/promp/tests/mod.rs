//! Tests of the ProMP / symmetrisation / REPS library (docs/methods.md §H; issue 7 item 2). Every
//! check compares against an independent reference: closed forms, finite differences, Monte Carlo.

mod gaussian;
mod motion;
mod promp;
mod promp_symmetry;
mod reps;
mod surface;
mod symmetry;

use super::symmetry::Surface;
use crate::numerics::Rng;
use nalgebra::{Matrix3, Rotation3, Vector3};

/// Random anisotropic SPD 3×3: random rotation, standard deviations spread over `ratio` (log-uniform).
pub fn random_cov(rng: &mut Rng, scale: f64, ratio: f64) -> Matrix3<f64> {
    let axis = Vector3::new(rng.normal(), rng.normal(), rng.normal());
    let rot = Rotation3::new(axis.normalize() * std::f64::consts::PI * rng.uniform());
    let sd = Vector3::from_fn(|_, _| scale * ratio.powf(-rng.uniform()));
    let d = Matrix3::from_diagonal(&sd.component_mul(&sd));
    let m = rot.matrix() * d * rot.matrix().transpose();
    0.5 * (m + m.transpose())
}

pub fn random_unit(rng: &mut Rng) -> Vector3<f64> {
    Vector3::new(rng.normal(), rng.normal(), rng.normal()).normalize()
}

/// Synthetic demonstrations of arm 1: a smooth 3-D curve `base(s)` plus, per demo, a random smooth
/// deformation (amplitude `var` m) and white sensor noise `noise` m, `t` samples each.
pub fn demos_arm1(
    rng: &mut Rng,
    k: usize,
    t: usize,
    base: &dyn Fn(f64) -> Vector3<f64>,
    var: f64,
    noise: f64,
) -> Vec<Vec<[f64; 3]>> {
    (0..k)
        .map(|_| {
            let a = Vector3::from_fn(|_, _| var * rng.normal());
            let b = Vector3::from_fn(|_, _| var * rng.normal());
            let c = Vector3::from_fn(|_, _| 0.5 * var * rng.normal());
            (0..t)
                .map(|i| {
                    let s = i as f64 / (t - 1) as f64;
                    let p = base(s) + a * (std::f64::consts::PI * s).sin() + b * s + c * (3.0 * s).cos();
                    [p.x + noise * rng.normal(), p.y + noise * rng.normal(), p.z + noise * rng.normal()]
                })
                .collect()
        })
        .collect()
}

/// Arm-2 demonstrations: the point-wise reflection of each arm-1 demo plus white noise.
pub fn reflect_demos(rng: &mut Rng, demos: &[Vec<[f64; 3]>], surface: &Surface, noise: f64) -> Vec<Vec<[f64; 3]>> {
    demos
        .iter()
        .map(|d| {
            d.iter()
                .map(|p| {
                    let q = surface.reflect_point(&Vector3::from(*p)).unwrap();
                    [q.x + noise * rng.normal(), q.y + noise * rng.normal(), q.z + noise * rng.normal()]
                })
                .collect()
        })
        .collect()
}
