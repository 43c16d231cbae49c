use super::super::error::PrompError;
use super::super::model::ProMp;
use super::super::promp_symmetry::{SymmetriseOptions, Symmetriser};
use super::super::refine::{kl_to_symmetric, refine_surface, RefineOptions};
use super::super::surface_estimation::{estimate_from_promps, estimate_plane, estimate_sphere, surface_statistics};
use super::super::symmetry::{Surface, SurfaceKind};
use super::promp_symmetry::{learn, plane, plane_base};
use super::{demos_arm1, reflect_demos};
use crate::numerics::Rng;
use nalgebra::Vector3;

const M: usize = 10;
type Demos = Vec<Vec<[f64; 3]>>;

fn angle_deg(a: [f64; 3], b: [f64; 3]) -> f64 {
    Vector3::from(a).angle(&Vector3::from(b)).to_degrees()
}

fn sphere() -> Surface {
    Surface::sphere(Vector3::new(0.1, -0.2, 0.4), 0.3).unwrap()
}
fn sphere_base(s: f64) -> Vector3<f64> {
    let (a, b) = (1.2 * s - 0.2, -0.3 + 0.7 * s);
    Vector3::new(0.1, -0.2, 0.4) + 0.2 * Vector3::new(a.cos() * b.cos(), a.sin() * b.cos(), b.sin())
}
fn cylinder() -> Surface {
    Surface::cylinder([0.2, 0.1], 0.25).unwrap()
}
fn cylinder_base(s: f64) -> Vector3<f64> {
    let a = 1.0 * s + 0.3;
    Vector3::new(0.2 + 0.17 * a.cos(), 0.1 + 0.17 * a.sin(), 0.2 + 0.3 * s)
}

/// 8 + 8 demos: arm 1 with 5 mm smooth variation and 0.2 mm noise, arm 2 its reflection + 0.2 mm noise.
fn pair(seed: u64, surface: &Surface, base: &dyn Fn(f64) -> Vector3<f64>, noise2: f64) -> (Demos, Demos) {
    let mut rng = Rng::new(seed);
    let d1 = demos_arm1(&mut rng, 8, 150, base, 0.005, 2e-4);
    let d2 = reflect_demos(&mut rng, &d1, surface, noise2);
    (d1, d2)
}

fn kl(p1: &ProMp, p2: &ProMp, s: &Surface) -> f64 {
    kl_to_symmetric(p1, p2, s, &Symmetriser::new(p1.basis(), SymmetriseOptions::default()).unwrap()).unwrap()
}

/// Plane from a noisy plane-symmetric pair (tolerance: normal < 0.5°, offset < 1 mm); perfect pair
/// to 1e-9; the symmetric ProMP₁'s KL is far below that of a 2° / 5 mm wrong plane; per-demo
/// parameter covariance is small and sign-consistent.
#[test]
fn plane_is_recovered_and_symmetrised_kl_is_small() {
    let truth = plane();
    let Surface::Plane { n: n0, d: d0 } = truth else { unreachable!() };
    let (d1, d2) = pair(41, &truth, &plane_base, 2e-4);
    let (p1, p2) = (learn(&d1, M), learn(&d2, M));
    let est = estimate_from_promps(SurfaceKind::Plane, &p1, &p2, 100).unwrap();
    let Surface::Plane { n, d } = est else { unreachable!() };
    let (ang, off) = (angle_deg(n, n0), (d - d0).abs());
    let wrong = Surface::plane(Vector3::from(n0) + Vector3::new(0.035, 0.0, 0.0), d0 + 0.005).unwrap();
    let (kl_est, kl_true, kl_wrong) = (kl(&p1, &p2, &est), kl(&p1, &p2, &truth), kl(&p1, &p2, &wrong));
    println!("plane: normal error {ang:.4}°, offset error {:.4} mm; KL estimated {kl_est:.3e}, true {kl_true:.3e}, 2°/5 mm wrong {kl_wrong:.3e}", off * 1e3);
    assert!(ang < 0.5 && off < 1e-3);
    assert!(kl_est < 1e-2 * kl_wrong && kl_true < 1e-2 * kl_wrong);
    let stats = surface_statistics(SurfaceKind::Plane, &d1, &d2).unwrap();
    assert!(stats
        .estimates
        .iter()
        .all(|s| matches!(s, Surface::Plane { n, .. } if Vector3::from(*n).dot(&Vector3::from(n0)) > 0.99)));
    let sd: Vec<f64> = (0..4).map(|i| stats.cov[i][i].sqrt()).collect();
    println!(
        "plane per-demo parameter std (nx, ny, nz, d): {:?}",
        sd.iter().map(|v| format!("{v:.2e}")).collect::<Vec<_>>()
    );
    assert!(sd.iter().all(|&v| v < 5e-3 && v > 0.0));
    // Perfect pair.
    let (e1, e2) = pair(42, &truth, &plane_base, 0.0);
    let Surface::Plane { n, d } =
        estimate_from_promps(SurfaceKind::Plane, &learn(&e1, M), &learn(&e2, M), 100).unwrap()
    else {
        unreachable!()
    };
    assert!(angle_deg(n, n0) < 1e-7 && (d - d0).abs() < 1e-9, "{} {}", angle_deg(n, n0), (d - d0).abs());
}

