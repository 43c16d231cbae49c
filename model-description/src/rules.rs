//! The FMI 2.0 rules a modelDescription must satisfy (FMI 2.0.5 §2.2.7 tables of causality ×
//! variability and of `initial`, §2.2.8 ModelStructure, §4.3.1 CoSimulation capability flags),
//! plus what this runtime needs (unique value references, declared units, the log categories it
//! uses). Every message names the file, the variable and the rule.

use crate::*;
use std::collections::{BTreeMap, BTreeSet};

/// Log categories the runtime logs under; each must be declared.
pub const REQUIRED_LOG_CATEGORIES: [&str; 6] =
    ["logEvents", "logStatusWarning", "logStatusDiscard", "logStatusError", "logStatusFatal", "logAll"];

/// Value references index dense lookup tables in the runtime; keep them small.
pub const MAX_VALUE_REFERENCE: u32 = 1 << 16;

/// The `initial` a variable has when the attribute is absent (FMI 2.0 §2.2.7, table of initial).
pub fn default_initial(c: Causality, v: Variability) -> Option<Initial> {
    use Causality::*;
    use Variability::*;
    match (c, v) {
        (Input, _) | (Independent, _) => None,
        (_, Constant) => Some(Initial::Exact),
        (Parameter, _) => Some(Initial::Exact),
        (CalculatedParameter, _) => Some(Initial::Calculated),
        (Local, Fixed | Tunable) => Some(Initial::Calculated),
        (Output | Local, Discrete | Continuous) => Some(Initial::Calculated),
        (Output, Fixed | Tunable) => Some(Initial::Calculated), // combination itself is illegal
    }
}

/// The `initial` in effect: the attribute, or its default.
pub fn effective_initial(v: &Variable) -> Option<Initial> {
    v.initial.or_else(|| default_initial(v.causality, v.variability))
}

fn combination_is_legal(c: Causality, v: Variability) -> bool {
    use Causality::*;
    use Variability::*;
    matches!(
        (c, v),
        (Output | Local, Constant)
            | (Parameter | CalculatedParameter | Local, Fixed | Tunable)
            | (Input | Output | Local, Discrete | Continuous)
            | (Independent, Continuous)
    )
}

fn allowed_initials(c: Causality, v: Variability) -> &'static [Initial] {
    use Causality::*;
    use Initial::*;
    use Variability::*;
    match (c, v) {
        (Output | Local, Constant) => &[Exact],
        (Parameter, Fixed | Tunable) => &[Exact],
        (CalculatedParameter | Local, Fixed | Tunable) => &[Calculated, Approx],
        (Output | Local, Discrete | Continuous) => &[Calculated, Exact, Approx],
        _ => &[],
    }
}

