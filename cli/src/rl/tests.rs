//! Tests of the RL steps: the returns against hand-computed values, the pipeline through IK, the
//! determinism of sample/evaluate, symmetric rollouts, and the REPS update.

use super::evaluate::{evaluate, parse_range};
use super::files;
use super::learning::{self, InitOptions};
use super::plane::{self, Anchored};
use super::reward::{self, Executed, FAILURE_PENALTY, SMOOTHNESS_WEIGHT};
use super::rollout::{Executor, Variant};
use super::soft::{self, SoftState};
use super::task::{self, TaskKind, N_STEPS, VIA_STEPS};
use controllers::promp::{Basis, Surface};
use nalgebra::Vector3;

fn opts(task: TaskKind, variant: Variant, k: usize) -> InitOptions {
    InitOptions {
        task,
        variant,
        seed: 7,
        wrong_surface: false,
        k,
        n_basis: learning::DEFAULT_N_BASIS,
        epsilon: 0.5,
        lambda: learning::DEFAULT_LAMBDA,
        lambda_rho: learning::DEFAULT_LAMBDA_RHO,
        lambda_rho_decay: learning::DEFAULT_LAMBDA_RHO_DECAY,
        rho_anchored: learning::DEFAULT_RHO_ANCHORED,
        soft: None,
    }
}

/// Positions: arm a at step t is the via-point plus `offset[a]` at the via steps, something else
/// elsewhere; joints: a ramp plus a single 0.1 rad kink at step 5 of joint 3.
fn known_execution(offset: [Vector3<f64>; 2], failures: [usize; 2]) -> Executed {
    let via = task::via_points();
    let reached = std::array::from_fn(|a| {
        (0..N_STEPS)
            .map(|t| match VIA_STEPS.iter().position(|&v| v == t) {
                Some(k) => via[a][k] + offset[a],
                None => Vector3::new(9.0, 9.0, 9.0),
            })
            .collect()
    });
    let joints = std::array::from_fn(|_| {
        (0..N_STEPS)
            .map(|t| {
                let mut q = [0.1 * t as f64; 7];
                if t == 5 {
                    q[3] += 0.1;
                }
                q
            })
            .collect()
    });
    Executed { reached, joints, failures }
}

#[test]
fn test1_return_of_a_known_execution_is_the_analytic_value() {
    let (o1, o2) = (Vector3::new(0.01, 0.0, 0.0), Vector3::new(0.0, -0.02, 0.02));
    let ex = known_execution([o1, o2], [1, 2]);
    let parts = reward::evaluate(TaskKind::Test1, &ex).unwrap();
    // E = 2 via-points × (0.01² + 0.02² + 0.02²) = 2 × 9e-4; a ramp has zero second differences, the
    // 0.1 kink contributes (−0.2)² at t = 5 and 0.1² at t = 4 and 6: 0.06 per arm.
    let e = 2.0 * (1e-4 + 8e-4);
    assert!((parts.task_error - e).abs() < 1e-15, "{}", parts.task_error);
    assert!((parts.smoothness - 0.12).abs() < 1e-13, "{}", parts.smoothness);
    assert_eq!(parts.failures, 3);
    let want = -e - SMOOTHNESS_WEIGHT * 0.12 - 3.0 * FAILURE_PENALTY;
    assert!((parts.total - want).abs() < 1e-15, "{} vs {want}", parts.total);
}

#[test]
fn test2_return_of_a_known_execution_is_the_analytic_value() {
    // Both arms displaced symmetrically about the path by ±(0, 0.1, 0) plus a common (0, 0, 0.01):
    // the mid-point is the path + 1 cm in z at each of the 15 steps.
    let reached: [Vec<Vector3<f64>>; 2] = std::array::from_fn(|a| {
        let sign = if a == 0 { 1.0 } else { -1.0 };
        (0..N_STEPS)
            .map(|t| task::mid_path(t as f64 / (N_STEPS - 1) as f64) + Vector3::new(0.0, 0.1 * sign, 0.01))
            .collect()
    });
    let ex = Executed { reached, joints: [vec![[0.0; 7]; N_STEPS], vec![[0.0; 7]; N_STEPS]], failures: [0, 0] };
    let parts = reward::evaluate(TaskKind::Test2, &ex).unwrap();
    assert!((parts.total + N_STEPS as f64 * 1e-4).abs() < 1e-15, "{}", parts.total);
}

