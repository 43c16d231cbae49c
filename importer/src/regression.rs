//! Controller regression cases: `tests/regression/<ModelIdentifier>/<case>/`.
//!
//! A case directory holds
//! * `inputs.csv` — header `time,<name>…`, one row per communication point `t_k`. A column may
//!   name an input or a tunable parameter of the FMU; it is set before the step of its row.
//! * `parameters.csv` (optional) — header `name,value`; set while the instance is *instantiated*
//!   (before `fmi2SetupExperiment`). A text value starting with `./` names a file of the case
//!   directory (e.g. a `sigma_profile` shipped with the case) and is set as its absolute path.
//! * `expected.csv` — header `time,<output name>…`, one row per input row: the outputs read
//!   after `fmi2DoStep(t_k, h_k)`, so its time column is `t_k + h_k` (`h_k = t_{k+1} - t_k`; the
//!   last row steps with the previous `h`).
//! * `tolerances.csv` — header `name,abs,rel`, one row per compared output; a value passes when
//!   `|got - expected| <= abs + rel * |expected|`.
//!
//! Replay: instantiate, set parameters, `fmi2SetupExperiment(startTime = t_0)`, enter/exit
//! initialization, then for each row: set the row's inputs, `fmi2DoStep(t_k, h_k)`, read the
//! outputs, compare. The first divergence (variable, time, expected, got) is reported.
//! Lines starting with `#` and blank lines are ignored in every CSV file.

use crate::ffi::{fmi2Status, fmi2Warning};
use crate::{status_name, Causality, Fmu, Instance, VarType, Variability};
use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};

/// A numeric CSV table with a header row.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// Parse CSV text (`what` names the source in error messages).
    pub fn parse(text: &str, what: &str) -> Result<Table, String> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let (_, header) = lines.next().ok_or_else(|| format!("{what}: empty file"))?;
        let columns: Vec<String> = header.split(',').map(|c| c.trim().to_string()).collect();
        if columns.iter().any(String::is_empty) {
            return Err(format!("{what}: empty column name in the header"));
        }
        let mut seen = std::collections::HashSet::new();
        if let Some(d) = columns.iter().find(|c| !seen.insert(c.as_str())) {
            return Err(format!("{what}: column {d:?} appears twice"));
        }
        let mut rows = Vec::new();
        for (lineno, line) in lines {
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            if cells.len() != columns.len() {
                return Err(format!("{what}:{lineno}: {} fields, the header has {}", cells.len(), columns.len()));
            }
            let mut row = Vec::with_capacity(cells.len());
            for (c, cell) in cells.iter().enumerate() {
                row.push(
                    cell.parse::<f64>()
                        .map_err(|_| format!("{what}:{lineno}: column {}: {cell:?} is not a number", columns[c]))?,
                );
            }
            rows.push(row);
        }
        Ok(Table { columns, rows })
    }

    pub fn read(path: &Path) -> Result<Table, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        Table::parse(&text, &path.display().to_string())
    }

    /// CSV text; numbers in Rust's shortest round-trip form, so parsing gives the same bits.
    pub fn to_csv(&self) -> String {
        let mut s = self.columns.join(",");
        s.push('\n');
        for r in &self.rows {
            s.push_str(&r.iter().map(|v| fmt_f64(*v)).collect::<Vec<_>>().join(","));
            s.push('\n');
        }
        s
    }

    pub fn write(&self, path: &Path) -> Result<(), String> {
        std::fs::write(path, self.to_csv()).map_err(|e| format!("cannot write {}: {e}", path.display()))
    }
}

/// Shortest representation that parses back to the same f64.
pub fn fmt_f64(v: f64) -> String {
    if v.is_finite() {
        format!("{v:?}")
    } else if v.is_nan() {
        "NaN".into()
    } else if v > 0.0 {
        "inf".into()
    } else {
        "-inf".into()
    }
}

/// Parameters: `name,value` rows.
/// A value of parameters.csv: a number for Real/Integer/Boolean parameters, text for String ones.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamValue {
    Number(f64),
    Text(String),
}

impl ParamValue {
    pub fn number(&self) -> Option<f64> {
        match self {
            ParamValue::Number(x) => Some(*x),
            ParamValue::Text(_) => None,
        }
    }
}

