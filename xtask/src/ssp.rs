//! `cargo xtask ssp [SCENARIO …]`: every scenario of `scenarios/*.json` (or the named ones) as an SSP 1.0
//! package `target/ssp/<scenario>.ssp`: `SystemStructure.ssd` (a flat system: components, their
//! connectors, the connections, a DefaultExperiment with libcosim's step-size annotation), the FMUs under
//! `resources/<component>.fmu` and one parameter set per component, `resources/<component>.ssv`, bound
//! to it with a ParameterBinding. No unit conversions and no connection transformations (libcosim has
//! no unit conversion; fmpy 0.3 applies none).
//!
//! A scenario file (one system, data only):
//! ```json
//! { "description": "…", "step_size": 0.001, "stop_time": 20.0,
//!   "components": [
//!     { "name": "ftc", "fmu": "AdmittanceFtc", "parameters": { "k_inf": 0.05, "robot": "wam" } },
//!     { "name": "dmp", "fmu": "CartesianDmp",
//!       "build": [["learn", "dmp", "--demo", "examples/demos/circle.csv", "--out", "{dir}/skill.json"],
//!                 ["pack", "CartesianDmp", "--model", "{dir}/skill.json", "--out", "{fmu}"]] } ],
//!   "connections": [
//!     { "from": "dmp", "to": "ftc", "by_name": true, "input_suffix": "_ref" },
//!     { "from": "plant.q[1]", "to": "pd.q[1]" } ],
//!   "variants": { "free": { "plant": { "push_schedule.duration": 0.0 } } } }
//! ```
//! `fmu` is a model identifier: `target/fmu/<fmu>.fmu` (`cargo xtask fmus` builds it first), or, with
//! `build`, the packed variant the `skillfmu` commands write to `{fmu}` (`{dir}`: the scenario's build
//! folder under `target/ssp/`). `parameters`: values by variable name, an array for `name[1..n]`
//! (its length must be the variable's); parameters and inputs (an input's value is its initial value,
//! held while unconnected); the type comes from the modelDescription. A `by_name` connection joins
//! every output `x` (`x[i]`) of `from` to the input `x<suffix>` (`x<suffix>[i]`) of `to` of the same
//! type; explicit ones name `component.variable` at both ends. Every connection is written out
//! explicitly; an input fed twice, an unknown name or a wrong causality is an error naming it. A variant
//! is the same system with some parameter values replaced or added: `<scenario>_<variant>.ssp`.
//!
//! Data a scenario computes (a scene, a learned plan, a start configuration): `prepare` steps run
//! before the components' `build`, in order, each a `skillfmu` command line or `["python", …]` (the
//! project's `.venv` interpreter, for what only the validation package computes, e.g. a refinement
//! pass); a component's `parameter_file` (a JSON object of values by name, like `parameters`,
//! typically written by a prepare step) adds values, and a name given in both is an error.

mod xml;

use crate::{pack, root, run};
use model_description::{Causality, ModelDescription, VarType};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    description: String,
    step_size: f64,
    stop_time: f64,
    /// Steps before the components' build (module documentation).
    #[serde(default)]
    prepare: Vec<Vec<String>>,
    components: Vec<ComponentSpec>,
    connections: Vec<ConnectionSpec>,
    /// Further packages of the same system: variant name -> component -> parameter values that replace
    /// or add to the component's (`<scenario>_<variant>.ssp`).
    #[serde(default)]
    variants: BTreeMap<String, BTreeMap<String, BTreeMap<String, serde_json::Value>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ComponentSpec {
    name: String,
    fmu: String,
    #[serde(default)]
    build: Vec<Vec<String>>,
    #[serde(default)]
    parameters: BTreeMap<String, serde_json::Value>,
    /// More values by name from a JSON file (`{dir}` substituted), e.g. written by a prepare step.
    #[serde(default)]
    parameter_file: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ConnectionSpec {
    from: String,
    to: String,
    #[serde(default)]
    by_name: bool,
    #[serde(default)]
    input_suffix: String,
}

/// A parameter or initial value as the .ssv writes it.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i64),
    Boolean(bool),
    String(String),
}

