//! `skillfmu pack MujocoPlant …`: a MuJoCo plant FMU with the user's scene in `resources/`.
//!
//! - `--scene scene.xml [--assets DIR]`: any MJCF that follows the plant's naming conventions (README
//!   "MujocoPlant"); DIR's files (meshes, textures, included XML) go to `resources/` beside it, so the
//!   scene's relative paths resolve as they did on disk. The build is the one named
//!   (MujocoPlant, MujocoPlant6, MujocoPlantBimanual).
//! - `--robot ARM` / `--rig RIG`: the scene `skillfmu robot mjcf` generates (docs/methods.md §I.6); the
//!   build follows the joint count (6: MujocoPlant6) or is MujocoPlantBimanual for a rig.
//!
//! The scene is compiled at pack time by the MuJoCo library the base FMU carries, so a scene MuJoCo
//! refuses is refused here with MuJoCo's message instead of at the user's first fmi2Instantiate.

use crate::mjcf::Options;
use crate::pack::{base, read_entries, required, write_entries, PackArgs};
use model_description::docs::esc;
use std::path::{Path, PathBuf};

/// The plant build for the scene source.
fn build(id: &str, a: &PackArgs, generated: Option<&crate::robot_mjcf::Generated>) -> Result<String, String> {
    let Some(g) = generated else { return Ok(id.to_string()) };
    let wanted = match (g.rig, g.joints) {
        (true, _) => "MujocoPlantBimanual",
        (false, 6) => "MujocoPlant6",
        (false, 7) => "MujocoPlant",
        (false, n) => return Err(format!("pack {id}: {} has {n} joints; the plant builds take 6 or 7", g.from)),
    };
    let asked_rig = a.rig.is_some();
    if (id == "MujocoPlantBimanual") != asked_rig {
        return Err(format!("pack {id}: {} is for {}", if asked_rig { "--rig" } else { "--robot" }, wanted));
    }
    Ok(wanted.to_string())
}

/// Every file under `dir`, relative to it, sorted.
fn files_under(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).map_err(|e| format!("--assets {}: {e}", d.display()))?.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).expect("under dir").to_path_buf());
            }
        }
    }
    out.sort();
    Ok(out)
}

/// Compiles `resources/scene.xml` of the FMU being written with the base FMU's own libmujoco.
fn compile_check(entries: &[(String, Vec<u8>, u32)], replace: &[(String, Vec<u8>)], from: &str) -> Result<(), String> {
    let tmp = tempfile::tempdir().map_err(|e| e.to_string())?;
    let mut lib = None;
    let files = entries.iter().map(|(n, d, _)| (n, d)).filter(|(n, _)| !replace.iter().any(|(r, _)| r == *n));
    for (name, data) in files.chain(replace.iter().map(|(n, d)| (n, d))) {
        let keep = name.starts_with("resources/") || name.contains("/libmujoco.so");
        if !keep || name.contains("..") {
            continue;
        }
        let path = tmp.path().join(name);
        std::fs::create_dir_all(path.parent().expect("a file")).map_err(|e| e.to_string())?;
        std::fs::write(&path, data).map_err(|e| e.to_string())?;
        if name.contains("/libmujoco.so") {
            lib = Some(path);
        }
    }
    let lib = lib.ok_or("the base FMU carries no libmujoco.so (not a MujocoPlant FMU?)")?;
    let mujoco = std::sync::Arc::new(mujoco_rt::MuJoCo::open(&lib).map_err(|e| e.to_string())?);
    mujoco_rt::Model::load(mujoco, &tmp.path().join("resources/scene.xml")).map_err(|e| match e {
        mujoco_rt::MjError::Scene { message, .. } => format!("MuJoCo refuses the scene ({from}): {message}"),
        other => other.to_string(),
    })?;
    Ok(())
}

pub fn run(a: &PackArgs) -> Result<(), String> {
    let id = a.id.as_str();
    if a.model.is_some() || a.promp.is_some() || a.surface.is_some() || a.arm2_base.is_some() || a.model_out.is_some() {
        return Err(format!(
            "pack {id}: --model, --promp, --surface, --arm2-base and --model-out are for the skill FMUs"
        ));
    }
    let out = required(a, &a.out, "out")?;
    let generated = match (&a.scene, &a.robot, &a.rig) {
        (Some(_), None, None) => None,
        (None, robot, rig) if robot.is_some() != rig.is_some() => {
            if a.assets.is_some() {
                return Err(format!("pack {id}: --assets goes with --scene"));
            }
            Some(crate::robot_mjcf::generate(robot.as_deref(), rig.as_deref(), &Options::default())?)
        }
        _ => return Err(format!("pack {id}: give one of --scene, --robot, --rig")),
    };
    let build = build(id, a, generated.as_ref())?;
    let (scene, from) = match (&generated, &a.scene) {
        (Some(g), _) => (g.xml.clone().into_bytes(), format!("generated from {}", g.from)),
        (None, Some(path)) => (std::fs::read(path).map_err(|e| format!("--scene {path}: {e}"))?, path.clone()),
        (None, None) => unreachable!("checked above"),
    };
    let mut replace = vec![("resources/scene.xml".to_string(), scene)];
    if let Some(dir) = &a.assets {
        for rel in files_under(Path::new(dir))? {
            let name = format!("resources/{}", rel.to_string_lossy().replace('\\', "/"));
            if name == "resources/scene.xml" {
                return Err(format!("--assets {dir}: holds a scene.xml, which would replace the --scene file"));
            }
            let data = std::fs::read(Path::new(dir).join(&rel)).map_err(|e| format!("{}: {e}", rel.display()))?;
            replace.push((name, data));
        }
    }
    let base_path = base(&build, a.base.as_deref())?;
    let entries = read_entries(&base_path)?;
    let xml = entries
        .iter()
        .find(|(n, _, _)| n == "modelDescription.xml")
        .map(|(_, d, _)| String::from_utf8_lossy(d).into_owned())
        .ok_or_else(|| format!("{}: no modelDescription.xml", base_path.display()))?;
    let md = model_description::parse_str(&xml, &base_path.display().to_string())?;
    if md.model_identifier() != build {
        return Err(format!(
            "pack {id}: --base {} is a {} FMU, not {build}",
            base_path.display(),
            md.model_identifier()
        ));
    }
    compile_check(&entries, &replace, &from).map_err(|e| format!("pack {build}: {e}"))?;
    let html = format!("<p>Scene <code>resources/scene.xml</code>: {}.</p>\n", esc(&from));
    replace.push(("documentation/index.html".into(), model_description::docs::index_html(&md, &html).into_bytes()));
    write_entries(entries, out, replace)?;
    eprintln!("pack: wrote {out} ({build} with the scene {from})");
    Ok(())
}
