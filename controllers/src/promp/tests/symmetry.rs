use super::super::error::PrompError;
use super::super::symmetry::Surface;
use super::{random_cov, random_unit};
use crate::numerics::Rng;
use nalgebra::{Matrix3, Vector3};

fn surfaces() -> Vec<Surface> {
    vec![
        Surface::plane(Vector3::new(0.3, -1.0, 0.2), 0.15).unwrap(),
        Surface::sphere(Vector3::new(0.1, -0.2, 0.4), 0.3).unwrap(),
        Surface::cylinder([0.2, 0.1], 0.25).unwrap(),
    ]
}

/// A random point at a radial distance in (0.2R, 1.8R) for curved surfaces, near the plane otherwise.
fn random_point(rng: &mut Rng, s: &Surface) -> Vector3<f64> {
    match *s {
        Surface::Plane { .. } => Vector3::from_fn(|_, _| 0.5 * rng.normal()),
        Surface::Sphere { c, r } => Vector3::from(c) + (0.2 + 1.6 * rng.uniform()) * r * random_unit(rng),
        Surface::Cylinder { c_xy, r } => {
            let a = std::f64::consts::TAU * rng.uniform();
            let rho = (0.2 + 1.6 * rng.uniform()) * r;
            Vector3::new(c_xy[0] + rho * a.cos(), c_xy[1] + rho * a.sin(), rng.normal())
        }
    }
}

fn is_spd(m: &Matrix3<f64>) -> bool {
    (m - m.transpose()).abs().max() == 0.0 && m.cholesky().is_some()
}

/// §H.2: reflecting twice returns (μ, Σ) to 1e-12 and every Σ_s is SPD, over 2000 random anisotropic
/// cases (standard deviations spread over 1e3) per surface.
#[test]
fn reflecting_twice_is_identity_and_always_spd() {
    let mut rng = Rng::new(11);
    for s in surfaces() {
        let mut worst = (0.0f64, 0.0f64);
        for _ in 0..2000 {
            let mu = random_point(&mut rng, &s);
            let sigma = random_cov(&mut rng, 0.05, 1e3);
            let (mu_s, sig_s) = s.reflect_gaussian(&mu, &sigma).unwrap();
            assert!(is_spd(&sig_s), "{s:?}: Σ_s not SPD for μ = {mu:?}");
            let (mu2, sig2) = s.reflect_gaussian(&mu_s, &sig_s).unwrap();
            worst.0 = worst.0.max((mu2 - mu).norm());
            worst.1 = worst.1.max((sig2 - sigma).abs().max() / sigma.abs().max());
        }
        println!(
            "{:?}: twice-reflection error mean {:.1e} m, covariance {:.1e} (relative)",
            s.kind(),
            worst.0,
            worst.1
        );
        assert!(worst.0 < 1e-12 && worst.1 < 1e-12, "{s:?}: {worst:?}");
    }
}

/// The mid-point of μ and μ_s lies on the surface (§H.2) and the plane map equals H μ + L.
#[test]
fn midpoint_lies_on_surface() {
    let mut rng = Rng::new(12);
    for s in surfaces() {
        for _ in 0..200 {
            let x = random_point(&mut rng, &s);
            let m = 0.5 * (x + s.reflect_point(&x).unwrap());
            let dist = match s {
                Surface::Plane { n, d } => Vector3::from(n).dot(&m) + d,
                Surface::Sphere { c, r } => (m - Vector3::from(c)).norm() - r,
                Surface::Cylinder { c_xy, r } => ((m.x - c_xy[0]).powi(2) + (m.y - c_xy[1]).powi(2)).sqrt() - r,
            };
            assert!(dist.abs() < 1e-14, "{s:?}: mid-point off the surface by {dist:e}");
        }
    }
}

/// The Jacobian form against central finite differences of the point map (h = 1e-6 m).
#[test]
fn jacobian_matches_finite_differences() {
    let mut rng = Rng::new(13);
    let h = 1e-6;
    for s in surfaces() {
        for _ in 0..200 {
            let x = random_point(&mut rng, &s);
            let j = s.jacobian(&x).unwrap();
            let fd = Matrix3::from_fn(|r, c| {
                let mut e = Vector3::zeros();
                e[c] = h;
                (s.reflect_point(&(x + e)).unwrap()[r] - s.reflect_point(&(x - e)).unwrap()[r]) / (2.0 * h)
            });
            // Central differences: O(h² · |∂³f|) ≈ 1e-12 / R² plus round-off 1e-16/h.
            assert!((j - fd).abs().max() < 1e-7, "{s:?} at {x:?}: J {j} vs FD {fd}");
        }
    }
}

