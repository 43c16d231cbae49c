//! `cargo xtask <command>`: the project's build, packaging, test and validation entry points.
//!
//! - `fmus`      build the FMU library in release mode and pack `target/fmu/<ModelIdentifier>.fmu`
//! - `venv`      create/refresh the project-local Python environment from requirements.txt
//! - `test`      everything: fmus, venv, Rust tests of the workspace, Python tests
//! - `validate`  the main job: fmus, ssp, venv, every co-simulation experiment in its quick form and the report;
//!   `validate --full` runs the full studies (the 80-run REPS campaign, every case)
//! - `ssp`       the scenarios of `scenarios/*.json` as SSP 1.0 packages `target/ssp/<scenario>.ssp`
//! - `regress`   replay (or `--record`) the controller regression cases (tests/regression/)

mod mujoco;
mod pack;
mod portable;
mod python;
mod regress;
mod ssp;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

/// The workspace root (xtask lives one level below it).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

/// Runs a command from the workspace root, failing with the command line on a non-zero exit.
pub fn run(cmd: &mut Command) -> Result<(), String> {
    let shown = format!("{cmd:?}");
    eprintln!("xtask: {shown}");
    let status = cmd.current_dir(root()).status().map_err(|e| format!("cannot start {shown}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{shown} failed ({status})"))
    }
}

fn cargo() -> Command {
    Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
}

fn usage() -> String {
    "usage: cargo xtask <fmus | venv | test | validate [--full] | ssp [SCENARIO …] | regress [--record …]>".into()
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("fmus") => pack::build_and_pack_all().map(|_| ()),
        Some("venv") => python::ensure_venv().map(|_| ()),
        Some("test") => test_all(),
        Some("validate") => validate(&args[1..]),
        Some("regress") => regress::main(&args[1..]),
        Some("ssp") => ssp::main(&args[1..]),
        _ => Err(usage()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The README's test command: format and lint checks, then every Rust and Python test, on a fresh machine.
fn test_all() -> Result<(), String> {
    lint_rust()?;
    pack::build_and_pack_all()?;
    build_cli()?;
    ssp::write_all()?; // tests/python/test_ssp.py and test_engines.py read target/ssp/
    let py = python::ensure_venv()?;
    lint_python(&py)?;
    run(cargo().args(["test", "--workspace", "--release", "--no-fail-fast"]))?;
    run(Command::new(py).args(["-m", "pytest", "-q", "tests/python"]))
}

/// rustfmt (settings in rustfmt.toml) and clippy with warnings as errors (allow-list in Cargo.toml's
/// `[workspace.lints]`).
fn lint_rust() -> Result<(), String> {
    run(cargo().args(["fmt", "--all", "--check"]))?;
    run(cargo().args(["clippy", "--workspace", "--all-targets", "--quiet", "--", "-D", "warnings"]))
}

/// ruff (settings in ruff.toml), the version pinned in requirements.txt.
fn lint_python(py: &Path) -> Result<(), String> {
    run(Command::new(py).args(["-m", "ruff", "check", "--quiet", "."]))?;
    run(Command::new(py).args(["-m", "ruff", "format", "--check", "--quiet", "."]))
}

/// The `skillfmu` CLI (the Python cross-checks evaluate the Rust robot model through it).
fn build_cli() -> Result<(), String> {
    run(cargo().args(["build", "--release", "--package", "skillfmu-cli"]))
}

/// The README's main job: build the FMUs, run every experiment (quick form unless `--full`), write the report.
fn validate(args: &[String]) -> Result<(), String> {
    let full = match args {
        [] => false,
        [flag] if flag == "--full" => true,
        _ => return Err(format!("validate: unexpected arguments {args:?}; {}", usage())),
    };
    pack::build_and_pack_all()?;
    build_cli()?;
    ssp::write_all()?; // the engines experiment runs the packages
    let py = python::ensure_venv()?;
    let mut cmd = Command::new(py);
    cmd.args(["-m", "skillfmu_validation.run_all"]);
    if full {
        cmd.arg("--full");
    }
    run(&mut cmd)?;
    eprintln!("xtask: report written to {}", root().join("target/report/index.html").display());
    Ok(())
}
