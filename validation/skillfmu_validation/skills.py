"""The skill-learning CLI from Python: write demonstration CSVs, run `skillfmu learn dmp` and
`skillfmu rollout`, read the rollout back (issue 4 item 2).

Everything numerical is done by the compiled Rust CLI; this module only moves files and parses CSV.
CSV values are written with 17 significant digits (lossless for float64); the CLI prints
shortest round-trip floats, so no precision is lost either way.

    write_demo(path, t, {"x": ..., "y": ..., "z": ...})
    model = learn([a.csv, b.csv], out, forcing="gpr", scaling="none")   -> the model file as a dict
    r = rollout(model_path, out, goal=[...], duration=...)              -> {column: np.ndarray}
"""

from __future__ import annotations

import json
import subprocess
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from .rust_model import cli_path


class CliError(RuntimeError):
    """The CLI exited non-zero; the message holds the command and its stderr."""


def write_demo(path: Path, t: np.ndarray, columns: Mapping[str, np.ndarray]) -> Path:
    """A demonstration CSV: header `t,<columns in the given order>`, one sample per row."""
    t = np.asarray(t, float)
    cols = [t] + [np.asarray(v, float) for v in columns.values()]
    for name, v in zip(columns, cols[1:]):
        if v.shape != t.shape:
            raise ValueError(f"column {name}: shape {v.shape}, t has {t.shape}")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savetxt(path, np.column_stack(cols), delimiter=",", header=",".join(["t", *columns]), comments="", fmt="%.17g")
    return path


def run(args: Sequence[str]) -> subprocess.CompletedProcess:
    cmd = [str(cli_path()), *map(str, args)]
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        raise CliError(f"{' '.join(cmd)} failed ({proc.returncode}):\n{proc.stderr.strip()}")
    return proc


def learn(
    demos: Sequence[Path],
    out: Path,
    *,
    forcing: str = "lwr",
    basis: int | None = None,
    scaling: str | None = None,
    orientation: str | None = None,
    gpr_support: int | None = None,
    emg: Mapping[str, object] | None = None,
) -> dict:
    """`skillfmu learn dmp`; returns the written model file as a dict. `emg`: window, eta, kmin, kmax."""
    args = ["learn", "dmp"]
    for d in demos:
        args += ["--demo", d]
    args += ["--forcing", forcing]
    if basis is not None:
        args += ["--basis", basis]
    if scaling is not None:
        args += ["--scaling", scaling]
    if orientation is not None:
        args += ["--orientation", orientation]
    if gpr_support is not None:
        args += ["--gpr-support", gpr_support]
    for key, value in (emg or {}).items():
        args += [f"--emg-{key}", ",".join(f"{v:.17g}" for v in np.atleast_1d(value))]
    args += ["--out", out]
    run(args)
    return json.loads(Path(out).read_text())


def read_csv(path: Path) -> dict[str, np.ndarray]:
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {n: data[:, i] for i, n in enumerate(names)}


def rollout(
    model: Path,
    out: Path,
    *,
    dt: float | None = None,
    goal: Sequence[float] | None = None,
    tau: float | None = None,
    duration: float | None = None,
) -> dict[str, np.ndarray]:
    """`skillfmu rollout`; returns the CSV columns (t, x.., q.., k_.., j.., phase) as arrays."""
    args = ["rollout", "--model", model]
    if dt is not None:
        args += ["--dt", f"{dt:.17g}"]
    if goal is not None:
        args += ["--goal", ",".join(f"{g:.17g}" for g in goal)]
    if tau is not None:
        args += ["--tau", f"{tau:.17g}"]
    if duration is not None:
        args += ["--duration", f"{duration:.17g}"]
    args += ["--out", out]
    run(args)
    return read_csv(Path(out))


def interp_rows(t_query: np.ndarray, t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Linear interpolation of the rows of y (len(t) × d) at t_query."""
    y = np.asarray(y, float)
    if y.ndim == 1:
        return np.interp(t_query, t, y)
    return np.column_stack([np.interp(t_query, t, y[:, i]) for i in range(y.shape[1])])
