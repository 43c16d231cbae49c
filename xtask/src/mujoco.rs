//! What the MuJoCo plant FMUs carry beyond the common layout: the MuJoCo library of the pinned wheel
//! (`mujoco-core` in requirements.txt, installed in `.venv` by `cargo xtask venv`) with its licences,
//! and a default scene generated from a robot description by the `skillfmu` CLI.

use crate::{python, root, run};
use std::path::{Path, PathBuf};

/// Whether the model is a MuJoCo plant (its library opens libmujoco from its own binaries/).
pub fn is_plant(id: &str) -> bool {
    id.starts_with("MujocoPlant")
}

/// The `skillfmu robot mjcf` source of a plant build's default scene: the arm (or rig) its default
/// `q0` was written for, as a file of robots/ (a name would be looked up in a packed PdBaseline, which
/// a fresh build has not written yet).
fn default_source(id: &str) -> [&'static str; 2] {
    match id {
        "MujocoPlant6" => ["--robot", "robots/ur5e.json"],
        "MujocoPlantBimanual" => ["--rig", "robots/rig_lwr2.json"],
        _ => ["--robot", "robots/wam.json"],
    }
}

fn find(dir: &Path, prefix: &str) -> Option<PathBuf> {
    let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
        .ok()?
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.starts_with(prefix)))
        .collect();
    found.sort();
    found.pop()
}

/// `(source, path in the FMU)` of the MuJoCo library and its licence texts.
pub fn wheel_files() -> Result<Vec<(PathBuf, String)>, String> {
    python::ensure_venv()?;
    let lib = root().join(".venv/lib");
    let site = find(&lib, "python3").map(|p| p.join("site-packages")).ok_or("no .venv/lib/python3*")?;
    let so =
        find(&site.join("mujoco"), "libmujoco.so").ok_or_else(|| format!("no libmujoco.so* in {}", site.display()))?;
    let dist =
        find(&site, "mujoco_core-").ok_or_else(|| format!("no mujoco_core-*.dist-info in {}", site.display()))?;
    let name = so.file_name().unwrap().to_string_lossy().to_string();
    Ok(vec![
        (so, format!("binaries/linux64/{name}")),
        (dist.join("licenses/LICENSE"), "documentation/licenses/mujoco/LICENSE".into()),
        (dist.join("licenses/LICENSES_THIRD_PARTY.md"), "documentation/licenses/mujoco/LICENSES_THIRD_PARTY.md".into()),
    ])
}

/// The default scene of a plant (`resources/scene.xml`): its default arm's or rig's MJCF, generated
/// from robots/ by `skillfmu robot mjcf`.
pub fn default_scene(id: &str, target: &Path) -> Result<PathBuf, String> {
    let dir = target.join("scenes").join(id);
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let out = dir.join("scene.xml");
    run(std::process::Command::new(target.join("release/skillfmu"))
        .current_dir(root())
        .args(["robot", "mjcf"])
        .args(default_source(id))
        .arg("--out")
        .arg(&out))?;
    Ok(out)
}
