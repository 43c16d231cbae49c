"""Side by side: `skillfmu learn dmp` + `skillfmu rollout` against movement_primitives 0.9.1's DMP
(issue 15 item 8) on one demonstration, with the same basis count, no amplitude scaling
(`--scaling none`; movement_primitives' DMP has none) and 1 ms integration in both.

The error is the RMS distance from the demonstration at its own sample times, t ∈ [0, T] (as in
lasa.py). The start-up transient is the rollout's acceleration at t = 0 minus the demonstration's
(the learner's own finite differences, docs/methods.md Conventions): a demonstration that starts at
rest wants the rollout to start at rest too.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from . import skills

DT = 1e-3  # rollout step and movement_primitives' int_dt [s]


def rms(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1))))


def second_derivative_at_start(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """ÿ at t[0] as the learner computes it (controllers::math::second_derivative: three-point central
    formula at t[1], t[2], extrapolated linearly to t[0]); y is (n, d)."""
    d = [
        2.0 * ((y[k + 1] - y[k]) / (t[k + 1] - t[k]) - (y[k] - y[k - 1]) / (t[k] - t[k - 1])) / (t[k + 1] - t[k - 1])
        for k in (1, 2)
    ]
    return d[0] + (t[0] - t[1]) / (t[2] - t[1]) * (d[1] - d[0])


def skillfmu(t: np.ndarray, y: np.ndarray, work: Path, name: str, forcing: str, basis: int) -> dict:
    """Learn (joint-space DMP, columns j1..jd) and roll out for T; RMS and the start-up step."""
    work.mkdir(parents=True, exist_ok=True)
    csv = skills.write_demo(work / f"{name}.csv", t, {f"j{i + 1}": y[:, i] for i in range(y.shape[1])})
    model = work / f"{name}_{forcing}.json"
    skills.learn([csv], model, forcing=forcing, basis=basis, scaling="none")
    r = skills.rollout(model, work / f"{name}_{forcing}_rollout.csv", dt=DT, duration=float(t[-1] - t[0]))
    cols = [f"j{i + 1}" for i in range(y.shape[1])]
    p = np.column_stack([r[c] for c in cols])
    a0 = np.array([r[f"jdd{i + 1}"][0] for i in range(y.shape[1])])
    return {
        "rms_m": rms(skills.interp_rows(t - t[0], r["t"], p), y),
        "start_acc_step": float(np.linalg.norm(a0 - second_derivative_at_start(t, y))),
    }


def movement_primitives(t: np.ndarray, y: np.ndarray, basis: int) -> dict:
    """movement_primitives' DMP: imitate (ridge regression, its default regularisation 0), open loop."""
    from movement_primitives.dmp import DMP

    t0 = t - t[0]
    dmp = DMP(n_dims=y.shape[1], execution_time=float(t0[-1]), dt=DT, n_weights_per_dim=basis, int_dt=DT)
    dmp.imitate(t0, y)
    tr, yr = dmp.open_loop()
    return {"rms_m": rms(skills.interp_rows(t0, tr, yr), y)}