/// One component of the flat system: its FMU, the connectors the connections use and its parameter set.
pub struct Component {
    pub name: String,
    pub fmu: PathBuf,
    /// `(variable, kind "input" | "output", type)`, in modelDescription order.
    pub connectors: Vec<(String, &'static str, VarType)>,
    pub parameters: Vec<(String, Value)>,
}

/// `(start element, start connector, end element, end connector)`.
pub type Connection = (String, String, String, String);

pub struct System {
    pub name: String,
    pub description: String,
    pub step_size: f64,
    pub stop_time: f64,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
}

/// The scenario names of `scenarios/*.json`, sorted.
fn scenario_names() -> Result<Vec<String>, String> {
    let dir = root().join("scenarios");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .flatten()
        .filter_map(|e| e.file_name().to_str().and_then(|n| n.strip_suffix(".json")).map(String::from))
        .collect();
    names.sort();
    Ok(names)
}

/// Every scenario's packages (`cargo xtask validate` and `test`, after their build).
pub fn write_all() -> Result<(), String> {
    write(&scenario_names()?)
}

pub fn main(args: &[String]) -> Result<(), String> {
    let mut names = scenario_names()?;
    if let Some(unknown) = args.iter().find(|a| !names.contains(a)) {
        return Err(format!("ssp: no scenario {unknown:?} in scenarios/ (there are {names:?})"));
    }
    if !args.is_empty() {
        names.retain(|n| args.contains(n));
    }
    pack::build_and_pack_all()?;
    write(&names)
}

/// Writes the packages of the named scenarios (all: `write_all`), the FMUs and the CLI already built.
fn write(names: &[String]) -> Result<(), String> {
    let dir = root().join("scenarios");
    let target = root().join("target");
    let out_dir = target.join("ssp");
    for name in names {
        for system in load(&dir.join(format!("{name}.json")), name, &target)? {
            let out = out_dir.join(format!("{}.ssp", system.name));
            write_ssp(&system, &out)?;
            eprintln!("xtask: wrote {}", out.display());
        }
    }
    Ok(())
}

/// Reads a scenario file, runs its build commands and resolves every name against the FMUs'
/// modelDescriptions: the system and one per variant.
fn load(path: &Path, name: &str, target: &Path) -> Result<Vec<System>, String> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{file}: {e}"))?;
    let spec: ScenarioFile = serde_json::from_str(&text).map_err(|e| format!("{file}: {e}"))?;
    let build_dir = target.join("ssp").join(name);
    std::fs::create_dir_all(&build_dir).map_err(|e| format!("{}: {e}", build_dir.display()))?;
    for step in &spec.prepare {
        run_step(step, &build_dir, None, target).map_err(|e| format!("{file}: prepare: {e}"))?;
    }
    let mut components = Vec::new();
    let mut given = Vec::new(); // each component's values (parameters and parameter_file)
    let mut mds = BTreeMap::new();
    for c in &spec.components {
        let ctx = format!("{file}: component {:?}", c.name);
        if c.name.is_empty() || c.name.contains('.') || mds.contains_key(&c.name) {
            return Err(format!("{ctx}: a component name must be non-empty, unique and without '.'"));
        }
        let fmu = if c.build.is_empty() {
            target.join("fmu").join(format!("{}.fmu", c.fmu))
        } else {
            let fmu = build_dir.join(format!("{}.fmu", c.name));
            for step in &c.build {
                run_step(step, &build_dir, Some(&fmu), target).map_err(|e| format!("{ctx}: build: {e}"))?;
            }
            fmu
        };
        let md = read_model_description(&fmu).map_err(|e| format!("{ctx}: {e}"))?;
        if md.model_identifier() != c.fmu {
            return Err(format!("{ctx}: {} is model {:?}, not {:?}", fmu.display(), md.model_identifier(), c.fmu));
        }
        let values = values_of(c, &build_dir).map_err(|e| format!("{ctx}: {e}"))?;
        let parameters = parameters(&md, &values).map_err(|e| format!("{ctx}: {e}"))?;
        given.push(values);
        components.push(Component { name: c.name.clone(), fmu, connectors: Vec::new(), parameters });
        mds.insert(c.name.clone(), md);
    }
    let connections = connections(&spec.connections, &mds).map_err(|e| format!("{file}: {e}"))?;
    for c in &mut components {
        let md = &mds[&c.name];
        c.connectors = md
            .variables
            .iter()
            .filter_map(|v| {
                let used_as = |out: bool| {
                    connections.iter().any(|(se, sc, ee, ec)| {
                        if out {
                            *se == c.name && *sc == v.name
                        } else {
                            *ee == c.name && *ec == v.name
                        }
                    })
                };
                match v.causality {
                    Causality::Output if used_as(true) => Some((v.name.clone(), "output", v.ty)),
                    Causality::Input if used_as(false) => Some((v.name.clone(), "input", v.ty)),
                    _ => None,
                }
            })
            .collect();
    }
    if !(spec.step_size > 0.0 && spec.stop_time > spec.step_size) {
        return Err(format!("{file}: need 0 < step_size < stop_time, got {} and {}", spec.step_size, spec.stop_time));
    }
    let mut systems = vec![System {
        name: name.to_string(),
        description: spec.description.clone(),
        step_size: spec.step_size,
        stop_time: spec.stop_time,
        components,
        connections,
    }];
    for (variant, changes) in &spec.variants {
        let ctx = format!("{file}: variant {variant:?}");
        let base = &systems[0];
        let mut components = Vec::new();
        for (c, given) in base.components.iter().zip(&given) {
            let mut values = given.clone();
            values.extend(changes.get(&c.name).cloned().unwrap_or_default());
            let parameters = parameters(&mds[&c.name], &values).map_err(|e| format!("{ctx}: {:?}: {e}", c.name))?;
            components.push(Component {
                parameters,
                fmu: c.fmu.clone(),
                name: c.name.clone(),
                connectors: c.connectors.clone(),
            });
        }
        if let Some(unknown) = changes.keys().find(|k| !mds.contains_key(*k)) {
            return Err(format!("{ctx}: no component {unknown:?}"));
        }
        let shown: Vec<String> = changes
            .iter()
            .map(|(c, p)| {
                format!("{c}: {}", serde_json::Value::from(p.clone().into_iter().collect::<serde_json::Map<_, _>>()))
            })
            .collect();
        systems.push(System {
            name: format!("{name}_{variant}"),
            description: format!("{} (variant {variant}: {})", spec.description, shown.join("; ")),
            step_size: spec.step_size,
            stop_time: spec.stop_time,
            components,
            connections: base.connections.clone(),
        });
    }
    Ok(systems)
}

