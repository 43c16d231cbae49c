//! The robot descriptions a controller FMU names by its `robot` parameter (`resources/robots/<robot>.json`,
//! format `skillfmu-robot/1`) and the rigs a bimanual one names by `rig` (same folder,
//! `skillfmu-rig/1`). One reader for every adapter, so that every FMU refuses the same names (a path,
//! a hidden file), tells an arm from a rig by the file's format tag, and lists only what the parameter
//! can load, in the same words.

use super::param_file;
use controllers::robot::rig::{Rig, RIG_SCHEMA};
use controllers::robot::Arm;
use std::path::Path;

/// The format tag of a description file (`"schema"`), `None` if the file has none or is not JSON.
fn schema(text: &str) -> Option<String> {
    #[derive(serde::Deserialize)]
    struct Tag {
        schema: Option<String>,
    }
    serde_json::from_str::<Tag>(text).ok()?.schema
}

/// The stems of the `*.json` files in `dir` that `keep(text)` accepts, sorted (for messages).
fn listed(dir: &Path, keep: impl Fn(&str) -> bool) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|d| {
            d.flatten()
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|x| x == "json"))
                .filter(|p| param_file::read("robot", "", p).is_ok_and(|t| keep(&t)))
                .filter_map(|p| p.file_stem()?.to_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

/// The robot descriptions in `dir` that are `N`-joint arms.
pub fn available<const N: usize>(dir: &Path) -> Vec<String> {
    listed(dir, |t| Arm::<N>::from_json(t, "").is_ok())
}

/// The rig descriptions in `dir` (by their format tag).
pub fn available_rigs(dir: &Path) -> Vec<String> {
    listed(dir, |t| schema(t).as_deref() == Some(RIG_SCHEMA))
}

/// `name` is a file stem of the folder, never a path: no '/', '\\', leading '.' (nor empty).
fn is_name(name: &str) -> bool {
    !(name.is_empty() || name.contains(['/', '\\']) || name.starts_with('.'))
}

/// The text of `dir/<name>.json` named by the parameter `param`, refused unless `name` is a name, the
/// file a regular one below the size cap, and its format tag `want`. `list` is what this FMU has.
fn text(dir: &Path, param: &str, name: &str, want: &str, list: &dyn Fn() -> String) -> Result<String, String> {
    if !is_name(name) {
        return Err(format!("{param} = \"{name}\" refused: not a {param} name; this FMU has: {}", list()));
    }
    let file = dir.join(format!("{name}.json"));
    let text = param_file::read(param, name, &file).map_err(|e| format!("{e}; this FMU has: {}", list()))?;
    match schema(&text) {
        Some(found) if found == want => Ok(text),
        found => Err(format!(
            "{param} = \"{name}\" refused: {} is a {} file, not a {want} one; this FMU has: {}",
            file.display(),
            found.as_deref().unwrap_or("(no \"schema\")"),
            list()
        )),
    }
}

fn choices(a: Vec<String>, none: &str, also: &str) -> String {
    let files = if a.is_empty() { none.to_string() } else { a.join(", ") };
    format!("{files}{also}")
}

/// Reads and validates `dir/<name>.json`, named by the parameter `robot`. `also` names choices
/// besides the files (e.g. `, or "none"`); every message names the parameter, its value and what this
/// FMU has.
pub fn read<const N: usize>(dir: &Path, name: &str, also: &str) -> Result<Arm<N>, String> {
    let list = || choices(available::<N>(dir), "no robot descriptions", also);
    let text = text(dir, "robot", name, controllers::robot::description::SCHEMA, &list)?;
    let file = dir.join(format!("{name}.json"));
    Arm::from_json(&text, &file.display().to_string())
        .map_err(|e| format!("robot = \"{name}\": {e}; this FMU has: {}", list()))
}

/// Reads and validates the rig `dir/<name>.json`, named by the parameter `rig`; its arms are files of
/// the same folder, read by the same rules.
pub fn read_rig(dir: &Path, name: &str) -> Result<Rig, String> {
    let list = || choices(available_rigs(dir), "no rig descriptions", "");
    let text = text(dir, "rig", name, RIG_SCHEMA, &list)?;
    let file = dir.join(format!("{name}.json"));
    let arm = |stem: &str| {
        if !is_name(stem) {
            return Err(format!("the arm \"{stem}\" is not a robot name (a file of {})", dir.display()));
        }
        param_file::read("robot", stem, &dir.join(format!("{stem}.json")))
    };
    Rig::from_json(&text, &file.display().to_string(), arm).map_err(|e| format!("rig = \"{name}\": {e}"))
}
