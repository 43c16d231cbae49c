//! `skillfmu robot mjcf`: the MuJoCo scene of a robot description or a two-arm rig (crate::mjcf,
//! docs/methods.md §I.6), as the MujocoPlant FMU loads it.

use crate::cli::{numbers, Numbers};
use crate::mjcf::{self, Options};
use crate::pack_robot::{named, shipped_by};
use clap::Args;
use controllers::robot::rig::RigDescription;
use controllers::robot::ArmDescription;
use std::path::Path;

/// Write the MJCF scene of an arm (--robot) or a rig (--rig): the arm's physics of
/// validation/skillfmu_validation/mjcf.py, site `flange`, bodies `payload` and `tool` at the flange,
/// force/torque sensors at site `ft`; a rig's names prefixed `arm1.` / `arm2.`.
#[derive(Args, Debug)]
pub struct MjcfArgs {
    /// A skillfmu-robot/1 file, or the name of a shipped arm (wam, lwr4, ...: resources/robots/<NAME>.json
    /// of the packaged PdBaseline.fmu beside this binary)
    #[arg(long, value_name = "NAME|JSON", required_unless_present = "rig", conflicts_with = "rig")]
    pub robot: Option<String>,
    /// A skillfmu-rig/1 file, or the name of a shipped rig (rig_lwr2, ...); the arms it names by file stem
    /// are read from beside it, else from the shipped ones
    #[arg(long, value_name = "NAME|JSON")]
    pub rig: Option<String>,
    /// Physics time step [s]
    #[arg(long, default_value_t = 0.001)]
    pub timestep: f64,
    /// Joint friction loss [N m]: one value for every joint or one per joint (each arm of a rig)
    #[arg(long, value_name = "F|F1,..,FN", value_parser = numbers)]
    pub frictionloss: Option<Numbers>,
    /// Joint damping and friction loss from the description's `damping` / `friction` (a URDF's
    /// <dynamics>) instead of 0 and --frictionloss
    #[arg(long, conflicts_with = "frictionloss")]
    pub description_dynamics: bool,
    /// Enable contacts (off by default: the arms have no collision geometry)
    #[arg(long)]
    pub contact: bool,
    /// The MJCF file to write
    #[arg(long, value_name = "XML")]
    pub out: String,
}

/// `(where it was read, text, directory its named arms are looked up in)` of a file path or a name.
fn read(given: &str) -> Result<(String, String, std::path::PathBuf), String> {
    let path = Path::new(given);
    if given.ends_with(".json") || path.components().count() > 1 {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{given}: {e}"))?;
        let dir = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        return Ok((given.to_string(), text, dir));
    }
    let (from, text) = named(Path::new("."), given, &shipped_by("PdBaseline", None))
        .map_err(|e| format!("{given}: {e}; or give the description's .json file"))?;
    Ok((from, text, Path::new(".").to_path_buf()))
}

/// What a scene was generated from.
pub struct Generated {
    pub xml: String,
    /// Where the description was read.
    pub from: String,
    /// Joints per arm.
    pub joints: usize,
    pub rig: bool,
}

/// The scene of the arm `robot` or the rig `rig` (a file or a shipped name).
pub fn generate(robot: Option<&str>, rig: Option<&str>, options: &Options) -> Result<Generated, String> {
    match (robot, rig) {
        (Some(robot), None) => {
            let (from, text, _) = read(robot)?;
            let d = ArmDescription::from_json(&text, &from).map_err(|e| e.to_string())?;
            let xml = mjcf::robot(&d, options).map_err(|e| format!("{from}: {e}"))?;
            Ok(Generated { xml, from, joints: d.joints.len(), rig: false })
        }
        (None, Some(rig)) => {
            let (from, text, dir) = read(rig)?;
            let d: RigDescription = serde_json::from_str(&text).map_err(|e| format!("{from}: {e}"))?;
            let shipped = shipped_by("PdBaseline", None);
            let arm = |stem: &str| named(&dir, stem, &shipped).map(|(_, t)| t);
            let xml = mjcf::rig(&d, &from, &arm, options)?;
            Ok(Generated { xml, from, joints: 7, rig: true })
        }
        _ => Err("give --robot or --rig".to_string()),
    }
}

pub fn run(a: &MjcfArgs) -> Result<(), String> {
    let options = Options {
        timestep: a.timestep,
        contact: a.contact,
        frictionloss: a.frictionloss.clone().map(|n| n.0).unwrap_or_default(),
        description_dynamics: a.description_dynamics,
    };
    let scene = generate(a.robot.as_deref(), a.rig.as_deref(), &options)?;
    std::fs::write(&a.out, scene.xml).map_err(|e| format!("{}: {e}", a.out))
}
