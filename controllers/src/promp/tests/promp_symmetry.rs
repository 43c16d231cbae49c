use super::super::basis::Basis;
use super::super::gaussian::kl_divergence;
use super::super::model::{LearnOptions, ProMp};
use super::super::promp_symmetry::{
    symmetrise_promp, RigidTransform, SymmetrisationMethod, SymmetriseOptions, Symmetriser,
};
use super::super::symmetry::Surface;
use super::{demos_arm1, reflect_demos};
use crate::numerics::Rng;
use faer::Mat;
use nalgebra::{Matrix3, Rotation3, Vector3};

pub fn plane() -> Surface {
    Surface::plane(Vector3::new(0.15, 1.0, -0.1), -0.05).unwrap()
}

/// Arm 1 on the positive side of [`plane`], about 0.3 m from it.
pub fn plane_base(s: f64) -> Vector3<f64> {
    Vector3::new(0.5 + 0.2 * s, 0.3 + 0.05 * (std::f64::consts::TAU * s).sin(), 0.3 + 0.2 * s * s)
}

pub fn learn(demos: &[Vec<[f64; 3]>], m: usize) -> ProMp {
    ProMp::learn(Basis::with_default_width(m).unwrap(), demos, &LearnOptions::default()).unwrap().0
}

/// §H.3: for a plane, method 3 is exactly `(H ⊗ I_M) Σ_w (H ⊗ I_M)ᵀ` and `μ_sw = (H ⊗ I_M) μ_w + L ⊗ 1`
/// (the Kronecker forms built independently here).
#[test]
fn plane_method3_is_the_kronecker_form() {
    let mut rng = Rng::new(31);
    let p = learn(&demos_arm1(&mut rng, 8, 120, &plane_base, 0.02, 2e-4), 10);
    let s = plane();
    let (q, rep) = symmetrise_promp(&p, &s, SymmetriseOptions::default()).unwrap();
    let Surface::Plane { n, d } = s else { unreachable!() };
    let h = Matrix3::identity() - 2.0 * Vector3::from(n) * Vector3::from(n).transpose();
    let m = 10;
    let hk = Mat::from_fn(3 * m, 3 * m, |i, j| if i % m == j % m { h[(i / m, j / m)] } else { 0.0 });
    let expect = &hk * p.cov_weights() * hk.transpose();
    let diff = (0..3 * m)
        .flat_map(|i| (0..3 * m).map(move |j| (i, j)))
        .map(|(i, j)| (q.cov_weights()[(i, j)] - expect[(i, j)]).abs())
        .fold(0.0, f64::max);
    let scale = (0..3 * m).map(|i| expect[(i, i)]).fold(0.0, f64::max);
    let mu_err = (0..3 * m)
        .map(|i| {
            let hm: f64 = (0..3).map(|e| h[(i / m, e)] * p.mean_weights()[e * m + i % m]).sum();
            (q.mean_weights()[i] - hm + 2.0 * d * n[i / m]).abs()
        })
        .fold(0.0, f64::max);
    println!(
        "plane method 3 vs Kronecker form: covariance {:.1e} (relative), mean {mu_err:.1e} m, min eigenvalue {:.2e}",
        diff / scale,
        rep.min_eigenvalue
    );
    assert!(diff < 1e-8 * scale && mu_err < 1e-8);
}

/// Perfectly symmetric demonstrations: KL(ProMP₂ ‖ symmetric ProMP₁) is 0 to round-off (method 3).
#[test]
fn perfectly_symmetric_demos_give_zero_kl() {
    let mut rng = Rng::new(32);
    let d1 = demos_arm1(&mut rng, 8, 150, &plane_base, 0.02, 2e-4);
    let d2 = reflect_demos(&mut rng, &d1, &plane(), 0.0);
    let (p1, p2) = (learn(&d1, 10), learn(&d2, 10));
    let (s1, _) = symmetrise_promp(&p1, &plane(), SymmetriseOptions::default()).unwrap();
    let kl = kl_divergence(p2.mean_weights(), p2.cov_weights(), s1.mean_weights(), s1.cov_weights()).unwrap();
    let kl_raw = kl_divergence(p2.mean_weights(), p2.cov_weights(), p1.mean_weights(), p1.cov_weights()).unwrap();
    println!("perfectly symmetric demos: KL(N2 || N_s1) = {kl:.2e} (unsymmetrised ProMP1: {kl_raw:.2e})");
    assert!(kl < 1e-8 && kl_raw > 1e3, "{kl} {kl_raw}");
}

