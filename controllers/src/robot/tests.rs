//! Internal consistency of the robot model against independent references: finite differences of
//! the forward kinematics, the potential energy's gradient, and RNEA ≡ M q̈ + C q̇ + G.
//! (MuJoCo and Pinocchio cross-checks live in tests/python.)

use super::*;
use nalgebra::{Matrix3, SVector, Vector3};

const WAM: &str = include_str!("../../../robots/wam.json");

fn wam() -> Arm<7> {
    Arm::from_json(WAM, "robots/wam.json").unwrap()
}

/// A deterministic pseudo-random sequence in [−1, 1] (xorshift), so failures reproduce.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    fn joints(&mut self, arm: &Arm<7>) -> [f64; 7] {
        std::array::from_fn(|i| {
            let l = &arm.links[i];
            0.5 * (l.lower + l.upper) + 0.5 * (l.upper - l.lower) * self.next()
        })
    }
    fn vec(&mut self, scale: f64) -> [f64; 7] {
        std::array::from_fn(|_| scale * self.next())
    }
}

/// Rotation vector of a small rotation from its skew part (acos-based formulas lose ~1e-5 here).
fn rotation_vector(r: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(r[(2, 1)] - r[(1, 2)], r[(0, 2)] - r[(2, 0)], r[(1, 0)] - r[(0, 1)]) * 0.5
}

fn add(q: &[f64; 7], dq: &[f64; 7], h: f64) -> [f64; 7] {
    std::array::from_fn(|i| q[i] + h * dq[i])
}

#[test]
fn jacobian_matches_finite_differences_of_the_tool_pose() {
    let arm = wam();
    let mut rng = Rng(7);
    for _ in 0..50 {
        let q = rng.joints(&arm);
        let jac = arm.tool_jacobian(&q);
        let h = 1e-6;
        for j in 0..7 {
            let mut e = [0.0; 7];
            e[j] = 1.0;
            let (tp, tm) = (arm.tool_pose(&add(&q, &e, h)), arm.tool_pose(&add(&q, &e, -h)));
            let lin = (tp.p - tm.p) / (2.0 * h);
            let ang = rotation_vector(&(tp.r * tm.r.transpose())) / (2.0 * h);
            for k in 0..3 {
                assert!((jac[(k, j)] - lin[k]).abs() < 1e-8, "linear J[{k},{j}]");
                assert!(
                    (jac[(k + 3, j)] - ang[k]).abs() < 1e-8,
                    "angular J[{k},{j}] {} vs {}",
                    jac[(k + 3, j)],
                    ang[k]
                );
            }
        }
    }
}

#[test]
fn jdot_qdot_matches_the_time_derivative_of_j_qdot() {
    let arm = wam();
    let mut rng = Rng(11);
    for _ in 0..50 {
        let (q, qd) = (rng.joints(&arm), rng.vec(2.0));
        let h = 1e-6;
        let v = |q: &[f64; 7]| arm.tool_jacobian(q) * SVector::<f64, 7>::from(qd);
        let fd = (v(&add(&q, &qd, h)) - v(&add(&q, &qd, -h))) / (2.0 * h);
        let jdqd = arm.tool_jdot_qdot(&q, &qd);
        assert!((fd - jdqd).amax() < 1e-6, "{fd} vs {jdqd}");
    }
}

#[test]
fn gravity_torque_is_the_gradient_of_potential_energy() {
    let arm = wam();
    let potential = |q: &[f64; 7]| {
        let f = arm.frames(q);
        (1..=7).map(|i| -arm.links[i - 1].mass * arm.gravity.dot(&f.frame(i).apply(&arm.links[i - 1].com))).sum::<f64>()
    };
    let mut rng = Rng(3);
    for _ in 0..50 {
        let q = rng.joints(&arm);
        let g = arm.gravity_torque(&q);
        for j in 0..7 {
            let mut e = [0.0; 7];
            e[j] = 1.0;
            let h = 1e-6;
            let fd = (potential(&add(&q, &e, h)) - potential(&add(&q, &e, -h))) / (2.0 * h);
            assert!((g[j] - fd).abs() < 1e-6 * (1.0 + fd.abs()), "G[{j}] = {} vs dV/dq = {fd}", g[j]);
        }
    }
}

