//! The nominal robot a controller FMU names by its `robot` parameter: `resources/robots/<robot>.json`.
//! One reader for every adapter, so that every FMU refuses the same names (a path, a hidden file) and
//! lists what it has in the same words.

use controllers::robot::Arm;
use std::path::Path;

/// The robot descriptions in `dir` that are `N`-joint arms (for messages).
pub fn available<const N: usize>(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|d| {
            d.flatten()
                .filter(|e| e.path().extension().is_some_and(|x| x == "json"))
                .filter(|e| std::fs::read_to_string(e.path()).is_ok_and(|t| Arm::<N>::from_json(&t, "").is_ok()))
                .filter_map(|e| e.path().file_stem()?.to_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

/// Reads and validates `dir/<name>.json`. `also` names choices besides the files (e.g. `, or "none"`);
/// every message names the parameter, its value and what this FMU has.
pub fn read<const N: usize>(dir: &Path, name: &str, also: &str) -> Result<Arm<N>, String> {
    let list = || {
        let a = available::<N>(dir);
        let files = if a.is_empty() { "no robot descriptions".to_string() } else { a.join(", ") };
        format!("{files}{also}")
    };
    if name.is_empty() || name.contains(['/', '\\']) || name.starts_with('.') {
        return Err(format!("robot = \"{name}\" refused: not a robot name; this FMU has: {}", list()));
    }
    let file = dir.join(format!("{name}.json"));
    let text = std::fs::read_to_string(&file)
        .map_err(|e| format!("robot = \"{name}\": cannot read {} ({e}); this FMU has: {}", file.display(), list()))?;
    Arm::from_json(&text, &file.display().to_string())
        .map_err(|e| format!("robot = \"{name}\": {e}; this FMU has: {}", list()))
}