/// Method 2 (§H.3): its raw Σ_sw is indefinite in most 8-demo cases (the reason for the floor);
/// with the floor it is SPD; method 3 has the lower KL in every case.
#[test]
fn method2_needs_its_floor_and_method3_wins() {
    let mut indefinite = 0;
    let cases = 10;
    for seed in 0..cases {
        let mut rng = Rng::new(300 + seed);
        let d1 = demos_arm1(&mut rng, 8, 150, &plane_base, 0.02, 2e-4);
        let d2 = reflect_demos(&mut rng, &d1, &plane(), 2e-4);
        let (p1, p2) = (learn(&d1, 10), learn(&d2, 10));
        let opts2 =
            SymmetriseOptions { method: SymmetrisationMethod::PerTime { floor_fraction: 1e-6 }, ..Default::default() };
        let (s2, rep2) = symmetrise_promp(&p1, &plane(), opts2).unwrap();
        let (s3, _) = symmetrise_promp(&p1, &plane(), SymmetriseOptions::default()).unwrap();
        indefinite += (rep2.min_eigenvalue < 0.0) as usize;
        let kl2 = kl_divergence(p2.mean_weights(), p2.cov_weights(), s2.mean_weights(), s2.cov_weights()).unwrap();
        let kl3 = kl_divergence(p2.mean_weights(), p2.cov_weights(), s3.mean_weights(), s3.cov_weights()).unwrap();
        if seed == 0 {
            println!(
                "method 2: {} eigenvalues floored (min {:.2e}); KL method 2 = {kl2:.3e}, method 3 = {kl3:.3e}",
                rep2.floored, rep2.min_eigenvalue
            );
        }
        assert!(kl3 < kl2, "seed {seed}: {kl3} vs {kl2}");
    }
    println!("method 2 indefinite before the floor in {indefinite}/{cases} cases");
    assert!(indefinite >= cases as usize / 2);
}

/// The change to arm 2's base frame: the symmetric ProMP's mean and covariance at s are those of the
/// base-changed symmetric Gaussian (plane: exact, since the map is affine).
#[test]
fn base_change_is_applied_after_the_symmetry() {
    let mut rng = Rng::new(33);
    let p = learn(&demos_arm1(&mut rng, 8, 120, &plane_base, 0.02, 2e-4), 10);
    let rot = Rotation3::from_euler_angles(0.1, -0.3, 2.0).into_inner();
    let tr = RigidTransform::new(rot, Vector3::new(0.1, -0.7, 0.05)).unwrap();
    let (q, _) =
        symmetrise_promp(&p, &plane(), SymmetriseOptions { base_change: Some(tr), ..Default::default() }).unwrap();
    for s in [0.0, 0.3, 0.77, 1.0] {
        let (m, c) = plane().reflect_gaussian(&p.mean_at(s).unwrap(), &p.cov_at(s).unwrap()).unwrap();
        assert!((q.mean_at(s).unwrap() - tr.apply(&m)).norm() < 1e-8);
        assert!((q.cov_at(s).unwrap() - rot * c * rot.transpose()).norm() < 1e-8 * c.norm());
    }
    assert!(RigidTransform::new(2.0 * rot, Vector3::zeros()).is_err());
}

/// Symmetric Learning's per-sample map (§H.6) for a plane is `(H ⊗ I)w + L ⊗ 1`.
#[test]
fn symmetric_weights_of_a_sample() {
    let basis = Basis::with_default_width(7).unwrap();
    let sym = Symmetriser::new(basis, SymmetriseOptions::default()).unwrap();
    let mut rng = Rng::new(34);
    let w: Vec<f64> = (0..21).map(|_| 0.3 * rng.normal() + 0.5).collect();
    let s = plane();
    let Surface::Plane { n, d } = s else { unreachable!() };
    let w2 = sym.weights(&w, &s).unwrap();
    for (i, v) in w2.iter().enumerate() {
        let hw: f64 = (0..3).map(|e| ((i / 7 == e) as u8 as f64 - 2.0 * n[i / 7] * n[e]) * w[e * 7 + i % 7]).sum();
        assert!((v - (hw - 2.0 * d * n[i / 7])).abs() < 1e-9, "{i}");
    }
    assert!(sym.weights(&w[..20], &s).is_err());
}
