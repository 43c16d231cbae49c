//! The packaged PdBaseline.fmu: archive layout and the modelDescription declarations other
//! exporters got wrong.
//!
//! Needs `target/fmu/PdBaseline.fmu` (`cargo xtask fmus`).

mod common;
use common::*;

#[test]
fn archive_layout() {
    let fmu = pd();
    let dir = fmu.dir.as_ref().unwrap().path();
    assert!(dir.join("modelDescription.xml").is_file());
    assert!(dir.join("binaries").join(importer::platform_dir()).join("PdBaseline.so").is_file());
    let doc = fmu_file(&fmu, "documentation/index.html").expect("documentation/index.html");
    let doc = String::from_utf8_lossy(&doc);
    for v in &fmu.md.variables {
        assert!(doc.contains(&v.name), "documentation/index.html does not list {}", v.name);
    }
    // The packaged description is the source of truth in modelDescription/.
    let src = std::fs::read(workspace_root().join("modelDescription/PdBaseline.xml")).unwrap();
    assert_eq!(
        fmu_file(&fmu, "modelDescription.xml").unwrap(),
        src,
        "the packaged modelDescription.xml differs from modelDescription/PdBaseline.xml"
    );
}

#[test]
fn model_description_declarations() {
    let fmu = pd();
    let md = &fmu.md;
    let xml = String::from_utf8(fmu_file(&fmu, "modelDescription.xml").unwrap()).unwrap();
    assert_eq!(md.fmi_version(), "2.0");
    assert_eq!(md.root_attr("variableNamingConvention"), Some("structured"));
    for flag in ["canNotUseMemoryManagementFunctions", "canGetAndSetFMUstate", "canSerializeFMUstate"] {
        assert!(md.flag(flag), "{flag}=\"true\" missing");
    }
    assert!(!md.flag("providesDirectionalDerivative"));
    assert!(xml.contains("<UnitDefinitions>"), "no UnitDefinitions");
    // Every unit used is defined.
    for v in &md.variables {
        if let Some(u) = &v.unit {
            assert!(xml.contains(&format!("<Unit name=\"{u}\"")), "unit {u} of {} not defined", v.name);
        }
    }
    // ModelStructure: every output listed, 1-based indices pointing at outputs.
    let outputs: Vec<usize> = md
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == importer::Causality::Output)
        .map(|(i, _)| i + 1)
        .collect();
    assert_eq!(md.output_indices(), outputs, "<Outputs> must list every output by its 1-based index");
    for idx in &md.initial_unknown_indices() {
        assert!(*idx >= 1 && *idx <= md.variables.len());
    }
    for o in &outputs {
        assert!(md.initial_unknown_indices().contains(o), "InitialUnknowns misses output index {o}");
    }
    // Standard log categories, kp/kd/tau_max bounded below by 0.
    for c in ["logStatusWarning", "logStatusError", "logAll"] {
        assert!(md.has_log_category(c), "log category {c} not declared");
    }
    for base in ["kp", "kd", "tau_max"] {
        for j in 1..=N {
            let v = md.variable(&format!("{base}[{j}]")).unwrap();
            assert_eq!(v.min, Some(0.0), "{} must declare min=\"0\"", v.name);
            assert_eq!(v.variability, importer::Variability::Tunable);
        }
    }
}

#[test]
fn guid_of_the_archive_is_accepted_and_resources_uri_is_a_file_uri() {
    let fmu = pd();
    assert!(fmu.resource_uri().starts_with("file:///"));
    let inst = instantiate(&fmu, "uri");
    drop(inst);
}