impl std::fmt::Display for ParamValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ParamValue::Number(x) => f.write_str(&fmt_f64(*x)),
            ParamValue::Text(t) => f.write_str(t),
        }
    }
}

pub type Parameters = Vec<(String, ParamValue)>;

pub fn read_parameters(path: &Path) -> Result<Parameters, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let what = path.display().to_string();
    parse_parameters(&text, &what)
}

pub fn parse_parameters(text: &str, what: &str) -> Result<Parameters, String> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let mut it = line.split(',').map(str::trim);
        let (name, value) = (it.next().unwrap_or(""), it.next().unwrap_or(""));
        if it.next().is_some() {
            return Err(format!("{what}:{}: expected `name,value`", i + 1));
        }
        if out.is_empty() && name == "name" && value == "value" {
            continue; // header
        }
        if value.is_empty() {
            return Err(format!("{what}:{}: {name} has no value", i + 1));
        }
        let v = value.parse::<f64>().map_or_else(|_| ParamValue::Text(value.to_string()), ParamValue::Number);
        out.push((name.to_string(), v));
    }
    Ok(out)
}

pub fn parameters_csv(params: &[(String, ParamValue)]) -> String {
    let mut s = String::from("name,value\n");
    for (n, v) in params {
        s.push_str(&format!("{n},{v}\n"));
    }
    s
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    pub abs: f64,
    pub rel: f64,
}

impl Tolerance {
    pub fn accepts(&self, expected: f64, got: f64) -> bool {
        if expected.is_nan() || got.is_nan() {
            return expected.is_nan() && got.is_nan();
        }
        if expected == got {
            return true; // also equal infinities
        }
        (got - expected).abs() <= self.abs + self.rel * expected.abs()
    }
}

pub fn read_tolerances(path: &Path) -> Result<HashMap<String, Tolerance>, String> {
    let t = Table::read_named(path)?;
    Ok(t)
}

impl Table {
    // tolerances.csv has a text column: parsed separately.
    fn read_named(path: &Path) -> Result<HashMap<String, Tolerance>, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        parse_tolerances(&text, &path.display().to_string())
    }
}

pub fn parse_tolerances(text: &str, what: &str) -> Result<HashMap<String, Tolerance>, String> {
    let mut out = HashMap::new();
    let mut header_seen = false;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if !header_seen {
            header_seen = true;
            if cells != ["name", "abs", "rel"] {
                return Err(format!("{what}:{}: the header must be `name,abs,rel`", i + 1));
            }
            continue;
        }
        if cells.len() != 3 {
            return Err(format!("{what}:{}: expected `name,abs,rel`", i + 1));
        }
        let num = |s: &str| s.parse::<f64>().ok().filter(|v| *v >= 0.0 && v.is_finite());
        let (Some(abs), Some(rel)) = (num(cells[1]), num(cells[2])) else {
            return Err(format!("{what}:{}: abs and rel must be finite numbers >= 0", i + 1));
        };
        if out.insert(cells[0].to_string(), Tolerance { abs, rel }).is_some() {
            return Err(format!("{what}:{}: {} listed twice", i + 1, cells[0]));
        }
    }
    Ok(out)
}

pub fn tolerances_csv(names: &[String], tol: Tolerance) -> String {
    let mut s = String::from("name,abs,rel\n");
    for n in names {
        s.push_str(&format!("{n},{},{}\n", fmt_f64(tol.abs), fmt_f64(tol.rel)));
    }
    s
}

/// One regression case, loaded from its directory.
#[derive(Clone, Debug)]
pub struct Case {
    pub model_identifier: String,
    pub name: String,
    pub dir: PathBuf,
    pub inputs: Table,
    pub parameters: Parameters,
    pub expected: Table,
    pub tolerances: HashMap<String, Tolerance>,
}

