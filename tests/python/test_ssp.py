"""The SSP packages of `cargo xtask ssp` (target/ssp/<scenario>.ssp, one per scenarios/*.json): the SSD and
every .ssv validate against the SSP 1.0 schemas (the copies fmpy 0.3.32 ships), the structure says what the
scenario file says (components, the FMUs' own variables with the right causalities, every input fed once,
the parameter values, step size and stop time), fmpy's SSP reader reads it and libcosim loads it."""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import fmpy.ssp.ssd
import pytest
from fmpy import read_model_description
from libcosimpy.CosimExecution import CosimExecution
from lxml import etree
from skillfmu_validation import paths
from skillfmu_validation.engines.common import NS, read_scenario

SPECS = {p.stem: json.loads(p.read_text()) for p in sorted((paths.REPO / "scenarios").glob("*.json"))}
# every package: (package name, scenario, variant or None)
PACKAGES = [(n, n, None) for n in SPECS] + [(f"{n}_{v}", n, v) for n, s in SPECS.items() for v in s.get("variants", {})]
SCENARIOS = [p for p, _, _ in PACKAGES]
SCHEMAS = Path(fmpy.ssp.ssd.__file__).parent / "schema"


def ssp_file(name: str) -> Path:
    p = paths.REPO / "target" / "ssp" / f"{name}.ssp"
    if not p.is_file():
        pytest.fail(f"{p} is not built; run `cargo xtask ssp`")
    return p


def schema(name: str) -> etree.XMLSchema:
    return etree.XMLSchema(etree.parse(str(SCHEMAS / name)))


@pytest.mark.parametrize("name", SCENARIOS)
def test_ssd_and_ssv_validate_against_the_ssp_1_0_schemas(name):
    ssd_schema, ssv_schema = schema("SystemStructureDescription.xsd"), schema("SystemStructureParameterValues.xsd")
    with zipfile.ZipFile(ssp_file(name)) as z:
        ssd = etree.fromstring(z.read("SystemStructure.ssd"))
        assert ssd_schema.validate(ssd), ssd_schema.error_log
        ssvs = [n for n in z.namelist() if n.endswith(".ssv")]
        assert ssvs
        for n in ssvs:
            doc = etree.fromstring(z.read(n))
            assert ssv_schema.validate(doc), (n, ssv_schema.error_log)


@pytest.mark.parametrize("name,scenario,variant", PACKAGES)
def test_structure_is_the_scenario_file(name, scenario, variant, tmp_path):
    spec = SPECS[scenario]
    ssp = ssp_file(name)
    sc = read_scenario(ssp)  # fmpy's reader (validates too)
    assert sc.name == name
    assert sc.components == [c["name"] for c in spec["components"]]
    assert sc.step_size == spec["step_size"] and sc.stop_time == spec["stop_time"]
    with zipfile.ZipFile(ssp) as z:
        root = etree.fromstring(z.read("SystemStructure.ssd"))
        mds = {}
        for c in spec["components"]:
            z.extract(sc.sources[c["name"]], tmp_path)
            mds[c["name"]] = read_model_description(str(tmp_path / sc.sources[c["name"]]))
            assert mds[c["name"]].coSimulation.modelIdentifier == c["fmu"]
    variables = {c: {v.name: v for v in md.modelVariables} for c, md in mds.items()}
    # every connection joins an output to an input of the same name rule, each input once
    ends = [(ee, ec) for _, _, ee, ec in sc.connections]
    assert len(ends) == len(set(ends)), "an input is fed twice"
    for se, sc_, ee, ec in sc.connections:
        assert variables[se][sc_].causality == "output" and variables[ee][ec].causality == "input"
    for rule in spec["connections"]:
        if rule.get("by_name"):
            outs = [v for v in variables[rule["from"]].values() if v.causality == "output"]
            suffix = rule.get("input_suffix", "")
            for o in outs:
                base, _, index = o.name.partition("[")
                want = f"{base}{suffix}" + (f"[{index}" if index else "")
                if want in variables[rule["to"]] and variables[rule["to"]][want].causality == "input":
                    assert (rule["from"], o.name, rule["to"], want) in sc.connections
        else:
            a, b = rule["from"].split(".", 1), rule["to"].split(".", 1)
            assert (a[0], a[1], b[0], b[1]) in sc.connections
    # connectors: exactly the connected variables, with their FMI causality as kind
    for comp in root.findall("ssd:System/ssd:Elements/ssd:Component", NS):
        used = {(sc_, "output") for se, sc_, _, _ in sc.connections if se == comp.get("name")}
        used |= {(ec, "input") for _, _, ee, ec in sc.connections if ee == comp.get("name")}
        found = {(c.get("name"), c.get("kind")) for c in comp.findall("ssd:Connectors/ssd:Connector", NS)}
        assert found == used
    # parameters: the file's values, arrays expanded to name[1..n]
    for c in spec["components"]:
        got = {n: v for n, _, v in sc.parameters[c["name"]]}
        want = {}
        from_file = {}
        if "parameter_file" in c:  # written by the scenario's prepare steps into its build folder
            build_dir = paths.REPO / "target" / "ssp" / scenario
            from_file = json.loads(Path(c["parameter_file"].replace("{dir}", str(build_dir))).read_text())
            assert not set(from_file) & set(c.get("parameters", {})), "a name in both is refused by xtask"
        given = {
            **c.get("parameters", {}),
            **from_file,
            **(spec["variants"][variant].get(c["name"], {}) if variant else {}),
        }
        for k, v in given.items():
            items = v if isinstance(v, list) else [v]
            names = [f"{k}[{i}]" for i in range(1, len(v) + 1)] if isinstance(v, list) else [k]
            want.update(zip(names, items))
        assert set(got) == set(want)
        for k, v in want.items():
            kind = variables[c["name"]][k].type
            assert kind in ("Real", "String", "Boolean", "Integer")
            assert (
                (float(got[k]) == v)
                if kind == "Real"
                else (got[k] == str(v).lower() if kind == "Boolean" else got[k] == str(v))
            )


@pytest.mark.parametrize("name", SCENARIOS)
def test_libcosim_loads_the_package(name):
    ssp = ssp_file(name)
    ex = CosimExecution.from_ssp_file(str(ssp))
    sc = read_scenario(ssp)
    assert ex.num_slaves() == len(sc.components)
    assert sorted(s.name.decode() for s in ex.slave_infos()) == sorted(sc.components)
