"""Two-arm rigs (issue 3 item 6): one PdBaseline instance per arm on the rig's MuJoCo plant, each with
`robot` = its arm and `base_rpy` = its mount's rpy, tau_ff = 0. Hold 1 s, quintic 3 s per arm, hold 1 s.

The FMU gets only its arm's q, qd: the rig is block-diagonal (arms on a fixed mount), so each arm's
gravity G0 depends only on its own q and its base orientation (gravity is -z in the world; the mount
translation does not enter G). Arm 2's poses mirror arm 1's so both arms work in the same way
(checked by the mirrored flange positions printed in results.json).

Quick and full form are the same (two 5 s runs).

    .venv/bin/python -m skillfmu_validation.experiments.rig_hold_track
"""

from __future__ import annotations

import sys
from contextlib import ExitStack
from pathlib import Path

import mujoco
import numpy as np

from .. import cosim, experiment, figures, paths
from .. import rig as rig_mod
from ..trajectories import quintic
from .wam_pd import Q_A as WAM_A
from .wam_pd import Q_B as WAM_B

NAME = "rig_hold_track"
FMU_MODEL = "PdBaseline"
T_HOLD, T_MOVE, T_FINAL = 1.0, 3.0, 1.0

# Arm 2 mirrors arm 1 in the rig's xz plane (y -> -y) with these joint sign flips (found by search over
# all 2^7 sign patterns on random q, the flange positions must mirror; tests/python/test_rig_closed_loop.py
# checks the result). WAM (parallel bases): j1, j3, j5, j7. LWR-4 (mounts rotated by pi about x
# relative to each other, arm2's base x axis flips, so every joint angle does): all seven.
# Start poses: wam_pd's Q_A / the LWR pose of robots/lwr4.json's gain matching, elbows bent; the LWR
# target reaches forward of the torso (flange x ~ +0.3 m), gravity <= 17 % of every torque limit.
_MIRROR = {"rig_wam2": np.array([-1, 1, -1, 1, -1, 1, -1.0]), "rig_lwr2": -np.ones(7)}
_POSES = {
    "rig_wam2": (WAM_A, WAM_B),
    "rig_lwr2": (np.array([0.0, 0.8, 0.0, -1.6, 0.0, 0.8, 0.0]), np.array([-0.8, 0.9, 0.4, -1.4, 0.3, 0.6, 0.2])),
}
RIGS = tuple(_POSES)


def poses(rig_name: str, arm_index: int):
    a, b = _POSES[rig_name]
    s = _MIRROR[rig_name] if arm_index == 1 else 1.0
    return s * a, s * b


def simulate(rig_name: str, fmu_path: Path | None = None, progress: bool = False):
    r = rig_mod.load(rig_name)
    m = rig_mod.load_model(r)
    h = m.opt.timestep
    steps = int(round((T_HOLD + T_MOVE + T_FINAL) / h))
    t = np.arange(steps + 1) * h
    q_ref, qd_ref, q0 = np.zeros((steps + 1, m.nv)), np.zeros((steps + 1, m.nv)), np.zeros(m.nv)
    ios = []
    with ExitStack() as fmus:
        for i, arm in enumerate(r.arms):
            dof = rig_mod.dof_index(m, arm)
            a, b = poses(rig_name, i)
            q_ref[:, dof], qd_ref[:, dof], _ = quintic(a, b, T_HOLD, T_MOVE, t)
            q0[dof] = a
            fmu = fmus.enter_context(
                cosim.open_pd(
                    fmu_path or paths.fmu_file(FMU_MODEL),
                    f"{rig_name}.{arm.prefix}",
                    arm.robot,
                    arm.robot.name,
                    arm.doc["base"]["rpy"],
                )
            )
            ios.append(cosim.ArmIo(fmu, dof, rig_mod.actuator_index(m, arm), rig_mod.site_id(m, arm)))
        res = cosim.run_arms(m, ios, q0, q_ref, qd_ref, progress_every=1.0 if progress else None, label=f"{rig_name} ")
    return r, m, ios, res


def reference_flange(m, ios, q_ref) -> np.ndarray:
    """World flange positions of every arm at the reference joint angles (plant kinematics)."""
    d = mujoco.MjData(m)
    out = np.empty((len(q_ref), len(ios), 3))
    for k, q in enumerate(q_ref):
        d.qpos[:] = q
        mujoco.mj_kinematics(m, d)
        out[k] = [d.site_xpos[io.site] for io in ios]
    return out


