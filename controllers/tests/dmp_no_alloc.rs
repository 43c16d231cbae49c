//! No allocation in the per-step path of the DMPs (docs/methods.md §A, §C.1, §C.2): one canonical
//! system stepping a position DMP and both orientation DMPs, with goal changes and varying ν, under a
//! counting global allocator (this integration-test binary has its own; thread-local arming).

use controllers::dmp::basis::RbfFit;
use controllers::dmp::canonical::{DmpParams, Speed};
use controllers::dmp::discrete::{self, Demonstration, Scaling};
use controllers::dmp::orientation::{OrientationDemonstration, OrientationSystem};
use controllers::dmp::quaternion_dmp as qd;
use controllers::dmp::rm_dmp::{self as rm, RmScaling};
use controllers::math::Quat;
use nalgebra::Vector3;

// The counting allocator shared by every no-allocation test (alloc-counter/).
#[global_allocator]
static GLOBAL: alloc_counter::Counting = alloc_counter::Counting;
use alloc_counter::count as count_allocs;

#[test]
fn stepping_position_and_orientation_dmps_does_not_allocate() {
    let t: Vec<f64> = (0..=2000).map(|k| k as f64 * 1e-3).collect();
    let mj = |s: f64| s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
    let y: Vec<Vec<f64>> = (0..3)
        .map(|d| t.iter().map(|t| 0.1 * (d + 1) as f64 * mj(t / 2.0) + 0.02 * (3.0 * t).sin()).collect())
        .collect();
    let q: Vec<Quat> =
        t.iter().map(|t| Quat::from_rotation_vector(&(Vector3::new(0.2, 0.5, 2.0) * mj(t / 2.0)))).collect();
    let od = OrientationDemonstration { t: &t, q: &q };
    let n = 50;
    let mut p =
        discrete::learn_rbf(&Demonstration::new(&t, &y), DmpParams::default(), Scaling::Amplitude, n, 1.0, RbfFit::Lwr)
            .unwrap()
            .into_dyn();
    let mut a = qd::learn_rbf(&od, DmpParams::default(), n, 1.0, RbfFit::Lwr).unwrap().into_dyn();
    let mut b =
        rm::learn_rbf(&od, DmpParams::default(), RmScaling::Elementwise, n, 1.0, RbfFit::Lwr).unwrap().0.into_dyn();
    let mut canon = p.canonical();
    let goal = [0.3, 0.1, -0.2];
    let qg = Quat::from_rotation_vector(&Vector3::new(0.1, 0.2, 1.5));
    let (allocs, ()) = count_allocs(|| {
        for k in 0..3000 {
            if k == 500 {
                p.set_goal(&goal).unwrap();
                a.set_goal(qg).unwrap();
                b.set_goal(qg).unwrap();
            }
            let tk = k as f64 * 1e-3;
            let speed = Speed { nu: 1.0 - 0.3 * (tk).sin().powi(2), nu_dot: -0.3 * (2.0 * tk).sin() };
            canon.step(1e-3, speed, &mut [&mut p, &mut a, &mut b]);
            canon.step(1e-2, speed, &mut [&mut p, &mut a, &mut b]); // 10 internal steps
        }
        let _ = (p.state(), a.q(), b.omega_dot());
    });
    assert_eq!(allocs, 0, "allocations in step");
    assert!(p.y().iter().all(|v| v.is_finite()) && (a.q().norm() - 1.0).abs() < 1e-12);
}