/// Monte Carlo: with small noise (σ ≈ 1e-3 R) the sample covariance of mapped samples agrees with
/// J Σ Jᵀ; both inside (k > 1, amplified) and outside (k < 1, shrunk) the sphere and cylinder.
#[test]
fn jacobian_covariance_matches_monte_carlo() {
    let mut rng = Rng::new(14);
    let n = 200_000;
    for s in surfaces().into_iter().skip(1) {
        for radial in [0.6, 1.5] {
            let (c, big_r) = match s {
                Surface::Sphere { c, r } => (Vector3::from(c), r),
                Surface::Cylinder { c_xy, r } => (Vector3::new(c_xy[0], c_xy[1], 0.3), r),
                _ => unreachable!(),
            };
            let mu = c + radial * big_r * Vector3::new(0.6, 0.8, 0.0);
            let sigma = random_cov(&mut rng, 1e-3 * big_r, 5.0);
            let l = sigma.cholesky().unwrap().l();
            let (_, expected) = s.reflect_gaussian(&mu, &sigma).unwrap();
            let ys: Vec<Vector3<f64>> = (0..n)
                .map(|_| s.reflect_point(&(mu + l * Vector3::new(rng.normal(), rng.normal(), rng.normal()))).unwrap())
                .collect();
            let mean = ys.iter().sum::<Vector3<f64>>() / n as f64;
            let cov = ys.iter().map(|y| (y - mean) * (y - mean).transpose()).sum::<Matrix3<f64>>() / (n - 1) as f64;
            let rel = (cov - expected).norm() / expected.norm();
            println!("{:?} r = {radial} R: Monte-Carlo vs J Σ Jᵀ relative error {rel:.2e}", s.kind());
            // Sampling error ≈ √(2/n) ≈ 0.3 %, linearisation bias ≈ σ/R ≈ 0.1 %.
            assert!(rel < 0.015, "{s:?}: {rel}");
        }
    }
}

/// A sphere of radius R tangent-equivalent to a plane (centre R behind it) tends to the planar
/// result as R → ∞, the error falling like 1/R (measured ≈ 0.4/R).
#[test]
fn large_sphere_tends_to_plane() {
    let mut rng = Rng::new(15);
    let n = Vector3::new(0.2, 0.9, -0.3).normalize();
    let p0 = Vector3::new(0.1, 0.2, 0.3);
    let plane = Surface::plane(n, -n.dot(&p0)).unwrap();
    let mu = p0 + 0.15 * n + Vector3::new(0.05, -0.02, 0.04);
    let sigma = random_cov(&mut rng, 0.02, 10.0);
    let (mp, sp) = plane.reflect_gaussian(&mu, &sigma).unwrap();
    let mut prev = f64::INFINITY;
    for big_r in [1e1, 1e2, 1e3, 1e4, 1e5] {
        let sphere = Surface::sphere(p0 - big_r * n, big_r).unwrap();
        let (ms, ss) = sphere.reflect_gaussian(&mu, &sigma).unwrap();
        let err = (ms - mp).norm() + (ss - sp).norm() / sp.norm();
        println!("R = {big_r:e}: sphere vs plane error {err:.2e}");
        assert!(err < prev / 5.0 && err < 1.0 / big_r, "R = {big_r}: {err}");
        prev = err;
    }
}

#[test]
fn invalid_inputs_are_refused() {
    let sphere = Surface::sphere(Vector3::zeros(), 0.3).unwrap();
    let e = sphere.reflect_point(&Vector3::zeros()).unwrap_err();
    assert!(
        matches!(&e, PrompError::Invalid { what, problem } if what == "symmetry map" && problem.contains("radial distance")),
        "{e}"
    );
    assert!(sphere.reflect_point(&Vector3::new(0.6, 0.0, 0.0)).is_err()); // r = 2R
    assert!(sphere.reflect_point(&Vector3::new(0.7, 0.0, 0.0)).is_err());
    let cyl = Surface::cylinder([0.0, 0.0], 0.3).unwrap();
    assert!(cyl.reflect_point(&Vector3::new(0.0, 0.0, 5.0)).is_err()); // on the axis
    assert!(Surface::sphere(Vector3::zeros(), 0.0).is_err());
    assert!(Surface::sphere(Vector3::zeros(), f64::NAN).is_err());
    assert!(Surface::plane(Vector3::zeros(), 1.0).is_err());
    assert!(Surface::Plane { n: [1.0, 1.0, 0.0], d: 0.0 }.reflect_point(&Vector3::zeros()).is_err());
    let bad = Matrix3::new(1.0, 2.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
    assert!(sphere.reflect_gaussian(&Vector3::new(0.1, 0.0, 0.0), &bad).is_err());
}