/// One prepare or build step: `["python", …]` runs the project's venv interpreter, anything else the
/// `skillfmu` CLI; `{dir}` is the scenario's build folder, `{fmu}` the component's FMU (build steps).
fn run_step(step: &[String], dir: &Path, fmu: Option<&Path>, target: &Path) -> Result<(), String> {
    let subst = |a: &String| {
        let a = a.replace("{dir}", &dir.to_string_lossy());
        fmu.map_or(a.clone(), |f| a.replace("{fmu}", &f.to_string_lossy()))
    };
    let mut cmd = match step.first().map(String::as_str) {
        None => return Err("an empty step".into()),
        Some("python") => {
            let mut c = std::process::Command::new(crate::python::ensure_venv()?);
            c.args(step[1..].iter().map(subst));
            c
        }
        Some(_) => {
            let mut c = std::process::Command::new(target.join("release/skillfmu"));
            c.args(step.iter().map(subst));
            c
        }
    };
    run(cmd.current_dir(root()))
}

/// A component's values by name: `parameters` and the `parameter_file`'s (a name in both is an error).
fn values_of(c: &ComponentSpec, dir: &Path) -> Result<BTreeMap<String, serde_json::Value>, String> {
    let mut values = c.parameters.clone();
    if let Some(file) = &c.parameter_file {
        let path = file.replace("{dir}", &dir.to_string_lossy());
        let text = std::fs::read_to_string(&path).map_err(|e| format!("parameter_file {path}: {e}"))?;
        let more: BTreeMap<String, serde_json::Value> =
            serde_json::from_str(&text).map_err(|e| format!("parameter_file {path}: {e}"))?;
        for (k, v) in more {
            if values.insert(k.clone(), v).is_some() {
                return Err(format!("parameter {k:?} is given in parameters and in parameter_file {path}"));
            }
        }
    }
    Ok(values)
}