#[test]
fn a_commanded_trajectory_through_the_via_points_reaches_them_through_ik_and_fk() {
    let exec = Executor::new(Basis::with_default_width(8).unwrap()).unwrap();
    let via = task::via_points();
    let commanded: [Vec<Vector3<f64>>; 2] = std::array::from_fn(|a| {
        (0..N_STEPS)
            .map(|t| match VIA_STEPS.iter().position(|&v| v == t) {
                Some(k) => via[a][k],
                None => {
                    if a == 0 {
                        task::nominal(t as f64 / (N_STEPS - 1) as f64)
                    } else {
                        task::mirror(&task::nominal(t as f64 / (N_STEPS - 1) as f64))
                    }
                }
            })
            .collect()
    });
    let ex = exec.execute(&commanded);
    assert_eq!(ex.failures, [0, 0], "the nominal motion and the via-points must be reachable");
    let e = reward::task_error(TaskKind::Test1, &ex.reached).unwrap();
    assert!(e < 1e-17, "via-point error {e} m² (IK + FK are exact to 1e-9 m)");
    // The start configurations keep the nominal motion smooth and away from the joint limits.
    let nominal: [Vec<Vector3<f64>>; 2] = std::array::from_fn(|a| {
        (0..N_STEPS)
            .map(|t| task::nominal(t as f64 / (N_STEPS - 1) as f64))
            .map(|p| if a == 0 { p } else { task::mirror(&p) })
            .collect()
    });
    let ex = exec.execute(&nominal);
    assert_eq!(ex.failures, [0, 0]);
    for a in 0..2 {
        let s = reward::smoothness(&ex.joints[a]);
        assert!(s < 0.02, "arm {a}: smoothness {s} rad² of the nominal motion");
        let links = &exec.rig.arms[a].links;
        let margin = ex.joints[a]
            .iter()
            .flat_map(|q| (0..7).map(move |j| (q[j] - links[j].lower).min(links[j].upper - q[j])))
            .fold(9.0, f64::min);
        assert!(margin > 0.1, "arm {a}: {margin} rad from a joint limit");
    }
}

#[test]
fn the_initial_policy_is_reachable_and_sampling_and_evaluation_are_deterministic() {
    for variant in [Variant::Dl, Variant::Sl, Variant::Rsl] {
        let state = learning::init(&opts(TaskKind::Test1, variant, 4)).unwrap();
        let s1 = learning::sample(&state).unwrap();
        let s2 = learning::sample(&state).unwrap();
        assert_eq!(s1.rollouts, s2.rollouts);
        assert_eq!(s1.rollouts.len(), 5);
        assert_eq!(s1.rollouts[4], state.mean, "the last rollout is the search mean");
        let all = evaluate(TaskKind::Test1, &s1, [0, 5], false).unwrap();
        let again = evaluate(TaskKind::Test1, &s2, [0, 5], false).unwrap();
        assert_eq!(all.returns, again.returns);
        let (a, b) = (
            evaluate(TaskKind::Test1, &s1, [0, 2], false).unwrap(),
            evaluate(TaskKind::Test1, &s1, [2, 5], false).unwrap(),
        );
        assert_eq!([a.returns, b.returns].concat(), all.returns, "{variant:?}: chunks differ from the whole");
        assert_eq!(all.details[4].ik_failures, 0, "{variant:?}: the initial mean policy must be reachable");
        assert!(all.returns.iter().all(|r| r.is_finite() && *r < 0.0));
    }
}

