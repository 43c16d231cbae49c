//! The project-local Python environment (`.venv/`), created from the one pinned requirements file,
//! with the validation package (`validation/`) installed editable on top. A stamp holding the
//! requirements' and the package's pyproject contents makes re-runs instant and refreshes the venv
//! when either changes.

use crate::{root, run};
use std::path::PathBuf;
use std::process::Command;

pub fn ensure_venv() -> Result<PathBuf, String> {
    let root = root();
    let venv = root.join(".venv");
    let python = venv.join("bin/python");
    let requirements = root.join("requirements.txt");
    let package = root.join("validation");
    let pyproject = package.join("pyproject.toml");
    let read = |p: &PathBuf| std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()));
    let wanted = format!("{}\n--- validation/pyproject.toml ---\n{}", read(&requirements)?, read(&pyproject)?);
    let stamp = venv.join(".skillfmu-requirements");
    if python.exists() && std::fs::read_to_string(&stamp).ok().as_deref() == Some(wanted.as_str()) {
        return Ok(python);
    }
    if !python.exists() {
        let host = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
        run(Command::new(host).args(["-m", "venv"]).arg(&venv))?;
    }
    run(Command::new(&python)
        .args(["-m", "pip", "install", "--disable-pip-version-check", "-q", "-r"])
        .arg(&requirements))?;
    // setuptools and wheel are pinned in requirements.txt, so the editable build needs no isolated
    // build environment (no download) and the package adds no dependencies of its own.
    run(Command::new(&python)
        .args(["-m", "pip", "install", "--disable-pip-version-check", "-q", "--no-deps", "--no-build-isolation", "-e"])
        .arg(&package))?;
    std::fs::write(&stamp, wanted).map_err(|e| e.to_string())?;
    Ok(python)
}
