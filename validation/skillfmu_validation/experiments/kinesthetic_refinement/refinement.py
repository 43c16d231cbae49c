"""§D.3 refinement of the demonstration table from an executed pass (docs/methods.md §D.3), by the
product's own update: `skillfmu refine` (controllers::dmp::refinement). tests/python/test_d3_update.py
checks it against an independent numpy transcription."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from ... import skills
from .nominal import NU_UPDATE_MIN, ZETA, Table

POSE = ("x", "y", "z", "qw", "qx", "qy", "qz")


def _write(path: Path, names: list[str], cols) -> None:
    np.savetxt(path, np.column_stack(cols), delimiter=",", header=",".join(names), comments="", fmt="%.17g")


def _names(prefix: str) -> list[str]:
    return [f"{prefix}.{c}" for c in POSE]


def d3_update(
    table: Table,
    te: np.ndarray,
    exec_p1,
    exec_q1,
    exec_p2,
    exec_q2,
    dmp_p1,
    dmp_q1,
    dmp_p2,
    dmp_q2,
    zeta: float = ZETA,
    orthogonal: bool = True,
    nu=None,
    tangent=None,
    valid=None,
) -> tuple[Table, np.ndarray]:
    """Apply §D.3 with one pass's samples (demonstration time te per sample) to the table samples
    inside [min te, max te] of the samples with |nu| >= NU_UPDATE_MIN (nu given; at the turning points
    the DMP stands nearly still while the robot's transient settles: no information about where the
    operator wants the path). orthogonal: the position deviation's component along the path tangent
    (the streamed path's world direction, `tangent`) is dropped. Returns the new table and the mask of
    updated samples."""
    with tempfile.TemporaryDirectory() as work:
        work = Path(work)
        _write(
            work / "table.csv",
            ["t", *_names("arm1"), *_names("arm2")],
            [table.t, table.p1, table.q1, table.p2, table.q2],
        )
        names, cols = ["te"], [np.asarray(te, float)]
        if nu is not None:
            names.append("nu")
            cols.append(np.asarray(nu, float))
            if valid is not None:
                names.append("valid")
                cols.append(np.asarray(valid, bool).astype(float))
        if tangent is not None:
            names += ["tangent.x", "tangent.y", "tangent.z"]
            cols.append(np.asarray(tangent, float))
        for arm, ep, eq, dp, dq in ((1, exec_p1, exec_q1, dmp_p1, dmp_q1), (2, exec_p2, exec_q2, dmp_p2, dmp_q2)):
            names += _names(f"arm{arm}.exec") + _names(f"arm{arm}.dmp")
            cols += [np.asarray(a, float) for a in (ep, eq, dp, dq)]
        _write(work / "pass.csv", names, cols)
        args = ["refine", "--table", work / "table.csv", "--pass", work / "pass.csv", "--zeta", repr(float(zeta))]
        args += ["--nu-min", repr(NU_UPDATE_MIN), "--out", work / "new.csv"] + (["--orthogonal"] if orthogonal else [])
        skills.run(args)
        got = np.genfromtxt(work / "new.csv", delimiter=",", names=True)
    new = table.copy()
    for arm, (P, Q) in ((1, (new.p1, new.q1)), (2, (new.p2, new.q2))):
        P[:] = np.column_stack([got[f"arm{arm}{c}"] for c in POSE[:3]])
        Q[:] = np.column_stack([got[f"arm{arm}{c}"] for c in POSE[3:]])
    return new, got["updated"].astype(bool)