#[test]
fn symmetric_learning_rollouts_are_reflections_of_arm_one_before_ik() {
    let state = learning::init(&opts(TaskKind::Test2, Variant::Sl, 3)).unwrap();
    let s = learning::sample(&state).unwrap();
    let r = evaluate(TaskKind::Test2, &s, [0, 4], true).unwrap();
    let plane = s.surface;
    for d in &r.details {
        let t = d.trajectories.as_ref().unwrap();
        for (p1, p2) in t.commanded[0].iter().zip(&t.commanded[1]) {
            let m = plane.reflect_point(&Vector3::from(*p1)).unwrap();
            assert!((m - Vector3::from(*p2)).norm() < 1e-12, "{p1:?} reflects to {m:?}, arm 2 got {p2:?}");
        }
    }
}

#[test]
fn wrong_surface_is_ten_degrees_and_five_centimetres_off_and_the_estimate_is_close() {
    let (angle, offset) = task::plane_error(&task::wrong_plane()).unwrap();
    assert!(
        (angle - 10.0).abs() < 1e-12 && (offset - (0.05 - 0.1 * 10f64.to_radians().sin())).abs() < 1e-12,
        "{angle} {offset}"
    );
    let state = learning::init(&opts(TaskKind::Test1, Variant::Sl, 3)).unwrap();
    let (a, o) = task::plane_error(&state.surface).unwrap();
    assert!(a < 0.5 && o < 2e-3, "estimated plane {:?}: {a}°, {o} m", state.surface);
}

#[test]
fn update_moves_the_mean_toward_the_better_samples_and_counts_iterations() {
    let state = learning::init(&opts(TaskKind::Test1, Variant::Sl, 6)).unwrap();
    let s = learning::sample(&state).unwrap();
    // Return = −distance² of weight 0 to sample 2's: the update must move toward sample 2.
    let target = s.rollouts[2][0];
    let returns: Vec<f64> = s.rollouts.iter().map(|w| -(w[0] - target).powi(2)).collect();
    let next = learning::update(&state, &s, &returns).unwrap();
    assert_eq!(next.iteration, 1);
    assert!((next.mean[0] - target).abs() < (state.mean[0] - target).abs());
    let info = next.last_update.as_ref().unwrap();
    assert!((info.sample_kl - 0.5).abs() < 1e-6 && info.reg_factor == 1.0, "{info:?}");
    // Stale samples (of another iteration) are refused, naming both.
    let err = learning::update(&next, &s, &returns).unwrap_err();
    assert!(err.contains("iteration 0") && err.contains("iteration 1"), "{err}");
}

#[test]
fn ranges_are_checked() {
    assert_eq!(parse_range("0:31", 31).unwrap(), [0, 31]);
    for bad in ["3:3", "0:32", "a:2", "5"] {
        assert!(parse_range(bad, 31).unwrap_err().contains(bad));
    }
}

fn ssl_opts(task: TaskKind, mu: &str, k: usize) -> InitOptions {
    InitOptions { soft: Some(SoftState::new("K1", mu).unwrap()), ..opts(task, Variant::Ssl, k) }
}

#[test]
fn soft_symmetric_learning_at_mu_one_is_double_learning_bit_for_bit() {
    let dl = learning::init(&opts(TaskKind::Test1, Variant::Dl, 4)).unwrap();
    let ssl = learning::init(&ssl_opts(TaskKind::Test1, "1", 4)).unwrap();
    assert_eq!((&dl.mean, &dl.cov), (&ssl.mean, &ssl.cov));
    let (sd, ss) = (learning::sample(&dl).unwrap(), learning::sample(&ssl).unwrap());
    assert_eq!(sd.rollouts, ss.rollouts);
    let (rd, rs) = (
        evaluate(TaskKind::Test1, &sd, [0, 5], false).unwrap(),
        evaluate(TaskKind::Test1, &ss, [0, 5], false).unwrap(),
    );
    assert_eq!(rd.returns, rs.returns);
}

