//! `cargo xtask regress` — the controller regression suite of `tests/regression/`.
//!
//! ```text
//! cargo xtask regress                       replay every case against target/fmu/<Model>.fmu
//! cargo xtask regress <Model>[/<case>] …    replay only these
//! cargo xtask regress --record <Model> <case> --inputs <in.csv> [--params <p.csv>]
//!                     [--abs 1e-12] [--rel 1e-12] [--force]
//!                                           run the packaged FMU and write the case directory
//! ```
//! The case format is described in `importer::regression` and tests/regression/README.md.

use importer::regression::{self, Case, ReplayError, Table, Tolerance};
use importer::Fmu;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

const USAGE: &str = "usage:
  cargo xtask regress [<Model>[/<case>] ...]
  cargo xtask regress --record <Model> <case> --inputs <in.csv> [--params <p.csv>] [--abs A] [--rel R] [--force]";

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask lives in the workspace").to_path_buf()
}

fn fmu_path(model: &str) -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root().join("target"));
    let target = if target.is_absolute() { target } else { root().join(target) };
    target.join("fmu").join(format!("{model}.fmu"))
}

fn load_fmu(model: &str) -> Result<Fmu, String> {
    let p = fmu_path(model);
    if !p.is_file() {
        return Err(format!("{} does not exist: run `cargo xtask fmus` first", p.display()));
    }
    Fmu::load(&p)
}

pub fn main(args: &[String]) -> Result<(), String> {
    let args: Vec<&str> = args.iter().map(String::as_str).skip_while(|a| *a == "regress").collect();
    if args.iter().any(|a| *a == "-h" || *a == "--help") {
        println!("{USAGE}");
        return Ok(());
    }
    if args.first() == Some(&"--record") {
        return record(&args[1..]);
    }
    if let Some(bad) = args.iter().find(|a| a.starts_with('-')) {
        return Err(format!("unknown option {bad}\n{USAGE}"));
    }
    replay_all(&args)
}

fn replay_all(filters: &[&str]) -> Result<(), String> {
    let dir = root().join("tests").join("regression");
    let cases = regression::discover(&dir)?;
    let selected: Vec<PathBuf> = cases
        .into_iter()
        .filter(|c| {
            let model =
                c.parent().and_then(Path::file_name).map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
            let id = format!("{model}/{}", c.file_name().unwrap().to_string_lossy());
            filters.is_empty() || filters.iter().any(|f| *f == model || *f == id)
        })
        .collect();
    if selected.is_empty() {
        return Err(format!("no regression cases found under {} matching {filters:?}", dir.display()));
    }
    let mut fmus: HashMap<String, Result<Fmu, String>> = HashMap::new();
    let (mut passed, mut failed) = (0, 0);
    for c in &selected {
        let case = match Case::load(c) {
            Ok(case) => case,
            Err(e) => {
                println!("FAIL {}: {e}", c.display());
                failed += 1;
                continue;
            }
        };
        let fmu = fmus.entry(case.model_identifier.clone()).or_insert_with(|| load_fmu(&case.model_identifier));
        let fmu = match fmu {
            Ok(f) => f,
            Err(e) => {
                println!("FAIL {}: {e}", case.id());
                failed += 1;
                continue;
            }
        };
        match regression::replay(fmu, &case) {
            Ok(s) => {
                let worst = s.max_abs_diff.iter().map(|(_, d)| *d).fold(0.0, f64::max);
                println!("PASS {} ({} rows, {} outputs, max |diff| {worst:e})", case.id(), s.rows, s.outputs);
                passed += 1;
            }
            Err(ReplayError::Diverged(d)) => {
                println!("FAIL {}: {d}", case.id());
                failed += 1;
            }
            Err(ReplayError::Failed(e)) => {
                println!("FAIL {}: {e}", case.id());
                failed += 1;
            }
        }
    }
    println!("regression: {passed} passed, {failed} failed");
    if failed > 0 {
        Err(format!("{failed} regression case(s) failed"))
    } else {
        Ok(())
    }
}

fn record(args: &[&str]) -> Result<(), String> {
    let mut pos = Vec::new();
    let (mut inputs, mut params, mut abs, mut rel, mut force) = (None, None, 1e-12, 1e-12, false);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut val = |name: &str| it.next().copied().ok_or_else(|| format!("{name} needs a value\n{USAGE}"));
        match *a {
            "--inputs" => inputs = Some(PathBuf::from(val("--inputs")?)),
            "--params" => params = Some(PathBuf::from(val("--params")?)),
            "--abs" => abs = val("--abs")?.parse::<f64>().map_err(|e| format!("--abs: {e}"))?,
            "--rel" => rel = val("--rel")?.parse::<f64>().map_err(|e| format!("--rel: {e}"))?,
            "--force" => force = true,
            s if s.starts_with('-') => return Err(format!("unknown option {s}\n{USAGE}")),
            s => pos.push(s),
        }
    }
    let [model, case] = pos[..] else {
        return Err(format!("--record needs <Model> <case>\n{USAGE}"));
    };
    if !(abs >= 0.0 && rel >= 0.0 && abs.is_finite() && rel.is_finite()) {
        return Err("--abs and --rel must be finite and >= 0".into());
    }
    if case.is_empty() || case.contains(['/', '\\']) || case.starts_with('.') {
        return Err(format!("bad case name {case:?}"));
    }
    let inputs_path = inputs.ok_or_else(|| format!("--record needs --inputs <in.csv>\n{USAGE}"))?;
    let table = Table::read(&inputs_path)?;
    let parameters = match &params {
        Some(p) => regression::read_parameters(p)?,
        None => Vec::new(),
    };
    let fmu = load_fmu(model)?;
    let dir = root().join("tests").join("regression").join(model).join(case);
    if dir.join("expected.csv").exists() && !force {
        return Err(format!("{} already holds a case; pass --force to overwrite it", dir.display()));
    }
    let expected = regression::record(&fmu, &table, &parameters)?;
    regression::write_case(&dir, &table, &parameters, &expected, Tolerance { abs, rel })?;
    // Replay what was written, so a recorded case is known to pass.
    let c = Case::load(&dir)?;
    regression::replay(&fmu, &c).map_err(|e| format!("the case just recorded does not replay: {e}"))?;
    println!(
        "recorded {model}/{case}: {} rows, {} outputs, tolerance abs {abs:e} rel {rel:e} -> {}",
        expected.rows.len(),
        expected.columns.len() - 1,
        dir.display()
    );
    Ok(())
}
