//! §E.5 stiffness adaptation and parameter validation.

use crate::bimanual_impedance::adaptation::{AdaptationParams, AxisPair};
use crate::bimanual_impedance::error::BimanualError;

#[test]
fn stiffness_is_kappa_minus_sigma_clipped_and_damping_is_critical() {
    let a = AdaptationParams::default();
    let mut sigma = [0.0; 12];
    sigma[0] = 250.0; // K = 750
    sigma[1] = 5000.0; // K = K_min = 100
    sigma[2] = -300.0; // K = κ = 1000 (upper clip)
    sigma[3] = 100.0; // rotational: 300 − 100 = 200
    sigma[9] = 1e6; // rotational: K_min = 30
    let k = a.stiffness(&sigma).unwrap();
    assert_eq!(&k[..4], &[750.0, 100.0, 1000.0, 200.0]);
    assert_eq!(k[9], 30.0);
    assert_eq!(k[6], 1000.0);
    let d = a.damping(&k);
    // D = 2ξ√(Km): m = 2 kg → D(750) = 2√1500, rotational m = 0.05 kg·m² → D(200) = 2√10.
    assert!((d[0] - 2.0 * 1500f64.sqrt()).abs() < 1e-12 && (d[3] - 2.0 * 10f64.sqrt()).abs() < 1e-12);
    assert!(matches!(a.stiffness(&[f64::NAN; 12]), Err(BimanualError::Sigma { index: 0, .. })));
}

#[test]
fn invalid_adaptation_parameters_are_rejected() {
    let d = AdaptationParams::default();
    let kappa_50 = |e: &BimanualError| matches!(e, BimanualError::Kappa { kind: "translational", kappa: 50.0, .. });
    let k_min = |e: &BimanualError| matches!(e, BimanualError::KMin { kind: "translational", value: -1.0 });
    let kappa_nan =
        |e: &BimanualError| matches!(e, BimanualError::Kappa { kind: "rotational", kappa, .. } if kappa.is_nan());
    let mass = |e: &BimanualError| matches!(e, BimanualError::AdaptationMass { kind: "translational", value: 0.0 });
    let xi = |e: &BimanualError| matches!(e, BimanualError::DampingRatio { value: 0.0 });
    let cases: [(AdaptationParams, &dyn Fn(&BimanualError) -> bool); 5] = [
        (AdaptationParams { kappa: AxisPair { translation: 50.0, rotation: 300.0 }, ..d }, &kappa_50),
        (AdaptationParams { k_min: AxisPair { translation: -1.0, rotation: 30.0 }, ..d }, &k_min),
        (AdaptationParams { kappa: AxisPair { translation: 1000.0, rotation: f64::NAN }, ..d }, &kappa_nan),
        (AdaptationParams { mass: AxisPair { translation: 0.0, rotation: 1.0 }, ..d }, &mass),
        (AdaptationParams { xi: 0.0, ..d }, &xi),
    ];
    for (p, expected) in cases {
        let e = p.check().unwrap_err();
        assert!(expected(&e), "{e}");
    }
    d.check().unwrap();
}
