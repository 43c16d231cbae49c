"""Replay tests/regression/<Model>/<case>/ through the packaged target/fmu/<Model>.fmu (fmpy).

Case format (the same as importer/src/regression.rs, which the Rust tests use):
inputs.csv (time,<inputs or tunable parameters>), parameters.csv (optional, name,value; set before
setupExperiment), expected.csv (time,<outputs>), tolerances.csv (name,abs,rel).
At row k: set the row's values, doStep(t_k, h_k) with h_k = t_{k+1} - t_k (the last row repeats
the previous h), read the outputs and compare with expected row k, whose time column is t_k + h_k
(the outputs are direct feed-through of the inputs at t_k). Pass: |got - exp| <= abs + rel |exp|.
Boolean and Integer inputs, parameters and outputs are numbers in the CSV files (0/1 for Booleans).
This replays through fmpy, independently of the Rust importer.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
from skillfmu_validation import paths
from skillfmu_validation.fmu_io import OpenFmu

REGRESSION = paths.REPO / "tests" / "regression"


def cases():
    found = sorted(p.parent for p in REGRESSION.glob("*/*/inputs.csv"))
    return found or [None]


def read_table(path: Path) -> tuple[list[str], np.ndarray]:
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].lstrip().startswith("#")]
    header, body = rows[0], rows[1:]
    return [h.strip() for h in header], np.array([[float(x) for x in r] for r in body], dtype=float)


def number_or_text(value: str) -> float | str:
    """parameters.csv values: a number for Real parameters, text for String ones (robot = none)."""
    try:
        return float(value)
    except ValueError:
        return value.strip()


def read_rows(path: Path) -> list[list[str]]:
    with open(path, newline="") as f:
        rows = [[x.strip() for x in r] for r in csv.reader(f) if r and not r[0].lstrip().startswith("#")]
    return rows[1:] if rows and rows[0][0] == "name" else rows


class TypedPort:
    """A fixed list of Real, Integer and Boolean variables set and read as one row of floats: the Reals
    through a RealPort, the Integer and Boolean ones (mode flags, counters) by value."""

    def __init__(self, fmu: OpenFmu, names: list[str]):
        by_name = {v.name: v for v in fmu.md.modelVariables}
        types = [by_name[n].type if n in by_name else None for n in names]
        bad = [(n, t) for n, t in zip(names, types) if t not in ("Real", "Integer", "Boolean")]
        if bad:
            raise TypeError(f"{fmu.md.modelName}: cannot replay {bad} (not a Real, Integer or Boolean variable)")
        self.idx = {t: [i for i, x in enumerate(types) if x == t] for t in ("Real", "Integer", "Boolean")}
        self.real = fmu.port([names[i] for i in self.idx["Real"]])
        self.vr = {t: [by_name[names[i]].valueReference for i in self.idx[t]] for t in ("Integer", "Boolean")}

    def set(self, f, row: np.ndarray) -> None:
        self.real.values[:] = row[self.idx["Real"]]
        self.real.set(f)
        if self.vr["Integer"]:
            f.setInteger(self.vr["Integer"], [round(float(x)) for x in row[self.idx["Integer"]]])
        if self.vr["Boolean"]:
            f.setBoolean(self.vr["Boolean"], [bool(x != 0) for x in row[self.idx["Boolean"]]])

    def get(self, f, out: np.ndarray) -> None:
        out[self.idx["Real"]] = self.real.get(f)
        if self.vr["Integer"]:
            out[self.idx["Integer"]] = f.getInteger(self.vr["Integer"])
        if self.vr["Boolean"]:
            out[self.idx["Boolean"]] = f.getBoolean(self.vr["Boolean"])


def initialize(fmu: OpenFmu, start_time: float, params: dict[str, float | str]) -> None:
    """parameters.csv (numbers by the variable's type, text for String ones) -> setupExperiment ->
    enter/exitInitializationMode."""
    numbers = [n for n, v in params.items() if not isinstance(v, str)]
    if numbers:
        TypedPort(fmu, numbers).set(fmu.fmu, np.array([params[n] for n in numbers], dtype=float))
    texts = {n: v for n, v in params.items() if isinstance(v, str)}
    if texts:
        by_name = {v.name: v for v in fmu.md.modelVariables}
        fmu.fmu.setString([by_name[n].valueReference for n in texts], list(texts.values()))
    fmu.fmu.setupExperiment(startTime=start_time)
    fmu.fmu.enterInitializationMode()
    fmu.fmu.exitInitializationMode()
    fmu.initialized = True


def replay(fmu_path: Path, case: Path):
    in_names, inputs = read_table(case / "inputs.csv")
    out_names, expected = read_table(case / "expected.csv")
    params = (
        {r[0]: number_or_text(r[1]) for r in read_rows(case / "parameters.csv")}
        if (case / "parameters.csv").exists()
        else {}
    )
    # a text value "./file" names a file of the case directory (tests/regression/README.md)
    params = {
        k: str((case / v[2:]).resolve()) if isinstance(v, str) and v.startswith("./") else v for k, v in params.items()
    }
    tol = {r[0]: (float(r[1]), float(r[2])) for r in read_rows(case / "tolerances.csv")}
    assert in_names[0] == "time" and out_names[0] == "time"
    missing = [n for n in out_names[1:] if n not in tol]
    assert not missing, f"{case}: no tolerance for {missing}"
    assert inputs.shape[0] == expected.shape[0] >= 2, f"{case}: inputs and expected row counts differ"
    t = inputs[:, 0]
    h = np.diff(t)
    assert (h > 0).all(), f"{case}: input times must increase strictly"
    h = np.append(h, h[-1])
    np.testing.assert_allclose(
        expected[:, 0], t + h, rtol=0, atol=1e-12, err_msg=f"{case}: expected.csv time must be t_k + h_k"
    )

    got = np.empty_like(expected)
    got[:, 0] = expected[:, 0]
    with OpenFmu(fmu_path, instance_name=case.name) as fmu:
        initialize(fmu, float(t[0]), params)
        ins, outs = TypedPort(fmu, in_names[1:]), TypedPort(fmu, out_names[1:])
        for k in range(len(t)):
            ins.set(fmu.fmu, inputs[k, 1:])
            fmu.fmu.doStep(float(t[k]), float(h[k]))
            outs.get(fmu.fmu, got[k, 1:])
    return out_names, expected, got, tol


@pytest.mark.parametrize("case", cases(), ids=lambda c: "none" if c is None else f"{c.parent.name}/{c.name}")
def test_regression_case(case, fmu_file):
    if case is None:
        pytest.fail(f"no regression cases under {REGRESSION}/<Model>/<case>/")
    fmu_path = fmu_file(case.parent.name)
    names, expected, got, tol = replay(fmu_path, case)
    a = np.array([tol[n][0] for n in names[1:]])
    r = np.array([tol[n][1] for n in names[1:]])
    bad = np.abs(got[:, 1:] - expected[:, 1:]) > a + r * np.abs(expected[:, 1:])
    if bad.any():
        k, j = np.argwhere(bad)[0]  # row-major: earliest time first, then column order
        pytest.fail(
            f"{case}: first divergence in {names[j + 1]} at t = {float(expected[k, 0])!r}: "
            f"expected {float(expected[k, j + 1])!r}, got {float(got[k, j + 1])!r} "
            f"(abs {float(a[j])!r}, rel {float(r[j])!r}); {int(bad.sum())} value(s) out of tolerance"
        )
