"""Every packaged FMU stepped by libcosim (libcosimpy, pinned) with the outputs fmpy gives.

1. The regression cases tests/regression/<Model>/<case>/ replayed in libcosim, the FMU the only slave
   (skillfmu_validation.engines.replay_libcosim: parameters.csv and the first row as initial values, each
   row through the override manipulator before its step, the outputs after it; in a child process, since
   libcosim ends its process on an fmi2Error during initialization), compared with fmpy's
   replay of the same case (test_regression.replay) and with expected.csv under the case's tolerances.
   libcosim's grid is start + k·step in integer ns, given to the FMU as t_k = ns/1e9 and
   h = t_{k+1} − t_k. On a case's rows 0..N−2 these are the doubles fmpy gets (the CSV's t_k and
   t_{k+1} − t_k: asserted), so the outputs must be bit-identical; on the last row fmpy repeats the
   previous h while libcosim steps to start + N·step, a relative step difference δ = |Δh|/h (6.3e-14 at
   7 ms, 0 at 1 ms), and the bound there is δ·max_k|y_k| per output. Measured: the largest differences
   3.1e-17 (BimanualDmp/nominal arm1.omegadot[3], bound 5.9e-14) and 2.3e-17 (BimanualDmp/goal_override
   arm2.omegadot[3], bound 7.3e-13); the largest ratio to the bound 0.41, on nominal's arm1.omegadot[2], a
   column of round-off size (max |y| 1.8e-13): 4.6e-27 against 1.2e-26; 0 on every other case, also on
   PdBaseline/gain_change and SymmetricProMp/seeded_sample where δ = 4.4e-14.
   Cases with a varying step size (CartesianDmp/speed_reversal, BimanualDmp/reversal) are skipped:
   libcosim's fixed-step algorithm steps a slave with one step size (its decimation factor is fixed).
2. Every FMU, with regression cases or without (the 6-joint builds, MujocoPlantBimanual), run
   0.2 s at its DefaultExperiment stepSize with default parameters (JointQuintic: t_start = 0, its motion
   starts at 2 s by default) and constant inputs (their start values; the plants: 1 N·m on every joint
   and a 5 N downward push) in libcosim and in fmpy on libcosim's grid of doubles: outputs bit-identical
   (bound 0, measured 0). At these inputs the outputs of PdBaseline, PdBaseline6 and BimanualImpedance stay
   constant (a fixed operating point); those of the other nine move.
"""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import read_model_description
from skillfmu_validation.engines.replay_libcosim import NS, fixed_grid, replay_isolated
from skillfmu_validation.fmu_io import OpenFmu
from test_regression import REGRESSION, TypedPort, cases, initialize, number_or_text, read_rows, read_table
from test_regression import replay as fmpy_replay

SHORT_RUN = 0.2  # s
PLANT_TAU = 1.0  # N·m on every joint
PLANT_PUSH_Z = -5.0  # N, push.f[3]
# Parameters other than the defaults: JointQuintic's default motion starts at t_start = 2 s.
SHORT_RUN_PARAMS = {"JointQuintic": {"t_start": 0.0}}


def read_case(case):
    in_names, inputs = read_table(case / "inputs.csv")
    out_names, expected = read_table(case / "expected.csv")
    params_file = case / "parameters.csv"
    params = {r[0]: number_or_text(r[1]) for r in read_rows(params_file)} if params_file.exists() else {}
    # a text value "./file" names a file of the case directory, as in test_regression.replay
    params = {
        k: str((case / v[2:]).resolve()) if isinstance(v, str) and v.startswith("./") else v for k, v in params.items()
    }
    return in_names[1:], inputs, out_names[1:], expected, params


