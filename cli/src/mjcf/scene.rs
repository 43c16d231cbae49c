//! The MJCF document around the arms (docs/methods.md §I.6): compiler, options, motors, sensors, and
//! the number format (shortest round-trip decimal, so no digit of a description is lost).

use super::chain::ArmParts;
use controllers::robot::GRAVITY;
use model_description::docs::esc;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion};

/// Physics options of a generated scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Physics step [s].
    pub timestep: f64,
    /// Contacts on (off by default: the arms carry no collision geometry, contype = conaffinity = 0).
    pub contact: bool,
    /// Joint friction losses [N m]: none = 0 (mjcf.py's default: the descriptions state no per-joint
    /// split of an arm's friction), one value for every joint, or one per joint (each arm of a rig).
    pub frictionloss: Vec<f64>,
    /// Joint damping and friction loss from the description (`damping`, `friction`: a URDF's
    /// `<dynamics>`, kept by urdf_plant.py) instead of 0 and `frictionloss`.
    pub description_dynamics: bool,
}

impl Default for Options {
    /// validation/skillfmu_validation/mjcf.py's: 1 ms, contacts off, no friction.
    fn default() -> Self {
        Options { timestep: 0.001, contact: false, frictionloss: Vec::new(), description_dynamics: false }
    }
}

/// A number as MJCF text: Rust's shortest representation that reads back to the same f64.
pub fn f(x: f64) -> String {
    format!("{x:?}")
}

pub fn fs(x: &[f64]) -> String {
    x.iter().map(|v| f(*v)).collect::<Vec<_>>().join(" ")
}

/// The quaternion (w, x, y, z) of a rotation matrix.
pub fn quat_of(r: &Matrix3<f64>) -> [f64; 4] {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
    [q.w, q.i, q.j, q.k]
}

/// The whole document: `arms` in order (their motors are the first actuators, in the same order).
pub fn document(model: &str, options: &Options, arms: &[ArmParts]) -> String {
    let mut lines = vec![
        format!(r#"<mujoco model="{}">"#, esc(model)),
        r#"  <compiler angle="radian" inertiafromgeom="false" autolimits="false"/>"#.to_string(),
        format!(
            r#"  <option timestep="{}" gravity="{}" integrator="implicitfast">"#,
            f(options.timestep),
            fs(&GRAVITY)
        ),
    ];
    if !options.contact {
        lines.push(r#"    <flag contact="disable"/>"#.to_string());
    }
    lines.extend(
        [
            "  </option>",
            "  <default>",
            r#"    <geom contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.75 1"/>"#,
            "  </default>",
            "  <worldbody>",
        ]
        .map(String::from),
    );
    for a in arms {
        lines.extend(a.bodies.iter().cloned());
    }
    lines.extend(["  </worldbody>".to_string(), "  <actuator>".to_string()]);
    for a in arms {
        lines.extend(a.motors.iter().cloned());
    }
    lines.extend(["  </actuator>".to_string(), "  <sensor>".to_string()]);
    for a in arms {
        lines.extend(a.sensors.iter().cloned());
    }
    lines.extend(["  </sensor>".to_string(), "</mujoco>".to_string()]);
    lines.join("\n") + "\n"
}
