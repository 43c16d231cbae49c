//! The skill pipeline end to end: demonstrations → model file → run-time skill.

use super::*;
use crate::dmp::canonical::Speed;
use crate::dmp::gpr::GprOptions;
use crate::math::Quat;
use nalgebra::Vector3;

/// A smooth Cartesian demonstration: a curved reach, a 60° tilt, stiffness rising then falling.
fn demo(shift: f64, speed: f64) -> SkillDemo {
    let n = 800;
    let duration = 2.0 / speed;
    let t: Vec<f64> = (0..n).map(|k| duration * k as f64 / (n - 1) as f64).collect();
    let s = |tk: f64| {
        let u = tk / duration;
        u * u * u * (10.0 - 15.0 * u + 6.0 * u * u) // minimum-jerk progress
    };
    let position = t.iter().map(|&tk| {
        let u = s(tk);
        [0.4 + 0.2 * u + shift, 0.1 * (std::f64::consts::PI * u).sin() + 0.05 * u, 0.3 - 0.1 * u]
    });
    let orientation = t.iter().map(|&tk| Quat::exp(&(Vector3::new(0.0, 1.0, 0.3).normalize() * (0.5 * 1.05 * s(tk)))));
    let stiffness = t.iter().map(|&tk| {
        let bump = (std::f64::consts::PI * s(tk)).sin();
        [300.0 + 150.0 * bump, 300.0, 250.0 + 100.0 * bump, 15.0, 15.0 + 4.0 * bump, 12.0]
    });
    let (position, orientation, stiffness) = (position.collect(), orientation.collect(), stiffness.collect());
    SkillDemo { t, position: Some(position), orientation: Some(orientation), stiffness: Some(stiffness), joints: None }
}

fn rollout_errors(skill: &mut Skill, d: &SkillDemo) -> (f64, f64, f64) {
    let dt = d.t[1] - d.t[0];
    let (mut ep, mut eo, mut ek) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..d.t.len() {
        if k > 0 {
            skill.step(dt, Speed::NOMINAL);
        }
        let p = skill.position.as_ref().unwrap().y();
        let target = d.position.as_ref().unwrap()[k];
        ep = ep.max((0..3).map(|i| (p[i] - target[i]).powi(2)).sum::<f64>().sqrt());
        let q = skill.orientation.as_ref().unwrap().q();
        eo = eo.max(crate::math::quaternion::rotation_vector_between(&q, &d.orientation.as_ref().unwrap()[k]).norm());
        let (kk, _, _) = skill.stiffness().unwrap();
        let want = d.stiffness.as_ref().unwrap()[k];
        ek = ek.max((0..6).map(|i| ((kk[i] - want[i]) / want[i]).abs()).fold(0.0, f64::max));
    }
    (ep, eo, ek)
}

#[test]
fn one_demonstration_is_reproduced_through_the_model_file() {
    let d = demo(0.0, 1.0);
    let opts = LearnOptions { forcing: ForcingKind::Lwr { basis: 60 }, ..Default::default() };
    let model = learn(std::slice::from_ref(&d), &opts, vec!["test".into()]).unwrap();
    let text = model.to_json();
    let back = SkillModel::from_json(&text, "model.json").unwrap();
    let mut skill = Skill::new(back).unwrap();
    let (ep, eo, ek) = rollout_errors(&mut skill, &d);
    eprintln!("max errors: position {ep:.2e} m, orientation {eo:.2e} rad, stiffness {ek:.2e} (relative)");
    // LWR smooths the forcing over a basis width: ≈ 5e-3 of the motion's range (0.2 m here, see
    // dmp::tests) → 1 mm; 5 mrad of the 60° tilt; 1 % of K.
    assert!(ep < 1e-3 && eo < 5e-3 && ek < 1e-2, "{ep} {eo} {ek}");
    // K stays positive and the stiffness DMP ends at the demonstrated end value.
    let (k, _, _) = skill.stiffness().unwrap();
    assert!(k.iter().all(|&k| k > 0.0));
}

