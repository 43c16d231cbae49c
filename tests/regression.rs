//! The controller regression suite (tests/regression/<ModelIdentifier>/<case>/) replayed through
//! the packaged FMUs, plus an independent check of the pinned PdBaseline expectations against the
//! PD law computed here.
//!
//! Needs `target/fmu/<Model>.fmu` (`cargo xtask fmus`).

mod common;
use common::*;
use importer::regression::{self, Case, ReplayError, Table};
use std::collections::HashMap;

fn cases() -> Vec<Case> {
    let root = workspace_root().join("tests").join("regression");
    let dirs = regression::discover(&root).unwrap();
    assert!(!dirs.is_empty(), "no regression cases under {}", root.display());
    dirs.iter().map(|d| Case::load(d).unwrap_or_else(|e| panic!("{e}"))).collect()
}

#[test]
fn every_case_replays_within_tolerance() {
    let mut fmus: HashMap<String, importer::Fmu> = HashMap::new();
    let mut failures = Vec::new();
    for case in cases() {
        let fmu = fmus.entry(case.model_identifier.clone()).or_insert_with(|| load(&case.model_identifier));
        match regression::replay(fmu, &case) {
            Ok(s) => eprintln!("PASS {} ({} rows)", case.id(), s.rows),
            Err(e) => failures.push(format!("FAIL {}: {e}", case.id())),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn pd_baseline_expectations_match_the_pd_law() {
    let fmu = pd();
    let mut checked = 0;
    for case in cases().into_iter().filter(|c| c.model_identifier == "PdBaseline") {
        let mut par: HashMap<String, f64> = fmu
            .md
            .with_causality(importer::Causality::Parameter)
            .filter(|v| v.ty != importer::VarType::String)
            .map(|v| (v.name.clone(), v.start_f64().unwrap()))
            .collect();
        // The law below is the PD part alone: these cases run without the nominal model.
        let robot = case.parameters.iter().find(|(n, _)| n == "robot").map(|(_, v)| v.to_string());
        if robot.as_deref() != Some("none") {
            continue;
        }
        for (n, v) in &case.parameters {
            if let Some(x) = v.number() {
                par.insert(n.clone(), x);
            }
        }
        let inp = &case.inputs;
        let exp = &case.expected;
        let h = regression::step_sizes(inp).unwrap();
        let mut saturated_rows = 0;
        for (k, row) in inp.rows.iter().enumerate() {
            // Parameter columns in inputs.csv change tunable parameters from their row on.
            for (c, name) in inp.columns.iter().enumerate().skip(1) {
                if par.contains_key(name) {
                    par.insert(name.clone(), row[c]);
                }
            }
            let x = |name: &str| row[inp.column(name).unwrap_or_else(|| panic!("{}: no column {name}", case.id()))];
            assert!((exp.rows[k][0] - (row[0] + h[k])).abs() < 1e-12, "{}: expected time of row {}", case.id(), k + 1);
            for j in 1..=N {
                let g = |b: &str| format!("{b}[{j}]");
                let (kp, kd, tmax) = (par[&g("kp")], par[&g("kd")], par[&g("tau_max")]);
                let raw = kp * (x(&g("q_ref")) - x(&g("q"))) + kd * (x(&g("qd_ref")) - x(&g("qd"))) + x(&g("tau_ff"));
                let want = raw.clamp(-tmax, tmax);
                if raw.abs() > tmax {
                    saturated_rows += 1;
                }
                let got = exp.rows[k][exp.column(&g("tau")).unwrap()];
                assert!(
                    (got - want).abs() <= 1e-12 + 1e-12 * want.abs(),
                    "{}: expected.csv row {} (time {}): tau[{j}] = {got}, the PD law gives {want}",
                    case.id(),
                    k + 1,
                    exp.rows[k][0]
                );
            }
        }
        if case.name.contains("no_saturation") {
            assert_eq!(saturated_rows, 0, "{}: saturates", case.id());
        } else if case.name.contains("saturation") {
            assert!(saturated_rows > 100, "{}: saturates in only {saturated_rows} joint-rows", case.id());
        }
        checked += 1;
    }
    assert!(checked >= 2, "expected at least two PdBaseline cases, found {checked}");
}

#[test]
fn the_first_divergence_is_reported() {
    let fmu = pd();
    let mut case = cases().into_iter().find(|c| c.model_identifier == "PdBaseline").unwrap();
    let col = case.expected.column("tau[3]").unwrap();
    case.expected.rows[7][col] += 1.0;
    case.expected.rows[9][1] += 1.0; // later: must not be the one reported
    match regression::replay(&fmu, &case) {
        Err(ReplayError::Diverged(d)) => {
            assert_eq!(d.variable, "tau[3]");
            assert_eq!(d.row, 8);
            assert_eq!(d.time, case.expected.rows[7][0]);
            assert_eq!(d.expected, case.expected.rows[7][col]);
            assert!((d.got - (d.expected - 1.0)).abs() < 1e-9);
            let text = d.to_string();
            assert!(text.contains("tau[3]") && text.contains("expected") && text.contains("got"), "{text}");
        }
        other => panic!("expected a divergence, got {other:?}"),
    }
}

#[test]
fn record_reproduces_the_pinned_expectations() {
    let fmu = pd();
    for case in cases().into_iter().filter(|c| c.model_identifier == "PdBaseline") {
        let rec: Table = regression::record(&fmu, &case.inputs, &case.parameters).unwrap();
        assert_eq!(rec.columns, case.expected.columns, "{}", case.id());
        assert_eq!(rec.rows.len(), case.expected.rows.len());
    }
}
