"""Shared helpers of the make_inputs.py scripts of tests/regression/<Model>/ (numpy only).

A script builds, for one case, the communication times, the input / tunable-parameter columns and the
parameters set at instantiation, and writes them with `write` as `<out_dir>/in.csv` and
`<out_dir>/params.csv`, the files `cargo xtask regress --record` reads. Numbers are written in Python's
shortest round-trip form, so the recorded inputs.csv holds exactly the values computed here.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np


def grid(h: float, n: int) -> np.ndarray:
    """n communication points 0, h, 2h, …, rounded to 12 decimals so that the CSV times are clean."""
    return np.round(np.arange(n) * h, 12)


def steps(pattern: list[float], n: int) -> np.ndarray:
    """n communication points whose step sizes cycle through `pattern` (variable step size)."""
    h = np.resize(np.asarray(pattern, dtype=float), n - 1)
    return np.round(np.concatenate([[0.0], np.cumsum(h)]), 12)


def smooth_bump(t: np.ndarray, t0: float, t1: float) -> np.ndarray:
    """0 outside [t0, t1], sin² rise and fall inside (C¹), peak 1 at the middle."""
    s = np.clip((t - t0) / (t1 - t0), 0.0, 1.0)
    return np.sin(np.pi * s) ** 2


def step_at(t: np.ndarray, t_switch: float, before, after) -> np.ndarray:
    """`before` for t < t_switch, `after` from t_switch on (zero-order hold per row)."""
    return np.where(t < t_switch, before, after).astype(float)


def quat_axis_angle(axis, angle: float) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a rotation by `angle` about `axis`."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    return np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * a])


def quat_mul(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product of (w, x, y, z) quaternions."""
    pw, pv = p[0], p[1:]
    qw, qv = q[0], q[1:]
    return np.concatenate([[pw * qw - pv @ qv], pw * qv + qw * pv + np.cross(pv, qv)])


def vector(columns: dict, name: str, values: np.ndarray) -> None:
    """Columns name[1] … name[n] from a (rows, n) array."""
    values = np.atleast_2d(values)
    for i in range(values.shape[1]):
        columns[f"{name}[{i + 1}]"] = values[:, i]


def constant(t: np.ndarray, value) -> np.ndarray:
    """(rows, n) array repeating `value` on every row."""
    return np.tile(np.asarray(value, dtype=float), (len(t), 1))


def write(out_dir: Path, t: np.ndarray, columns: dict, params: dict) -> None:
    """in.csv (time + columns, booleans as 0/1) and params.csv (name,value) in out_dir."""
    out_dir.mkdir(parents=True, exist_ok=True)
    names = list(columns)
    data = [np.asarray(columns[n], dtype=float) for n in names]
    for n, d in zip(names, data):
        if d.shape != t.shape or not np.isfinite(d).all():
            raise ValueError(f"column {n}: shape {d.shape} (want {t.shape}) or non-finite values")
    with open(out_dir / "in.csv", "w") as f:
        f.write(",".join(["time", *names]) + "\n")
        for k in range(len(t)):
            f.write(",".join(repr(float(x)) for x in [t[k], *(d[k] for d in data)]) + "\n")
    with open(out_dir / "params.csv", "w") as f:
        f.write("name,value\n")
        for n, v in params.items():
            f.write(f"{n},{v if isinstance(v, str) else repr(float(v))}\n")


def main(cases: dict[str, Callable[[], tuple[np.ndarray, dict, dict]]]) -> None:
    """`make_inputs.py <case> <out_dir>`: build the case and write in.csv and params.csv."""
    if len(sys.argv) != 3 or sys.argv[1] not in cases:
        sys.exit(f"usage: {sys.argv[0]} {'|'.join(cases)} <out_dir>")
    t, columns, params = cases[sys.argv[1]]()
    write(Path(sys.argv[2]), t, columns, params)