#[test]
fn several_demonstrations_with_gpr_reproduce_their_mean_shape() {
    let demos = [demo(-0.01, 1.0), demo(0.0, 0.8), demo(0.01, 1.25), demo(0.005, 0.9)];
    let gpr = GprOptions { spacing: crate::dmp::gpr::SupportSpacing::LogPhase, ..GprOptions::default() };
    let opts = LearnOptions { forcing: ForcingKind::Gpr(gpr), ..Default::default() };
    let model = learn(&demos, &opts, vec![]).unwrap();
    let mut skill = Skill::new(SkillModel::from_json(&model.to_json(), "m").unwrap()).unwrap();
    // The medoid is the middle demonstration in shape; compare with the unshifted, time-normalised one.
    let reference = demo(0.0, 2.0 / skill.learned_tau());
    let (ep, eo, ek) = rollout_errors(&mut skill, &reference);
    eprintln!("4 demos, GPR: position {ep:.2e} m, orientation {eo:.2e} rad, stiffness {ek:.2e}");
    // The demonstrations differ by up to ±1 cm in offset and share their orientation and stiffness
    // profiles: the position lies within the spread, orientation and stiffness reproduce closely.
    assert!(ep < 0.011 && eo < 2e-3 && ek < 5e-3, "{ep} {eo} {ek}");
}

#[test]
fn corrupt_or_foreign_model_files_are_refused() {
    let d = demo(0.0, 1.0);
    let model = learn(&[d], &LearnOptions::default(), vec![]).unwrap();
    let text = model.to_json();
    use crate::dmp::error::DmpError;
    assert!(matches!(SkillModel::from_json("{", "m.json"), Err(DmpError::NotJson { line: 1, .. })));
    assert!(matches!(
        SkillModel::from_json(&text.replace(SKILL_FORMAT, "other"), "m"),
        Err(DmpError::WrongFormat { found, .. }) if found == "other"
    ));
    assert!(matches!(
        SkillModel::from_json(&text.replacen("\"version\": 2", "\"version\": 7", 1), "m"),
        Err(DmpError::UnsupportedVersion { version: 7, .. })
    ));
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["position"]["spec"]["goal"] = serde_json::json!([1.0, 2.0]);
    assert!(SkillModel::from_json(&v.to_string(), "m").is_err());
}

#[test]
fn a_closed_curve_is_learned_with_unit_scaling_and_the_reversed_part_agrees() {
    // Start == goal in every position dimension (a loop): the default amplitude scaling uses s = 1
    // there (docs/methods.md §A.2) and says so, in the forward and the time-reversed part.
    let mut d = demo(0.0, 1.0);
    let p = d.position.as_mut().unwrap();
    let (first, n) = (p[0], p.len());
    p[n - 1] = first;
    let model = learn(&[d], &LearnOptions::default(), vec![]).unwrap();
    assert_eq!(model.position.as_ref().unwrap().spec.unit_scaling, vec![0, 1, 2]);
    let rev = model.reverse.as_ref().unwrap().position.as_ref().unwrap();
    assert_eq!(rev.spec.unit_scaling, vec![0, 1, 2]);
    let notes: Vec<&String> = model.provenance.iter().filter(|n| n.contains("s = 1 there")).collect();
    assert_eq!(notes.len(), 2, "{:?}", model.provenance);
    // Files without the field (every dimension scaled) load as before.
    let text = model.to_json();
    assert!(text.contains("unit_scaling"));
    let model = learn(&[demo(0.0, 1.0)], &LearnOptions::default(), vec![]).unwrap();
    assert!(!model.to_json().contains("unit_scaling"));
}