/// Collinear mid-points (both arms move along parallel lines): the fallback normal from the mean of
/// μ₁ − μ₂ still gives the plane; the sign convention points to arm 1.
#[test]
fn plane_collinear_fallback() {
    let truth = plane();
    let Surface::Plane { n: n0, d: d0 } = truth else { unreachable!() };
    let n0v = Vector3::from(n0);
    let along = n0v.cross(&Vector3::z()).normalize();
    let t1: Vec<[f64; 3]> = (0..50)
        .map(|i| {
            let p = -d0 * n0v + 0.2 * n0v + 0.01 * i as f64 * along;
            [p.x, p.y, p.z]
        })
        .collect();
    let t2: Vec<[f64; 3]> = t1
        .iter()
        .map(|p| {
            let q = truth.reflect_point(&Vector3::from(*p)).unwrap();
            [q.x, q.y, q.z]
        })
        .collect();
    let Surface::Plane { n, d } = estimate_plane(&t1, &t2).unwrap() else { unreachable!() };
    assert!(angle_deg(n, n0) < 1e-6 && (d - d0).abs() < 1e-9);
    let e = estimate_sphere(&t1, &t2).unwrap_err();
    assert!(matches!(&e, PrompError::ParallelLines { kind, .. } if kind == "sphere"), "{e}");
    let Surface::Plane { n, .. } = estimate_plane(&t2, &t1).unwrap() else { unreachable!() };
    assert!(angle_deg(n, n0) > 179.9);
}

