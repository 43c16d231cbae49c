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
