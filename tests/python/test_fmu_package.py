"""Every packaged .fmu in target/fmu/: fmpy's validator finds no problem, and it simulates
standalone with finite outputs."""

from __future__ import annotations

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu


def test_validate_fmu_reports_no_problems(fmu_path):
    problems = validate_fmu(str(fmu_path))
    for p in problems:
        print(f"{fmu_path.name}: {p}")
    assert problems == []


def test_simulates_standalone_with_finite_outputs(fmu_path):
    md = read_model_description(str(fmu_path))
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    assert outputs, f"{fmu_path.name} declares no outputs"
    res = simulate_fmu(
        str(fmu_path), fmi_type="CoSimulation", stop_time=1.0, step_size=0.001, output_interval=0.001, output=outputs
    )
    assert len(res) == 1001 and res["time"][-1] == 1.0
    for name in outputs:
        assert np.isfinite(res[name]).all(), f"{fmu_path.name}: {name} is not finite"


def test_the_packed_library_is_lean_and_its_glibc_floor_is_the_stated_one(fmu_path, tmp_path):
    """No debug info in the packed binary (it stays in target/fmu-symbols/), and the newest glibc symbol
    version it needs is within README's stated floor (glibc 2.17: linked by zig, xtask/src/portable.rs;
    measured: GLIBC_2.15 is the newest it references; the host toolchain's build needs 2.34)."""
    import re
    import subprocess
    import zipfile

    md = read_model_description(str(fmu_path))
    so = tmp_path / "lib.so"
    with zipfile.ZipFile(fmu_path) as z:
        so.write_bytes(z.read(f"binaries/linux64/{md.coSimulation.modelIdentifier}.so"))
    sections = subprocess.run(["readelf", "-S", "-W", str(so)], capture_output=True, text=True, check=True).stdout
    assert ".debug_info" not in sections and ".gnu_debuglink" in sections
    assert so.stat().st_size < 10e6, so.stat().st_size  # measured 6.2 MB (30 MB with debug info)
    symbols = subprocess.run(["objdump", "-T", str(so)], capture_output=True, text=True, check=True).stdout
    versions = {tuple(int(x) for x in v.split(".")) for v in re.findall(r"GLIBC_(\d+(?:\.\d+)+)", symbols)}
    assert max(versions) <= (2, 17), max(versions)