@pytest.mark.parametrize("case", cases(), ids=lambda c: "none" if c is None else f"{c.parent.name}/{c.name}")
def test_regression_case_in_libcosim(case, fmu_file):
    if case is None:
        pytest.fail(f"no regression cases under {REGRESSION}/<Model>/<case>/")
    fmu = fmu_file(case.parent.name)
    in_names, inputs, out_names, expected, params = read_case(case)
    t = inputs[:, 0]
    grid = fixed_grid(t)
    if isinstance(grid, str):
        pytest.skip(f"{case.parent.name}/{case.name}: {grid}")
    start, step = grid
    times, got = replay_isolated(fmu, start, step, params, in_names, inputs[:, 1:], out_names)
    n = len(t)
    assert np.array_equal(times, start + step * np.arange(1, n + 1)), "libcosim's step times"

    # libcosim's doubles against the case's (fmpy's): equal on every step but the last.
    t_lc = (start + step * np.arange(n + 1)) / NS
    h_lc = np.diff(t_lc)
    h_case = np.diff(t)
    assert np.array_equal(t_lc[:n], t), "libcosim's t_k differ from the case's"
    assert np.array_equal(h_lc[: n - 1], h_case), "libcosim's step sizes differ from the case's"
    delta = abs(h_lc[-1] - h_case[-1]) / h_case[-1]

    names, _, fmpy_got, tol = fmpy_replay(fmu, case)
    assert names[1:] == out_names
    fm = fmpy_got[:, 1:]
    diff = np.abs(got - fm)
    assert np.array_equal(got[:-1], fm[:-1]), (
        f"libcosim differs from fmpy before the last row: max {diff[:-1].max():.3g} "
        f"in {out_names[int(np.argmax(diff[:-1].max(axis=0)))]}"
    )
    bound = delta * np.abs(fm).max(axis=0)
    worst = int(np.argmax(diff[-1] - bound))
    assert (diff[-1] <= bound).all(), (
        f"last row: libcosim - fmpy = {diff[-1, worst]:.3g} in {out_names[worst]} "
        f"above δ·max|y| = {bound[worst]:.3g} (δ = {delta:.3g})"
    )

    a = np.array([tol[n][0] for n in out_names])
    r = np.array([tol[n][1] for n in out_names])
    allowed = a + r * np.abs(expected[:, 1:])
    allowed[-1] += bound
    bad = np.abs(got - expected[:, 1:]) > allowed
    if bad.any():
        k, j = np.argwhere(bad)[0]
        pytest.fail(
            f"{case}: libcosim's first divergence in {out_names[j]} at t = {float(expected[k, 0])!r}: "
            f"expected {float(expected[k, j + 1])!r}, got {float(got[k, j])!r}; {int(bad.sum())} value(s)"
        )


def start_number(v) -> float:
    """A Real, Integer or Boolean start value as a number (Booleans 0/1)."""
    if v.type == "Boolean":
        return float(str(v.start).lower() in ("true", "1"))
    return float(v.start)


def constant_inputs(md) -> dict[str, float]:
    """Start values; on the MuJoCo plants a constant torque on every joint and a downward push."""
    values = {v.name: start_number(v) for v in md.modelVariables if v.causality == "input"}
    if md.coSimulation.modelIdentifier.startswith("MujocoPlant"):
        for name in values:
            if name.split(".")[-1].startswith("tau["):
                values[name] = PLANT_TAU
        values["push.f[3]"] = PLANT_PUSH_Z
    return values


def fmpy_run(
    fmu, t: np.ndarray, params: dict[str, float], in_names: list[str], row: np.ndarray, out_names: list[str]
) -> np.ndarray:
    """Steps t_k -> t_{k+1} with the same inputs before every step; the outputs after each step."""
    got = np.empty((len(t) - 1, len(out_names)))
    with OpenFmu(fmu, instance_name=fmu.stem) as f:
        initialize(f, float(t[0]), params)
        ins, outs = TypedPort(f, in_names), TypedPort(f, out_names)
        for k in range(len(t) - 1):
            ins.set(f.fmu, row)
            f.fmu.doStep(float(t[k]), float(t[k + 1] - t[k]))
            outs.get(f.fmu, got[k])
    return got


def test_short_run_in_libcosim_and_fmpy(fmu_path):
    md = read_model_description(str(fmu_path))
    h = md.defaultExperiment.stepSize
    step = round(float(h) * NS)
    assert step == float(h) * NS, f"{fmu_path.name}: DefaultExperiment stepSize {h} is not whole nanoseconds"
    n = round(SHORT_RUN * NS / step)
    inputs = constant_inputs(md)
    in_names = list(inputs)
    row = np.array([inputs[k] for k in in_names])
    out_names = [v.name for v in md.modelVariables if v.causality == "output"]
    params = SHORT_RUN_PARAMS.get(fmu_path.stem, {})
    times, got = replay_isolated(fmu_path, 0, step, params, in_names, np.tile(row, (n, 1)), out_names)
    assert times[-1] == n * step
    fm = fmpy_run(fmu_path, np.arange(n + 1) * step / NS, params, in_names, row, out_names)
    assert np.isfinite(fm).all()
    diff = np.abs(got - fm)
    assert np.array_equal(got, fm), (
        f"{fmu_path.name}: libcosim - fmpy up to {diff.max():.3g} in {out_names[int(np.argmax(diff.max(axis=0)))]}"
    )
