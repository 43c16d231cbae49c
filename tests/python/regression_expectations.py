"""Helpers of the test_regression_expectations*.py files: a golden-trace case's tables (tests/regression/README.md)
and the value every input or parameter had at each row (the row's inputs.csv column, else parameters.csv,
else the start value in the packaged FMU's modelDescription), so that a recomputation follows the case's own
files and stays valid after a re-record."""

from __future__ import annotations

import csv
import math
from functools import cached_property
from pathlib import Path

import numpy as np
from fmpy import read_model_description
from skillfmu_validation import paths
from test_regression import read_table

REGRESSION = paths.REPO / "tests" / "regression"


def table(path: Path) -> dict[str, np.ndarray]:
    head, body = read_table(path)
    return {h: body[:, i] for i, h in enumerate(head)}


def parameters(case: Path) -> dict[str, float | str]:
    p = case / "parameters.csv"
    if not p.is_file():
        return {}
    with open(p, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")][1:]
    out: dict[str, float | str] = {}
    for k, v in rows:
        try:
            out[k.strip()] = float(v)
        except ValueError:
            out[k.strip()] = v.strip()
    return out


def vec(d: dict, name: str, n: int, default=None) -> np.ndarray:
    return np.array([d.get(f"{name}[{i}]", None if default is None else default[i - 1]) for i in range(1, n + 1)])


def stack(d: dict, name: str, n: int) -> np.ndarray:
    return np.stack([d[f"{name}[{i}]"] for i in range(1, n + 1)], axis=1)


def start_values(model: str) -> dict[str, str]:
    """The start attribute of every variable of target/fmu/<model>.fmu (text: Strings stay text)."""
    md = read_model_description(str(paths.fmu_file(model)))
    return {v.name: v.start for v in md.modelVariables if v.start is not None}


class Case:
    """tests/regression/<model>/<name>: inputs (`inp`), expected outputs (`exp`), parameters (`par`)."""

    def __init__(self, model: str, name: str):
        self.dir = REGRESSION / model / name
        self.model = model
        self.inp, self.exp, self.par = (
            table(self.dir / "inputs.csv"),
            table(self.dir / "expected.csv"),
            parameters(self.dir),
        )
        self.n = len(self.inp["time"])

    @cached_property
    def start(self) -> dict[str, str]:
        return start_values(self.model)

    def value(self, name: str) -> float | str:
        """A parameter that is not an inputs.csv column (parameters.csv, else its start value; Booleans 0/1)."""
        v = self.par.get(name, self.start[name])
        if v in ("true", "false"):
            return float(v == "true")
        try:
            return float(v)
        except ValueError:
            return v

    def col(self, name: str) -> np.ndarray:
        """The value of an input or tunable parameter at every row."""
        return self.inp[name] if name in self.inp else np.full(self.n, float(self.value(name)))

    def cols(self, name: str, m: int) -> np.ndarray:
        return np.stack([self.col(f"{name}[{i}]") for i in range(1, m + 1)], axis=1)

    def steps(self) -> np.ndarray:
        """h_k = t_{k+1} - t_k, the last row repeating the previous h (tests/regression/README.md)."""
        t = self.inp["time"]
        return np.diff(np.append(t, 2 * t[-1] - t[-2]))


def episodes(flags: np.ndarray) -> int:
    """Rising edges of boolean columns (rows × channels), a flag already set at row 0 counting as one."""
    f = np.asarray(flags, bool)
    return int(f[:1].sum() + (f[1:] & ~f[:-1]).sum())


def dexp_inv(phi: np.ndarray, w: np.ndarray) -> np.ndarray:
    """docs/methods.md Conventions: φ̇ = dexp⁻¹_φ(ω) on SO(3), Taylor series below θ = 1e-4."""
    th = np.linalg.norm(phi)
    k = 1.0 / 12 + th * th / 720 if th < 1e-4 else (1 - (th / 2) / np.tan(th / 2)) / th**2
    return w - 0.5 * cross(phi, w) + k * cross(phi, cross(phi, w))


def quarter_tangent(phi: np.ndarray, phi_dot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """§E.2: u = tan(θ/4) n̂ = g(θ) φ and u̇ = g φ̇ + (g'(θ)/θ)(φ·φ̇) φ, g(θ) = tan(θ/4)/θ (series below 1e-3 rad),
    for the base-frame relative rotation φ = θ n̂ = 2 log(q₂ q̄₁)."""
    th = np.linalg.norm(phi)
    if th > 1e-3:
        g, g_d = np.tan(th / 4) / th, ((th / 4) / np.cos(th / 4) ** 2 - np.tan(th / 4)) / th**3
    else:
        g, g_d = 0.25 + th * th / 192, 1.0 / 96
    return g * phi, g * phi_dot + g_d * (phi @ phi_dot) * phi


# The quaternion algebra of docs/methods.md Conventions on single (w, x, y, z) arrays, written out: the step
# loops of the DMP reference call it ~10⁵ times, where scipy's Rotation (skillfmu_validation.geometry) and
# np.cross cost 10–30 µs per call.
def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product a ⊗ b."""
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]
    )


def qconj(q: np.ndarray) -> np.ndarray:
    return np.array([q[0], -q[1], -q[2], -q[3]])


def qexp(r: np.ndarray) -> np.ndarray:
    """exp r = (cos‖r‖, sin‖r‖ r/‖r‖), the series of sin‖r‖/‖r‖ below ‖r‖ = 1e-4."""
    n = math.sqrt(r @ r)
    s = 1.0 - n * n / 6 if n < 1e-4 else math.sin(n) / n
    return np.array([math.cos(n), s * r[0], s * r[1], s * r[2]])


def rotvec_between(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """2 log(a ⊗ b̄) with the shortest-rotation flip: the base-frame rotation vector taking b to a."""
    q = qmul(a, qconj(b))
    q = q if q[0] >= 0 else -q
    n = math.sqrt(q[1:] @ q[1:])
    return np.zeros(3) if n == 0 else 2 * math.atan2(n, q[0]) * q[1:] / n