/// The modelDescription.xml inside a packaged FMU (parsed as an importer reads it).
fn read_model_description(fmu: &Path) -> Result<ModelDescription, String> {
    let shown = fmu.display();
    let file = std::fs::File::open(fmu).map_err(|e| format!("{shown}: {e} (run `cargo xtask fmus`)"))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{shown}: {e}"))?;
    let mut text = String::new();
    zip.by_name("modelDescription.xml")
        .map_err(|e| format!("{shown}: modelDescription.xml: {e}"))?
        .read_to_string(&mut text)
        .map_err(|e| format!("{shown}: modelDescription.xml: {e}"))?;
    model_description::parse_str(&text, &format!("{shown}!modelDescription.xml"))
}

/// The parameter set of one component: every `name` (or `name[1..n]` for an array) checked against
/// the modelDescription (a parameter or an input, of the value's type).
fn parameters(
    md: &ModelDescription,
    given: &BTreeMap<String, serde_json::Value>,
) -> Result<Vec<(String, Value)>, String> {
    let find = |n: &str| md.variables.iter().find(|v| v.name == n);
    let mut out = Vec::new();
    for (name, value) in given {
        let scalars: Vec<(String, &serde_json::Value)> = match value {
            serde_json::Value::Array(items) => {
                let len = (1..).take_while(|i| find(&format!("{name}[{i}]")).is_some()).count();
                if len != items.len() {
                    return Err(format!(
                        "parameter {name:?}: {} values given, the FMU has {name}[1..{len}]",
                        items.len()
                    ));
                }
                items.iter().enumerate().map(|(i, v)| (format!("{name}[{}]", i + 1), v)).collect()
            }
            v => vec![(name.clone(), v)],
        };
        for (var, v) in scalars {
            let decl = find(&var)
                .ok_or_else(|| format!("parameter {var:?}: no such variable in {}", md.model_identifier()))?;
            if !matches!(decl.causality, Causality::Parameter | Causality::Input) {
                return Err(format!("parameter {var:?}: causality {:?}, not a parameter or an input", decl.causality));
            }
            let typed = match (decl.ty, v) {
                (VarType::Real, serde_json::Value::Number(x)) => x.as_f64().map(Value::Real),
                (VarType::Integer, serde_json::Value::Number(x)) => x.as_i64().map(Value::Integer),
                (VarType::Boolean, serde_json::Value::Bool(b)) => Some(Value::Boolean(*b)),
                (VarType::String, serde_json::Value::String(s)) => Some(Value::String(s.clone())),
                _ => None,
            };
            let typed = typed.ok_or_else(|| format!("parameter {var:?}: {v} is not a {:?} value", decl.ty))?;
            if matches!(typed, Value::Real(x) if !x.is_finite()) {
                return Err(format!("parameter {var:?}: {v} is not finite"));
            }
            out.push((var, typed));
        }
    }
    Ok(out)
}