impl Case {
    /// Load `<root>/<ModelIdentifier>/<case>/`; the model identifier and case name are the
    /// directory names.
    pub fn load(dir: &Path) -> Result<Case, String> {
        let name = dir.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let model_identifier =
            dir.parent().and_then(Path::file_name).map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let inputs = Table::read(&dir.join("inputs.csv"))?;
        let pfile = dir.join("parameters.csv");
        let mut parameters = if pfile.exists() { read_parameters(&pfile)? } else { Vec::new() };
        for (_, v) in &mut parameters {
            if let ParamValue::Text(t) = v {
                if let Some(file) = t.strip_prefix("./") {
                    let abs = std::path::absolute(dir.join(file)).map_err(|e| format!("{}: {e}", pfile.display()))?;
                    *t = abs.to_string_lossy().into_owned();
                }
            }
        }
        let expected = Table::read(&dir.join("expected.csv"))?;
        let tolerances = read_tolerances(&dir.join("tolerances.csv"))?;
        let case = Case { model_identifier, name, dir: dir.to_path_buf(), inputs, parameters, expected, tolerances };
        case.check()?;
        Ok(case)
    }

    fn check(&self) -> Result<(), String> {
        let d = self.dir.display();
        if self.inputs.columns.first().map(String::as_str) != Some("time") {
            return Err(format!("{d}/inputs.csv: the first column must be `time`"));
        }
        if self.expected.columns.first().map(String::as_str) != Some("time") {
            return Err(format!("{d}/expected.csv: the first column must be `time`"));
        }
        if self.inputs.rows.is_empty() {
            return Err(format!("{d}/inputs.csv: no rows"));
        }
        if self.inputs.rows.len() != self.expected.rows.len() {
            return Err(format!(
                "{d}: inputs.csv has {} rows, expected.csv {}: one expected row per input row",
                self.inputs.rows.len(),
                self.expected.rows.len()
            ));
        }
        for c in &self.expected.columns[1..] {
            if !self.tolerances.contains_key(c) {
                return Err(format!("{d}/tolerances.csv: no tolerance for output {c}"));
            }
        }
        step_sizes(&self.inputs).map_err(|e| format!("{d}/inputs.csv: {e}"))?;
        Ok(())
    }

    pub fn id(&self) -> String {
        format!("{}/{}", self.model_identifier, self.name)
    }
}

/// Every case directory under `root` (`root/<ModelIdentifier>/<case>/` holding an inputs.csv),
/// sorted.
pub fn discover(root: &Path) -> Result<Vec<PathBuf>, String> {
    let mut out = Vec::new();
    let rd = |p: &Path| std::fs::read_dir(p).map_err(|e| format!("cannot list {}: {e}", p.display()));
    for m in rd(root)? {
        let m = m.map_err(|e| e.to_string())?.path();
        if !m.is_dir() {
            continue;
        }
        for c in rd(&m)? {
            let c = c.map_err(|e| e.to_string())?.path();
            if c.is_dir() && c.join("inputs.csv").is_file() {
                out.push(c);
            }
        }
    }
    out.sort();
    Ok(out)
}

/// `h_k = t_{k+1} - t_k`, the last one repeating the previous (a single row steps with 1e-3).
pub fn step_sizes(inputs: &Table) -> Result<Vec<f64>, String> {
    let t: Vec<f64> = inputs.rows.iter().map(|r| r[0]).collect();
    let mut h = Vec::with_capacity(t.len());
    for k in 0..t.len() {
        if !t[k].is_finite() {
            return Err(format!("row {}: time {} is not finite", k + 1, t[k]));
        }
        if k + 1 < t.len() {
            let d = t[k + 1] - t[k];
            if d.is_nan() || d <= 0.0 {
                return Err(format!("time must increase strictly: {} then {}", t[k], t[k + 1]));
            }
            h.push(d);
        } else {
            h.push(h.last().copied().unwrap_or(1e-3));
        }
    }
    Ok(h)
}

/// The first value that is out of tolerance.
#[derive(Clone, Debug, PartialEq)]
pub struct Divergence {
    pub variable: String,
    /// The time of the expected row (`t_k + h_k`).
    pub time: f64,
    /// 1-based data row of expected.csv.
    pub row: usize,
    pub expected: f64,
    pub got: f64,
    pub tolerance: Tolerance,
}

impl fmt::Display for Divergence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "first divergence: {} at time {} (expected.csv row {}): expected {}, got {} (|diff| {:e} > abs {:e} + rel {:e} * |expected|)",
            self.variable,
            fmt_f64(self.time),
            self.row,
            fmt_f64(self.expected),
            fmt_f64(self.got),
            (self.got - self.expected).abs(),
            self.tolerance.abs,
            self.tolerance.rel
        )
    }
}

