//! The part of an FMI 2.0 modelDescription.xml an importer needs.

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use std::collections::HashMap;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

#[derive(Clone, Debug)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    pub causality: String,
    pub variability: String,
    pub initial: Option<String>,
    pub description: Option<String>,
    pub ty: VarType,
    /// Attributes of the type element (`start`, `min`, `max`, `unit`, …).
    pub type_attrs: HashMap<String, String>,
}

impl ScalarVariable {
    pub fn start(&self) -> Option<&str> {
        self.type_attrs.get("start").map(String::as_str)
    }
    pub fn start_f64(&self) -> Option<f64> {
        self.start().and_then(|s| parse_value(self.ty, s))
    }
    pub fn min_f64(&self) -> Option<f64> {
        self.type_attrs.get("min").and_then(|s| s.trim().parse().ok())
    }
    pub fn max_f64(&self) -> Option<f64> {
        self.type_attrs.get("max").and_then(|s| s.trim().parse().ok())
    }
}

/// A numeric view of a start value (Boolean as 0/1).
pub fn parse_value(ty: VarType, s: &str) -> Option<f64> {
    let s = s.trim();
    match ty {
        VarType::Boolean => match s {
            "true" | "1" => Some(1.0),
            "false" | "0" => Some(0.0),
            _ => None,
        },
        VarType::String => None,
        _ => s.parse().ok(),
    }
}

#[derive(Clone, Debug, Default)]
pub struct ModelDescription {
    pub fmi_version: String,
    pub model_name: String,
    pub guid: String,
    /// Attributes of `<fmiModelDescription>`.
    pub attrs: HashMap<String, String>,
    /// `modelIdentifier` of `<CoSimulation>`; empty when the FMU has no Co-Simulation interface.
    pub model_identifier: String,
    /// Attributes of `<CoSimulation>`.
    pub co_simulation: HashMap<String, String>,
    pub has_model_exchange: bool,
    pub log_categories: Vec<String>,
    /// Attributes of `<DefaultExperiment>`.
    pub default_experiment: HashMap<String, String>,
    pub variables: Vec<ScalarVariable>,
    /// `<ModelStructure><Outputs>` indices (1-based into `variables`).
    pub outputs_structure: Vec<usize>,
    pub initial_unknowns_structure: Vec<usize>,
}

impl ModelDescription {
    pub fn parse(xml: &str) -> Result<ModelDescription, String> {
        let mut reader = Reader::from_str(xml);
        reader.config_mut().trim_text(true);
        let mut md = ModelDescription::default();
        let mut in_var = false;
        let mut section: Vec<String> = Vec::new();
        loop {
            let ev = reader
                .read_event()
                .map_err(|e| format!("modelDescription.xml: XML error at {}: {e}", reader.buffer_position()))?;
            let (e, empty) = match &ev {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(e) => {
                    let n = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                    if n == "ScalarVariable" {
                        in_var = false;
                    }
                    section.pop();
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
            let attrs = attributes(e)?;
            match name.as_str() {
                "fmiModelDescription" => {
                    md.fmi_version = attrs.get("fmiVersion").cloned().unwrap_or_default();
                    md.model_name = attrs.get("modelName").cloned().unwrap_or_default();
                    md.guid = attrs.get("guid").cloned().ok_or("modelDescription.xml: no guid attribute")?;
                    md.attrs = attrs;
                }
                "CoSimulation" => {
                    md.model_identifier = attrs
                        .get("modelIdentifier")
                        .cloned()
                        .ok_or("modelDescription.xml: CoSimulation without modelIdentifier")?;
                    md.co_simulation = attrs;
                }
                "ModelExchange" => md.has_model_exchange = true,
                "Category" => {
                    if let Some(n) = attrs.get("name") {
                        md.log_categories.push(n.clone());
                    }
                }
                "DefaultExperiment" => md.default_experiment = attrs,
                "ScalarVariable" => {
                    let get = |k: &str| attrs.get(k).cloned();
                    let vname = get("name").ok_or("modelDescription.xml: ScalarVariable without name")?;
                    let vr = get("valueReference")
                        .ok_or_else(|| format!("modelDescription.xml: variable {vname} has no valueReference"))?
                        .trim()
                        .parse::<u32>()
                        .map_err(|e| format!("modelDescription.xml: variable {vname}: bad valueReference: {e}"))?;
                    md.variables.push(ScalarVariable {
                        name: vname,
                        value_reference: vr,
                        causality: get("causality").unwrap_or_else(|| "local".into()),
                        variability: get("variability").unwrap_or_else(|| "continuous".into()),
                        initial: get("initial"),
                        description: get("description"),
                        ty: VarType::Real,
                        type_attrs: HashMap::new(),
                    });
                    // Mark "type not seen yet" with an impossible key, checked below.
                    md.variables.last_mut().unwrap().type_attrs.insert("\u{0}untyped".into(), String::new());
                    in_var = !empty;
                }
                "Real" | "Integer" | "Boolean" | "String" | "Enumeration" if in_var => {
                    let v = md.variables.last_mut().unwrap();
                    v.ty = match name.as_str() {
                        "Real" => VarType::Real,
                        "Integer" => VarType::Integer,
                        "Boolean" => VarType::Boolean,
                        "String" => VarType::String,
                        _ => VarType::Enumeration,
                    };
                    v.type_attrs = attrs;
                }
                "Unknown" => {
                    let idx = attrs
                        .get("index")
                        .and_then(|s| s.trim().parse::<usize>().ok())
                        .ok_or("modelDescription.xml: <Unknown> without a valid index")?;
                    match section.last().map(String::as_str) {
                        Some("Outputs") => md.outputs_structure.push(idx),
                        Some("InitialUnknowns") => md.initial_unknowns_structure.push(idx),
                        _ => {}
                    }
                }
                _ => {}
            }
            if !empty {
                section.push(name);
            }
        }
        for v in &md.variables {
            if v.type_attrs.contains_key("\u{0}untyped") {
                return Err(format!("modelDescription.xml: variable {} has no type element", v.name));
            }
        }
        if md.guid.is_empty() {
            return Err("modelDescription.xml: empty or missing guid".into());
        }
        Ok(md)
    }

    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.name == name)
    }
    /// The variable with this value reference and type.
    pub fn variable_by_vr(&self, ty: VarType, vr: u32) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.ty == ty && v.value_reference == vr)
    }
    pub fn vr(&self, name: &str) -> Result<u32, String> {
        self.variable(name)
            .map(|v| v.value_reference)
            .ok_or_else(|| format!("no variable named {name:?} in {}", self.model_name))
    }
    pub fn with_causality<'a>(&'a self, causality: &'a str) -> impl Iterator<Item = &'a ScalarVariable> + 'a {
        self.variables.iter().filter(move |v| v.causality == causality)
    }
    pub fn flag(&self, attr: &str) -> bool {
        self.co_simulation.get(attr).map(|s| s == "true").unwrap_or(false)
    }
}

fn attributes(e: &BytesStart) -> Result<HashMap<String, String>, String> {
    let mut out = HashMap::new();
    for a in e.attributes() {
        let a = a.map_err(|err| format!("modelDescription.xml: bad attribute: {err}"))?;
        let k = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let v =
            a.unescape_value().map_err(|err| format!("modelDescription.xml: bad attribute {k}: {err}"))?.into_owned();
        out.insert(k, v);
    }
    Ok(out)
}
