"""WAM + PdBaseline FMU: hold a pose, track a quintic to a second pose, hold again.

Gains are libbarrett's defaults (robots/wam.json), set explicitly even though they are also the
FMU's start values, so a changed FMU default cannot change this experiment. The FMU's own nominal
model is switched off (robot = "none") and tau_ff is the plant's own gravity torque G(q_k) at the
measured q (plant.GravityProbe), i.e. perfect gravity compensation; the PD loop then only has to
supply inertial and Coriolis torques. (Model-based compensation inside the FMU, robot = "wam", is
the subject of the gravity-compensation experiments.)

Quick and full form are the same 6 s run (a few seconds of wall time).

    .venv/bin/python -m skillfmu_validation.experiments.wam_pd
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from .. import cosim, experiment, figures, mjcf, paths
from .. import robot as robot_mod
from ..fmu_io import OpenFmu, indexed
from ..trajectories import quintic

NAME = "wam_pd"
FMU_MODEL = "PdBaseline"

# Poses inside Barrett's limits with >= 0.5 rad margin; the elbow is bent so gravity on j2 uses
# ~35 % of its continuous torque limit and the small wrist limits (3.4, 3.4, 1.36 N.m) are not
# approached (inverse dynamics along the path: <= 4.3 % of the wrist limits).
Q_A = np.array([0.0, -0.6, 0.0, 1.8, 0.0, 0.4, 0.0])
Q_B = np.array([0.7, 0.4, -0.6, 1.2, -1.0, -0.5, 0.8])
T_HOLD, T_MOVE, T_FINAL = 2.0, 3.0, 1.0


def reference(h: float):
    steps = int(round((T_HOLD + T_MOVE + T_FINAL) / h))
    t = np.arange(steps + 1) * h
    q, qd, _ = quintic(Q_A, Q_B, T_HOLD, T_MOVE, t)
    return t, q, qd


def simulate(fmu_path: Path | None = None, progress: bool = False, gravity_ff: bool = True):
    rob = robot_mod.load(paths.robot_file("wam"))
    m = mjcf.load_model(rob)
    _, q_ref, qd_ref = reference(m.opt.timestep)
    with OpenFmu(fmu_path or paths.fmu_file(FMU_MODEL), instance_name=NAME) as fmu:
        params = dict(zip(indexed("kp", rob.n), rob.kp))
        params.update(zip(indexed("kd", rob.n), rob.kd))
        params.update(zip(indexed("tau_max", rob.n), rob.array("torque_limit")))
        params["robot"] = "none"
        fmu.initialize(0.0, T_HOLD + T_MOVE + T_FINAL, params)
        res = cosim.run(m, fmu, Q_A, q_ref, qd_ref, gravity_ff=gravity_ff, progress_every=0.5 if progress else None)
    return rob, res


def metrics(rob, res) -> dict:
    err = res.q_ref - res.q
    track = (res.t >= T_HOLD) & (res.t <= T_HOLD + T_MOVE)
    limits = rob.array("torque_limit")
    ratio = np.abs(res.tau).max(axis=0) / limits
    return {
        "final_error_rad": np.abs(err[-1]).tolist(),
        "max_abs_error_tracking_rad": np.abs(err[track]).max(axis=0).tolist(),
        "rmse_tracking_rad": np.sqrt((err[track] ** 2).mean(axis=0)).tolist(),
        "max_abs_error_initial_hold_rad": np.abs(err[res.t < T_HOLD]).max(axis=0).tolist(),
        "max_tau_over_limit": ratio.tolist(),
        "saturated_fraction": (np.abs(res.tau) >= limits * (1 - 1e-12)).mean(axis=0).tolist(),
        "badqacc_warnings": res.badqacc,
        "steps": len(res.t) - 1,
        "step_size_s": float(res.t[1] - res.t[0]),
        "wall_s": res.wall_s,
        "steps_per_s": res.steps_per_s,
        "poses": {"q_a": Q_A.tolist(), "q_b": Q_B.tolist()},
        "timing_s": {"hold": T_HOLD, "move": T_MOVE, "final_hold": T_FINAL},
        "gravity_feedforward": "MuJoCo qfrc_bias at the measured q with qvel = 0 (second MjData, mj_fwdPosition + mj_fwdVelocity)",
    }


def run(out_dir: Path, quick: bool) -> experiment.Result:
    print(f"[{NAME}] co-simulating {FMU_MODEL} with the WAM plant", flush=True)
    rob, res = simulate(progress=True)
    out_dir.mkdir(parents=True, exist_ok=True)
    result = metrics(rob, res)
    figures.joints(res, out_dir / "joints.png", "WAM + PdBaseline: reference vs measured")
    figures.error_and_torque(
        res, rob.array("torque_limit"), out_dir / "error_torque.png", "tracking error and torque / continuous limit"
    )
    result["figures"] = ["joints.png", "error_torque.png"]
    print(f"[{NAME}] final |error| [rad]: " + " ".join(f"{e:.2e}" for e in result["final_error_rad"]))
    print(
        f"[{NAME}] max |error| while tracking [rad]: "
        + " ".join(f"{e:.2e}" for e in result["max_abs_error_tracking_rad"])
    )
    print(f"[{NAME}] max |tau|/limit: " + " ".join(f"{e:.3f}" for e in result["max_tau_over_limit"]))
    print(f"[{NAME}] BADQACC warnings: {result['badqacc_warnings']}   {result['steps_per_s']:.0f} steps/s")
    # Failure = the plant diverged or the controller exceeded the drive limits; accuracy bounds
    # are asserted by tests/python/test_closed_loop.py.
    checks = {
        "no_badqacc": result["badqacc_warnings"] == 0,
        "tau_within_limits": max(result["max_tau_over_limit"]) <= 1.0,
    }
    return experiment.finish(NAME, out_dir, result, checks, quick)


if __name__ == "__main__":
    sys.exit(experiment.main(sys.modules[__name__]))
