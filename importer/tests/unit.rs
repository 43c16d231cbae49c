//! Importer self-tests that need no FMU: modelDescription parsing, the C logger shim.

use importer::ffi::*;
use importer::{parse_model_description, Causality, LogBuffer, ModelDescription, VarType, Variability};
use std::os::raw::c_void;

fn pd_md() -> ModelDescription {
    let p = concat!(env!("CARGO_MANIFEST_DIR"), "/../modelDescription/PdBaseline.xml");
    parse_model_description(&std::fs::read_to_string(p).unwrap(), p).unwrap()
}

#[test]
fn parses_the_pd_baseline_model_description() {
    let md = pd_md();
    assert_eq!(md.fmi_version(), "2.0");
    assert_eq!(md.model_identifier(), "PdBaseline");
    assert!(md.guid().starts_with('{'));
    assert_eq!(md.with_causality(Causality::Input).count(), 35);
    assert_eq!(md.with_causality(Causality::Output).count(), 7);
    assert_eq!(md.with_causality(Causality::Parameter).count(), 25); // kp, kd, tau_max, robot, base_rpy
    assert_eq!(md.variable("robot").unwrap().ty, VarType::String);
    let kp1 = md.variable("kp[1]").unwrap();
    assert_eq!((kp1.value_reference, kp1.ty, kp1.start_f64()), (43, VarType::Real, Some(900.0)));
    assert_eq!(kp1.variability, Variability::Tunable);
    assert_eq!(md.vr("tau[7]").unwrap(), 42);
    assert_eq!(md.output_indices().len(), 7);
    assert_eq!(md.initial_unknown_indices().len(), 7);
    assert!(md.has_log_category("logAll"));
    assert!(
        md.flag("canGetAndSetFMUstate") && md.flag("canSerializeFMUstate") && !md.flag("providesDirectionalDerivative")
    );
}

#[test]
fn rejects_broken_model_descriptions() {
    let parse = |xml: &str| parse_model_description(xml, "m.xml");
    let e = parse("<fmiModelDescription fmiVersion=\"2.0\"/>").unwrap_err();
    assert!(e.contains("m.xml") && e.contains("guid"), "{e}");
    let untyped = r#"<fmiModelDescription guid="g"><ModelVariables><ScalarVariable name="x" valueReference="1"/></ModelVariables></fmiModelDescription>"#;
    let e = parse(untyped).unwrap_err();
    assert!(e.contains("m.xml:1: variable 'x'") && e.contains("no type element"), "{e}");
    let bad_vr = r#"<fmiModelDescription guid="g"><ModelVariables><ScalarVariable name="x" valueReference="-1"><Real/></ScalarVariable></ModelVariables></fmiModelDescription>"#;
    let e = parse(bad_vr).unwrap_err();
    assert!(e.contains("variable 'x'") && e.contains("valueReference"), "{e}");
}

#[test]
fn c_logger_formats_printf_style_into_the_instance_buffer() {
    let buf = LogBuffer::new();
    let env = &buf as *const LogBuffer as *mut c_void;
    unsafe {
        importer::log::importer_logger(
            env,
            c"inst".as_ptr(),
            fmi2Warning,
            c"logStatusWarning".as_ptr(),
            c"%s: %d%% of %g".as_ptr(),
            c"tau[1]".as_ptr(),
            50 as std::os::raw::c_int,
            2.5f64,
        );
        // A long message goes through the heap path of the shim.
        let long = std::ffi::CString::new("x".repeat(5000)).unwrap();
        importer::log::importer_logger(
            env,
            c"inst".as_ptr(),
            fmi2Error,
            c"logStatusError".as_ptr(),
            c"%s".as_ptr(),
            long.as_ptr(),
        );
    }
    let r = buf.records();
    assert_eq!(r.len(), 2);
    assert_eq!(
        (r[0].instance.as_str(), r[0].status, r[0].category.as_str()),
        ("inst", fmi2Warning, "logStatusWarning")
    );
    assert_eq!(r[0].message, "tau[1]: 50% of 2.5");
    assert_eq!(r[1].message.len(), 5000);
    assert_eq!(buf.count(fmi2Warning), 1);
    assert_eq!(buf.count(fmi2Error), 1);
    assert_eq!(buf.find(Some(fmi2Warning), &["TAU[1]"]).len(), 1);

    buf.set_recording(false);
    unsafe {
        importer::log::importer_logger(
            env,
            c"inst".as_ptr(),
            fmi2OK,
            c"logEvents".as_ptr(),
            c"%s".as_ptr(),
            c"quiet".as_ptr(),
        );
    }
    assert_eq!(buf.records().len(), 2);
    assert_eq!(buf.total(), 3);
}

#[test]
fn a_missing_library_or_archive_is_a_clear_error() {
    let e = importer::Fmu::load(std::path::Path::new("/nonexistent/X.fmu")).err().unwrap();
    assert!(e.contains("/nonexistent/X.fmu"), "{e}");
    let e = unsafe { importer::Fmi2Api::from_lookup(|_| std::ptr::null()) }.err().unwrap();
    assert!(e.contains("34") && e.contains("fmi2DoStep"), "{e}");
}