#[test]
fn rnea_equals_mass_matrix_times_acceleration_plus_bias() {
    let arm = wam();
    let mut rng = Rng(5);
    for _ in 0..100 {
        let (q, qd, qdd) = (rng.joints(&arm), rng.vec(2.0), rng.vec(5.0));
        let m = arm.mass_matrix(&q);
        assert!((m - m.transpose()).amax() < 1e-14, "M symmetric");
        assert!(m.cholesky().is_some(), "M positive definite");
        let (c, g) = (arm.coriolis_torque(&q, &qd), arm.gravity_torque(&q));
        let g_rnea = arm.rnea(&q, &[0.0; 7], &[0.0; 7], true);
        for i in 0..7 {
            assert!((g[i] - g_rnea[i]).abs() < 1e-12 * (1.0 + g[i].abs()), "G[{i}] {} vs RNEA {}", g[i], g_rnea[i]);
        }
        let tau = arm.rnea(&q, &qd, &qdd, true);
        let mqdd = m * SVector::<f64, 7>::from(qdd);
        for i in 0..7 {
            let expected = mqdd[i] + c[i] + g[i];
            assert!((tau[i] - expected).abs() < 1e-10 * (1.0 + expected.abs()), "τ[{i}] {} vs {expected}", tau[i]);
        }
    }
}

#[test]
fn kinetic_energy_rate_matches_power() {
    // d/dt(½ q̇ᵀ M q̇) = q̇ᵀ (τ − G) along free motion: checks C against M independently.
    let arm = wam();
    let mut rng = Rng(13);
    for _ in 0..20 {
        let (q, qd, qdd) = (rng.joints(&arm), rng.vec(1.0), rng.vec(1.0));
        let ke = |q: &[f64; 7], qd: &[f64; 7]| {
            let v = SVector::<f64, 7>::from(*qd);
            0.5 * (v.transpose() * arm.mass_matrix(q) * v)[0]
        };
        let h = 1e-6;
        let fd = (ke(&add(&q, &qd, h), &add(&qd, &qdd, h)) - ke(&add(&q, &qd, -h), &add(&qd, &qdd, -h))) / (2.0 * h);
        let tau = arm.rnea(&q, &qd, &qdd, false);
        let power: f64 = (0..7).map(|i| qd[i] * tau[i]).sum();
        assert!((fd - power).abs() < 1e-6 * (1.0 + power.abs()), "{fd} vs {power}");
    }
}

#[test]
fn invalid_descriptions_are_rejected_naming_link_and_rule() {
    // The rule broken by link `name` of the file bad.json.
    let link_rule = |e: RobotError, name: &str| match e {
        RobotError::InFile { origin, source } if origin == "bad.json" => match *source {
            RobotError::Link { link, rule } if link == name => rule,
            other => panic!("{other}"),
        },
        other => panic!("{other}"),
    };
    let mut d: serde_json::Value = serde_json::from_str(WAM).unwrap();
    d["joints"][2]["link"]["inertia"] = serde_json::json!([0.01, 0.01, 0.05, 0.0, 0.0, 0.0]);
    let e = ArmDescription::from_json(&d.to_string(), "bad.json").unwrap_err();
    assert!(matches!(link_rule(e, "j3"), LinkRule::InertiaTriangle { .. }));

    let mut d: serde_json::Value = serde_json::from_str(WAM).unwrap();
    d["joints"][0]["link"]["inertia"] = serde_json::json!([0.1, 0.1, 0.1, 0.2, 0.0, 0.0]);
    let e = ArmDescription::from_json(&d.to_string(), "bad.json").unwrap_err();
    assert!(matches!(link_rule(e, "j1"), LinkRule::InertiaNotPositive { .. }));

    let mut d: serde_json::Value = serde_json::from_str(WAM).unwrap();
    d["joints"][3]["lower"] = serde_json::json!(3.5);
    let e = ArmDescription::from_json(&d.to_string(), "bad.json").unwrap_err();
    assert!(matches!(link_rule(e, "j4"), LinkRule::Limits { lower: 3.5, .. }));

    let mut d: serde_json::Value = serde_json::from_str(WAM).unwrap();
    d["joints"][6]["link"]["mass"] = serde_json::json!(0.0);
    let e = ArmDescription::from_json(&d.to_string(), "bad.json").unwrap_err();
    assert!(matches!(link_rule(e, "j7"), LinkRule::Mass { value: 0.0 }));

    let e = ArmDescription::from_json("{\"schema\": 3}", "bad.json").unwrap_err();
    assert!(matches!(&e, RobotError::Json { origin, line: 1, .. } if origin == "bad.json"), "{e}");
}