#[test]
fn soft_symmetric_rollouts_at_mu_zero_are_mirror_images_and_in_between_the_asymmetry_shrinks_by_mu() {
    let state = learning::init(&ssl_opts(TaskKind::Test2, "0", 3)).unwrap();
    let s = learning::sample(&state).unwrap();
    assert_eq!((s.soft_group.as_deref(), s.mu), (Some("K1"), Some(0.0)));
    let asymmetry = |s: &files::Samples| -> Vec<f64> {
        let r = evaluate(TaskKind::Test2, s, [0, 4], true).unwrap();
        r.details
            .iter()
            .map(|d| {
                let t = d.trajectories.as_ref().unwrap();
                t.commanded[0]
                    .iter()
                    .zip(&t.commanded[1])
                    .map(|(p1, p2)| (s.surface.reflect_point(&Vector3::from(*p1)).unwrap() - Vector3::from(*p2)).norm())
                    .fold(0.0, f64::max)
            })
            .collect()
    };
    // Measured 1.7e-16 m (the affine action is exact on the normalised basis, §H.1).
    assert!(asymmetry(&s).iter().all(|&e| e < 1e-12), "{:?}", asymmetry(&s));
    // The anti-symmetric part of F_μ θ is μ times that of θ: arm 2's distance from arm 1's mirror too.
    let full = files::Samples { mu: Some(1.0), ..s.clone() };
    let third = files::Samples { mu: Some(1.0 / 3.0), ..s.clone() };
    for (a, b) in asymmetry(&full).iter().zip(asymmetry(&third)) {
        assert!((b - a / 3.0).abs() < 1e-12 && *a > 1e-3, "{a} {b}");
    }
}

#[test]
fn the_sard_schedule_moves_between_neighbouring_levels_and_tries_unvisited_ones_first() {
    let s = SoftState::new("K1", "sard").unwrap();
    assert_eq!((s.mu, s.level), (1.0, 0));
    let mut rng = controllers::numerics::Rng::new(1);
    // V(1) < 0 = V(unvisited ⅔): the greedy move goes to ⅔ (unless the ε-draw picks another neighbour).
    let mut greedy = 0;
    for seed in 0..200 {
        let mut rng = controllers::numerics::Rng::new(seed);
        let n = s.step(-0.01, &mut rng);
        assert!(n.level <= 1 && n.history == [1.0] && n.values[0] == Some(-0.01));
        greedy += usize::from(n.level == 1);
    }
    // ε = 0.1 over 2 neighbours: P(level 1) = 0.9 + 0.05; measured 191/200.
    assert!((180..=200).contains(&greedy), "{greedy}");
    let mut st = s.clone();
    for _ in 0..50 {
        let n = st.step(-0.01 * (1.0 + st.mu), &mut rng);
        assert!(n.level.abs_diff(st.level) <= 1, "{} -> {}", st.level, n.level);
        assert_eq!(n.mu, soft::LEVELS[n.level]);
        st = n;
    }
    // Returns that improve as μ falls settle the search at μ = 0.
    assert_eq!(st.mu, 0.0, "{:?}", st.history);
    let fixed = SoftState::new("K1", "0.25").unwrap().step(-1.0, &mut rng);
    assert_eq!((fixed.mu, fixed.schedule.as_str(), fixed.history.as_slice()), (0.25, "fixed", &[0.25][..]));
    for bad in ["1.5", "x", "-0.1"] {
        assert!(SoftState::new("K1", bad).unwrap_err().contains(bad));
    }
    assert!(SoftState::new("K7", "sard").unwrap_err().contains("'K7' is not a subgroup"));
}