#[test]
fn a_gpr_skill_converges_to_its_goal_after_the_demonstration() {
    let d = demo(0.0, 1.0);
    let gpr = GprOptions { spacing: crate::dmp::gpr::SupportSpacing::LogPhase, ..GprOptions::default() };
    let model =
        learn(std::slice::from_ref(&d), &LearnOptions { forcing: ForcingKind::Gpr(gpr), ..Default::default() }, vec![])
            .unwrap();
    let mut skill = Skill::new(model).unwrap();
    for _ in 0..8000 {
        skill.step(1e-3, Speed::NOMINAL); // 8 s = 4 τ
    }
    let p = skill.position.as_ref().unwrap().y();
    let goal = d.position.as_ref().unwrap().last().unwrap();
    let err = (0..3).map(|i| (p[i] - goal[i]).powi(2)).sum::<f64>().sqrt();
    let q_err = crate::math::quaternion::rotation_vector_between(
        &skill.orientation.as_ref().unwrap().q(),
        d.orientation.as_ref().unwrap().last().unwrap(),
    )
    .norm();
    eprintln!("GPR skill at 4 τ: {err:.2e} m, {q_err:.2e} rad from the goal");
    assert!(err < 1e-5 && q_err < 1e-4, "{err} {q_err}");
}

// ------------------------------------------------------------------------------------------------
// Reverse execution (docs/methods.md §D.1)

/// The running outputs: p, v, q, ω, K.
#[derive(Clone, Copy, Debug)]
struct Out {
    p: Vector3<f64>,
    v: Vector3<f64>,
    q: Quat,
    w: Vector3<f64>,
    k: [f64; 6],
    kd: [f64; 6],
    x: f64,
}

fn out(s: &Skill) -> Out {
    let p = s.active_position().unwrap();
    let o = s.active_orientation().unwrap();
    let (k, kd, _) = s.stiffness().unwrap();
    Out {
        p: Vector3::from_column_slice(p.y()),
        v: Vector3::from_column_slice(p.yd()),
        q: o.q(),
        w: o.omega(),
        k,
        kd,
        x: s.phase(),
    }
}

fn skill_for(opts: LearnOptions) -> (Skill, SkillDemo) {
    let mut d = demo(0.0, 1.0);
    if opts.orientation == OrientationKind::Riemannian {
        // A rotation whose axis turns and that does not start at the identity, so that the RM-DMP's
        // parallel transport (and the η hand-over between the tangent spaces at z₀) matters.
        let q0 = Quat::exp(&Vector3::new(0.1, 0.2, -0.05));
        let n = d.t.len();
        d.orientation = Some(
            (0..n)
                .map(|k| {
                    let u = k as f64 / (n - 1) as f64;
                    let s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
                    Quat::exp(&Vector3::new(0.0, 0.0, 0.6 * s))
                        * Quat::exp(&Vector3::new(0.4 * (std::f64::consts::PI * s).sin(), 0.0, 0.0))
                        * q0
                })
                .collect(),
        );
    }
    let model = learn(std::slice::from_ref(&d), &opts, vec![]).unwrap();
    assert!(model.reverse.is_some());
    let mut s = Skill::new(SkillModel::from_json(&model.to_json(), "m").unwrap()).unwrap();
    assert!(s.reversible());
    s.refresh(Speed::NOMINAL);
    (s, d)
}

/// Runs `speed(k)` for `n` steps of 1 ms from reset, sampling after every step (sample 0 = reset).
fn run(s: &mut Skill, n: usize, speed: impl Fn(usize) -> Speed) -> Vec<Out> {
    s.reset();
    s.refresh(speed(0));
    let mut r = vec![out(s)];
    for k in 0..n {
        s.step(1e-3, speed(k));
        r.push(out(s));
    }
    r
}

fn rel_k(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    (0..6).map(|i| ((a[i] - b[i]) / b[i]).abs()).fold(0.0, f64::max)
}

