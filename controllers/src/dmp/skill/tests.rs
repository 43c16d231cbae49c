//! The skill pipeline end to end: demonstrations → model file → run-time skill.

use super::*;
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
    assert!(SkillModel::from_json("{", "m.json").unwrap_err().starts_with("m.json:1:"));
    assert!(SkillModel::from_json(&text.replace(SKILL_FORMAT, "other"), "m").unwrap_err().contains("not a skill model"));
    assert!(SkillModel::from_json(&text.replacen("\"version\": 1", "\"version\": 7", 1), "m").unwrap_err().contains("version 7"));
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["position"]["spec"]["goal"] = serde_json::json!([1.0, 2.0]);
    assert!(SkillModel::from_json(&v.to_string(), "m").is_err());
}

#[test]
fn amplitude_scaling_is_refused_for_a_closed_curve() {
    let mut d = demo(0.0, 1.0);
    let p = d.position.as_mut().unwrap();
    let first = p[0];
    let n = p.len();
    p[n - 1] = first; // start == goal
    let e = learn(&[d], &LearnOptions::default(), vec![]).unwrap_err();
    assert!(e.contains("position") && e.contains("amplitude scaling"), "{e}");
}


#[test]
fn a_gpr_skill_converges_to_its_goal_after_the_demonstration() {
    let d = demo(0.0, 1.0);
    let gpr = GprOptions { spacing: crate::dmp::gpr::SupportSpacing::LogPhase, ..GprOptions::default() };
    let model = learn(&[d.clone()], &LearnOptions { forcing: ForcingKind::Gpr(gpr), ..Default::default() }, vec![]).unwrap();
    let mut skill = Skill::new(model).unwrap();
    for _ in 0..8000 {
        skill.step(1e-3, Speed::NOMINAL); // 8 s = 4 τ
    }
    let p = skill.position.as_ref().unwrap().y();
    let goal = d.position.as_ref().unwrap().last().unwrap();
    let err = (0..3).map(|i| (p[i] - goal[i]).powi(2)).sum::<f64>().sqrt();
    let q_err = crate::math::quaternion::rotation_vector_between(&skill.orientation.as_ref().unwrap().q(), d.orientation.as_ref().unwrap().last().unwrap()).norm();
    eprintln!("GPR skill at 4 τ: {err:.2e} m, {q_err:.2e} rad from the goal");
    assert!(err < 1e-5 && q_err < 1e-4, "{err} {q_err}");
}