#[test]
fn the_asymmetric_task_moves_arm_twos_via_points_and_its_symmetric_optimum_is_bounded_away_from_zero() {
    let [a1, a2] = task::via_points_of(TaskKind::Test1Asym);
    let [s1, s2] = task::via_points();
    assert_eq!(a1, s1);
    for (p, q) in a2.iter().zip(&s2) {
        assert!((p - q - Vector3::from(task::ASYM_SHIFT)).norm() < 1e-15);
    }
    // Best mirror-symmetric via-points: each arm halfway, E = 2 × 2 × (3 cm)² = 3.6e-3 m².
    let reached: [Vec<Vector3<f64>>; 2] = std::array::from_fn(|a| {
        (0..N_STEPS)
            .map(|t| match VIA_STEPS.iter().position(|&v| v == t) {
                Some(k) => {
                    let mid = 0.5 * (a1[k] + task::mirror(&a2[k]));
                    if a == 0 {
                        mid
                    } else {
                        task::mirror(&mid)
                    }
                }
                None => Vector3::zeros(),
            })
            .collect()
    });
    let e = reward::task_error(TaskKind::Test1Asym, &reached).unwrap();
    assert!((e - 3.6e-3).abs() < 1e-14, "{e}");
    let state = learning::init(&opts(TaskKind::Test1Asym, Variant::Dl, 2)).unwrap();
    let r = evaluate(TaskKind::Test1Asym, &learning::sample(&state).unwrap(), [2, 3], false).unwrap();
    println!("test1asym initial policy: E = {:.4e} m²", r.details[0].task_error);
    assert!(r.details[0].task_error > 10.0 * 3.6e-3, "{}", r.details[0].task_error);
}

#[test]
fn the_anchored_plane_parameters_round_trip_and_their_jacobian_matches_finite_differences() {
    let reference = task::wrong_plane();
    let a = Anchored::new(&reference).unwrap();
    let rho = a.rho_of(&reference).unwrap();
    let back = a.plane(&rho).unwrap();
    let (Surface::Plane { n: n0, d: d0 }, Surface::Plane { n: n1, d: d1 }) = (reference, back) else { unreachable!() };
    assert!((Vector3::from(n0) - Vector3::from(n1)).norm() < 1e-15 && (d0 - d1).abs() < 1e-15, "{back:?}");
    // o is the signed distance of the workspace centre: 5 cm − 0.1 m · sin 10° for the wrong plane.
    let (_, offset) = task::plane_error(&reference).unwrap();
    assert!((rho[2].abs() - offset).abs() < 1e-15 && rho[0] == 0.0 && rho[1] == 0.0, "{rho:?}");
    // ∂ρ/∂(n, d) against central differences of rho_of on planes (n + h e_k, d) (not normalised).
    let j = a.jacobian();
    let h = 1e-6;
    for k in 0..4 {
        let bump = |s: f64| {
            let mut p = [n0[0], n0[1], n0[2], d0];
            p[k] += s * h;
            a.rho_of(&Surface::Plane { n: [p[0], p[1], p[2]], d: p[3] }).unwrap()
        };
        let (up, down) = (bump(1.0), bump(-1.0));
        for i in 0..3 {
            let fd = (up[i] - down[i]) / (2.0 * h);
            assert!((fd - j[(i, k)]).abs() < 1e-9, "d rho{i}/d p{k}: {fd} vs {}", j[(i, k)]);
        }
    }
    // A tilt a = L·sin δ turns the normal by δ about t₁ (measured to round-off).
    let tilted = a.plane(&[plane::LEVER_M * 0.1, 0.0, rho[2]]).unwrap();
    let Surface::Plane { n: nt, .. } = tilted else { unreachable!() };
    let angle = Vector3::from(nt).dot(&Vector3::from(n0)).acos();
    assert!((angle - 0.1f64.atan()).abs() < 1e-12, "{angle}");
    assert!(a.plane(&[0.0, f64::NAN, 0.0]).unwrap_err().contains("3 finite values"));
}

#[test]
fn rsl_samples_carry_the_anchored_form_and_the_initial_policy_plane_is_the_estimate() {
    let state = learning::init(&opts(TaskKind::Test1, Variant::Rsl, 3)).unwrap();
    assert!(state.rho_anchored && state.mean.len() == 24 + plane::N_PARAMS);
    let diff: f64 = state
        .policy_surface
        .params()
        .iter()
        .zip(state.surface.params())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(diff < 1e-15, "policy plane {:?} vs the estimate {:?}", state.policy_surface, state.surface);
    let s = learning::sample(&state).unwrap();
    assert!(s.rho_anchored);
    let r = evaluate(TaskKind::Test1, &s, [0, 4], false).unwrap();
    assert!(r.details.iter().all(|d| d.surface.is_some()));
}