/// ν = −1 after 40 % of the motion: the reversed DMP retraces the forward rollout sample by sample
/// (reversed sample k_s + m has the forward phase of forward sample k_s − m, exactly), back to the start.
fn retrace(opts: LearnOptions, what: &str) -> (f64, f64, f64) {
    let (mut s, d) = skill_for(opts);
    let n = (s.learned_tau() / 1e-3).round() as usize; // 2000
    let ks = 2 * n / 5;
    let fwd = run(&mut s, n, |_| Speed::NOMINAL);
    let back = run(&mut s, 2 * ks, |k| Speed::constant(if k < ks { 1.0 } else { -1.0 }));
    let (mut ep, mut eo, mut ek, mut ex) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for m in 0..=ks {
        let (a, b) = (&back[ks + m], &fwd[ks - m]);
        ep = ep.max((a.p - b.p).norm());
        eo = eo.max(crate::math::quaternion::rotation_vector_between(&a.q, &b.q).norm());
        ek = ek.max(rel_k(&a.k, &b.k));
        ex = ex.max((a.x - b.x).abs() / b.x);
    }
    assert!(s.reversed());
    let start = d.position.as_ref().unwrap()[0];
    let end = back.last().unwrap();
    let e_start = (end.p - Vector3::from(start)).norm();
    eprintln!("{what}: retrace max error position {ep:.2e} m, orientation {eo:.2e} rad, stiffness {ek:.2e}, phase {ex:.1e}; {e_start:.2e} m from the start");
    assert!(ex < 1e-12, "{ex}");
    assert!(e_start < 2e-3, "{e_start}");
    (ep, eo, ek)
}

#[test]
fn nu_below_zero_retraces_the_forward_path() {
    // Bounds: the forward and the reversed DMP each reproduce their demonstration to ~1 mm, 5 mrad,
    // 1 % (one_demonstration_is_reproduced_through_the_model_file); the retrace error is at most the sum.
    let (ep, eo, ek) =
        retrace(LearnOptions { forcing: ForcingKind::Lwr { basis: 60 }, ..Default::default() }, "LWR, quaternion DMP");
    assert!(ep < 2e-3 && eo < 1e-2 && ek < 2e-2, "{ep} {eo} {ek}");
    let opts = LearnOptions {
        forcing: ForcingKind::Lwr { basis: 60 },
        orientation: OrientationKind::Riemannian,
        ..Default::default()
    };
    let (ep, eo, ek) = retrace(opts, "LWR, RM-DMP");
    assert!(ep < 2e-3 && eo < 1e-2 && ek < 2e-2, "{ep} {eo} {ek}");
    let gpr = GprOptions { spacing: crate::dmp::gpr::SupportSpacing::LogPhase, ..GprOptions::default() };
    let (ep, eo, ek) =
        retrace(LearnOptions { forcing: ForcingKind::Gpr(gpr), ..Default::default() }, "GPR (gated), quaternion DMP");
    assert!(ep < 2e-3 && eo < 1e-2 && ek < 2e-2, "{ep} {eo} {ek}");
}

/// Largest step-to-step change of each output over a run.
fn max_changes(r: &[Out], range: std::ops::Range<usize>) -> [f64; 5] {
    let mut m = [0.0f64; 5];
    for k in range {
        let (a, b) = (&r[k], &r[k + 1]);
        let c = [
            (b.p - a.p).norm(),
            (b.v - a.v).norm(),
            (b.w - a.w).norm(),
            rel_k(&b.k, &a.k),
            (0..6).map(|i| (b.kd[i] - a.kd[i]).abs()).fold(0.0, f64::max),
        ];
        for i in 0..5 {
            m[i] = m[i].max(c[i]);
        }
    }
    m
}