#[derive(Clone, Debug)]
pub enum ReplayError {
    /// An output left its tolerance.
    Diverged(Divergence),
    /// The case could not be run (bad case, FMU call failed, …).
    Failed(String),
}

impl fmt::Display for ReplayError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReplayError::Diverged(d) => d.fmt(f),
            ReplayError::Failed(s) => f.write_str(s),
        }
    }
}

impl From<String> for ReplayError {
    fn from(s: String) -> Self {
        ReplayError::Failed(s)
    }
}

/// What a successful replay did.
#[derive(Clone, Debug)]
pub struct ReplaySummary {
    pub rows: usize,
    pub outputs: usize,
    /// Largest |got - expected| per output.
    pub max_abs_diff: Vec<(String, f64)>,
}

fn check_status(what: &str, s: fmi2Status, inst: &Instance) -> Result<(), String> {
    if s > fmi2Warning {
        Err(format!("{what} returned {}; FMU log:\n{}", status_name(s), inst.log().dump()))
    } else {
        Ok(())
    }
}

/// Run `inputs` through a fresh instance of `fmu` and call `on_row(k, t_k + h_k, outputs)` after
/// each step with the values of `outputs` (names).
pub fn drive(
    fmu: &Fmu,
    inputs: &Table,
    parameters: &[(String, ParamValue)],
    outputs: &[String],
    mut on_row: impl FnMut(usize, f64, &[f64]) -> Result<(), ReplayError>,
) -> Result<(), ReplayError> {
    let md = &fmu.md;
    if inputs.columns.first().map(String::as_str) != Some("time") {
        return Err(ReplayError::Failed("inputs: the first column must be `time`".into()));
    }
    let h = step_sizes(inputs)?;
    let settable = |name: &str, allow_params: bool| -> Result<(), String> {
        let v = md.variable(name).ok_or_else(|| format!("{name}: no such variable in {}", md.model_name()))?;
        let ok = v.causality == Causality::Input
            || (v.causality == Causality::Parameter && (allow_params || v.variability == Variability::Tunable));
        if !ok {
            return Err(format!(
                "{name}: causality {:?} variability {:?} cannot be set here",
                v.causality, v.variability
            ));
        }
        if v.ty == VarType::String && !allow_params {
            return Err(format!("{name}: String variables can only be set in parameters.csv, not as input columns"));
        }
        Ok(())
    };
    for (n, _) in parameters {
        settable(n, true)?;
    }
    for n in &inputs.columns[1..] {
        settable(n, false).map_err(|e| format!("inputs column {e}"))?;
    }
    for n in outputs {
        let v = md.variable(n).ok_or_else(|| format!("output {n}: no such variable in {}", md.model_name()))?;
        if v.ty == VarType::String {
            return Err(ReplayError::Failed(format!("output {n}: String variables are not supported")));
        }
    }
    let inst = fmu.instantiate("regression").map_err(|e| e.to_string())?;
    for (n, v) in parameters {
        let var = md.variable(n).expect("checked above");
        let status = match (v, var.ty == VarType::String) {
            (ParamValue::Text(t), true) => inst.set_string(&[var.value_reference], &[t.as_str()]),
            (ParamValue::Number(x), false) => inst.set_by_name(n, *x)?,
            _ => {
                return Err(ReplayError::Failed(format!(
                    "parameter {n} = {v}: a {:?} variable needs {}",
                    var.ty,
                    if var.ty == VarType::String { "text" } else { "a number" }
                )))
            }
        };
        check_status(&format!("setting parameter {n} = {v}"), status, &inst)?;
    }
    let t0 = inputs.rows[0][0];
    check_status("fmi2SetupExperiment", inst.setup_experiment(None, t0, None), &inst)?;
    check_status("fmi2EnterInitializationMode", inst.enter_initialization_mode(), &inst)?;
    check_status("fmi2ExitInitializationMode", inst.exit_initialization_mode(), &inst)?;
    // Typed value-reference lists (fast path for Real).
    let out_vars: Vec<_> = outputs.iter().map(|n| md.variable(n).unwrap().clone()).collect();
    let mut values = vec![0.0; outputs.len()];
    for (k, row) in inputs.rows.iter().enumerate() {
        let t = row[0];
        for (c, name) in inputs.columns.iter().enumerate().skip(1) {
            let s = inst.set_by_name(name, row[c])?;
            check_status(
                &format!("row {} (time {}): setting {name} = {}", k + 1, fmt_f64(t), fmt_f64(row[c])),
                s,
                &inst,
            )?;
        }
        check_status(
            &format!("row {}: fmi2DoStep({}, {})", k + 1, fmt_f64(t), fmt_f64(h[k])),
            inst.do_step(t, h[k]),
            &inst,
        )?;
        for (i, v) in out_vars.iter().enumerate() {
            let (s, x) = inst.get_by_name(&v.name)?;
            check_status(&format!("row {}: reading {}", k + 1, v.name), s, &inst)?;
            values[i] = x;
        }
        on_row(k, t + h[k], &values)?;
    }
    let _ = inst.terminate();
    Ok(())
}