def metrics(r, m, ios, res) -> dict:
    track = (res.t >= T_HOLD) & (res.t <= T_HOLD + T_MOVE)
    hold = res.t < T_HOLD
    fl_ref = reference_flange(m, ios, res.q_ref)
    arms = {}
    for i, (arm, io) in enumerate(zip(r.arms, ios)):
        err = res.q_ref[:, io.dof] - res.q[:, io.dof]
        fl_err = np.linalg.norm(res.flange[:, i] - fl_ref[:, i], axis=1)
        ratio = np.abs(res.tau[:, io.actuators]).max(axis=0) / arm.robot.array("torque_limit")
        arms[arm.prefix] = {
            "max_abs_error_tracking_rad": np.abs(err[track]).max(axis=0).tolist(),
            "final_error_rad": np.abs(err[-1]).tolist(),
            "max_flange_drift_initial_hold_mm": float(
                np.linalg.norm(res.flange[hold, i] - res.flange[0, i], axis=1).max() * 1e3
            ),
            "max_flange_error_tracking_mm": float(fl_err[track].max() * 1e3),
            "final_flange_error_mm": float(fl_err[-1] * 1e3),
            "max_tau_over_limit": ratio.tolist(),
            "flange_start_m": res.flange[0, i].tolist(),
            "flange_target_m": fl_ref[-1, i].tolist(),
        }
    return {
        "arms": arms,
        "badqacc_warnings": res.badqacc,
        "steps": len(res.t) - 1,
        "steps_per_s": res.steps_per_s,
        "max_abs_error_tracking_rad": max(max(a["max_abs_error_tracking_rad"]) for a in arms.values()),
        "max_flange_error_tracking_mm": max(a["max_flange_error_tracking_mm"] for a in arms.values()),
        "max_tau_over_limit": max(max(a["max_tau_over_limit"]) for a in arms.values()),
    }


def write(rig_name, r, m, ios, res, out: Path) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    result = metrics(r, m, ios, res)
    labels = {f"{rig_name} {a.prefix}": io.dof for a, io in zip(r.arms, ios)}
    figures.arms_joints(
        res.t,
        res.q,
        res.q_ref,
        labels,
        out / f"joints_{rig_name}.png",
        f"{rig_name}: two PdBaseline instances, hold - quintic - hold",
    )
    fl_ref = reference_flange(m, ios, res.q_ref)
    curves = {
        f"{a.prefix} |p - p(q_ref)|": np.linalg.norm(res.flange[:, i] - fl_ref[:, i], axis=1) * 1e3
        for i, a in enumerate(r.arms)
    }
    figures.series(
        res.t,
        curves,
        "flange position error [mm]",
        out / f"flange_error_{rig_name}.png",
        f"{rig_name}: flange error vs the flange at the reference angles",
    )
    result["figures"] = [f"joints_{rig_name}.png", f"flange_error_{rig_name}.png"]
    return result


def run(out: Path, quick: bool) -> experiment.Result:
    summary = {
        "timing_s": {"hold": T_HOLD, "move": T_MOVE, "final_hold": T_FINAL},
        "step_size_s": 0.001,
        "tau_ff": "0 (each FMU's nominal model, robot = arm, base_rpy = mount rpy)",
        "rigs": {},
        "figures": [],
    }
    checks = {}
    for rig_name in RIGS:
        print(f"[{NAME}] {rig_name}: two PdBaseline instances on one plant", flush=True)
        r, m, ios, res = simulate(rig_name, progress=True)
        res_d = write(rig_name, r, m, ios, res, out)
        summary["figures"] += res_d.pop("figures")
        summary["rigs"][rig_name] = res_d
        for prefix, a in res_d["arms"].items():
            print(
                f"[{NAME}] {rig_name} {prefix} max tracking error {max(a['max_abs_error_tracking_rad']):.2e} rad, "
                f"flange {a['max_flange_error_tracking_mm']:.3f} mm; hold drift "
                f"{a['max_flange_drift_initial_hold_mm']:.1e} mm; max |tau|/limit {max(a['max_tau_over_limit']):.3f}",
                flush=True,
            )
        checks[f"{rig_name}_no_badqacc"] = res_d["badqacc_warnings"] == 0
        checks[f"{rig_name}_tau_below_limits"] = res_d["max_tau_over_limit"] < 1.0
    for key in ("max_abs_error_tracking_rad", "max_flange_error_tracking_mm", "max_tau_over_limit"):
        summary[key] = max(s[key] for s in summary["rigs"].values())
    summary["badqacc_warnings"] = sum(s["badqacc_warnings"] for s in summary["rigs"].values())
    return experiment.finish(NAME, out, summary, checks, quick)


if __name__ == "__main__":
    sys.exit(experiment.main(sys.modules[__name__]))
