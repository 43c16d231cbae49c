//! The text of `SystemStructure.ssd` and of the `.ssv` parameter sets (SSP 1.0, namespaces
//! `http://ssp-standard.org/SSP1/…`), element order as the SSP 1.0 schemas require. libcosim reads the
//! fixed step size from the OSP annotation of the DefaultExperiment (`osp:FixedStepAlgorithm
//! baseStepSize`, seconds); fmpy ignores it.

use super::{System, Value};
use model_description::VarType;
use quick_xml::escape::escape;
use std::fmt::Write;

const SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
const OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";

/// A double as xs:double, shortest form that reads back to the same value.
fn real(x: f64) -> String {
    format!("{x:?}")
}

fn type_name(ty: VarType) -> &'static str {
    match ty {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

pub fn ssd(s: &System) -> String {
    let mut x = String::new();
    let e = |t: &str| escape(t).into_owned();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<ssd:SystemStructureDescription xmlns:ssc=\"{SSC}\" xmlns:ssd=\"{SSD}\" xmlns:osp=\"{OSP}\" \
         name=\"{}\" version=\"1.0\" generationTool=\"skillfmu cargo xtask ssp\">",
        e(&s.name)
    );
    let _ = writeln!(x, "  <ssd:System name=\"{}\" description=\"{}\">", e(&s.name), e(&s.description));
    x.push_str("    <ssd:Elements>\n");
    for c in &s.components {
        let _ = writeln!(
            x,
            "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{}.fmu\">",
            e(&c.name),
            e(&c.name)
        );
        if !c.connectors.is_empty() {
            x.push_str("        <ssd:Connectors>\n");
            for (name, kind, ty) in &c.connectors {
                let _ = writeln!(
                    x,
                    "          <ssd:Connector name=\"{}\" kind=\"{kind}\"><ssc:{}/></ssd:Connector>",
                    e(name),
                    type_name(*ty)
                );
            }
            x.push_str("        </ssd:Connectors>\n");
        }
        x.push_str("        <ssd:ParameterBindings>\n");
        let _ = writeln!(
            x,
            "          <ssd:ParameterBinding type=\"application/x-ssp-parameter-set\" source=\"resources/{}.ssv\"/>",
            e(&c.name)
        );
        x.push_str("        </ssd:ParameterBindings>\n");
        x.push_str("      </ssd:Component>\n");
    }
    x.push_str("    </ssd:Elements>\n");
    if !s.connections.is_empty() {
        x.push_str("    <ssd:Connections>\n");
        for (se, sc, ee, ec) in &s.connections {
            let _ = writeln!(
                x,
                "      <ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"/>",
                e(se),
                e(sc),
                e(ee),
                e(ec)
            );
        }
        x.push_str("    </ssd:Connections>\n");
    }
    x.push_str("  </ssd:System>\n");
    let _ = writeln!(x, "  <ssd:DefaultExperiment startTime=\"0.0\" stopTime=\"{}\">", real(s.stop_time));
    x.push_str("    <ssd:Annotations>\n");
    x.push_str("      <ssc:Annotation type=\"com.opensimulationplatform\">\n");
    let _ = writeln!(
        x,
        "        <osp:Algorithm><osp:FixedStepAlgorithm baseStepSize=\"{}\"/></osp:Algorithm>",
        real(s.step_size)
    );
    x.push_str("      </ssc:Annotation>\n    </ssd:Annotations>\n  </ssd:DefaultExperiment>\n");
    x.push_str("</ssd:SystemStructureDescription>\n");
    x
}

pub fn ssv(name: &str, parameters: &[(String, Value)]) -> String {
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(x, "<ssv:ParameterSet xmlns:ssv=\"{SSV}\" version=\"1.0\" name=\"{}\">", escape(name));
    x.push_str("  <ssv:Parameters>\n");
    for (var, v) in parameters {
        let (ty, text) = match v {
            Value::Real(r) => ("Real", real(*r)),
            Value::Integer(i) => ("Integer", i.to_string()),
            Value::Boolean(b) => ("Boolean", b.to_string()),
            Value::String(s) => ("String", escape(s.as_str()).into_owned()),
        };
        let _ = writeln!(
            x,
            "    <ssv:Parameter name=\"{}\"><ssv:{ty} value=\"{text}\"/></ssv:Parameter>",
            escape(var.as_str())
        );
    }
    x.push_str("  </ssv:Parameters>\n</ssv:ParameterSet>\n");
    x
}
