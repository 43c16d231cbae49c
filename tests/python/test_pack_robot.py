"""`skillfmu pack PdBaseline|AdmittanceFtc --robot arm.json` and `pack BimanualImpedance --rig rig.json`:
the packed FMU controls the packed arm without any parameter set (the arm is the start value of
`robot` / `rig` in its modelDescription.xml and what the FMU reports and uses), names it on its
documentation page, and an arm in URDF form loads exactly like the DH one it restates
(tests/robots/lwr4_urdf.json = dh_to_urdf(robots/lwr4.json), kept equal by cli/tests/pack_robot.rs):
the gravity torques equal the nominal model's (`skillfmu robot eval` of robots/lwr4.json)."""

from __future__ import annotations

import json
import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from skillfmu_validation import paths, rust_model

URDF_ARM = paths.REPO / "tests" / "robots" / "lwr4_urdf.json"
N = 7


def pack(model: str, flag: str, description: Path, out: Path) -> str:
    proc = subprocess.run(
        [str(rust_model.cli_path()), "pack", model, flag, str(description), "--out", str(out)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    return proc.stderr


def names(base: str, n: int = N, prefix: str = "") -> list[str]:
    return [f"{prefix}{base}[{i}]" for i in range(1, n + 1)]


@pytest.fixture(scope="module")
def packed_pd(tmp_path_factory, fmu_file):
    fmu_file("PdBaseline")  # fails clearly when the base FMU is not built
    out = tmp_path_factory.mktemp("pack") / "PdLwr4Urdf.fmu"
    pack("PdBaseline", "--robot", URDF_ARM, out)
    return out


def test_the_packed_arm_is_the_default_and_named_on_the_documentation_page(packed_pd):
    md = read_model_description(str(packed_pd))
    robot = next(v for v in md.modelVariables if v.name == "robot")
    assert robot.start == "lwr4_urdf"
    with zipfile.ZipFile(packed_pd) as z:
        doc = z.read("documentation/index.html").decode()
        assert json.loads(z.read("resources/start_values.json")) == {"robot": "lwr4_urdf"}
        assert z.read("resources/robots/lwr4_urdf.json") == URDF_ARM.read_bytes()
        assert "resources/robots/wam.json" in z.namelist(), "the shipped arms stay"
    assert "<b>lwr4_urdf</b>" in doc and "7 joints (Urdf form)" in doc and "lwr4_urdf.json" in doc
    assert "gaz2016" in doc, "the description's sources are listed"


def test_gravity_torques_with_the_default_robot_are_the_nominal_models(packed_pd):
    """No `robot` set: the FMU reports and uses lwr4_urdf; with q = q_ref, qd = 0 and no saturation,
    tau = G0(q), which must equal G of the DH description it restates."""
    md = read_model_description(str(packed_pd))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    rng = np.random.default_rng(12)
    qs = rng.uniform(-2.0, 2.0, size=(5, N))
    nominal = rust_model.eval_file(paths.robot_file("lwr4"), qs, np.zeros_like(qs), np.zeros_like(qs))["gravity"]
    slave = FMU2Slave(
        guid=md.guid,
        unzipDirectory=extract(str(packed_pd)),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="packed",
    )
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.setReal([vr[n] for n in names("tau_max")], [1e6] * N)
    slave.enterInitializationMode()
    assert slave.getString([vr["robot"]]) == [b"lwr4_urdf"]
    slave.exitInitializationMode()
    worst = 0.0
    for q, g in zip(qs, nominal, strict=True):
        slave.setReal([vr[n] for n in names("q") + names("q_ref")], list(q) + list(q))
        tau = np.array(slave.getReal([vr[n] for n in names("tau")]))
        worst = max(worst, float(np.max(np.abs(tau - g) / np.maximum(np.abs(g), 1.0))))
    slave.reset()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    assert slave.getString([vr["robot"]]) == [b"lwr4_urdf"], "fmi2Reset returns to the packed default"
    slave.exitInitializationMode()
    slave.terminate()
    slave.freeInstance()
    print("max relative |tau - G| (URDF form in the FMU vs DH nominal):", worst)
    assert worst < 1e-12  # measured 8.9e-16 (the two forms agree to rounding)


def _run(fmu: Path, stop: float, outputs: list[str], start_values: dict | None = None):
    res = simulate_fmu(
        str(fmu),
        fmi_type="CoSimulation",
        stop_time=stop,
        step_size=0.001,
        output_interval=0.001,
        start_values=start_values or {},
        output=outputs,
    )
    return np.stack([res[n] for n in outputs], axis=1)


def test_admittance_ftc_runs_the_packed_arm_like_the_shipped_one(tmp_path, fmu_file):
    out = tmp_path / "AdmLwr4Urdf.fmu"
    pack("AdmittanceFtc", "--robot", URDF_ARM, out)
    q0 = {n: x for n, x in zip(names("q"), [0.1, 0.5, -0.2, -1.2, 0.1, 0.6, 0.0], strict=True)}
    outputs = names("tau") + names("q_cmd")
    packed = _run(out, 0.05, outputs, q0)
    shipped = _run(fmu_file("AdmittanceFtc"), 0.05, outputs, {**q0, "robot": "lwr4"})
    diff = float(np.max(np.abs(packed - shipped)))
    print("max |packed - shipped| over 50 steps:", diff)
    assert diff < 1e-11  # measured 1.1e-13 (N.m and rad; the forms differ in rounding only)


def test_a_rig_with_a_urdf_form_arm_beside_it(tmp_path, fmu_file):
    shutil.copy(URDF_ARM, tmp_path / "lwr4_urdf.json")
    rig = json.loads(paths.robot_file("rig_lwr2").read_text())
    rig["name"] = "rig_lwr2_urdf"
    for arm in rig["arms"]:
        arm["robot"] = "lwr4_urdf"
    (tmp_path / "my_rig.json").write_text(json.dumps(rig))
    out = tmp_path / "BiUrdf.fmu"
    pack("BimanualImpedance", "--rig", tmp_path / "my_rig.json", out)
    md = read_model_description(str(out))
    assert next(v for v in md.modelVariables if v.name == "rig").start == "rig_lwr2_urdf"
    with zipfile.ZipFile(out) as z:
        assert json.loads(z.read("resources/robots/rig_lwr2_urdf.json")) == rig
        assert z.read("resources/robots/lwr4_urdf.json") == URDF_ARM.read_bytes()
        doc = z.read("documentation/index.html").decode()
    assert "<code>arm1.</code> <b>lwr4_urdf</b>" in doc and "<code>arm2.</code> <b>lwr4_urdf</b>" in doc
    outputs = names("tau", prefix="arm1.") + names("tau", prefix="arm2.")
    packed = _run(out, 0.02, outputs)
    shipped = _run(fmu_file("BimanualImpedance"), 0.02, outputs, {"rig": "rig_lwr2"})
    diff = float(np.max(np.abs(packed - shipped)))
    print("max |packed - shipped| arm torques:", diff)
    assert diff < 1e-12  # measured 7.1e-15 N.m


def _sigma_profile(tmp_path: Path) -> Path:
    """A profile learned from synthetic samples: rel.Sigma[1] = 600 N/m for phase x > 0.5, 0 below."""
    x = np.linspace(0.01, 1.0, 400)
    cols = [f"abs.Sigma[{i}]" for i in range(1, 7)] + [f"rel.Sigma[{i}]" for i in range(1, 7)]
    rows = np.zeros((len(x), 12))
    rows[:, 6] = np.where(x > 0.5, 600.0, 0.0)
    csv = tmp_path / "samples.csv"
    csv.write_text(
        "phase,"
        + ",".join(cols)
        + "\n"
        + "\n".join(",".join(repr(float(v)) for v in [xi, *r]) for xi, r in zip(x, rows))
        + "\n"
    )
    out = tmp_path / "profile.json"
    cmd = [str(rust_model.cli_path()), "learn", "sigma-profile", "--samples", str(csv), "--out", str(out)]
    subprocess.run(cmd, check=True, capture_output=True)
    return out


def test_a_packed_sigma_profile_is_the_default_and_adapts_the_stiffness(tmp_path, fmu_file):
    from skillfmu_validation.experiments.peg_in_hole_assembly.scene import profile_eval

    profile = _sigma_profile(tmp_path)
    rigged = tmp_path / "BiUrdf.fmu"
    shutil.copy(URDF_ARM, tmp_path / "lwr4_urdf.json")
    rig = json.loads(paths.robot_file("rig_lwr2").read_text())
    rig["name"] = "rig_lwr2_urdf"
    (tmp_path / "my_rig.json").write_text(json.dumps(rig))
    pack("BimanualImpedance", "--rig", tmp_path / "my_rig.json", rigged)
    out = tmp_path / "BiProfile.fmu"
    proc = subprocess.run(
        [str(rust_model.cli_path()), "pack", "BimanualImpedance", "--sigma-profile", str(profile)]
        + ["--base", str(rigged), "--out", str(out)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    md = read_model_description(str(out))
    start = {v.name: v.start for v in md.modelVariables}
    assert start["sigma_profile"] == "sigma_profile.json" and start["rig"] == "rig_lwr2_urdf"  # both kept
    with zipfile.ZipFile(out) as z:
        assert z.read("resources/sigma_profile.json") == profile.read_bytes()
        assert json.loads(z.read("resources/start_values.json")) == {
            "rig": "rig_lwr2_urdf",
            "sigma_profile": "sigma_profile.json",
        }
    for x in (0.9, 0.2):
        k = _run(out, 0.002, ["rel.K[1]"], {"adapt_stiffness": True, "phase": x})[-1, 0]
        # §E.5: K = clip(kappa - Sigma(x), K_min, kappa), kappa 1000, K_min 100 (the FMU's defaults);
        # Sigma(x) recomputed from the profile file (the normalised RBF form)
        want = float(np.clip(1000.0 - profile_eval(profile, [x])[0, 6], 100.0, 1000.0))
        print("rel.K[1]", x, k, want)
        assert abs(k - want) <= 1e-9, (x, k, want)  # measured 1.1e-13 N/m (x = 0.9: K 399.74), 0.0 (x = 0.2)
    assert _run(out, 0.002, ["rel.K[1]"], {"adapt_stiffness": True, "phase": 0.9})[-1, 0] < 500.0


def test_a_corrupt_sigma_profile_is_refused_by_pack(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"sigma": {"basis": {"centres": [1.0], "widths": [1.0]}, "weights": [[1.0]]}}')
    proc = subprocess.run(
        [str(rust_model.cli_path()), "pack", "BimanualImpedance", "--sigma-profile", str(bad)]
        + ["--out", str(tmp_path / "x.fmu")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode != 0 and str(bad) in proc.stderr and "refused" in proc.stderr, proc.stderr
    assert not (tmp_path / "x.fmu").exists()
