use super::*;

fn description(stem: &str) -> ArmDescription {
    let path = format!("{}/../robots/{stem}.json", env!("CARGO_MANIFEST_DIR"));
    ArmDescription::from_json(&std::fs::read_to_string(&path).unwrap(), &path).unwrap()
}

#[test]
fn placeholder_compiles() {
    let xml = robot(&description("wam"), &Options::default()).unwrap();
    assert!(xml.contains("flange"));
}
