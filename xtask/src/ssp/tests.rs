use super::*;

fn md(id: &str) -> ModelDescription {
    model_description::load(&root().join(format!("modelDescription/{id}.xml"))).unwrap()
}

fn mds() -> BTreeMap<String, ModelDescription> {
    [("dmp".to_string(), md("CartesianDmp")), ("ftc".to_string(), md("AdmittanceFtc"))].into_iter().collect()
}

fn spec(from: &str, to: &str, by_name: bool, suffix: &str) -> ConnectionSpec {
    ConnectionSpec { from: from.into(), to: to.into(), by_name, input_suffix: suffix.into() }
}

#[test]
fn by_name_with_a_suffix_joins_every_dmp_output_to_its_ref_input() {
    let c = connections(&[spec("dmp", "ftc", true, "_ref")], &mds()).unwrap();
    // p, v, a (3 each), quat (4), omega, omegadot (3 each), K (6): phase and done have no *_ref input
    assert_eq!(c.len(), 3 * 3 + 4 + 3 * 2 + 6, "{c:?}");
    assert!(c.contains(&("dmp".into(), "quat[4]".into(), "ftc".into(), "quat_ref[4]".into())));
    assert!(c.iter().all(|(_, o, _, i)| i.starts_with(o.split('[').next().unwrap())));
}

#[test]
fn an_input_fed_twice_an_unknown_name_and_a_wrong_causality_are_errors_naming_them() {
    let twice = [spec("dmp", "ftc", true, "_ref"), spec("dmp.v[1]", "ftc.p_ref[1]", false, "")];
    let e = connections(&twice, &mds()).unwrap_err();
    assert!(e.contains("ftc.p_ref[1] is connected twice"), "{e}");
    let e = connections(&[spec("dmp.p[9]", "ftc.p_ref[1]", false, "")], &mds()).unwrap_err();
    assert!(e.contains("dmp.p[9]: no such variable"), "{e}");
    let e = connections(&[spec("ftc.q[1]", "dmp.nu", false, "")], &mds()).unwrap_err();
    assert!(e.contains("ftc.q[1]: causality Input, want Output"), "{e}");
    let e = connections(&[spec("dmp", "ftc", true, "")], &mds()).unwrap_err();
    assert!(e.contains("no output matches"), "{e}");
}

#[test]
fn parameters_expand_arrays_and_check_length_type_and_causality() {
    let ftc = md("AdmittanceFtc");
    let given = |j: &str| serde_json::from_str::<BTreeMap<String, serde_json::Value>>(j).unwrap();
    let p = parameters(&ftc, &given(r#"{"k_inf": 0.01, "robot": "wam", "q": [0,1,2,3,4,5,6]}"#)).unwrap();
    assert_eq!(p[0], ("k_inf".into(), Value::Real(0.01)));
    assert_eq!(p[1].0, "q[1]");
    assert_eq!(p[7], ("q[7]".into(), Value::Real(6.0)));
    assert_eq!(p[8], ("robot".into(), Value::String("wam".into())));
    let e = parameters(&ftc, &given(r#"{"q": [0, 1]}"#)).unwrap_err();
    assert!(e.contains("2 values given, the FMU has q[1..7]"), "{e}");
    let e = parameters(&ftc, &given(r#"{"robot": 3}"#)).unwrap_err();
    assert!(e.contains("\"robot\": 3 is not a String value"), "{e}");
    let e = parameters(&ftc, &given(r#"{"tau[1]": 1.0}"#)).unwrap_err();
    assert!(e.contains("causality Output"), "{e}");
}

#[test]
fn the_xml_escapes_names_and_values_and_keeps_reals_exact() {
    let system = System {
        name: "a&b".into(),
        description: "<\"x\">".into(),
        step_size: 1e-3,
        stop_time: 0.1 + 0.2,
        components: vec![Component {
            name: "c".into(),
            fmu: PathBuf::from("c.fmu"),
            connectors: vec![("q[1]".into(), "input", VarType::Real)],
            parameters: vec![("s".into(), Value::String("1 < 2 & 'x'".into()))],
        }],
        connections: vec![],
    };
    let ssd = xml::ssd(&system);
    assert!(ssd.contains("name=\"a&amp;b\"") && ssd.contains("description=\"&lt;&quot;x&quot;&gt;\""), "{ssd}");
    assert!(ssd.contains("stopTime=\"0.30000000000000004\"") && ssd.contains("baseStepSize=\"0.001\""), "{ssd}");
    let ssv = xml::ssv("c", &system.components[0].parameters);
    assert!(ssv.contains("value=\"1 &lt; 2 &amp; &apos;x&apos;\""), "{ssv}");
}

#[test]
fn packages_are_reproducible_and_hold_the_ssd_the_fmus_and_the_parameter_sets() {
    let dir = std::env::temp_dir().join(format!("ssp-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fmu = dir.join("c.fmu");
    std::fs::write(&fmu, b"PK not really an fmu").unwrap();
    let system = System {
        name: "s".into(),
        description: "d".into(),
        step_size: 1e-3,
        stop_time: 1.0,
        components: vec![Component {
            name: "c".into(),
            fmu,
            connectors: vec![],
            parameters: vec![("k".into(), Value::Real(0.5))],
        }],
        connections: vec![],
    };
    let (a, b) = (dir.join("a.ssp"), dir.join("b.ssp"));
    write_ssp(&system, &a).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1100)); // a clock tick would show in the bytes
    write_ssp(&system, &b).unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&a).unwrap()).unwrap();
    let names: Vec<String> = (0..zip.len()).map(|i| zip.by_index(i).unwrap().name().to_string()).collect();
    assert_eq!(names, ["SystemStructure.ssd", "resources/c.fmu", "resources/c.ssv"]);
    let mut data = Vec::new();
    zip.by_name("resources/c.fmu").unwrap().read_to_end(&mut data).unwrap();
    assert_eq!(data, b"PK not really an fmu", "the FMU is stored as it is");
    std::fs::remove_dir_all(dir).unwrap();
}
