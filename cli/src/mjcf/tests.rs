use super::chain::{body_placement, link_in_body, Placement};
use super::*;
use controllers::robot::Frame;
use nalgebra::{Quaternion, UnitQuaternion};

fn description(stem: &str) -> ArmDescription {
    let path = format!("{}/../robots/{stem}.json", env!("CARGO_MANIFEST_DIR"));
    ArmDescription::from_json(&std::fs::read_to_string(&path).unwrap(), &path).unwrap()
}

fn frame(p: &Placement) -> Frame {
    let [w, x, y, z] = p.quat;
    let r = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)).to_rotation_matrix().into_inner();
    Frame { r, p: p.pos }
}

fn max_diff(a: &Frame, b: &Frame) -> f64 {
    (a.r - b.r).abs().max().max((a.p - b.p).abs().max())
}

/// The body chain as MuJoCo composes it (body i = body i−1 · placement_i · Rz(q_i)) puts link frame i
/// (body i · E_i), the link's COM and the flange where the Rust model has them.
fn chain_matches_the_model<const N: usize>(arm: &Arm<N>) -> f64 {
    let mut worst: f64 = 0.0;
    for k in 0..5 {
        let q: [f64; N] = std::array::from_fn(|i| 0.3 * (k as f64 + 1.0) * ((i as f64) * 1.7).sin());
        let frames = arm.frames(&q);
        let mut body = Frame::identity();
        for (i, link) in arm.links.iter().enumerate() {
            body = body.compose(&frame(&body_placement(arm, i))).then_rz(q[i]);
            let e = link_in_body(link).0;
            worst = worst.max(max_diff(&body.compose(&e), &frames.links[i]));
            let com = (body.apply(&e.apply(&link.com)) - frames.links[i].apply(&link.com)).abs().max();
            worst = worst.max(com);
        }
        let flange = body.compose(&link_in_body(&arm.links[N - 1]).0).compose(&arm.tool);
        worst = worst.max(max_diff(&flange, &arm.tool_pose(&q)));
    }
    worst
}

#[test]
fn the_body_chain_is_the_models_kinematics_in_both_forms() {
    let wam = Arm::<7>::from_description(&description("wam")).unwrap();
    let panda = Arm::<7>::from_description(&description("panda")).unwrap(); // URDF form
    let ur5 = Arm::<6>::from_description(&description("ur5")).unwrap();
    let mut offset = description("lwr4");
    for (i, j) in offset.joints.iter_mut().enumerate() {
        j.theta_offset = Some(0.1 * (i as f64 + 1.0)); // mjcf.py refuses these; the Rust chain folds them in
    }
    let offset = Arm::<7>::from_description(&offset).unwrap();
    // measured: wam 2.2e-16, panda 5.6e-16, ur5 2.2e-16, lwr4 with θ offsets 1.2e-15
    for (name, worst) in [
        ("wam", chain_matches_the_model(&wam)),
        ("panda", chain_matches_the_model(&panda)),
        ("ur5", chain_matches_the_model(&ur5)),
        ("lwr4 + offsets", chain_matches_the_model(&offset)),
    ] {
        assert!(worst <= 5e-15, "{name}: {worst:e}");
    }
}

#[test]
fn a_rig_names_everything_with_the_arm_prefixes() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots");
    let text = std::fs::read_to_string(format!("{dir}/rig_lwr2.json")).unwrap();
    let d: RigDescription = serde_json::from_str(&text).unwrap();
    let read = |stem: &str| std::fs::read_to_string(format!("{dir}/{stem}.json")).map_err(|e| e.to_string());
    let xml = rig(&d, "rig_lwr2.json", &read, &Options::default()).unwrap();
    let names: Vec<&str> = xml.split(" name=\"").skip(1).map(|s| &s[..s.find('"').unwrap()]).collect();
    assert_eq!(names.len(), 2 * (7 * 3 + 6), "7 links, joints, motors; flange, payload, tool, ft, 2 sensors");
    assert!(names.iter().all(|n| n.starts_with("arm1.") || n.starts_with("arm2.")), "{names:?}");
    for n in ["arm1.tool", "arm2.payload", "arm1.ft", "arm2.flange_torque", "arm1.m_j1", "arm2.link7"] {
        assert_eq!(names.iter().filter(|m| *m == &n).count(), 1, "{n}");
    }
}

#[test]
fn names_are_escaped_and_options_written() {
    let mut d = description("wam");
    d.joints[0].name = "a<&\"b".into();
    let o = Options { timestep: 0.002, contact: true, frictionloss: vec![0.25], description_dynamics: false };
    let xml = robot(&d, &o).unwrap();
    assert!(xml.contains(r#"<joint name="a&lt;&amp;&quot;b""#) && xml.contains(r#"joint="a&lt;&amp;&quot;b""#));
    assert!(xml.contains(r#"timestep="0.002""#) && !xml.contains("contact=\"disable\""));
    assert_eq!(xml.matches(r#"frictionloss="0.25""#).count(), 7);
    assert!(robot(&description("wam"), &Options::default()).unwrap().contains(r#"<flag contact="disable"/>"#));
}

#[test]
fn bad_options_and_joint_counts_are_refused_naming_the_value() {
    let wam = description("wam");
    let with = |frictionloss: Vec<f64>, description_dynamics| Options {
        frictionloss,
        description_dynamics,
        ..Options::default()
    };
    let e = robot(&wam, &with(vec![1.0, 2.0], false)).unwrap_err();
    assert_eq!(e, "frictionloss: 2 values for wam, which has 7 joints (give 1 or 7)");
    let e = robot(&wam, &with(vec![-1.0], false)).unwrap_err();
    assert_eq!(e, "frictionloss[1] = -1 for wam: must be finite and >= 0");
    let e = robot(&wam, &with(vec![1.0], true)).unwrap_err();
    assert_eq!(e, "frictionloss: give either values or the description's dynamics, not both");
    let e = robot(&wam, &Options { timestep: 0.0, ..Options::default() }).unwrap_err();
    assert_eq!(e, "timestep = 0: must be finite and > 0 [s]");
    let mut five = wam.clone();
    five.joints.truncate(5);
    five.flange.frame = 5;
    assert_eq!(
        robot(&five, &Options::default()).unwrap_err(),
        "robot 'wam' has 5 joints; scenes are generated for 6 or 7"
    );
}
