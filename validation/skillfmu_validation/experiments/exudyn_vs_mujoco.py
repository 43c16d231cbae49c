"""The WAM closed loop on two plants (issue 3 item 6, last part): MuJoCo (MJCF from robots/wam.json) and
exudyn (exudyn.robotics KinematicTree from the same file, exudyn_plant.py), each driven by PdBaseline
with robot = "wam" (gravity compensation by the FMU's nominal model, tau_ff = 0) and the wam_pd
gains and reference (hold 2 s, quintic 3 s, hold 1 s), controller period 1 ms.

What limits agreement: both plants receive the same kind of zero-order-hold torque, and their models
agree (cross-check ~1e-15), so the difference is integration error: MuJoCo implicitfast is first
order (semi-implicit Euler), exudyn's generalized-alpha second order. To show it, both plants are
also run with 10 physics substeps per controller step (0.1 ms, torque held over the 1 ms period):
the fine-step difference must be much smaller than the 1 ms one, and the 1 ms MuJoCo run must be
about as far from fine-step MuJoCo as it is from exudyn. A modelling error shared by neither plant
(wrong inertia transform, armature, gravity sign) would not shrink with the step.

Quick and full form are the same (the 1 ms and 0.1 ms pairs are both needed for the convergence claim).

    .venv/bin/python -m skillfmu_validation.experiments.exudyn_vs_mujoco
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from .. import cosim, experiment, exudyn_plant, figures, mjcf, paths
from .. import robot as robot_mod
from . import wam_pd

NAME = "exudyn_vs_mujoco"
FMU_MODEL = "PdBaseline"
H = 1e-3
FINE_SUBSTEPS = 10
# Bounds (rad), measured with MuJoCo 4.0.1 / exudyn 1.13.6: 1 ms max |q_mujoco - q_exudyn| =
# 7.1e-6 (j2), 0.1 ms 7.5e-7; bounds leave ~3x. The 1 ms bound is 2 % of the wam_pd tracking error
# (4.3e-4 rad), i.e. the plants agree far better than either tracks.
BOUND_1MS = 2e-5
BOUND_FINE = 3e-6
# First-order convergence: 10x smaller step -> ~10x smaller difference (measured ratio 0.100).
# Require <= 0.2: a modelling difference between the plants would not shrink with the step.
CONVERGENCE_RATIO_BOUND = 0.2


def _pd(name: str, rob):
    return cosim.open_pd(paths.fmu_file(FMU_MODEL), name, rob, "wam", rob.raw["base"]["rpy"])


def simulate(substeps: int = 1):
    """(rob, MuJoCo result, exudyn result) at controller period H with `substeps` physics steps each."""
    rob = robot_mod.load(paths.robot_file("wam"))
    _, q_ref, qd_ref = wam_pd.reference(H)
    m = mjcf.load_model(rob, timestep=H / substeps)
    with _pd(f"{NAME}_mujoco", rob) as fmu:
        io = cosim.ArmIo(fmu, np.arange(rob.n), np.arange(rob.n), 0)
        mj = cosim.run_arms(m, [io], wam_pd.Q_A, q_ref, qd_ref, substeps=substeps)
    with _pd(f"{NAME}_exudyn", rob) as fmu:
        ex = exudyn_plant.run(rob, fmu, wam_pd.Q_A, q_ref, qd_ref, h=H, substeps=substeps)
    return rob, mj, ex


def compare(a, b) -> np.ndarray:
    return np.abs(a.q - b.q).max(axis=0)


def run(out: Path, quick: bool) -> experiment.Result:
    out.mkdir(parents=True, exist_ok=True)
    print(f"[{NAME}] WAM + PdBaseline(robot = wam) on MuJoCo and exudyn, 1 ms", flush=True)
    rob, mj, ex = simulate(1)
    print(f"[{NAME}] same with {FINE_SUBSTEPS} physics substeps", flush=True)
    _, mj_f, ex_f = simulate(FINE_SUBSTEPS)
    d1, df = compare(mj, ex), compare(mj_f, ex_f)
    d_mj_step = compare(mj, mj_f)
    d_ex_step = compare(ex, ex_f)
    result = {
        "max_abs_q_diff_1ms_rad": d1.tolist(),
        "max_abs_q_diff_fine_rad": df.tolist(),
        "mujoco_1ms_vs_fine_rad": d_mj_step.tolist(),
        "exudyn_1ms_vs_fine_rad": d_ex_step.tolist(),
        "bound_1ms_rad": BOUND_1MS,
        "bound_fine_rad": BOUND_FINE,
        "convergence_ratio": float(df.max() / d1.max()),
        "convergence_ratio_bound": CONVERGENCE_RATIO_BOUND,
        "max_abs_error_tracking_rad": {
            "mujoco": np.abs(mj.q - mj.q_ref).max(axis=0).tolist(),
            "exudyn": np.abs(ex.q - ex.q_ref).max(axis=0).tolist(),
        },
        "badqacc_warnings": mj.badqacc + mj_f.badqacc,
        "steps_per_s": {"mujoco": mj.steps_per_s, "exudyn": ex.steps_per_s},
        "controller_period_s": H,
        "fine_substeps": FINE_SUBSTEPS,
        "plants": {
            "mujoco": "MJCF (mjcf.py), implicitfast, armature = joint armature",
            "exudyn": "exudyn.robotics KinematicTree, generalized-alpha rho=0.9, armature as ObjectGenericODE2 "
            "diag mass on the tree's node",
        },
        "figures": ["overlay.png", "difference.png"],
    }
    labels = {"MuJoCo 1 ms": mj, "exudyn 1 ms": ex}
    _overlay(labels, out / "overlay.png")
    figures.series(
        mj.t,
        {
            "|q_mujoco - q_exudyn|, 1 ms (max over joints)": np.abs(mj.q - ex.q).max(axis=1),
            f"same, {FINE_SUBSTEPS} substeps": np.abs(mj_f.q - ex_f.q).max(axis=1),
            "|q_mujoco(1 ms) - q_mujoco(fine)|": np.abs(mj.q - mj_f.q).max(axis=1),
        },
        "joint difference [rad]",
        out / "difference.png",
        "plant-to-plant difference over time",
        log=True,
    )
    print(
        f"[{NAME}] max |q_mj - q_ex| 1 ms: {d1.max():.2e} rad, fine: {df.max():.2e} rad; "
        f"MuJoCo 1 ms vs fine {d_mj_step.max():.2e}, exudyn 1 ms vs fine {d_ex_step.max():.2e}",
        flush=True,
    )
    checks = {
        "agree_1ms": d1.max() <= BOUND_1MS,
        "agree_fine": df.max() <= BOUND_FINE,
        "no_badqacc": result["badqacc_warnings"] == 0,
        "first_order_convergence": result["convergence_ratio"] <= CONVERGENCE_RATIO_BOUND,
    }
    return experiment.finish(NAME, out, result, checks, quick)


def _overlay(runs: dict, path: Path) -> None:
    import matplotlib.pyplot as plt

    first = next(iter(runs.values()))
    n = first.q.shape[1]
    fig, axes = plt.subplots(n, 1, figsize=(8, 1.6 * n), sharex=True)
    for i, ax in enumerate(axes):
        ax.plot(first.t, first.q_ref[:, i], "k--", lw=1, label="reference")
        for c, (label, r) in enumerate(runs.items()):
            ax.plot(r.t, r.q[:, i], f"C{c}", lw=1.2 if c == 0 else 0.8, ls="-" if c == 0 else ":", label=label)
        ax.set_ylabel(f"q[{i + 1}] [rad]")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[0].set_title("WAM + PdBaseline(robot = wam): MuJoCo vs exudyn plant")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(experiment.main(sys.modules[__name__]))
