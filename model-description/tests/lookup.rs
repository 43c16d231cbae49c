//! The look-ups an importer uses: variables by name and by (type, value reference), start values
//! as numbers, CoSimulation flags, ModelStructure indices.

use model_description::{parse_str, Causality, VarType};

const XML: &str = r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}">
  <CoSimulation modelIdentifier="M" canGetAndSetFMUstate="true" canSerializeFMUstate="false"/>
  <LogCategories><Category name="logAll"/></LogCategories>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="1" causality="input"><Real start="0.25" unit="m"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="1" causality="parameter" variability="fixed"><Integer start="-3"/></ScalarVariable>
    <ScalarVariable name="on" valueReference="2" causality="input" variability="discrete"><Boolean start="true"/></ScalarVariable>
    <ScalarVariable name="s" valueReference="3" causality="parameter" variability="fixed"><String start="2.0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="4" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="bad" valueReference="5" causality="parameter" variability="tunable"><Real start="one"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="5" dependencies="1"/></Outputs>
    <InitialUnknowns><Unknown index="5"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>"#;

#[test]
fn attributes_flags_and_log_categories() {
    let md = parse_str(XML, "M.xml").unwrap();
    assert_eq!((md.fmi_version(), md.model_name(), md.guid(), md.model_identifier()), ("2.0", "M", "{g}", "M"));
    assert!(md.flag("canGetAndSetFMUstate"));
    assert!(!md.flag("canSerializeFMUstate") && !md.flag("providesDirectionalDerivative"));
    assert!(md.has_log_category("logAll") && !md.has_log_category("logEvents"));
    assert_eq!(md.output_indices(), vec![5]);
    assert_eq!(md.initial_unknown_indices(), vec![5]);
}

#[test]
fn variables_by_name_type_and_value_reference() {
    let md = parse_str(XML, "M.xml").unwrap();
    assert_eq!(md.vr("on"), Ok(2));
    assert_eq!(md.vr("z"), Err("no variable named \"z\" in M".to_string()));
    // Value references are unique per type only.
    assert_eq!(md.variable_by_vr(VarType::Real, 1).unwrap().name, "x");
    assert_eq!(md.variable_by_vr(VarType::Integer, 1).unwrap().name, "n");
    assert!(md.variable_by_vr(VarType::Boolean, 1).is_none());
    let inputs: Vec<&str> = md.with_causality(Causality::Input).map(|v| v.name.as_str()).collect();
    assert_eq!(inputs, ["x", "on"]);
}

#[test]
fn start_values_as_numbers() {
    let md = parse_str(XML, "M.xml").unwrap();
    let start = |n: &str| md.variable(n).unwrap().start_f64();
    assert_eq!(start("x"), Some(0.25));
    assert_eq!(start("n"), Some(-3.0));
    assert_eq!(start("on"), Some(1.0));
    assert_eq!(start("s"), None, "a String start value is text, even when it looks like a number");
    assert_eq!(start("y"), None, "no start value");
    assert_eq!(start("bad"), None, "a start value that is not a Real");
}
