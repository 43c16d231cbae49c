//! The crate against MuJoCo itself: a pendulum scene, its errors, state round trip.

mod wheel;

use mujoco_rt::{Data, MjError, Model, MuJoCo};
use std::sync::Arc;

const PENDULUM: &str = r#"<mujoco><option timestep="0.002"/><worldbody><body name="link" pos="0 0 1">
<joint name="hinge" type="hinge" axis="0 1 0"/><geom type="capsule" fromto="0 0 0 0.5 0 0" size="0.02" mass="1"/>
<site name="tip" pos="0.5 0 0"/></body></worldbody><actuator><motor name="m" joint="hinge"/></actuator></mujoco>"#;

fn scene(text: &str) -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.xml");
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

#[test]
fn loads_steps_and_restores_the_state_bit_exactly() {
    let lib = Arc::new(MuJoCo::open(&wheel::library()).unwrap());
    let (_dir, path) = scene(PENDULUM);
    let m = Model::load(lib, &path).unwrap();
    assert_eq!((m.nq(), m.nv(), m.nu(), m.timestep()), (1, 1, 1, 0.002));
    let mut d = Data::new(&m).unwrap();
    d.qpos_mut()[0] = 0.3;
    for _ in 0..100 {
        d.step(&m);
    }
    let mut saved = vec![0.0; d.state_size(&m)];
    d.get_state(&m, &mut saved);
    let mut first = Vec::new();
    for _ in 0..100 {
        d.step(&m);
        first.push((d.qpos()[0], d.qvel()[0]));
    }
    d.set_state(&m, &saved);
    for k in 0..100 {
        d.step(&m);
        assert_eq!((d.qpos()[0], d.qvel()[0]), first[k], "step {k} after restoring");
    }
    // It falls under gravity from 0.3 rad about y (x-z plane): the angle grows.
    assert!(d.qpos()[0] > 0.3, "{}", d.qpos()[0]);
    assert!((d.time() - 0.4).abs() < 1e-12);
}

#[test]
fn a_scene_that_does_not_compile_is_refused_with_mujocos_message() {
    let lib = Arc::new(MuJoCo::open(&wheel::library()).unwrap());
    let (_dir, path) = scene("<mujoco><worldbody><body><joint type=\"hinge\"/></body></worldbody></mujoco>");
    let err = Model::load(lib.clone(), &path).err().expect("a massless moving body must be refused");
    let text = err.to_string();
    assert!(matches!(err, MjError::Scene { .. }) && text.contains("mass"), "{text}");
    let (_d2, missing) = scene("<mujoco><include file=\"nowhere.xml\"/></mujoco>");
    let text = Model::load(lib, &missing).err().unwrap().to_string();
    assert!(text.contains("nowhere.xml"), "{text}");
}

#[test]
fn a_library_of_another_version_or_no_library_is_refused() {
    let err = MuJoCo::open(std::path::Path::new("/nonexistent/libmujoco.so")).err().unwrap();
    assert!(matches!(err, MjError::Open { .. }), "{err}");
}

#[test]
fn divergence_is_counted_and_its_message_kept() {
    let lib = Arc::new(MuJoCo::open(&wheel::library()).unwrap());
    let (_dir, path) = scene(PENDULUM);
    let m = Model::load(lib, &path).unwrap();
    let mut d = Data::new(&m).unwrap();
    d.ctrl_mut()[0] = 1e300;
    d.step(&m);
    d.step(&m);
    let w = d.warnings();
    assert!(w.bad_qacc + w.bad_ctrl + w.bad_qvel > 0, "{w:?}");
    let msg = mujoco_rt::take_log_message();
    assert!(!msg.is_empty(), "MuJoCo's warning text was not captured");
}