/// Replay a case; the first divergence is an error.
pub fn replay(fmu: &Fmu, case: &Case) -> Result<ReplaySummary, ReplayError> {
    if case.model_identifier != fmu.md.model_identifier() {
        return Err(ReplayError::Failed(format!(
            "case {} is for model {}, the FMU is {}",
            case.id(),
            case.model_identifier,
            fmu.md.model_identifier()
        )));
    }
    let outputs: Vec<String> = case.expected.columns[1..].to_vec();
    let tols: Vec<Tolerance> = outputs.iter().map(|n| case.tolerances[n]).collect();
    let mut max_abs = vec![0.0f64; outputs.len()];
    drive(fmu, &case.inputs, &case.parameters, &outputs, |k, t_out, got| {
        let exp_row = &case.expected.rows[k];
        let t_exp = exp_row[0];
        if (t_exp - t_out).abs() > 1e-9 * t_out.abs().max(1.0) {
            return Err(ReplayError::Failed(format!(
                "{}: expected.csv row {} has time {}, but the outputs read after the step of inputs row {} are at time {} (t_k + h_k)",
                case.id(),
                k + 1,
                fmt_f64(t_exp),
                k + 1,
                fmt_f64(t_out)
            )));
        }
        for (i, g) in got.iter().enumerate() {
            let e = exp_row[i + 1];
            if !tols[i].accepts(e, *g) {
                return Err(ReplayError::Diverged(Divergence {
                    variable: outputs[i].clone(),
                    time: t_exp,
                    row: k + 1,
                    expected: e,
                    got: *g,
                    tolerance: tols[i],
                }));
            }
            if (g - e).is_finite() {
                max_abs[i] = max_abs[i].max((g - e).abs());
            }
        }
        Ok(())
    })?;
    Ok(ReplaySummary {
        rows: case.inputs.rows.len(),
        outputs: outputs.len(),
        max_abs_diff: outputs.into_iter().zip(max_abs).collect(),
    })
}

/// Run `inputs` and return the expected table: `time` (= `t_k + h_k`) and every output of the FMU,
/// in modelDescription order.
pub fn record(fmu: &Fmu, inputs: &Table, parameters: &[(String, ParamValue)]) -> Result<Table, String> {
    let outputs: Vec<String> =
        fmu.md.with_causality(Causality::Output).filter(|v| v.ty != VarType::String).map(|v| v.name.clone()).collect();
    if outputs.is_empty() {
        return Err(format!("{} has no numeric outputs", fmu.md.model_name()));
    }
    let mut columns = vec!["time".to_string()];
    columns.extend(outputs.iter().cloned());
    let mut rows = Vec::with_capacity(inputs.rows.len());
    drive(fmu, inputs, parameters, &outputs, |_, t, vals| {
        let mut r = Vec::with_capacity(vals.len() + 1);
        r.push(t);
        r.extend_from_slice(vals);
        rows.push(r);
        Ok(())
    })
    .map_err(|e| e.to_string())?;
    Ok(Table { columns, rows })
}

