//! The FMU library built for an old glibc: linked by zig (the pinned `ziglang` wheel in `.venv`)
//! through cargo-zigbuild against glibc 2.17 symbols (manylinux2014), so the FMUs load on Linux
//! installations back to that glibc instead of needing this machine's (2.34). The code is rustc's as in
//! the host build; only the link differs.

use crate::{cargo, python, root, run};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The glibc floor of the packed library.
pub const GLIBC: &str = "2.17";
const TARGET: &str = "x86_64-unknown-linux-gnu";
const ZIGBUILD_VERSION: &str = "0.25.0";

/// cargo-zigbuild, installed once into `target/tools/` (pinned, with its lockfile).
fn zigbuild(target_dir: &Path) -> Result<PathBuf, String> {
    let tools = target_dir.join("tools");
    let exe = tools.join("bin/cargo-zigbuild");
    let current =
        Command::new(&exe).arg("--version").output().ok().map(|o| String::from_utf8_lossy(&o.stdout).into_owned());
    if current.is_none_or(|v| v.trim() != format!("cargo-zigbuild {ZIGBUILD_VERSION}")) {
        run(cargo()
            .args(["install", "cargo-zigbuild", "--version", ZIGBUILD_VERSION, "--locked", "--root"])
            .arg(&tools))?;
    }
    Ok(exe)
}

/// Builds the release library for glibc [`GLIBC`]; returns its path.
pub fn library(target_dir: &Path) -> Result<PathBuf, String> {
    let python = python::ensure_venv()?;
    let exe = zigbuild(target_dir)?;
    run(Command::new(exe)
        .current_dir(root())
        .env("CARGO_ZIGBUILD_PYTHON_PATH", python)
        .args(["zigbuild", "--release", "--package", "skillfmu", "--lib", "--target"])
        .arg(format!("{TARGET}.{GLIBC}")))?;
    Ok(target_dir.join(TARGET).join("release/libskillfmu.so"))
}
