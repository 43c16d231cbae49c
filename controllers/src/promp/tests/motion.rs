//! Basis derivatives and the symmetric motion (docs/methods.md §H.1–H.2) against central finite
//! differences of the positions they differentiate.

use super::super::basis::Basis;
use super::super::error::PrompError;
use super::super::motion::{Motion, WeightMotion};
use super::super::symmetry::Surface;
use crate::numerics::Rng;
use nalgebra::Vector3;

#[test]
fn basis_derivatives_match_finite_differences_and_sum_to_zero() {
    let basis = Basis::with_default_width(12).unwrap();
    let m = basis.n_basis;
    let (mut b, mut db, mut ddb) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
    let h = 1e-5;
    let mut worst = [0.0f64; 2];
    for k in 0..=40 {
        let s = -0.1 + 1.2 * k as f64 / 40.0;
        basis.derivatives_into(s, &mut b, &mut db, &mut ddb);
        assert_eq!(b, basis.values(s).unwrap(), "b(s) must equal values()");
        let (p, q, c) = (basis.values(s + h).unwrap(), basis.values(s - h).unwrap(), basis.values(s).unwrap());
        for i in 0..m {
            worst[0] = worst[0].max((db[i] - (p[i] - q[i]) / (2.0 * h)).abs());
            worst[1] = worst[1].max((ddb[i] - (p[i] - 2.0 * c[i] + q[i]) / (h * h)).abs() / (1.0 + ddb[i].abs()));
        }
        // Σ bᵢ = 1 everywhere, so its derivatives vanish (partition of unity, §H.1).
        assert!(db.iter().sum::<f64>().abs() < 1e-9 && ddb.iter().sum::<f64>().abs() < 1e-6);
    }
    println!("basis derivatives vs finite differences: b' {:.1e}, b'' (relative) {:.1e}", worst[0], worst[1]);
    assert!(worst[0] < 1e-6 && worst[1] < 1e-4, "{worst:?}");
}

/// A smooth curve and its exact derivatives (for the reflected-motion check).
fn curve(t: f64, centre: Vector3<f64>) -> Motion {
    let w = 1.3;
    let p = centre + Vector3::new(0.15 * (w * t).cos(), 0.12 * (w * t).sin(), 0.05 * t);
    let v = Vector3::new(-0.15 * w * (w * t).sin(), 0.12 * w * (w * t).cos(), 0.05);
    let a = Vector3::new(-0.15 * w * w * (w * t).cos(), -0.12 * w * w * (w * t).sin(), 0.0);
    Motion { p, v, a }
}

#[test]
fn reflected_velocity_and_acceleration_match_finite_differences() {
    let c = Vector3::new(0.1, -0.2, 0.4);
    let surfaces = [
        Surface::plane(Vector3::new(0.2, 1.0, 0.1), -0.05).unwrap(),
        Surface::sphere(c, 0.3).unwrap(),
        Surface::cylinder([c.x, c.y], 0.25).unwrap(),
    ];
    let h = 1e-4;
    for s in &surfaces {
        let mut worst = [0.0f64; 3];
        for k in 0..20 {
            let t = 0.2 * k as f64;
            let (m, mp, mm) = (curve(t, c), curve(t + h, c), curve(t - h, c));
            let (r, rp, rm) =
                (s.reflect_motion(&m).unwrap(), s.reflect_motion(&mp).unwrap(), s.reflect_motion(&mm).unwrap());
            let fd_v = (rp.p - rm.p) / (2.0 * h);
            let fd_a = (rp.p - 2.0 * r.p + rm.p) / (h * h);
            worst[0] = worst[0].max((r.v - fd_v).norm());
            worst[1] = worst[1].max((r.a - fd_a).norm());
            // ẋ_s = J ẋ with §H.2's Jacobian.
            worst[2] = worst[2].max((r.v - s.jacobian(&m.p).unwrap() * m.v).norm());
        }
        println!("{:?}: |v - FD| {:.1e}, |a - FD| {:.1e}, |v - J v| {:.1e}", s.kind(), worst[0], worst[1], worst[2]);
        assert!(worst[0] < 1e-7 && worst[1] < 1e-5 && worst[2] < 1e-12, "{s:?}: {worst:?}");
    }
}

#[test]
fn weight_motion_is_the_promp_position_and_its_time_derivatives() {
    let basis = Basis::with_default_width(8).unwrap();
    let mut rng = Rng::new(3);
    let w: Vec<f64> = (0..basis.dim()).map(|_| 0.1 * rng.normal()).collect();
    let mut wm = WeightMotion::new(basis, w.clone()).unwrap();
    let duration = 2.5;
    let h = 1e-5;
    for k in 0..=10 {
        let s = k as f64 / 10.0;
        let m = wm.at(s, duration);
        let pos = |s: f64| {
            let b = basis.values(s).unwrap();
            Vector3::from_fn(|d, _| (0..8).map(|i| b[i] * w[d * 8 + i]).sum::<f64>())
        };
        assert!((m.p - pos(s)).norm() < 1e-15);
        let fd_v = (pos(s + h) - pos(s - h)) / (2.0 * h * duration);
        assert!((m.v - fd_v).norm() < 1e-8, "{} vs {}", m.v, fd_v);
    }
    let e = WeightMotion::new(basis, vec![0.0; 5]).unwrap_err();
    assert!(
        matches!(&e, PrompError::Invalid { what, problem } if what == "ProMP motion" && problem.contains("24 expected")),
        "{e}"
    );
}