#[test]
fn the_lwr4_description_loads_and_is_consistent() {
    let arm: Arm<7> = Arm::from_json(include_str!("../../../robots/lwr4.json"), "robots/lwr4.json").unwrap();
    let mut rng = Rng(17);
    let q = rng.joints(&arm);
    let m = arm.mass_matrix(&q);
    assert!(m.cholesky().is_some());
    // Straight up at q = 0: the flange is at d1 + d3 + d5 + d7 above the base.
    let p = arm.tool_pose(&[0.0; 7]).p;
    assert!((p - Vector3::new(0.0, 0.0, 0.3105 + 0.40 + 0.39 + 0.078)).norm() < 1e-12, "{p}");
}

mod ik {
    use super::*;
    use crate::robot::wam_ik::{IkError, WamIk, BRANCH_WEIGHTS};
    use std::f64::consts::PI;

    fn weighted(a: &[f64; 7], b: &[f64; 7]) -> f64 {
        (0..7).map(|i| BRANCH_WEIGHTS[i] * (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
    }

    /// Poses per sweep: 10⁴ in release (the robot tests run there), fewer in a debug build.
    const POSES: usize = if cfg!(debug_assertions) { 300 } else { 10_000 };

    fn inverse(f: &Frame) -> Frame {
        Frame { r: f.r.transpose(), p: -(f.r.transpose() * f.p) }
    }

    fn rx(t: f64) -> Matrix3<f64> {
        let (s, c) = t.sin_cos();
        Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
    }

    /// Both ZYZ triples of `m` (regular case only: a sampled swivel never meets θ₂ = 0 exactly).
    fn zyz_pair(m: &Matrix3<f64>) -> [[f64; 3]; 2] {
        let sb = m[(0, 2)].hypot(m[(1, 2)]);
        [
            [m[(1, 2)].atan2(m[(0, 2)]), sb.atan2(m[(2, 2)]), m[(2, 1)].atan2(-m[(2, 0)])],
            [(-m[(1, 2)]).atan2(-m[(0, 2)]), -sb.atan2(m[(2, 2)]), (-m[(2, 1)]).atan2(m[(2, 0)])],
        ]
    }

    /// The brute-force reference: the swivel angle sampled at `n` points over a full turn, every
    /// branch, each joint's in-limit representative; the lowest weighted squared distance to
    /// `previous`. Independent of `WamIk`: the elbow and wrist geometry come from the arm's FK.
    fn oracle(arm: &Arm<7>, target: &Frame, previous: &[f64; 7], n: usize) -> Option<(f64, [f64; 7])> {
        let base_inv = inverse(&arm.base);
        let t07 = base_inv.compose(target).compose(&inverse(&arm.tool));
        let dh7 = arm.links[6].dh().unwrap();
        let r07 = t07.r * rx(dh7.alpha).transpose();
        let pw = t07.p - r07.column(2) * dh7.d;
        let at_elbow = |q4: f64| {
            let f = arm.frames(&[0.0, 0.0, 0.0, q4, 0.0, 0.0, 0.0]);
            (base_inv.compose(f.frame(4)).r, base_inv.compose(f.frame(5)).p)
        };
        let d2 = |q4: f64| at_elbow(q4).1.norm_squared();
        let (f0, fpi, fh) = (d2(0.0), d2(PI), d2(0.5 * PI));
        let (k, a, b) = (0.5 * (f0 + fpi), 0.5 * (f0 - fpi), fh - 0.5 * (f0 + fpi));
        let c = ((pw.norm_squared() - k) / a.hypot(b)).clamp(-1.0, 1.0);
        let in_limits = |i: usize, x: f64| {
            let (lo, hi) = (arm.links[i].lower, arm.links[i].upper);
            (-2..=2).map(|k| x + 2.0 * PI * k as f64).find(|y| *y >= lo && *y <= hi)
        };
        let axis = nalgebra::Unit::new_normalize(pw);
        let mut best: Option<(f64, [f64; 7])> = None;
        for q4 in [b.atan2(a) + c.acos(), b.atan2(a) - c.acos()] {
            let (e, v) = at_elbow(q4);
            let rs0 = nalgebra::Rotation3::rotation_between(&v, &pw).unwrap();
            for j in 0..n {
                let phi = -PI + 2.0 * PI * j as f64 / n as f64;
                let rs = (nalgebra::Rotation3::from_axis_angle(&axis, phi) * rs0).into_inner();
                let m = (rs * e).transpose() * r07;
                for s in zyz_pair(&rs) {
                    'wrist: for w in zyz_pair(&m) {
                        let raw = [s[0], s[1], s[2], q4, w[0], w[1], w[2]];
                        let mut q = [0.0; 7];
                        for i in 0..7 {
                            let Some(x) = in_limits(i, raw[i]) else { continue 'wrist };
                            q[i] = x;
                        }
                        let cost = weighted(&q, previous).powi(2);
                        if best.is_none_or(|b| cost < b.0) {
                            best = Some((cost, q));
                        }
                    }
                }
            }
        }
        best
    }

    /// FK round trip, limits, and the cost against the oracle's; returns the excess cost over it.
    fn check(arm: &Arm<7>, ik: &WamIk, q: &[f64; 7], target: &Frame, previous: &[f64; 7], n: usize) -> f64 {
        assert!(ik.verify(q, target), "FK of the solution {q:?} misses the target");
        for i in 0..7 {
            assert!(q[i] >= arm.links[i].lower && q[i] <= arm.links[i].upper, "joint {i} outside its limits: {q:?}");
        }
        let (reference, _) = oracle(arm, target, previous, n).expect("the oracle finds an in-limit solution");
        weighted(q, previous).powi(2) - reference
    }

    /// Solves `poses` random reachable poses, each from `previous(rng, q_true)`; checks each against
    /// the oracle and the known solution q_true (which competes: the chosen one is at least as near).
    /// Returns (poses above the oracle by > 1e-9, the worst excess, the largest gain below it).
    fn oracle_sweep(seed: u64, poses: usize, previous: impl Fn(&mut Rng, &[f64; 7]) -> [f64; 7]) -> (usize, f64, f64) {
        let arm = wam();
        let ik = WamIk::new(&arm).unwrap();
        let mut rng = Rng(seed);
        let (mut worst, mut disagree, mut gain) = (0.0f64, 0, 0.0f64);
        for n in 0..poses {
            let q_true = rng.joints(&arm);
            let target = arm.tool_pose(&q_true);
            let previous = previous(&mut rng, &q_true);
            let q = ik.solve(&target, &previous).unwrap_or_else(|e| panic!("pose {n}: {e}"));
            let excess = check(&arm, &ik, &q, &target, &previous, 2048);
            worst = worst.max(excess);
            gain = gain.max(-excess);
            if excess > 1e-9 {
                disagree += 1;
                eprintln!("pose {n}: cost {excess:e} above the sampled oracle's: {q:?} from {previous:?}");
            }
            let over_true = weighted(&q, &previous) - weighted(&q_true, &previous);
            assert!(over_true < 1e-9, "pose {n}: chose a branch {over_true} farther than the true one");
        }
        eprintln!("{poses} poses: {disagree} above the oracle by > 1e-9 (worst {worst:e}), at most {gain:e} below it");
        (disagree, worst, gain)
    }

    #[test]
    fn ten_thousand_random_reachable_poses_are_solved_exactly_and_nearest() {
        // The previous configuration near the true one (the loop's case): 0.05 rad per joint.
        let (disagree, worst, _) = oracle_sweep(23, POSES, |rng, q| add(q, &rng.vec(0.05), 1.0));
        assert_eq!(disagree, 0, "worst excess over the oracle {worst:e}");
    }

    #[test]
    fn far_previous_configurations_get_the_oracle_nearest_branch() {
        // The previous configuration anywhere in the limits: the nearest solution is often on another
        // branch or at a limit, the case the swivel intervals decide.
        let arm = wam();
        let (disagree, worst, _) = oracle_sweep(37, POSES / 2, |rng, _| rng.joints(&arm));
        assert_eq!(disagree, 0, "worst excess over the oracle {worst:e}");
    }

    #[test]
    fn the_previous_configuration_itself_is_recovered() {
        let arm = wam();
        let ik = WamIk::new(&arm).unwrap();
        let mut rng = Rng(29);
        for _ in 0..200 {
            let q_true = rng.joints(&arm);
            let q = ik.solve(&arm.tool_pose(&q_true), &q_true).unwrap();
            assert!(weighted(&q, &q_true) < 1e-6, "{q:?} vs {q_true:?}");
        }
    }

    #[test]
    fn singular_shoulder_and_wrist_are_recovered_exactly() {
        // q₂ = 0 (q₁ + q₃ determined), q₆ = 0 (q₅ + q₇ determined), both, and nearly singular.
        let arm = wam();
        let ik = WamIk::new(&arm).unwrap();
        let base = [0.3, 0.7, -0.4, 1.2, 0.5, 0.6, -0.2];
        // The recovery bound: 1e-6, except with both sin q₂ and sin q₆ at 1e-9, where one ulp of the
        // swivel angle (4e-16 rad) moves q₁ and q₃ by ~4e-7 (measured 2.2e-6).
        let cases = [(0.0, 0.6, 1e-6), (0.7, 0.0, 1e-6), (0.0, 0.0, 1e-6), (1e-7, 0.6, 1e-6), (0.7, -1e-8, 1e-6)];
        for (q2, q6, bound) in cases.into_iter().chain([(1e-9, 1e-9, 1e-5)]) {
            let mut q_true = base;
            (q_true[1], q_true[5]) = (q2, q6);
            let target = arm.tool_pose(&q_true);
            let q = ik.solve(&target, &q_true).unwrap();
            assert!(ik.verify(&q, &target), "q₂ = {q2}, q₆ = {q6}: FK misses");
            assert!(weighted(&q, &q_true) < bound, "q₂ = {q2}, q₆ = {q6}: {q:?} vs {q_true:?}");
            // From a nearby previous configuration: nearest as the oracle says.
            let mut rng = Rng(41);
            for _ in 0..20 {
                let previous = add(&q_true, &rng.vec(0.05), 1.0);
                let q = ik.solve(&target, &previous).unwrap();
                let excess = check(&arm, &ik, &q, &target, &previous, 4096);
                assert!(excess < 1e-9, "q₂ = {q2}, q₆ = {q6}: cost {excess:e} above the oracle's");
            }
        }
    }

    #[test]
    fn unreachable_and_out_of_limit_poses_are_typed_errors() {
        let arm = wam();
        let ik = WamIk::new(&arm).unwrap();
        let mut far = arm.tool_pose(&[0.0; 7]);
        far.p = Vector3::new(2.0, 0.0, 0.5);
        assert!(matches!(ik.solve(&far, &[0.0; 7]), Err(IkError::Unreachable { .. })));
        let mut nan = far;
        nan.p.x = f64::NAN;
        assert_eq!(ik.solve(&nan, &[0.0; 7]), Err(IkError::NotFinite));
        // |P_w|² = k + ρ cos(q₄ − φ) with φ ≈ 0.23: the elbow angle 3.3 (beyond its 3.1 limit) brings
        // the wrist closer to the shoulder than any in-limit elbow can; the mirror 2φ − 3.3 is
        // outside the limits too.
        let mut q = [0.0; 7];
        q[3] = 3.3;
        let folded = arm.tool_pose(&q);
        assert_eq!(ik.solve(&folded, &[0.0; 7]), Err(IkError::OutsideJointLimits));
    }

    #[test]
    fn a_non_wam_arm_is_refused() {
        let lwr: Arm<7> = Arm::from_json(include_str!("../../../robots/lwr4.json"), "lwr4").unwrap();
        assert!(matches!(WamIk::new(&lwr), Err(RobotError::NotWam { robot, .. }) if robot == lwr.name));
    }
}

mod rigs {
    use super::*;

    fn robot(name: &str) -> Result<String, String> {
        match name {
            "wam" => Ok(WAM.to_string()),
            "lwr4" => Ok(include_str!("../../../robots/lwr4.json").to_string()),
            _ => Err(format!("no robot {name}")),
        }
    }

    #[test]
    fn rigs_are_two_independent_arms_at_their_mounts() {
        for (text, name) in [
            (include_str!("../../../robots/rig_wam2.json"), "rig_wam2"),
            (include_str!("../../../robots/rig_lwr2.json"), "rig_lwr2"),
        ] {
            let rig = Rig::from_json(text, name, robot).unwrap();
            let mut rng = Rng(31);
            let q: [f64; 14] = std::array::from_fn(|i| {
                let l = &rig.arms[i / 7].links[i % 7];
                0.5 * (l.lower + l.upper) + 0.5 * (l.upper - l.lower) * rng.next()
            });
            let qd: [f64; 14] = std::array::from_fn(|_| rng.next());
            let qdd: [f64; 14] = std::array::from_fn(|_| rng.next());
            let m = rig.mass_matrix(&q);
            assert!(
                m.fixed_view::<7, 7>(0, 7).amax() == 0.0 && m.fixed_view::<7, 7>(7, 0).amax() == 0.0,
                "{name}: block-diagonal"
            );
            let (tau, blocks) = (rig.rnea(&q, &qd, &qdd), rig.torque_from_blocks(&q, &qd, &qdd));
            for i in 0..14 {
                assert!((tau[i] - blocks[i]).abs() < 1e-10 * (1.0 + tau[i].abs()), "{name}: τ[{i}]");
            }
            // Each arm's tool pose is its own FK moved by its mount.
            let poses = rig.tool_poses(&q);
            let mut alone: Arm<7> =
                Arm::from_json(&robot(if name == "rig_wam2" { "wam" } else { "lwr4" }).unwrap(), "arm").unwrap();
            for k in 0..2 {
                alone.base = rig.arms[k].base;
                let qk: [f64; 7] = std::array::from_fn(|i| q[7 * k + i]);
                assert!((alone.tool_pose(&qk).p - poses[k].p).norm() < 1e-14);
            }
            assert_ne!(rig.arms[0].base, rig.arms[1].base, "{name}: distinct mounts");
        }
    }

    #[test]
    fn a_torso_mount_changes_gravity_in_the_arm() {
        // rig_lwr2 mounts the arms sideways: at q = 0 (arm straight along its base z, horizontal)
        // the shoulder carries the whole arm's weight, unlike the upright single arm.
        let rig = Rig::from_json(include_str!("../../../robots/rig_lwr2.json"), "rig_lwr2", robot).unwrap();
        let g = rig.gravity_torque(&[0.0; 14]);
        let upright: Arm<7> = Arm::from_json(&robot("lwr4").unwrap(), "lwr4").unwrap();
        let g_up = upright.gravity_torque(&[0.0; 7]);
        // Upright, only the COMs' small offsets from the axis load the joints.
        assert!(g_up.iter().all(|x| x.abs() < 0.1), "upright: {g_up:?}");
        assert!(g[1].abs() > 10.0 && g[8].abs() > 10.0, "sideways shoulders carry the arms: {g:?}");
    }
}
