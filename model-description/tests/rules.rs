//! A wrong modelDescription must be refused with a message naming the file, the variable and the
//! rule. Each case mutates the real PdBaseline description in one place.

use model_description::{parse_str, rules::check};

fn pd_baseline() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../modelDescription/PdBaseline.xml")).unwrap()
}

fn problems(xml: &str) -> Vec<String> {
    match parse_str(xml, "Bad.xml") {
        Ok(md) => check(&md),
        Err(e) => vec![e],
    }
}

/// Applies `from → to` once (the pattern must occur) and returns the problems.
fn mutated(from: &str, to: &str) -> Vec<String> {
    let xml = pd_baseline();
    assert!(xml.contains(from), "test pattern not found: {from}");
    problems(&xml.replacen(from, to, 1))
}

fn assert_reports(p: &[String], needles: &[&str]) {
    assert!(
        p.iter().any(|m| m.starts_with("Bad.xml") && needles.iter().all(|n| m.contains(n))),
        "expected a problem containing {needles:?}, got {p:#?}"
    );
}

#[test]
fn the_real_description_is_valid() {
    assert_eq!(problems(&pd_baseline()), Vec::<String>::new());
}

#[test]
fn duplicate_value_reference() {
    let p = mutated(r#"name="qd[1]" valueReference="8""#, r#"name="qd[1]" valueReference="1""#);
    assert_reports(&p, &["'qd[1]'", "value references must be unique", "'q[1]'"]);
}

#[test]
fn duplicate_name() {
    let p = mutated(r#"name="qd[1]""#, r#"name="q[1]""#);
    assert_reports(&p, &["'q[1]'", "names must be unique"]);
}

#[test]
fn illegal_causality_variability() {
    let p = mutated(
        r#"name="kp[1]" valueReference="43" causality="parameter" variability="tunable""#,
        r#"name="kp[1]" valueReference="43" causality="parameter" variability="continuous""#,
    );
    assert_reports(&p, &["'kp[1]'", "causality=Parameter with variability=Continuous is not allowed"]);
}

#[test]
fn a_tunable_string() {
    let p = mutated(
        r#"name="robot" valueReference="64" causality="parameter" variability="fixed""#,
        r#"name="robot" valueReference="64" causality="parameter" variability="tunable""#,
    );
    assert_reports(&p, &["'robot'", "a String can be neither an input nor tunable"]);
}

#[test]
fn illegal_initial() {
    let p = mutated(
        r#"name="kp[2]" valueReference="44" causality="parameter" variability="tunable" initial="exact""#,
        r#"name="kp[2]" valueReference="44" causality="parameter" variability="tunable" initial="calculated""#,
    );
    assert_reports(&p, &["'kp[2]'", "initial=Calculated is not allowed"]);
}

#[test]
fn missing_start_of_input() {
    let xml = pd_baseline();
    let at = xml.find(r#"name="q_ref[3]""#).unwrap();
    let start = at + xml[at..].find(r#" start="0.0""#).unwrap();
    let bad = format!("{}{}", &xml[..start], &xml[start + r#" start="0.0""#.len()..]);
    assert_reports(&problems(&bad), &["'q_ref[3]'", "a start value is required"]);
}

#[test]
fn start_on_a_calculated_output() {
    let xml = pd_baseline();
    let at = xml.find(r#"name="tau[1]""#).unwrap();
    let real = at + xml[at..].find(r#"<Real unit="N.m""#).unwrap();
    let bad = format!("{}<Real start=\"1\" {}", &xml[..real], &xml[real + "<Real ".len()..]);
    assert_reports(&problems(&bad), &["'tau[1]'", "a start value is not allowed"]);
}

#[test]
fn undeclared_unit() {
    let p = mutated(r#"<Unit name="N.m/rad">"#, r#"<Unit name="Nm/rad">"#);
    assert_reports(&p, &["'kp[1]'", "unit 'N.m/rad' is not declared"]);
}

#[test]
fn start_outside_range() {
    let p = mutated(r#"<Real min="0" unit="N.m/rad" start="900"/>"#, r#"<Real min="0" unit="N.m/rad" start="-900"/>"#);
    assert_reports(&p, &["'kp[1]'", "below min"]);
}

#[test]
fn output_missing_from_model_structure() {
    let p = mutated(r#"<Unknown index="36" dependencies="1 2 3 4 5 6 7 8 15 22 29"/>"#, "");
    assert_reports(&p, &["ModelStructure/Outputs", "missing: [tau[1]]"]);
}

#[test]
fn dependency_on_an_output() {
    let p = mutated(
        r#"<Unknown index="36" dependencies="1 2 3 4 5 6 7 8 15 22 29"/>"#,
        r#"<Unknown index="36" dependencies="1 37"/>"#,
    );
    assert_reports(&p, &["Unknown index 36", "dependency 37 must be an input"]);
}

#[test]
fn missing_guid_and_flags() {
    let p = mutated(r#"canNotUseMemoryManagementFunctions="true""#, r#"canNotUseMemoryManagementFunctions="false""#);
    assert_reports(&p, &["canNotUseMemoryManagementFunctions must be \"true\""]);
    let xml = pd_baseline();
    let guid = xml.split("guid=\"").nth(1).unwrap().split('"').next().unwrap();
    let p = problems(&xml.replacen(&format!("guid=\"{guid}\""), "guid=\"\"", 1));
    assert_reports(&p, &["a non-empty guid is required"]);
}

#[test]
fn undeclared_log_category() {
    let p = mutated(r#"<Category name="logStatusError""#, r#"<Category name="logErrors""#);
    assert_reports(&p, &["log category 'logStatusError' must be declared"]);
}

#[test]
fn unstructured_name() {
    let p = mutated(r#"name="qd[2]""#, r#"name="qd 2""#);
    assert_reports(&p, &["'qd 2'", "structured naming convention"]);
}

#[test]
fn malformed_xml_names_the_line() {
    let xml = pd_baseline().replacen("</ModelVariables>", "</ModelVariable>", 1);
    let p = problems(&xml);
    assert!(p[0].starts_with("Bad.xml:") && p[0].contains("XML error"), "{p:?}");
}

#[test]
fn file_must_be_named_after_model_identifier() {
    let dir = std::env::temp_dir().join(format!("md-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("Other.xml");
    std::fs::write(&path, pd_baseline()).unwrap();
    let err = model_description::load(&path).unwrap_err().to_string();
    assert!(err.contains("must be named after its modelIdentifier ('PdBaseline')"), "{err}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_skill_fmus_are_the_ones_with_a_model_parameter() {
    let ids = model_description::repository::skill_fmus().unwrap();
    assert_eq!(ids, ["BimanualDmp", "CartesianDmp", "SymmetricProMp"]);
}
