//! §E.4 phase profiles: encoding a known Σ(x), serde round trip and validation.

use crate::bimanual_impedance::error::BimanualError;
use crate::bimanual_impedance::profile::{PhaseProfile, StiffnessProfile};
use crate::dmp::basis::RbfBasis;

/// A smooth known profile of the 12 axes: a stiffness bump around x = 0.4 on some axes.
fn known(x: f64) -> [f64; 12] {
    std::array::from_fn(|i| {
        if i % 3 == 1 {
            0.0
        } else {
            (200.0 + 50.0 * i as f64) * (-((x - 0.4) / 0.15).powi(2)).exp() + 10.0 * i as f64 * x
        }
    })
}

fn phases(n: usize) -> Vec<f64> {
    // Phases of a run with α_x = 4 sampled evenly in time (x = e^{−4t/T}).
    (0..n).map(|k| (-4.0 * k as f64 / (n - 1) as f64).exp()).collect()
}

#[test]
fn encodes_a_known_profile() {
    let basis = RbfBasis::new(40, 4.0, 1.0).unwrap();
    let x = phases(2000);
    let y: Vec<[f64; 12]> = x.iter().map(|x| known(*x)).collect();
    let p = StiffnessProfile { sigma: PhaseProfile::fit(basis, &x, &y, 1e-8).unwrap(), wrench: None };
    p.check().unwrap();
    let mut worst = 0.0f64;
    for k in 0..=500 {
        let xk = 0.02 + 0.98 * k as f64 / 500.0;
        let (got, want) = (p.sigma_at(xk), known(xk));
        worst = worst.max((0..12).map(|i| (got[i] - want[i]).abs()).fold(0.0, f64::max));
    }
    println!("§E.4 profile: 40 RBFs, max error {worst:.3} N/m over x ∈ [0.02, 1] (peak 750 N/m)");
    assert!(worst < 1.0, "{worst}");
    // Serde round trip with validation.
    let back = StiffnessProfile::from_json(&p.to_json(), "profile.json").unwrap();
    assert_eq!(back, p);
}

#[test]
fn invalid_profiles_are_rejected_with_the_reason() {
    let basis = RbfBasis::new(5, 3.0, 1.0).unwrap();
    let good = PhaseProfile { basis: basis.clone(), weights: vec![vec![0.0; 5]; 12] };
    let wrong_dims =
        StiffnessProfile { sigma: PhaseProfile { basis: basis.clone(), weights: vec![vec![0.0; 5]; 6] }, wrench: None };
    assert!(matches!(wrong_dims.check(), Err(BimanualError::ProfileDims { name: "sigma", dims: 6 })));
    let mut nan = good.clone();
    nan.weights[3][2] = f64::NAN;
    let e = StiffnessProfile { sigma: good.clone(), wrench: Some(nan) }.check().unwrap_err();
    let BimanualError::InProfile { name: "wrench", source } = &e else { panic!("{e}") };
    assert!(matches!(**source, BimanualError::ProfileWeight { dim: 3, index: 2, .. }), "{e}");
    let short = PhaseProfile { basis, weights: vec![vec![0.0; 4]; 12] };
    assert!(matches!(short.check(), Err(BimanualError::ProfileWeightCount { dim: 0, weights: 4, basis: 5 })));
    let text = StiffnessProfile { sigma: good.clone(), wrench: None }.to_json().replace("\"weights\"", "\"w\"");
    let e = StiffnessProfile::from_json(&text, "bad.json").unwrap_err();
    assert!(matches!(&e, BimanualError::Json { origin, .. } if origin == "bad.json"), "{e}");
    let x = [0.5, 1.5];
    let e = PhaseProfile::fit(good.basis.clone(), &x, &[[1.0; 12]; 2], 1e-6).unwrap_err();
    assert!(matches!(e, BimanualError::ProfilePhase { k: 1, phase: 1.5 }), "{e}");
}
