"""The Rust robot model (controllers crate) evaluated from Python through the `skillfmu robot eval` CLI.

One process call evaluates a whole batch of states, so a 1000-state cross-check costs one start-up.
The values come from the compiled Rust code, not from a Python copy of its formulas: that is the
point of the cross-check. JSON floats are printed by Rust with shortest round-trip formatting, so
no precision is lost on the way.

    states: (K, 3, n) or three (K, n) arrays q, qd, qdd
    -> dict of numpy arrays: tool (K,4,4), frames (K,n,4,4), jacobian (K,6,n), jdot_qdot (K,6),
       mass (K,n,n), coriolis (K,n), gravity (K,n), rnea (K,n)
"""

from __future__ import annotations

import json
import os
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from . import paths

CLI = Path(os.environ.get("SKILLFMU_CLI", paths.REPO / "target" / "release" / "skillfmu"))


def cli_path() -> Path:
    if not CLI.is_file():
        raise FileNotFoundError(f"{CLI} does not exist (build it with `cargo build --release -p skillfmu-cli`)")
    return CLI


def eval_file(description: str | Path, q, qd, qdd) -> dict[str, np.ndarray]:
    q, qd, qdd = (np.atleast_2d(np.asarray(x, float)) for x in (q, qd, qdd))
    k, n = q.shape
    states = [{"q": q[i].tolist(), "qd": qd[i].tolist(), "qdd": qdd[i].tolist()} for i in range(k)]
    proc = subprocess.run(
        [str(cli_path()), "robot", "eval", "--robot", str(description)],
        input=json.dumps(states),
        capture_output=True,
        text=True,
        check=False,
    )
    if proc.returncode != 0:
        raise RuntimeError(f"skillfmu robot eval --robot {description} failed ({proc.returncode}): {proc.stderr}")
    out = json.loads(proc.stdout)
    if len(out) != k:
        raise RuntimeError(f"skillfmu robot eval returned {len(out)} results for {k} states")
    shapes = {
        "tool": (4, 4),
        "frames": (n, 4, 4),
        "jacobian": (6, n),
        "jdot_qdot": (6,),
        "mass": (n, n),
        "coriolis": (n,),
        "gravity": (n,),
        "rnea": (n,),
    }
    return {key: np.array([r[key] for r in out], float).reshape((k,) + shape) for key, shape in shapes.items()}


def eval_doc(doc: dict, q, qd, qdd) -> dict[str, np.ndarray]:
    """Evaluate a description given as a dict (e.g. an arm with a rig mount as `base`, or a deliberately
    perturbed copy) through a temporary JSON file."""
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / f"{doc['name']}.json"
        f.write_text(json.dumps(doc))
        return eval_file(f, q, qd, qdd)