/// Every connection written out: the by-name rules expanded, explicit ones checked.
fn connections(specs: &[ConnectionSpec], mds: &BTreeMap<String, ModelDescription>) -> Result<Vec<Connection>, String> {
    let component = |c: &str| mds.get(c).ok_or_else(|| format!("connection: no component {c:?}"));
    let split = |end: &str| -> Result<(String, String), String> {
        let (c, v) = end.split_once('.').ok_or_else(|| format!("connection end {end:?}: want component.variable"))?;
        Ok((c.to_string(), v.to_string()))
    };
    let mut out: Vec<Connection> = Vec::new();
    for s in specs {
        if s.by_name {
            let (from, to) = (component(&s.from)?, component(&s.to)?);
            let before = out.len();
            for o in from.variables.iter().filter(|v| v.causality == Causality::Output) {
                let wanted = match o.name.split_once('[') {
                    Some((base, index)) => format!("{base}{}[{index}", s.input_suffix),
                    None => format!("{}{}", o.name, s.input_suffix),
                };
                if to.variables.iter().any(|i| i.causality == Causality::Input && i.name == wanted && i.ty == o.ty) {
                    out.push((s.from.clone(), o.name.clone(), s.to.clone(), wanted));
                }
            }
            if out.len() == before {
                return Err(format!("connection {} -> {} by name: no output matches an input", s.from, s.to));
            }
        } else {
            if !s.input_suffix.is_empty() {
                return Err(format!("connection {} -> {}: input_suffix needs by_name", s.from, s.to));
            }
            let ((fc, fv), (tc, tv)) = (split(&s.from)?, split(&s.to)?);
            let var = |c: &str, v: &str, causality: Causality| -> Result<VarType, String> {
                let decl = component(c)?.variables.iter().find(|x| x.name == v);
                match decl {
                    Some(d) if d.causality == causality => Ok(d.ty),
                    Some(d) => Err(format!("connection end {c}.{v}: causality {:?}, want {causality:?}", d.causality)),
                    None => Err(format!("connection end {c}.{v}: no such variable")),
                }
            };
            let (a, b) = (var(&fc, &fv, Causality::Output)?, var(&tc, &tv, Causality::Input)?);
            if a != b {
                return Err(format!("connection {}.{} ({a:?}) -> {}.{} ({b:?}): types differ", fc, fv, tc, tv));
            }
            out.push((fc, fv, tc, tv));
        }
    }
    for (k, (_, _, ee, ec)) in out.iter().enumerate() {
        if let Some((se, sc, ..)) = out[..k].iter().find(|(_, _, e, c)| e == ee && c == ec) {
            let (se2, sc2) = (&out[k].0, &out[k].1);
            return Err(format!("input {ee}.{ec} is connected twice (from {se}.{sc} and {se2}.{sc2})"));
        }
    }
    Ok(out)
}

/// The .ssp archive: entries in a fixed order with fixed timestamps (reproducible); the FMUs are stored
/// as they are (already compressed), the XML deflated.
fn write_ssp(system: &System, out: &Path) -> Result<(), String> {
    let mut entries: Vec<(String, Vec<u8>)> = vec![("SystemStructure.ssd".into(), xml::ssd(system).into_bytes())];
    for c in &system.components {
        let fmu = std::fs::read(&c.fmu).map_err(|e| format!("{}: {e}", c.fmu.display()))?;
        entries.push((format!("resources/{}.fmu", c.name), fmu));
        entries.push((format!("resources/{}.ssv", c.name), xml::ssv(&c.name, &c.parameters).into_bytes()));
    }
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let file = std::fs::File::create(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut zip = ZipWriter::new(file);
    for (name, data) in entries {
        let method = if name.ends_with(".fmu") { CompressionMethod::Stored } else { CompressionMethod::Deflated };
        let options = SimpleFileOptions::default()
            .compression_method(method)
            .last_modified_time(DateTime::default())
            .unix_permissions(0o644);
        zip.start_file(name.as_str(), options).map_err(|e| e.to_string())?;
        zip.write_all(&data).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    Ok(())
}

#[cfg(test)]
mod tests;
