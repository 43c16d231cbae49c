"""Model-based gravity compensation (issue 3 item 6): PdBaseline with `robot` = the arm holds a pose
for 10 s at 1 ms on the MuJoCo plant of the same arm, with tau_ff = 0.

The FMU's G0(q) comes from the description packed in the FMU; the plant is the MJCF generated from
robots/<arm>.json. If both are right, G0 = plant gravity and the arm does not move at all. The same
hold with robot = "none" (no compensation) is run as the control case: it sags by G/kp, which shows
the drift bound separates working from broken compensation.

Poses: WAM Q_A of wam_pd (elbow bent, j2 gravity ~35 % of its limit); LWR-4 the pose at which
robots/lwr4.json's gains were bandwidth-matched to the WAM's (gains.note).

Quick and full form are the same (four 10 s holds, seconds of wall time).

    .venv/bin/python -m skillfmu_validation.experiments.gravity_hold
"""

from __future__ import annotations

import sys
from pathlib import Path

import mujoco
import numpy as np

from .. import cosim, experiment, figures, mjcf, paths
from .. import robot as robot_mod
from .wam_pd import Q_A as WAM_POSE

NAME = "gravity_hold"
FMU_MODEL = "PdBaseline"
POSES = {"wam": WAM_POSE, "lwr4": np.array([0.0, 0.6, 0.0, -1.5, 0.0, 0.9, 0.0])}
T_HOLD = 10.0
DRIFT_BOUND_M = 1e-3  # issue 3 item 6


def simulate(arm: str, compensation: bool = True, fmu_path: Path | None = None, t_hold: float = T_HOLD):
    rob = robot_mod.load(paths.robot_file(arm))
    m = mjcf.load_model(rob)
    steps = int(round(t_hold / m.opt.timestep))
    q0 = POSES[arm]
    q_ref, qd_ref = np.tile(q0, (steps + 1, 1)), np.zeros((steps + 1, rob.n))
    site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "flange")
    with cosim.open_pd(
        fmu_path or paths.fmu_file(FMU_MODEL),
        f"{NAME}_{arm}",
        rob,
        arm if compensation else "none",
        rob.raw["base"]["rpy"],
    ) as fmu:
        io = cosim.ArmIo(fmu, np.arange(rob.n), np.arange(rob.n), site)
        res = cosim.run_arms(m, [io], q0, q_ref, qd_ref)
    return rob, res


def drift_m(res) -> np.ndarray:
    """|p_flange(t) - p_flange(0)| of the first arm [m]."""
    return np.linalg.norm(res.flange[:, 0] - res.flange[0, 0], axis=1)


def metrics(rob, res) -> dict:
    ratio = np.abs(res.tau).max(axis=0) / rob.array("torque_limit")
    return {
        "max_flange_drift_mm": float(drift_m(res).max() * 1e3),
        "final_flange_drift_mm": float(drift_m(res)[-1] * 1e3),
        "max_abs_joint_error_rad": np.abs(res.q - res.q_ref).max(axis=0).tolist(),
        "max_tau_over_limit": ratio.tolist(),
        "badqacc_warnings": res.badqacc,
        "steps": len(res.t) - 1,
        "steps_per_s": res.steps_per_s,
    }


def run(out: Path, quick: bool) -> experiment.Result:
    out.mkdir(parents=True, exist_ok=True)
    result = {
        "t_hold_s": T_HOLD,
        "step_size_s": 0.001,
        "drift_bound_mm": DRIFT_BOUND_M * 1e3,
        "poses": {k: v.tolist() for k, v in POSES.items()},
        "tau_ff": "0 (gravity compensation is the FMU's nominal model G0(q), parameter robot = the arm)",
        "control_case": "robot = 'none': no gravity compensation, same gains",
        "arms": {},
        "figures": [],
    }
    checks = {}
    curves, t = {}, None
    for arm in POSES:
        print(
            f"[{NAME}] {arm}: hold {T_HOLD:g} s with robot = {arm!r} (and the control case robot = 'none')", flush=True
        )
        rob, res = simulate(arm)
        _, res_none = simulate(arm, compensation=False)
        r = metrics(rob, res)
        r["without_compensation"] = metrics(rob, res_none)
        result["arms"][arm] = r
        t = res.t
        curves[f"{arm}, robot = {arm}"] = drift_m(res) * 1e3
        curves[f"{arm}, robot = none (control)"] = drift_m(res_none) * 1e3
        figures.arms_joints(
            res.t,
            res.q,
            res.q_ref,
            {arm: np.arange(rob.n)},
            out / f"joints_{arm}.png",
            f"{arm}: hold with model-based gravity compensation",
        )
        result["figures"].append(f"joints_{arm}.png")
        print(
            f"[{NAME}] {arm}: max flange drift {r['max_flange_drift_mm']:.3e} mm "
            f"(without compensation {r['without_compensation']['max_flange_drift_mm']:.3f} mm), "
            f"max |tau|/limit {max(r['max_tau_over_limit']):.3f}, BADQACC {r['badqacc_warnings']}",
            flush=True,
        )
        checks[f"{arm}_drift_within_bound"] = r["max_flange_drift_mm"] <= DRIFT_BOUND_M * 1e3
        checks[f"{arm}_no_badqacc"] = r["badqacc_warnings"] == 0
        checks[f"{arm}_tau_below_limits"] = max(r["max_tau_over_limit"]) < 1.0
    figures.series(
        t,
        {k: np.maximum(v, 1e-12) for k, v in curves.items()},
        "flange drift [mm] (floored at 1e-12)",
        out / "flange_drift.png",
        "flange drift |p(t) - p(0)| over a 10 s hold",
        log=True,
        bound=DRIFT_BOUND_M * 1e3,
    )
    result["figures"].insert(0, "flange_drift.png")
    result["max_flange_drift_mm"] = max(a["max_flange_drift_mm"] for a in result["arms"].values())
    result["badqacc_warnings"] = sum(a["badqacc_warnings"] for a in result["arms"].values())
    result["max_tau_over_limit"] = max(max(a["max_tau_over_limit"]) for a in result["arms"].values())
    return experiment.finish(NAME, out, result, checks, quick)


if __name__ == "__main__":
    sys.exit(experiment.main(sys.modules[__name__]))