fn curved_case(name: &str, truth: Surface, base: &dyn Fn(f64) -> Vector3<f64>, kind: SurfaceKind, seed: u64) {
    let (d1, d2) = pair(seed, &truth, base, 2e-4);
    let (p1, p2) = (learn(&d1, M), learn(&d2, M));
    let est = estimate_from_promps(kind, &p1, &p2, 100).unwrap();
    let (pt, pe) = (truth.params(), est.params());
    let nc = pt.len() - 1;
    let centre_err = (0..nc).map(|i| (pt[i] - pe[i]).powi(2)).sum::<f64>().sqrt();
    let radius_err = (pt[nc] - pe[nc]).abs();
    let mut wrong_p = pt.clone();
    wrong_p[nc] += 0.01;
    let wrong = Surface::from_params(kind, &wrong_p).unwrap();
    let (kl_est, kl_true, kl_wrong) = (kl(&p1, &p2, &est), kl(&p1, &p2, &truth), kl(&p1, &p2, &wrong));
    let kl_raw =
        super::super::gaussian::kl_divergence(p2.mean_weights(), p2.cov_weights(), p1.mean_weights(), p1.cov_weights())
            .unwrap();
    let refined = refine_surface(&p1, &p2, &est, &RefineOptions::default()).unwrap();
    let pr = refined.surface.params();
    let centre_ref = (0..nc).map(|i| (pt[i] - pr[i]).powi(2)).sum::<f64>().sqrt();
    println!(
        "{name}: centre error {:.3} mm, radius error {:.3} mm; KL estimated {kl_est:.3e}, true {kl_true:.3e}, R + 1 cm {kl_wrong:.3e}, unsymmetrised {kl_raw:.3e}; \
         refined KL {:.3e} (centre error {:.3} mm, radius error {:.3} mm, {} evaluations)",
        centre_err * 1e3, radius_err * 1e3, refined.kl_final, centre_ref * 1e3, (pt[nc] - pr[nc]).abs() * 1e3, refined.evaluations
    );
    assert!(centre_err < 2e-3 && radius_err < 1e-3, "{name}");
    assert!(kl_est < 0.2 * kl_wrong && kl_true < 0.2 * kl_wrong && kl_est < 1e-2 * kl_raw, "{name}");
    // With noisy demonstrations the KL minimum is not the true surface (the KL at the truth is above
    // that at the estimate): refinement may only lower the KL and stay within 1 cm.
    assert!(refined.kl_final <= kl_est && refined.converged, "{name}");
    assert!(centre_ref < 1e-2 && (pt[nc] - pr[nc]).abs() < 1e-2, "{name}");
    let stats = surface_statistics(kind, &d1, &d2).unwrap();
    assert!(stats.cov.iter().enumerate().all(|(i, r)| r[i] > 0.0 && r[i].sqrt() < 5e-3), "{name}: {:?}", stats.cov);
}

/// Sphere (C = (0.1, −0.2, 0.4), R = 0.3; arm 1 at 0.2 m from C): centre < 2 mm, radius < 1 mm.
#[test]
fn sphere_is_recovered() {
    curved_case("sphere", sphere(), &sphere_base, SurfaceKind::Sphere, 43);
}

/// Vertical cylinder (axis (0.2, 0.1), R = 0.25; arm 1 at 0.17 m): axis < 2 mm, radius < 1 mm.
#[test]
fn cylinder_is_recovered() {
    curved_case("cylinder", cylinder(), &cylinder_base, SurfaceKind::Cylinder, 44);
}

/// KL refinement from a wrong plane (3°, 2 cm) by Nelder–Mead on the 3-DOF chart: to the truth within
/// 1e-4° / 1 µm on perfectly symmetric demos; within 0.5° / 2 mm on noisy ones (the KL minimum then
/// moves with the noise) with a KL reduction of more than 100×.
#[test]
fn plane_refinement_recovers_a_wrong_plane() {
    let truth = plane();
    let Surface::Plane { n: n0, d: d0 } = truth else { unreachable!() };
    let start = Surface::plane(Vector3::from(n0) + Vector3::new(0.0, 0.0, 0.0524), d0 + 0.02).unwrap();
    let Surface::Plane { n: ns, .. } = start else { unreachable!() };
    for (noise, tol_deg, tol_m) in [(0.0, 1e-4, 1e-6), (2e-4, 0.5, 2e-3)] {
        let (d1, d2) = pair(45, &truth, &plane_base, noise);
        let (p1, p2) = (learn(&d1, M), learn(&d2, M));
        let rep = refine_surface(&p1, &p2, &start, &RefineOptions::default()).unwrap();
        let Surface::Plane { n, d } = rep.surface else { unreachable!() };
        println!(
            "plane refinement (arm-2 noise {noise:e} m): start {:.2}° / {:.1} mm (KL {:.3e}) -> {:.2e}° / {:.2e} mm (KL {:.3e}), {} evaluations",
            angle_deg(ns, n0), (start.params()[3] - d0).abs() * 1e3, rep.kl_initial, angle_deg(n, n0), (d - d0).abs() * 1e3, rep.kl_final, rep.evaluations
        );
        assert!(
            angle_deg(n, n0) < tol_deg
                && (d - d0).abs() < tol_m
                && rep.kl_final < 1e-2 * rep.kl_initial
                && rep.converged
        );
    }
}