/// `a.b[3].c` style names (variableNamingConvention="structured", without quoted identifiers).
pub fn is_structured_name(name: &str) -> bool {
    !name.is_empty()
        && name.split('.').all(|part| {
            let (ident, index) = match part.find('[') {
                Some(i) => (&part[..i], Some(&part[i..])),
                None => (part, None),
            };
            let mut chars = ident.chars();
            let ident_ok = matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
                && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
            let index_ok = match index {
                None => true,
                Some(ix) => {
                    ix.len() > 2
                        && ix.ends_with(']')
                        && ix[1..ix.len() - 1]
                            .split(',')
                            .all(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
                }
            };
            ident_ok && index_ok
        })
}

pub(crate) fn parse_start(v: &Variable, s: &str) -> Result<Option<f64>, String> {
    match v.ty {
        VarType::Real => s.trim().parse::<f64>().map(Some).map_err(|_| format!("start=\"{s}\" is not a Real")),
        VarType::Integer => s
            .trim()
            .parse::<i32>()
            .map(|i| Some(i as f64))
            .map_err(|_| format!("start=\"{s}\" is not a 32-bit Integer")),
        VarType::Boolean => match s.trim() {
            "true" | "1" => Ok(Some(1.0)),
            "false" | "0" => Ok(Some(0.0)),
            _ => Err(format!("start=\"{s}\" is not a Boolean (true/false)")),
        },
        VarType::String => Ok(None),
    }
}

/// All problems of one modelDescription; empty when it is valid.
pub fn check(md: &ModelDescription) -> Vec<String> {
    let f = &md.file;
    let mut p = Vec::new();
    let mut root_rule = |ok: bool, rule: &str| {
        if !ok {
            p.push(format!("{f}: rule: {rule}"));
        }
    };
    root_rule(md.root_attr("fmiVersion") == Some("2.0"), "fmiVersion must be \"2.0\"");
    root_rule(!md.guid().trim().is_empty(), "a non-empty guid is required");
    root_rule(md.root_attr("modelName").is_some_and(|s| !s.is_empty()), "modelName is required");
    root_rule(
        md.root_attr("variableNamingConvention") == Some("structured"),
        "variableNamingConvention must be \"structured\" (array elements are named q[1] … q[n])",
    );
    root_rule(
        md.co_simulation.is_some(),
        "a <CoSimulation> element is required (this runtime exports Co-Simulation FMUs)",
    );
    root_rule(!md.has_model_exchange, "<ModelExchange> is not supported by this runtime");
    if md.co_simulation.is_some() {
        let flag = |name: &str| md.cs_attr(name).map(|v| v == "true");
        root_rule(!md.model_identifier().is_empty(), "CoSimulation modelIdentifier is required");
        root_rule(
            flag("canNotUseMemoryManagementFunctions") == Some(true),
            "CoSimulation canNotUseMemoryManagementFunctions must be \"true\" (the runtime allocates with Rust's allocator)",
        );
        root_rule(flag("canGetAndSetFMUstate") == Some(true), "CoSimulation canGetAndSetFMUstate must be \"true\"");
        root_rule(flag("canSerializeFMUstate") == Some(true), "CoSimulation canSerializeFMUstate must be \"true\"");
        root_rule(
            flag("providesDirectionalDerivative") != Some(true),
            "CoSimulation providesDirectionalDerivative must be false (not implemented by the runtime)",
        );
        root_rule(flag("needsExecutionTool") != Some(true), "CoSimulation needsExecutionTool must be false");
        root_rule(
            flag("canRunAsynchronuously") != Some(true),
            "CoSimulation canRunAsynchronuously must be false (doStep is synchronous)",
        );
    }
    for cat in REQUIRED_LOG_CATEGORIES {
        root_rule(
            md.log_categories.iter().any(|(n, _)| n == cat),
            &format!("log category '{cat}' must be declared in <LogCategories> (the runtime logs under it)"),
        );
    }

    let mut names = BTreeSet::new();
    let mut vrs: BTreeMap<(u8, u32), &str> = BTreeMap::new();
    for v in &md.variables {
        let who = format!("{f}:{}: variable '{}' (valueReference {})", v.line, v.name, v.value_reference);
        let mut rule = |ok: bool, text: String| {
            if !ok {
                p.push(format!("{who}: rule: {text}"));
            }
        };
        rule(names.insert(v.name.as_str()), "names must be unique".into());
        rule(is_structured_name(&v.name), "name must follow the structured naming convention (a.b[i])".into());
        rule(
            v.value_reference < MAX_VALUE_REFERENCE,
            format!("valueReference must be below {MAX_VALUE_REFERENCE} (the runtime indexes dense tables by it)"),
        );
        if let Some(other) = vrs.insert((v.ty as u8, v.value_reference), &v.name) {
            rule(false, format!("value references must be unique per type; '{other}' has the same one"));
        }
        let legal = combination_is_legal(v.causality, v.variability);
        rule(
            legal,
            format!("causality={:?} with variability={:?} is not allowed (FMI 2.0 §2.2.7)", v.causality, v.variability),
        );
        rule(
            v.ty != VarType::String || (v.causality != Causality::Input && v.variability != Variability::Tunable),
            "a String can be neither an input nor tunable (this runtime takes strings in only at initialization, \
             fmu-src/instance.rs)"
                .into(),
        );
        if v.variability == Variability::Continuous || v.causality == Causality::Independent {
            rule(v.ty == VarType::Real, "only Real variables can be continuous or independent".into());
        }
        if let Some(i) = v.initial {
            rule(
                allowed_initials(v.causality, v.variability).contains(&i),
                format!(
                    "initial={i:?} is not allowed with causality={:?}, variability={:?}",
                    v.causality, v.variability
                ),
            );
        }
        let init = effective_initial(v);
        let needs_start = v.causality == Causality::Input || matches!(init, Some(Initial::Exact | Initial::Approx));
        let forbids_start = v.causality == Causality::Independent || init == Some(Initial::Calculated);
        rule(!needs_start || v.start.is_some(), "a start value is required (input, or initial exact/approx)".into());
        rule(
            !forbids_start || v.start.is_none(),
            "a start value is not allowed (initial calculated, or independent)".into(),
        );
        let start = match v.start.as_deref().map(|s| parse_start(v, s)) {
            Some(Err(e)) => {
                rule(false, e);
                None
            }
            Some(Ok(s)) => s,
            None => None,
        };
        if v.ty == VarType::Real {
            match &v.unit {
                None => rule(false, "Real variables must declare a unit (use unit=\"1\" when dimensionless)".into()),
                Some(u) => rule(md.units.contains(u), format!("unit '{u}' is not declared in <UnitDefinitions>")),
            }
        }
        if let (Some(lo), Some(hi)) = (v.min, v.max) {
            rule(lo <= hi, format!("min ({lo}) must not exceed max ({hi})"));
        }
        if let Some(s) = start {
            rule(s.is_finite() || v.ty != VarType::Real, format!("start ({s}) must be finite"));
            rule(v.min.is_none_or(|lo| s >= lo), format!("start ({s}) is below min ({})", v.min.unwrap_or(0.0)));
            rule(v.max.is_none_or(|hi| s <= hi), format!("start ({s}) is above max ({})", v.max.unwrap_or(0.0)));
        }
    }

    // ModelStructure (FMI 2.0 §2.2.8): 1-based indices into ModelVariables, in ascending order.
    let n = md.variables.len();
    let var = |i: usize| md.variables.get(i.wrapping_sub(1));
    let expected_outputs: Vec<usize> =
        (1..=n).filter(|&i| md.variables[i - 1].causality == Causality::Output).collect();
    let expected_initial: Vec<usize> = (1..=n)
        .filter(|&i| {
            let v = &md.variables[i - 1];
            (v.causality == Causality::Output
                && matches!(effective_initial(v), Some(Initial::Approx | Initial::Calculated)))
                || v.causality == Causality::CalculatedParameter
        })
        .collect();
    for (list, expected, what) in
        [(&md.outputs, &expected_outputs, "Outputs"), (&md.initial_unknowns, &expected_initial, "InitialUnknowns")]
    {
        let got: Vec<usize> = list.iter().map(|u| u.index).collect();
        if &got != expected {
            let name = |i: &usize| var(*i).map_or(format!("#{i} (no such variable)"), |v| v.name.clone());
            let missing: Vec<String> = expected.iter().filter(|i| !got.contains(i)).map(name).collect();
            let extra: Vec<String> = got.iter().filter(|i| !expected.contains(i)).map(name).collect();
            p.push(format!(
                "{f}: rule: ModelStructure/{what} must list exactly {} in ascending order of index; missing: [{}], not allowed: [{}]",
                if what == "Outputs" { "every output" } else { "every output with initial approx/calculated and every calculatedParameter" },
                missing.join(", "),
                extra.join(", ")
            ));
        }
        for u in list {
            for &d in u.dependencies.iter().flatten() {
                let ok = var(d).is_some_and(|dv| {
                    dv.causality == Causality::Input
                        || (what == "InitialUnknowns" && effective_initial(dv) == Some(Initial::Exact))
                });
                if !ok {
                    p.push(format!(
                        "{f}:{}: rule: ModelStructure/{what} Unknown index {}: dependency {d} must be an input{}",
                        u.line,
                        u.index,
                        if what == "InitialUnknowns" { " or a variable with initial exact" } else { "" }
                    ));
                }
            }
        }
    }
    if !md.derivatives.is_empty() {
        p.push(format!(
            "{f}: rule: ModelStructure/Derivatives must be empty (Co-Simulation FMUs here expose no states)"
        ));
    }
    p
}
