//! One arm as a nested `<body>` chain (docs/methods.md §I.6): body i carries hinge i about its local
//! z axis, so its frame is the frame joint i turns: DH frame i−1 · Rz(q_i) for the DH form, link
//! frame L_i = L_{i−1} T_i Rz(q_i) for the URDF form (controllers::robot::Joint::Fixed). Link i's
//! inertial data, given in link frame i, is re-expressed in body i through the constant transform E_i
//! from body i to link frame i (DH: Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i); URDF form: the identity).

use super::scene::{f, fs, quat_of};
use controllers::robot::{Arm, Frame, Joint, Link};
use model_description::docs::esc;
use nalgebra::{Matrix3, Vector3};

/// A body placement in its parent body: position and quaternion (w, x, y, z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    pub pos: Vector3<f64>,
    pub quat: [f64; 4],
}

impl Placement {
    fn of(frame: &Frame) -> Self {
        Placement { pos: frame.p, quat: quat_of(&frame.r) }
    }
    fn attrs(&self) -> String {
        format!(r#"pos="{}" quat="{}""#, fs(self.pos.as_slice()), fs(&self.quat))
    }
}

/// Link frame i in body i (E_i) and where body i's child body sits in it.
pub(super) fn link_in_body(link: &Link) -> (Frame, Placement) {
    match link.joint {
        Joint::Dh(dh) => {
            let e = Frame::dh(dh.theta_offset, dh.d, dh.a, dh.alpha);
            // Rz(θ) Rx(α) as a quaternion product, so θ = 0 gives exactly (cos α/2, sin α/2, 0, 0),
            // the quaternion validation/skillfmu_validation/mjcf.py writes.
            let (sz, cz) = (0.5 * dh.theta_offset).sin_cos();
            let (sx, cx) = (0.5 * dh.alpha).sin_cos();
            (e, Placement { pos: e.p, quat: [cz * cx, cz * sx, sz * sx, sz * cx] })
        }
        Joint::Fixed(_) => (Frame::identity(), Placement::of(&Frame::identity())),
    }
}

/// Where body i sits in body i−1 (in the world for i = 1, at the arm's base): at link frame i−1 (E_{i−1})
/// in the DH form; after the joint's fixed transform T_i in the URDF form, where E_{i−1} is the identity.
pub(super) fn body_placement<const N: usize>(arm: &Arm<N>, i: usize) -> Placement {
    match (i, arm.links[i].joint) {
        (0, Joint::Dh(_)) => Placement::of(&arm.base),
        (0, Joint::Fixed(t)) => Placement::of(&arm.base.compose(&t)),
        (_, Joint::Fixed(t)) => Placement::of(&t),
        (_, Joint::Dh(_)) => link_in_body(&arm.links[i - 1]).1,
    }
}

/// The MJCF of one arm's joints, motors and end bodies.
pub struct ArmParts {
    /// `<body>` lines for the world body (two-space indented from `indent`).
    pub bodies: Vec<String>,
    /// `<motor>` lines, joint order.
    pub motors: Vec<String>,
    /// The `flange_force` / `flange_torque` sensor lines.
    pub sensors: Vec<String>,
}

/// The body chain of `arm` with its joint `names` (base to tip), every name prefixed by `prefix`;
/// `damping` and `frictionloss` per joint. Bodies `link<i>`, joints `<name>`, motors `m_<name>`, site `flange` at the
/// flange frame, and at the flange two bodies fixed to the last link: `payload` (massless until a user
/// sets it) and `tool` (massless, site `ft` at its origin, measured by the force/torque sensors).
pub fn arm<const N: usize>(
    arm: &Arm<N>,
    names: &[String; N],
    prefix: &str,
    (damping, frictionloss): ([f64; N], [f64; N]),
    indent: &str,
) -> ArmParts {
    let p = esc(prefix);
    let mut bodies = Vec::new();
    let mut indent = indent.to_string();
    for (i, (link, name)) in arm.links.iter().zip(names).enumerate() {
        let placement = body_placement(arm, i);
        let (e, next) = link_in_body(link);
        let ipos = e.apply(&link.com);
        let inertia: Matrix3<f64> = e.r * link.inertia * e.r.transpose();
        let full =
            [inertia[(0, 0)], inertia[(1, 1)], inertia[(2, 2)], inertia[(0, 1)], inertia[(0, 2)], inertia[(1, 2)]];
        bodies.push(format!(r#"{indent}<body name="{p}link{}" {}>"#, i + 1, placement.attrs()));
        bodies.push(format!(
            r#"{indent}  <inertial pos="{}" mass="{}" fullinertia="{}"/>"#,
            fs(ipos.as_slice()),
            f(link.mass),
            fs(&full)
        ));
        let range = if link.lower.is_finite() && link.upper.is_finite() {
            format!(r#"range="{}" limited="true""#, fs(&[link.lower, link.upper]))
        } else {
            r#"limited="false""#.to_string()
        };
        bodies.push(format!(
            r#"{indent}  <joint name="{p}{}" type="hinge" axis="0 0 1" pos="0 0 0" {range} armature="{}" damping="{}" frictionloss="{}"/>"#,
            esc(name),
            f(link.armature),
            f(damping[i]),
            f(frictionloss[i])
        ));
        // Visual only (massless, no contact): a capsule to the next joint's origin.
        let end = match arm.links.get(i + 1).map(|l| l.joint) {
            Some(Joint::Fixed(t)) => t.p,
            _ => next.pos,
        };
        if end.norm() > 1e-9 {
            bodies
                .push(format!(r#"{indent}  <geom type="capsule" fromto="0 0 0 {}" size="0.03"/>"#, fs(end.as_slice())));
        } else {
            bodies.push(format!(r#"{indent}  <geom type="sphere" size="0.04"/>"#));
        }
        indent += "  ";
    }
    let flange = Placement::of(&link_in_body(&arm.links[N - 1]).0.compose(&arm.tool));
    let at = flange.attrs();
    bodies.push(format!(r#"{indent}<site name="{p}flange" {at} size="0.01"/>"#));
    // Both bodies state their (empty) inertial at their origin: a body without <inertial> under
    // inertiafromgeom="false" gets MuJoCo's body_ipos = its pos in the parent (measured: 0.0609 m for the
    // WAM's tool), and xfrc_applied acts at xipos, so a push on `tool` would act off the ft site.
    let massless = format!(r#"{indent}  <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>"#);
    bodies.push(format!(r#"{indent}<body name="{p}payload" {at}>"#));
    bodies.push(massless.clone());
    bodies.push(format!("{indent}</body>"));
    bodies.push(format!(r#"{indent}<body name="{p}tool" {at}>"#));
    bodies.push(massless);
    bodies.push(format!(r#"{indent}  <site name="{p}ft" size="0.005"/>"#));
    bodies.push(format!("{indent}</body>"));
    for _ in 0..N {
        indent.truncate(indent.len() - 2);
        bodies.push(format!("{indent}</body>"));
    }
    let motors = arm
        .links
        .iter()
        .zip(names)
        .map(|(link, name)| {
            let (name, lim) = (esc(name), link.torque_limit);
            format!(
                r#"    <motor name="{p}m_{name}" joint="{p}{name}" gear="1" ctrllimited="true" ctrlrange="{}" forcelimited="true" forcerange="{}"/>"#,
                fs(&[-lim, lim]),
                fs(&[-lim, lim])
            )
        })
        .collect();
    let sensors = vec![
        format!(r#"    <force name="{p}flange_force" site="{p}ft"/>"#),
        format!(r#"    <torque name="{p}flange_torque" site="{p}ft"/>"#),
    ];
    ArmParts { bodies, motors, sensors }
}
