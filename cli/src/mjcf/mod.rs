//! MuJoCo scenes (MJCF) of a robot description or a two-arm rig, for the MujocoPlant FMU and the
//! Python plants (docs/methods.md §I.6). The physics is validation/skillfmu_validation/mjcf.py's
//! (DH arms) and rig.py's (rigs), extended to the URDF form of a description; on top come the scene
//! conventions of the plant FMU: site `flange`, bodies `payload` and `tool` at the flange, site `ft`
//! and the sensors `flange_force` / `flange_torque` (README.md, "MujocoPlant").

mod chain;
mod scene;
#[cfg(test)]
mod tests;

pub use scene::Options;

use controllers::robot::rig::{RigDescription, RigRobot};
use controllers::robot::{Arm, ArmDescription, Rig};

/// Joint damping and friction losses of `arm` (named `what` in messages) from `options`.
fn dynamics<const N: usize>(arm: &Arm<N>, options: &Options, what: &str) -> Result<([f64; N], [f64; N]), String> {
    let given = &options.frictionloss;
    if options.description_dynamics {
        if !given.is_empty() {
            return Err("frictionloss: give either values or the description's dynamics, not both".to_string());
        }
        return Ok((arm.links.each_ref().map(|l| l.damping), arm.links.each_ref().map(|l| l.friction)));
    }
    let v: [f64; N] = match given.len() {
        0 => [0.0; N],
        1 => [given[0]; N],
        n if n == N => std::array::from_fn(|i| given[i]),
        n => return Err(format!("frictionloss: {n} values for {what}, which has {N} joints (give 1 or {N})")),
    };
    match v.iter().position(|x| !(x.is_finite() && *x >= 0.0)) {
        Some(i) => Err(format!("frictionloss[{}] = {} for {what}: must be finite and >= 0", i + 1, v[i])),
        None => Ok(([0.0; N], v)),
    }
}

fn names<const N: usize>(d: &ArmDescription) -> [String; N] {
    std::array::from_fn(|i| d.joints[i].name.clone())
}

fn one_arm<const N: usize>(d: &ArmDescription, options: &Options) -> Result<String, String> {
    let arm = Arm::<N>::from_description(d).map_err(|e| e.to_string())?;
    let parts = chain::arm(&arm, &names(d), "", dynamics(&arm, options, &d.name)?, "    ");
    Ok(scene::document(&d.name, options, &[parts]))
}

/// The scene of one arm (6 or 7 joints, either kinematics form).
pub fn robot(d: &ArmDescription, options: &Options) -> Result<String, String> {
    check(options)?;
    match d.joints.len() {
        6 => one_arm::<6>(d, options),
        7 => one_arm::<7>(d, options),
        n => Err(format!("robot '{}' has {n} joints; scenes are generated for 6 or 7", d.name)),
    }
}

/// Name prefixes of a rig's arms in the scene: the plant FMU's variables (`arm1.q[i]`, …) find them by
/// position in the rig, whatever the rig file calls its arms.
pub const RIG_PREFIXES: [&str; 2] = ["arm1.", "arm2."];

/// The scene of a rig `d` (read from `origin`); `read(stem)` returns the text of an arm description the
/// rig names by file stem. Each arm at its mount, with its own description's joint names.
pub fn rig(
    d: &RigDescription,
    origin: &str,
    read: &dyn Fn(&str) -> Result<String, String>,
    options: &Options,
) -> Result<String, String> {
    check(options)?;
    let rig = Rig::from_description(d, origin, read).map_err(|e| e.to_string())?;
    let mut parts = Vec::new();
    for (k, (a, arm)) in d.arms.iter().zip(&rig.arms).enumerate() {
        let desc = match &a.robot {
            RigRobot::Stem(stem) => ArmDescription::from_json(&read(stem)?, stem).map_err(|e| e.to_string())?,
            RigRobot::Inline(desc) => (**desc).clone(),
        };
        let what = format!("{origin}: arm {}", RIG_PREFIXES[k]);
        parts.push(chain::arm(arm, &names(&desc), RIG_PREFIXES[k], dynamics(arm, options, &what)?, "    "));
    }
    Ok(scene::document(&d.name, options, &parts))
}

fn check(options: &Options) -> Result<(), String> {
    if !(options.timestep.is_finite() && options.timestep > 0.0) {
        return Err(format!("timestep = {}: must be finite and > 0 [s]", options.timestep));
    }
    Ok(())
}