/// Write a case directory: inputs.csv (normalised copy), parameters.csv (if any), expected.csv,
/// tolerances.csv (`tol` for every output).
pub fn write_case(
    dir: &Path,
    inputs: &Table,
    parameters: &[(String, ParamValue)],
    expected: &Table,
    tol: Tolerance,
) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    inputs.write(&dir.join("inputs.csv"))?;
    let p = dir.join("parameters.csv");
    if parameters.is_empty() {
        if p.exists() {
            std::fs::remove_file(&p).map_err(|e| format!("cannot remove {}: {e}", p.display()))?;
        }
    } else {
        std::fs::write(&p, parameters_csv(parameters)).map_err(|e| format!("cannot write {}: {e}", p.display()))?;
    }
    expected.write(&dir.join("expected.csv"))?;
    let t = dir.join("tolerances.csv");
    std::fs::write(&t, tolerances_csv(&expected.columns[1..], tol))
        .map_err(|e| format!("cannot write {}: {e}", t.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trip_is_bit_exact() {
        let t = Table {
            columns: vec!["time".into(), "x".into()],
            rows: vec![vec![0.0, 0.1 + 0.2], vec![0.1, -1e-300], vec![0.2, 12345.678901234567]],
        };
        let back = Table::parse(&t.to_csv(), "t").unwrap();
        for (a, b) in t.rows.iter().flatten().zip(back.rows.iter().flatten()) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
    }

    #[test]
    fn csv_errors_name_file_line_and_column() {
        let e = Table::parse("time,x\n0,1\n0.1,abc\n", "f.csv").unwrap_err();
        assert!(e.contains("f.csv:3") && e.contains("column x"), "{e}");
        let e = Table::parse("time,x\n0,1,2\n", "f.csv").unwrap_err();
        assert!(e.contains("f.csv:2"), "{e}");
        let e = Table::parse("time,x,x\n", "f.csv").unwrap_err();
        assert!(e.contains("twice"), "{e}");
        let t = Table::parse("# comment\ntime,x\n\n0,1\n", "f").unwrap();
        assert_eq!(t.rows, vec![vec![0.0, 1.0]]);
    }

    #[test]
    fn parameters_and_tolerances() {
        let p = parse_parameters("name,value\nkp[1],100\n# c\nkd[1], 2.5\n", "p").unwrap();
        assert_eq!(
            p,
            vec![("kp[1]".to_string(), ParamValue::Number(100.0)), ("kd[1]".to_string(), ParamValue::Number(2.5))]
        );
        assert_eq!(parse_parameters("robot,none\n", "p").unwrap()[0].1, ParamValue::Text("none".into()));
        assert!(parse_parameters("kp[1],\n", "p").is_err());
        let t = parse_tolerances("name,abs,rel\ntau[1],1e-12,1e-9\n", "t").unwrap();
        assert_eq!(t["tau[1]"], Tolerance { abs: 1e-12, rel: 1e-9 });
        assert!(parse_tolerances("name,abs\n", "t").is_err());
        assert!(parse_tolerances("name,abs,rel\nx,-1,0\n", "t").is_err());
        let back = parse_tolerances(&tolerances_csv(&["a".into()], Tolerance { abs: 1e-12, rel: 0.0 }), "t").unwrap();
        assert_eq!(back["a"], Tolerance { abs: 1e-12, rel: 0.0 });
    }

    #[test]
    fn tolerance_rule() {
        let t = Tolerance { abs: 1e-3, rel: 1e-2 };
        assert!(t.accepts(100.0, 101.0));
        assert!(!t.accepts(100.0, 101.1));
        assert!(t.accepts(0.0, 1e-3));
        assert!(!t.accepts(0.0, 1.1e-3));
        assert!(!t.accepts(1.0, f64::NAN));
        assert!(t.accepts(f64::INFINITY, f64::INFINITY));
        let exact = Tolerance { abs: 0.0, rel: 0.0 };
        assert!(exact.accepts(0.3, 0.1 + 0.2 - 5.551115123125783e-17));
        assert!(!exact.accepts(0.3, 0.1 + 0.2));
    }

    #[test]
    fn step_sizes_repeat_the_last() {
        let t = Table::parse("time\n0\n0.1\n0.3\n", "t").unwrap();
        let h = step_sizes(&t).unwrap();
        assert_eq!(h.len(), 3);
        assert!((h[0] - 0.1).abs() < 1e-15 && (h[1] - 0.2).abs() < 1e-15 && h[2] == h[1]);
        assert!(step_sizes(&Table::parse("time\n0\n0\n", "t").unwrap()).is_err());
    }
}
