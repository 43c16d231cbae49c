"""The peg_in_hole packages (scenarios/peg_in_hole.json: BimanualDmp -> BimanualImpedance -> MujocoPlantBimanual
with the experiment's scene, its refinement pass's Σ profile, W_a = 1) in the three engines: the
experiment's metrics (peg_in_hole_assembly/scene.py: metrics) recomputed from what the engines record
(the plant's flange poses and F/T wrench, the controller's torques and stiffness), per engine, adapted
(peg_in_hole.ssp) and fixed stiffness (peg_in_hole_fixed.ssp), and the claim that experiment asserts:
the insertion completes in both and the adapted steady lateral force is below the fixed one by at least
FORCE_FACTOR_MIN. Beside them the experiment's own Python master (its min-jerk plan instead of the skill,
the same settings, W_a = 1) as the reference run."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from .. import figures
from .. import geometry as geo
from .. import peg_in_hole as ph
from .. import rig as rig_mod
from ..engines import fixed_step, libcosim, lockstep
from .peg_in_hole_assembly import scene as S
from .peg_in_hole_assembly import ssp_assets

PACKAGES = {"adapted": "peg_in_hole", "fixed": "peg_in_hole_fixed"}
ENGINES = ("libcosim", "fmpy", "lockstep")
N = 7


def record() -> list[str]:
    rec = []
    for arm in ("arm1", "arm2"):
        for base, n in (("q", N), ("qd", N), ("p", 3), ("quat", 4)):
            rec += [f"plant.{arm}.{base}[{i}]" for i in range(1, n + 1)]
        rec += [f"imp.{arm}.tau[{i}]" for i in range(1, N + 1)]
    rec += [f"plant.arm1.f_ext[{i}]" for i in range(1, 4)] + [f"plant.arm1.m_ext[{i}]" for i in range(1, 4)]
    rec += [f"imp.rel.K[{i}]" for i in range(1, 7)] + [f"imp.abs.K[{i}]" for i in range(1, 7)]
    rec += [f"dmp.rel.p[{i}]" for i in range(1, 4)] + ["dmp.phase"]
    return rec


def run_engine(engine: str, ssp: Path):
    rec = record()
    return {"libcosim": libcosim.run, "fmpy": fixed_step.run, "lockstep": lockstep.run}[engine](ssp, rec)


def tip_in_tube(scene: ph.Scene, p1, quat1, p2, quat2) -> tuple[np.ndarray, np.ndarray]:
    """ph._tip_in_tube from the flange poses (rows): the peg tip (arm 1's flange z at peg_length) relative
    to the tube mouth (arm 2's flange frame at tube_offset + tube_length z), and the unit vector into the
    bore (-z of arm 2's flange)."""
    rel, into = [], []
    for a, qa, b, qb in zip(p1, quat1, p2, quat2):
        R1, R2 = geo.quat_to_mat(qa), geo.quat_to_mat(qb)
        tip = a + R1 @ [0.0, 0.0, scene.peg_length]
        mouth = b + R2 @ (scene.tube_offset + [0.0, 0.0, scene.tube_length])
        rel.append(tip - mouth)
        into.append(-R2[:, 2])
    return np.array(rel), np.array(into)


def as_run(tr, scene: ph.Scene, label: str) -> S.Run:
    """An engine's trace as the experiment's Run (rows 0..N-1: the state at t_k and the torque over
    [t_k, t_k+1]); the fixture force and operator force, which no FMU outputs, are zero (the metrics
    that use them are not compared)."""
    k = len(tr.t) - 1
    a = {
        arm: {b: tr.array("plant", f"{arm}.{b}", n)[:k] for b, n in (("q", N), ("qd", N), ("p", 3), ("quat", 4))}
        for arm in ("arm1", "arm2")
    }
    rel, into = tip_in_tube(scene, a["arm1"]["p"], a["arm1"]["quat"], a["arm2"]["p"], a["arm2"]["quat"])
    depth = np.einsum("ij,ij->i", rel, into)
    lateral = np.linalg.norm(rel - depth[:, None] * into, axis=1)
    w1 = np.hstack([tr.array("plant", "arm1.f_ext", 3), tr.array("plant", "arm1.m_ext", 3)])[:k]
    tau = np.hstack([tr.array("imp", "arm1.tau", N), tr.array("imp", "arm2.tau", N)])[:k]
    K = np.hstack([tr.array("imp", "abs.K", 6), tr.array("imp", "rel.K", 6)])[:k]
    limits = np.concatenate([arm.robot.array("torque_limit") for arm in rig_mod.load(ph.RIG).arms])
    coords = [
        ph.scene_absolute_relative(((p1, q1), (p2, q2)))["p_a"]
        for p1, q1, p2, q2 in zip(a["arm1"]["p"], a["arm1"]["quat"], a["arm2"]["p"], a["arm2"]["quat"])
    ]
    t = tr.t[:k]
    zeros3 = np.zeros((k, 3))
    return S.Run(
        label,
        scene,
        t,
        tr.values["dmp.phase"][:k],
        np.hstack([a["arm1"]["q"], a["arm2"]["q"]]),
        np.hstack([a["arm1"]["qd"], a["arm2"]["qd"]]),
        tau,
        K,
        np.zeros((k, 12)),
        np.zeros((k, 12)),
        np.ones(k),
        w1,
        into,
        depth,
        lateral,
        np.array(coords),
        np.array(coords),
        zeros3,
        zeros3,
        limits,
        0,
        0,
        0,
        0,
        tr.wall_s,
    )


COMPARED = (
    "completed",
    "depth_end_insertion_mm",
    "insertion_time_s",
    "lateral_force_peak_N",
    "lateral_force_steady_N",
    "axial_force_peak_N",
    "K_across_hold_mean",
    "lateral_force_mean_later_N",
    "lateral_force_max_later_N",
    "lateral_force_final_N",
    "K_across_later_mean",
    "lateral_offset_max_inside_mm",
    "max_tau_over_limit",
)


def metrics(run: S.Run) -> dict:
    m = S.metrics(run)
    return {k: m[k] for k in COMPARED}


def claim(adapted: dict, fixed: dict) -> dict:
    factor = fixed["lateral_force_steady_N"] / adapted["lateral_force_steady_N"]
    return {
        "lateral_steady_fixed_over_adapted": factor,
        "claim_holds": bool(adapted["completed"] and fixed["completed"] and factor >= S.FORCE_FACTOR_MIN),
    }


def python_master() -> dict:
    """The experiment's own loop (S.refinement, S.execute; Python MuJoCo scene, min-jerk plan, its phase),
    W_a = 1: its metrics adapted and fixed."""
    init = ph.initial_configuration(ssp_assets.SCENE, S.STANDOFF)
    with tempfile.TemporaryDirectory(prefix="engines_peg_") as work:
        _, profile = S.refinement(ssp_assets.SCENE, init, Path(work))
        runs = {
            mode: S.execute(
                ssp_assets.SCENE, init, mode == "adapted", profile if mode == "adapted" else None, ssp_assets.PLAN
            )
            for mode in PACKAGES
        }
    return {mode: metrics(r) for mode, r in runs.items()}


def skill_reproduction(tr) -> dict:
    """The plan skill's relative position against the experiment's nominal (what the min-jerk plan gives)."""
    init = ph.initial_configuration(ssp_assets.SCENE, S.STANDOFF)
    nom = S.Nominal(ssp_assets.SCENE, init, ssp_assets.PLAN)
    k = len(tr.t) - 1
    p_r = np.array([nom.at(t)[3] for t in tr.t[:k]])
    err = tr.array("dmp", "rel.p", 3)[:k] - p_r
    return {
        "rel_p_max_mm": 1e3 * float(np.linalg.norm(err, axis=1).max()),
        "rel_p_lateral_max_mm": 1e3 * float(np.linalg.norm(err[:, :2], axis=1).max()),
    }


def differences(traces: dict) -> dict:
    out = {}
    for a, b in (("libcosim", "fmpy"), ("fmpy", "lockstep"), ("libcosim", "lockstep")):
        q = [np.hstack([traces[e].array("plant", f"{arm}.q", N) for arm in ("arm1", "arm2")]) for e in (a, b)]
        tau = [np.hstack([traces[e].array("imp", f"{arm}.tau", N) for arm in ("arm1", "arm2")]) for e in (a, b)]
        out[f"{a}_vs_{b}"] = {
            "max_abs_q_rad": float(np.abs(q[0] - q[1]).max()),
            "max_abs_tau_Nm": float(np.abs(tau[0] - tau[1]).max()),
        }
    return out


def figure(runs: dict, path: Path) -> Path:
    """Insertion depth and 10 ms-filtered lateral force on the peg against t, per engine, adapted and fixed."""
    plt = figures.plt
    fig, axes = plt.subplots(2, 2, figsize=(12, 6), sharex=True)
    for col, mode in enumerate(PACKAGES):
        for e, style in zip(ENGINES, ("C0-", "C1--", "C2-")):
            r = runs[mode][e]
            axes[0, col].plot(r.t, 1e3 * r.depth, style, lw=0.9, label=e)
            axes[1, col].plot(r.t, r.forces()[1], style, lw=0.9, label=e)
        axes[0, col].axhline(1e3 * S.COMPLETION * ssp_assets.SCENE.insertion_depth, color="k", ls=":", lw=0.8)
        axes[0, col].set_title(f"{mode} stiffness", fontsize=9)
        axes[1, col].set_xlabel("t [s]")
    axes[0, 0].set_ylabel("peg tip depth [mm]")
    axes[1, 0].set_ylabel("lateral force on the peg [N]")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle("peg_in_hole: the engines on the SSP packages (dotted: 95 % of the target depth)")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


TABLE_HEADER = (
    "engine | claim holds | completed adapted / fixed | depth adapted [mm] | t95 adapted / fixed [s]"
    " | steady lateral force adapted / fixed [N] | fixed / adapted | max |dq| vs lockstep adapted [rad] | steps/s"
)


def table(result: dict) -> list[list]:
    rows = [TABLE_HEADER.split(" | ")]
    for e in (*ENGINES, "python_master"):
        m = result["python_master"] if e == "python_master" else result["engines"][e]
        a, f = m["adapted"], m["fixed"]
        d = (
            result["differences"]["adapted"]
            .get(f"{e}_vs_lockstep", {})
            .get("max_abs_q_rad", 0.0 if e == "lockstep" else "-")
        )
        rows.append(
            [e, m["claim_holds"], f"{a['completed']} / {f['completed']}", a["depth_end_insertion_mm"]]
            + [f"{a['insertion_time_s']} / {f['insertion_time_s']}"]
            + [f"{a['lateral_force_steady_N']:.4f} / {f['lateral_force_steady_N']:.4f}"]
            + [m["lateral_steady_fixed_over_adapted"], d, m.get("steps_per_s", "-")]
        )
    return rows


def run(ssp_dir: Path, out_dir: Path, log) -> tuple[dict, str]:
    """Every package in every engine, the Python master beside them: (result, the figure's file name)."""
    traces: dict = {mode: {} for mode in PACKAGES}
    for mode, name in PACKAGES.items():
        ssp = ssp_dir / f"{name}.ssp"
        if not ssp.is_file():
            raise FileNotFoundError(f"{ssp} is not built; run `cargo xtask ssp`")
        for e in ENGINES:
            log(f"peg_in_hole ({mode}): {e} ...")
            traces[mode][e] = run_engine(e, ssp)
    runs = {
        mode: {e: as_run(tr, ssp_assets.SCENE, f"{e}_{mode}") for e, tr in per.items()} for mode, per in traces.items()
    }
    per_engine = {}
    for e in ENGINES:
        m = {mode: metrics(runs[mode][e]) for mode in PACKAGES}
        per_engine[e] = {
            **m,
            **claim(m["adapted"], m["fixed"]),
            "steps_per_s": 0.5 * sum(traces[mode][e].steps_per_s for mode in PACKAGES),
        }
    log("peg_in_hole: the experiment's own Python master (refinement pass, adapted and fixed runs) ...")
    py = python_master()
    result = {
        "engines": per_engine,
        "differences": {mode: differences(traces[mode]) for mode in PACKAGES},
        "python_master": {**py, **claim(py["adapted"], py["fixed"])},
        "skill_vs_plan": skill_reproduction(traces["adapted"]["lockstep"]),
    }
    result["table"] = table(result)
    fn = "peg_in_hole_engines.png"
    figure(runs, out_dir / fn)
    return result, fn
