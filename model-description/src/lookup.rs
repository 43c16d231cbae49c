//! Look-ups on a parsed [`ModelDescription`] for code that drives an FMU (the `importer` crate,
//! the Rust tests, `cargo xtask regress`): variables by name or value reference, start values as
//! numbers, capability flags, the ModelStructure indices.

use crate::*;

impl ModelDescription {
    /// The `fmiVersion` attribute ("" when absent).
    pub fn fmi_version(&self) -> &str {
        self.root_attr("fmiVersion").unwrap_or("")
    }

    /// The `modelName` attribute ("" when absent).
    pub fn model_name(&self) -> &str {
        self.root_attr("modelName").unwrap_or("")
    }

    /// A `<CoSimulation>` capability flag: true only when the attribute is "true".
    pub fn flag(&self, name: &str) -> bool {
        self.cs_attr(name) == Some("true")
    }

    /// Whether `<LogCategories>` declares this category.
    pub fn has_log_category(&self, name: &str) -> bool {
        self.log_categories.iter().any(|(n, _)| n == name)
    }

    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The variable with this value reference and type.
    pub fn variable_by_vr(&self, ty: VarType, vr: u32) -> Option<&Variable> {
        self.variables.iter().find(|v| v.ty == ty && v.value_reference == vr)
    }

    /// The value reference of a named variable; the error names the variable and the model.
    pub fn vr(&self, name: &str) -> Result<u32, String> {
        self.variable(name)
            .map(|v| v.value_reference)
            .ok_or_else(|| format!("no variable named {name:?} in {}", self.model_name()))
    }

    pub fn with_causality(&self, causality: Causality) -> impl Iterator<Item = &Variable> + '_ {
        self.variables.iter().filter(move |v| v.causality == causality)
    }

    /// `<ModelStructure><Outputs>`: 1-based indices into [`ModelDescription::variables`].
    pub fn output_indices(&self) -> Vec<usize> {
        self.outputs.iter().map(|u| u.index).collect()
    }

    /// `<ModelStructure><InitialUnknowns>`: 1-based indices into [`ModelDescription::variables`].
    pub fn initial_unknown_indices(&self) -> Vec<usize> {
        self.initial_unknowns.iter().map(|u| u.index).collect()
    }
}

impl Variable {
    /// The start value as a number (Boolean as 0/1); `None` for String variables, without a start
    /// value, or when the start value does not parse as its type.
    pub fn start_f64(&self) -> Option<f64> {
        rules::parse_start(self, self.start.as_deref()?).ok().flatten()
    }
}