#[test]
fn the_switch_is_continuous_in_position_and_velocity() {
    for kind in [OrientationKind::Quaternion, OrientationKind::Riemannian] {
        let (mut s, _) = skill_for(LearnOptions {
            forcing: ForcingKind::Lwr { basis: 60 },
            orientation: kind,
            ..Default::default()
        });
        // ν ramps from +1 to −1 over 0.2 s starting at 0.7 s (first-order hold, ν̇ = −10/s): the
        // switch happens in the step where ν crosses 0 (k = 800).
        let nu = |k: usize| {
            let t = k as f64 * 1e-3;
            if t < 0.7 {
                Speed::NOMINAL
            } else if t < 0.9 - 1e-12 {
                Speed { nu: 1.0 - 10.0 * (t - 0.7), nu_dot: -10.0 }
            } else {
                Speed::constant(-1.0)
            }
        };
        let r = run(&mut s, 1200, nu);
        assert!(s.reversed());
        // Per step k (sample k → k+1): first differences (the step-to-step change) and second
        // differences (a jump J at the switch shows as |Δ²| ≈ J; smooth motion gives O(h²)).
        let vecs =
            |o: &Out| [o.p, o.v, o.w, Vector3::new(o.k[0], o.k[2], o.k[4]), Vector3::new(o.kd[0], o.kd[2], o.kd[4])];
        let d1 = |k: usize, i: usize| (vecs(&r[k + 1])[i] - vecs(&r[k])[i]).norm();
        let d2 = |k: usize, i: usize| (vecs(&r[k + 1])[i] - vecs(&r[k])[i] * 2.0 + vecs(&r[k - 1])[i]).norm();
        let names = ["p", "v", "ω", "K", "K̇"];
        for i in 0..5 {
            let jump = (795..806).map(|k| d2(k, i)).fold(0.0, f64::max);
            let smooth = (705..790).chain(810..895).map(|k| d2(k, i)).fold(0.0, f64::max);
            let change = (795..806).map(|k| d1(k, i)).fold(0.0, f64::max);
            eprintln!("{kind:?} {}: at the switch max |Δ²| {jump:.2e} (elsewhere on the ramp {smooth:.2e}), step-to-step change {change:.2e}", names[i]);
            assert!(jump <= 1.5 * smooth + 1e-14, "{kind:?} {}: {jump} vs {smooth}", names[i]);
        }
    }
    // A jump of ν from +1 to −1: the position is continuous and the velocity reverses (to the change
    // of one step).
    for kind in [OrientationKind::Quaternion, OrientationKind::Riemannian] {
        let (mut s, _) = skill_for(LearnOptions { orientation: kind, ..Default::default() });
        let r = run(&mut s, 801, |k| Speed::constant(if k < 800 { 1.0 } else { -1.0 }));
        let fwd = run(&mut s, 2000, |_| Speed::NOMINAL);
        let nominal = max_changes(&fwd, 0..1999);
        let (a, b) = (&r[800], &r[801]);
        eprintln!(
            "{kind:?}, ν +1 → −1: |Δp| {:.2e}, |v' + v| {:.2e}, |ω' + ω| {:.2e} (|v| {:.2e}, |ω| {:.2e}; nominal step changes {:.2e}, {:.2e}, {:.2e})",
            (b.p - a.p).norm(), (b.v + a.v).norm(), (b.w + a.w).norm(), a.v.norm(), a.w.norm(), nominal[0], nominal[1], nominal[2]
        );
        assert!((b.p - a.p).norm() <= nominal[0] * 1.01, "{} {}", (b.p - a.p).norm(), nominal[0]);
        assert!((b.v + a.v).norm() <= nominal[1] * 1.01, "{} {}", (b.v + a.v).norm(), nominal[1]);
        assert!((b.w + a.w).norm() <= nominal[2] * 1.01, "{} {}", (b.w + a.w).norm(), nominal[2]);
    }
}

#[test]
fn switching_back_forward_continues_to_the_goal_and_nu_zero_stands_still() {
    let (mut s, d) = skill_for(LearnOptions::default());
    let goal = Vector3::from(*d.position.as_ref().unwrap().last().unwrap());
    let q_goal = *d.orientation.as_ref().unwrap().last().unwrap();
    // Forward 0.8 s, back 0.3 s, still 0.2 s, forward 6 s.
    let speed = |k: usize| match k {
        0..=799 => Speed::NOMINAL,
        800..=1099 => Speed::constant(-1.0),
        1100..=1299 => Speed::STILL,
        _ => Speed::NOMINAL,
    };
    let r = run(&mut s, 7300, speed);
    // ν = 0 stands still (bit-exactly), in the reversed direction.
    for k in 1101..=1300 {
        assert_eq!(r[k].p, r[1100].p);
        assert_eq!(r[k].q, r[1100].q);
        assert_eq!(r[k].k, r[1100].k);
        assert_eq!(r[k].x, r[1100].x);
        assert_eq!(r[k].v, Vector3::zeros());
    }
    assert!(!s.reversed());
    let e = (r.last().unwrap().p - goal).norm();
    let eo = crate::math::quaternion::rotation_vector_between(&r.last().unwrap().q, &q_goal).norm();
    // The phase went 0.8 s forward, 0.3 s back, 6 s forward: like 6.5 s of a forward run.
    let x_expect = (-s.canonical().alpha_x * 6.5 / s.learned_tau()).exp();
    eprintln!(
        "back and forth: {e:.2e} m, {eo:.2e} rad from the goal; phase {:.3e} (expected {x_expect:.3e})",
        r.last().unwrap().x
    );
    assert!(e < 1e-4 && eo < 1e-3, "{e} {eo}");
    assert!((r.last().unwrap().x / x_expect - 1.0).abs() < 1e-9);
}

#[test]
fn skill_state_round_trip_mid_reverse_continues_bit_identically() {
    let (mut a, _) = skill_for(LearnOptions::default());
    let speed = |k: usize| Speed::constant(if k < 900 { 1.0 } else { -0.7 });
    a.reset();
    for k in 0..1000 {
        a.step(1e-3, speed(k));
    }
    assert!(a.reversed());
    let st = a.state();
    assert!(st.reversed && st.reverse.is_some());
    let json = serde_json::to_string(&st).unwrap();
    let (mut b, _) = skill_for(LearnOptions::default());
    b.set_state(&serde_json::from_str(&json).unwrap()).unwrap();
    assert!(b.reversed());
    for k in 1000..1600 {
        a.step(1e-3, speed(k));
        b.step(1e-3, speed(k));
        let (oa, ob) = (out(&a), out(&b));
        assert_eq!((oa.p, oa.v, oa.q, oa.w, oa.k, oa.x), (ob.p, ob.v, ob.q, ob.w, ob.k, ob.x), "step {k}");
    }
    // Switching forward again after the restore is identical too.
    for _ in 0..300 {
        a.step(1e-3, Speed::NOMINAL);
        b.step(1e-3, Speed::NOMINAL);
    }
    assert_eq!(a.state(), b.state());
    // A state of a skill without reversed DMPs is refused.
    let mut m = learn(&[demo(0.0, 1.0)], &LearnOptions { reverse: false, ..Default::default() }, vec![]).unwrap();
    m.reverse = None;
    let mut c = Skill::new(m).unwrap();
    assert!(matches!(c.set_state(&st), Err(crate::dmp::error::DmpError::StateMismatch { what: "skill", .. })));
}

#[test]
fn version_1_files_without_reversed_dmps_still_load() {
    let model = learn(&[demo(0.0, 1.0)], &LearnOptions { reverse: false, ..Default::default() }, vec![]).unwrap();
    assert!(model.reverse.is_none());
    let text = model.to_json().replacen("\"version\": 2", "\"version\": 1", 1);
    assert!(!text.contains("\"reverse\""));
    let mut s = Skill::new(SkillModel::from_json(&text, "old.json").unwrap()).unwrap();
    assert!(!s.reversible());
    // As before: ν < 0 runs the forward dynamics backward in time (for a short while it retraces).
    for _ in 0..500 {
        s.step(1e-3, Speed::NOMINAL);
    }
    let p = Vector3::from_column_slice(s.position.as_ref().unwrap().y());
    for _ in 0..100 {
        s.step(1e-3, Speed::constant(-1.0));
    }
    assert!(!s.reversed());
    assert!(Vector3::from_column_slice(s.position.as_ref().unwrap().y()) != p);
    // A model whose reversed parts differ from the forward ones is refused.
    let mut m = learn(&[demo(0.0, 1.0)], &LearnOptions::default(), vec![]).unwrap();
    m.reverse.as_mut().unwrap().stiffness = None;
    assert!(m.check().unwrap_err().to_string().contains("reverse"));
}
