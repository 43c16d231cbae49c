"""Seed 002 §5.1: the circle of docs/methods.md §F.10 on a MuJoCo arm whose dynamics differ from the
controllers' nominal model (perturbed_plant.py: links +20 % mass and inertia, unknown 1.5 kg payload at
the flange). Compared:
  (a) PdBaseline(robot = arm): joint PD with the arm's gains (WAM: libbarrett defaults; LWR-4: the
      matched-bandwidth gains of robots/lwr4.json) + gravity compensation G0(q) from the NOMINAL model,
      tracking the joint command q_cmd, qd_cmd that AdmittanceFtc's IK produced for the same Cartesian
      reference in run (c) (recorded, then replayed: identical joint reference for all three runs;
      with zero wrench q_cmd does not depend on the measured q, checked: max |q_cmd(b) - q_cmd(c)|);
  (b) AdmittanceFtc with Gamma_adapt = 0 (no adaptation);
  (c) AdmittanceFtc with its default adaptation.
each at the seed's funnel (k_inf = 0.05) and a tightened one (k_inf = 0.01; (a) does not depend on it).

Reference: the circle p(t) = c + 0.05 [sin wt, cos wt - 1, sin wt] m, w = 2 pi / 10 s, 20 s (two laps);
c = the flange position at the comfortable start posture q0 (MuJoCo forward kinematics), i.e. the
seed's circle (centre offsets 0.415/0.21/0.3 m in the ROKAE base frame) shifted into this arm's
workspace so that it starts at the flange. Orientation held at the flange orientation at q0, omega = 0,
K_ref = 500 N/m (x3) / 20 N m/rad (x3), zero wrench. 1 ms physics step = 1 ms communication step.

Errors: joint e1 = q - q_cmd (the FMU's own e1 output for (b), (c); the same formula for (a));
Cartesian = |flange(q) - p(t)| with the flange from MuJoCo's kinematics of the measured q (the
perturbed plant's kinematics equal the nominal ones). RMSE over t < 10 s and t >= 10 s.

Quick form: the WAM only (the LWR-4 arm and the not-asserted payload-COM case run in the full form);
the claims are per arm, so the bounds stay the same.

    .venv/bin/python -m skillfmu_validation.experiments.admittance_ftc_circle [--full]
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
from fmpy.fmi2 import fmi2True

from .. import cosim, experiment, figures, paths, perturbed_plant
from .. import geometry as geo
from .. import robot as robot_mod
from ..fmu_io import OpenFmu, indexed
from ..plant import badqacc

NAME = "admittance_ftc_circle"
T_END = 20.0
RADIUS, PERIOD = 0.05, 10.0
K_REF = np.array([500.0, 500.0, 500.0, 20.0, 20.0, 20.0])
# Comfortable start postures (the AdmittanceFtc default q for the WAM; the posture at which the LWR-4
# gains of robots/lwr4.json were matched).
Q0 = {"wam": np.array([0.2, 0.6, -0.1, 1.6, -0.3, 0.6, 0.2]), "lwr4": np.array([0.0, 0.6, 0.0, -1.5, 0.0, 0.9, 0.0])}


def circle(c: np.ndarray, t: np.ndarray):
    w = 2 * np.pi / PERIOD
    s, co = np.sin(w * t), np.cos(w * t)
    p = c + RADIUS * np.stack([s, co - 1.0, s], axis=1)
    v = RADIUS * w * np.stack([co, -s, co], axis=1)
    return p, v


def flange_pose(m: mujoco.MjModel, q: np.ndarray):
    d = mujoco.MjData(m)
    d.qpos[:] = q
    mujoco.mj_kinematics(m, d)
    sid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "flange")
    return d.site_xpos[sid].copy(), geo.mat_to_quat(d.site_xmat[sid].reshape(3, 3))


def flange_path(m: mujoco.MjModel, q: np.ndarray) -> np.ndarray:
    d = mujoco.MjData(m)
    sid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "flange")
    out = np.empty((len(q), 3))
    for k, qk in enumerate(q):
        d.qpos[:] = qk
        mujoco.mj_kinematics(m, d)
        out[k] = d.site_xpos[sid]
    return out


@dataclass
class FtcResult:
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    tau: np.ndarray
    q_cmd: np.ndarray
    qd_cmd: np.ndarray
    e1: np.ndarray
    rho: np.ndarray
    w_norm: np.ndarray
    p_cmd: np.ndarray
    funnel_violations: int
    saturation_episodes: int
    badqacc: int
    wall_s: float
    dostep_warnings: int  # fmi2Warning returns (the FMU logs saturation / funnel events as warnings)
    saturated: np.ndarray | None = None  # per step saturated[i] outputs (only with run_ftc(log_warnings=True))
    rho_widened: np.ndarray | None = None  # the funnel in force (docs/methods.md §F.11)


def run_ftc(
    m: mujoco.MjModel,
    robot: str,
    q0: np.ndarray,
    p_ref: np.ndarray,
    v_ref: np.ndarray,
    quat0: np.ndarray,
    k_inf: float,
    adapt: bool,
    fmu_path: Path | None = None,
    noise: np.ndarray | None = None,
    log_warnings: bool = False,
    extra_params: dict | None = None,
) -> FtcResult:
    """noise (optional, shape (steps, 2n + 6)): added at step k to the measured q, qd, f_ext, m_ext fed
    to the FMU (the plant itself is unaffected). log_warnings: switch on the FMU's logStatusWarning
    category (messages go to fmpy's default logger, i.e. stdout) and record saturated[i] every step.
    extra_params: further FMU parameters by name (e.g. {"wrench_filter_tau": 0.0})."""
    n, h = m.nu, m.opt.timestep
    steps = len(p_ref) - 1
    with OpenFmu(fmu_path or paths.fmu_file("AdmittanceFtc"), instance_name=f"ftc_{robot}") as fmu:
        f = fmu.fmu
        params = {"dt": h, "k_inf": k_inf}
        if not adapt:
            params.update(dict.fromkeys(indexed("Gamma_adapt", n), 0.0))
        params.update(extra_params or {})
        pp = fmu.port(list(params))
        pp.values[:] = list(params.values())
        pp.set(f)
        by_name = {v.name: v for v in fmu.md.modelVariables}
        f.setString([by_name["robot"].valueReference], [robot])
        if log_warnings:
            f.setDebugLogging(False, [])
            f.setDebugLogging(True, ["logStatusWarning"])
            sat_vr = [by_name[nm].valueReference for nm in indexed("saturated", n)]
            sat_log = np.zeros((steps + 1, n), dtype=bool)
        inputs = fmu.port(
            indexed("q", n)
            + indexed("qd", n)
            + indexed("p_ref", 3)
            + indexed("v_ref", 3)
            + indexed("quat_ref", 4)
            + indexed("omega_ref", 3)
            + indexed("K_ref", 6)
            + indexed("f_ext", 3)
            + indexed("m_ext", 3)
        )
        u = inputs.values
        u[:] = 0.0
        u[:n] = q0
        u[2 * n : 2 * n + 3] = p_ref[0]
        u[2 * n + 6 : 2 * n + 10] = quat0
        u[2 * n + 13 : 2 * n + 19] = K_REF
        f.setupExperiment(startTime=0.0, stopTime=None)
        f.enterInitializationMode()
        inputs.set(f)  # q in initialization mode: the IK rest posture and q_cmd(0) = q0
        f.exitInitializationMode()
        fmu.initialized = True
        outputs = fmu.port(
            indexed("tau", n)
            + indexed("q_cmd", n)
            + indexed("qd_cmd", n)
            + indexed("e1", n)
            + indexed("rho", n)
            + indexed("W_norm", n)
            + indexed("p_cmd", 3)
            + indexed("rho_widened", n)
        )
        logs = np.empty((steps + 1, outputs.n))
        d = mujoco.MjData(m)
        d.qpos[:] = q0
        q_log, qd_log = np.empty((steps + 1, n)), np.empty((steps + 1, n))
        raw, comp = f.fmi2DoStep, f.component
        p0, v0 = 2 * n, 2 * n + 3
        warnings = 0

        def control(k: int) -> None:
            nonlocal warnings
            u[:n], u[n : 2 * n] = d.qpos, d.qvel
            u[p0 : p0 + 3], u[v0 : v0 + 3] = p_ref[k], v_ref[k]
            if noise is not None:
                u[: 2 * n] += noise[k, : 2 * n]
                u[2 * n + 19 : 2 * n + 25] = noise[k, 2 * n :]
            inputs.set(f)
            status = raw(comp, k * h, h, fmi2True)
            if status == 1:
                warnings += 1
            elif status != 0:
                raise RuntimeError(f"fmi2DoStep returned {status} at t = {k * h}")
            y = outputs.get(f)
            d.ctrl[:] = y[:n]
            logs[k] = y
            if log_warnings:
                sat_log[k] = f.getBoolean(sat_vr)
            q_log[k], qd_log[k] = d.qpos, d.qvel

        wall0 = time.perf_counter()
        cosim.lockstep(m, d, steps, control)
        wall = time.perf_counter() - wall0
        q_log[steps], qd_log[steps] = d.qpos, d.qvel
        # The state at t_N: one more input/output exchange without a step (outputs of doStep(t_{N-1})
        # are held), so the last e1 row is computed here from the logged command.
        logs[steps] = logs[steps - 1]
        vi, vs = by_name["funnel_violations"].valueReference, by_name["saturation_episodes"].valueReference
        viol, sat = f.getInteger([vi, vs])
    cols = [logs[:, i * n : (i + 1) * n] for i in range(6)]
    e1 = cols[3].copy()
    e1[steps] = q_log[steps] - cols[1][steps]
    return FtcResult(
        np.arange(steps + 1) * h,
        q_log,
        qd_log,
        cols[0],
        cols[1],
        cols[2],
        e1,
        cols[4],
        cols[5],
        logs[:, 6 * n : 6 * n + 3],
        int(viol),
        int(sat),
        badqacc(d),
        wall,
        warnings,
        sat_log if log_warnings else None,
        logs[:, 6 * n + 3 : 7 * n + 3],
    )


def run_pd(m, rob, robot: str, q0, q_ref, qd_ref, fmu_path: Path | None = None):
    with cosim.open_pd(fmu_path or paths.fmu_file("PdBaseline"), f"pd_{robot}", rob, robot, [0.0, 0.0, 0.0]) as fmu:
        res = cosim.run(m, fmu, q0, q_ref, qd_ref, gravity_ff=False)  # tau_ff = 0: G0 is the FMU's own
    return res


def _rmse(x: np.ndarray, mask: np.ndarray) -> float:
    return float(np.sqrt((x[mask] ** 2).sum(axis=1).mean())) if x.ndim == 2 else float(np.sqrt((x[mask] ** 2).mean()))


def _errors(t, q, q_ref, cart, p_ref) -> dict:
    e = q - q_ref
    ec = cart - p_ref
    first, second = t < T_END / 2, t >= T_END / 2
    return {
        "joint_rmse_rad_first_half": np.sqrt((e[first] ** 2).mean(axis=0)).tolist(),
        "joint_rmse_rad_second_half": np.sqrt((e[second] ** 2).mean(axis=0)).tolist(),
        "joint_rmse_norm_rad_first_half": _rmse(e, first),
        "joint_rmse_norm_rad_second_half": _rmse(e, second),
        "cartesian_rmse_mm_first_half": 1e3 * _rmse(ec, first),
        "cartesian_rmse_mm_second_half": 1e3 * _rmse(ec, second),
        "joint_rmse_norm_rad_full": _rmse(e, t >= 0.0),
        "cartesian_rmse_mm_full": 1e3 * _rmse(ec, t >= 0.0),
        "cartesian_max_mm": 1e3 * float(np.linalg.norm(ec, axis=1).max()),
    }


def widening_metrics(t: np.ndarray, r: FtcResult) -> dict:
    """The anti-windup funnel widening (docs/methods.md §F.11): how wide, how long, when back."""
    wid = (r.rho_widened - r.rho).max(axis=1)
    rel = wid / r.rho.min(axis=1)
    back = np.flatnonzero(rel > 1e-2)
    return {
        "max_widening_rad": float(wid.max()),
        "widened_s": float((rel > 1e-3).sum() * (t[1] - t[0])),
        "back_to_nominal_funnel_s": float(t[back[-1]] + (t[1] - t[0])) if len(back) else 0.0,
        "steps_outside_widened_funnel": int((np.abs(r.e1) >= r.rho_widened).any(axis=1).sum()),
    }


def simulate_arm(
    robot: str,
    k_infs=(0.05, 0.01),
    runs=("a", "b", "c"),
    fmu_dir: Path | None = None,
    progress: bool = False,
    plant_kw: dict | None = None,
):
    """Returns (metrics dict, traces for the figures). plant_kw: perturbed_plant.generate options."""
    rob = robot_mod.load(paths.robot_file(robot))
    m = perturbed_plant.load_model(rob, **(plant_kw or {}))
    plant = perturbed_plant.description(
        **{k: v for k, v in (plant_kw or {}).items() if k in ("mass_scale", "payload_mass", "payload_com")}
    )
    return simulate(
        m,
        rob,
        robot,
        Q0[robot],
        plant,
        k_infs,
        runs,
        fmu_dir / "AdmittanceFtc.fmu" if fmu_dir else None,
        fmu_dir / "PdBaseline.fmu" if fmu_dir else None,
        progress,
    )


def simulate(m, rob, robot: str, q0, plant: dict, k_infs, runs, ftc_path, pd_path, progress: bool):
    """The three runs on the plant `m` (a `flange` site, actuators = dofs = the arm's joints) for the FMUs'
    robot `robot`; `rob` gives n, the PD gains (kp, kd, raw["gains"]["source"]) and the torque limits."""
    c, quat0 = flange_pose(m, q0)
    steps = int(round(T_END / m.opt.timestep))
    t = np.arange(steps + 1) * m.opt.timestep
    p_ref, v_ref = circle(c, t)
    out = {
        "plant": plant,
        "q0": q0.tolist(),
        "circle_centre_m": c.tolist(),
        "orientation_quat_wxyz": quat0.tolist(),
        "runs": {},
    }
    traces = {}
    q_cmd_ref = None
    for k_inf in k_infs:
        for run in [r for r in ("c", "b") if r in runs]:  # (c) first: its q_cmd is (a)'s reference
            key = f"{run}_kinf{k_inf:g}"
            if progress:
                print(f"[{NAME}] {robot} {key} ...", flush=True)
            r = run_ftc(m, robot, q0, p_ref, v_ref, quat0, k_inf, adapt=(run == "c"), fmu_path=ftc_path)
            cart = flange_path(m, r.q)
            ratio = np.abs(r.e1) / r.rho
            met = _errors(t, r.q, r.q_cmd, cart, p_ref)
            met.update(
                {
                    "max_abs_e1_over_rho": float(ratio.max()),
                    "max_abs_e1_over_rho_per_joint": ratio.max(axis=0).tolist(),
                    "steps_outside_funnel": int((ratio >= 1.0).sum()),
                    **widening_metrics(t, r),
                    "funnel_violations_fmu": r.funnel_violations,
                    "saturation_episodes_fmu": r.saturation_episodes,
                    "dostep_warning_returns": r.dostep_warnings,
                    "max_tau_over_limit": (np.abs(r.tau).max(axis=0) / rob.array("torque_limit")).tolist(),
                    "final_W_norm": r.w_norm[-1].tolist(),
                    "badqacc_warnings": r.badqacc,
                    "wall_s": r.wall_s,
                    "k_inf": k_inf,
                    "gamma_adapt": "0" if run == "b" else "FMU default",
                }
            )
            out["runs"][key] = met
            traces[key] = (r, cart)
            if run == "c" and q_cmd_ref is None:
                q_cmd_ref = (r.q_cmd.copy(), r.qd_cmd.copy())
        if "b" in runs and "c" in runs:
            rb, rc = traces[f"b_kinf{k_inf:g}"][0], traces[f"c_kinf{k_inf:g}"][0]
            out[f"max_abs_q_cmd_diff_b_vs_c_kinf{k_inf:g}_rad"] = float(np.abs(rb.q_cmd - rc.q_cmd).max())
    if "a" in runs:
        if q_cmd_ref is None:
            raise ValueError("run (a) needs run (c) for its joint reference")
        if progress:
            print(f"[{NAME}] {robot} a_pd ...", flush=True)
        ra = run_pd(m, rob, robot, q0, *q_cmd_ref, fmu_path=pd_path)
        cart = flange_path(m, ra.q)
        met = _errors(t, ra.q, ra.q_ref, cart, p_ref)
        met.update(
            {
                "max_tau_over_limit": (np.abs(ra.tau).max(axis=0) / rob.array("torque_limit")).tolist(),
                "badqacc_warnings": ra.badqacc,
                "wall_s": ra.wall_s,
                "gains": {"kp": rob.kp.tolist(), "kd": rob.kd.tolist(), "source": rob.raw["gains"]["source"]},
                "reference": f"q_cmd, qd_cmd recorded from run c_kinf{k_infs[0]:g}",
            }
        )
        out["runs"]["a_pd"] = met
        traces["a_pd"] = (ra, cart)
    return out, (t, p_ref, traces)


def funnel_figure(t, r: FtcResult, path: Path, title: str) -> Path:
    plt = figures.plt
    n = r.e1.shape[1]
    fig, axes = plt.subplots(n, 1, figsize=(8, 1.5 * n), sharex=True)
    for i, ax in enumerate(axes):
        ax.fill_between(t, -r.rho[:, i], r.rho[:, i], color="0.85", label="funnel ±rho")
        ax.plot(t, r.e1[:, i], "C0", lw=0.8, label="e1")
        lim = max(np.abs(r.e1[:, i]).max() * 3, r.rho[-1, i] * 1.2)
        ax.set_ylim(-lim, lim)
        ax.set_ylabel(f"e1[{i + 1}] [rad]", fontsize=8)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=7)
    axes[0].set_title(title)
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def path_figure(p_ref, paths_: dict, path: Path, title: str) -> Path:
    plt = figures.plt
    fig = plt.figure(figsize=(11, 4.5))
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    ax3.plot(*p_ref.T, "k--", lw=1, label="circle")
    for i, (label, cart) in enumerate(paths_.items()):
        ax3.plot(*cart.T, f"C{i}", lw=0.8, label=label)
    ax3.set_xlabel("x [m]")
    ax3.set_ylabel("y [m]")
    ax3.set_zlabel("z [m]")
    ax3.legend(fontsize=7)
    ax = fig.add_subplot(1, 2, 2)
    t = np.arange(len(p_ref)) * 1e-3
    for i, (label, cart) in enumerate(paths_.items()):
        ax.semilogy(t, 1e3 * np.maximum(np.linalg.norm(cart - p_ref, axis=1), 1e-6), f"C{i}", lw=0.8, label=label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("|p - p_circle| [mm]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def table(result: dict) -> list[list]:
    rows = [
        [
            "arm",
            "run",
            "joint RMSE 1st [rad]",
            "joint RMSE 2nd [rad]",
            "Cart RMSE 1st [mm]",
            "Cart RMSE 2nd [mm]",
            "Cart RMSE all [mm]",
            "max |e1|/rho",
            "violations",
        ]
    ]
    for arm, res in result["arms"].items():
        for key, r in res["runs"].items():
            rows.append(
                [
                    arm,
                    key,
                    r["joint_rmse_norm_rad_first_half"],
                    r["joint_rmse_norm_rad_second_half"],
                    r["cartesian_rmse_mm_first_half"],
                    r["cartesian_rmse_mm_second_half"],
                    r["cartesian_rmse_mm_full"],
                    r.get("max_abs_e1_over_rho", "-"),
                    r.get("funnel_violations_fmu", "-"),
                ]
            )
    return rows


def run(out_dir: Path, quick: bool) -> experiment.Result:
    arms = ["wam"] if quick else ["wam", "lwr4"]
    out_dir.mkdir(parents=True, exist_ok=True)
    result = {
        "perturbation": perturbed_plant.description(),
        "duration_s": T_END,
        "step_s": 0.001,
        "K_ref": K_REF.tolist(),
        "circle": "c + 0.05 [sin(2 pi t/10), cos(2 pi t/10) - 1, sin(2 pi t/10)] m",
        "arms": {},
        "figures": [],
    }
    checks = {}
    for arm in arms:
        wall0 = time.perf_counter()
        met, (t, p_ref, traces) = simulate_arm(arm, progress=True)
        met["wall_total_s"] = time.perf_counter() - wall0
        result["arms"][arm] = met
        for key, (r, _) in traces.items():
            if key != "a_pd":
                fn = f"{arm}_funnel_{key}.png"
                funnel_figure(t, r, out_dir / fn, f"{arm.upper()} {key}: e1 and funnel ±rho (perturbed plant)")
                result["figures"].append(fn)
        for k_inf in (0.05, 0.01):
            sel = {k: c for k, (_, c) in traces.items() if k.endswith(f"kinf{k_inf:g}") or k == "a_pd"}
            fn = f"{arm}_path_kinf{k_inf:g}.png"
            path_figure(p_ref, sel, out_dir / fn, f"{arm.upper()}: flange path vs circle (k_inf = {k_inf:g})")
            result["figures"].append(fn)
        for key, r in met["runs"].items():
            if key != "a_pd":
                checks[f"{arm}_{key}_inside_funnel"] = (
                    r["funnel_violations_fmu"] == 0 and r["max_abs_e1_over_rho"] < 1.0
                )
            checks[f"{arm}_{key}_no_badqacc"] = r["badqacc_warnings"] == 0
        print(f"[{NAME}] {arm} done in {met['wall_total_s']:.1f} s", flush=True)
    if not quick:  # not asserted: the same payload with its COM 5 cm out along the flange z axis (seed gains)
        met, _ = simulate_arm("wam", k_infs=(0.05,), runs=("b", "c"), plant_kw={"payload_com": (0.0, 0.0, 0.05)})
        result["arms"]["wam_payload_com_5cm_out"] = met
    result["table"] = table(result)
    for row in result["table"]:
        print("  " + " | ".join(f"{v:.4g}" if isinstance(v, float) else str(v) for v in row))
    return experiment.finish(NAME, out_dir, result, checks, quick)


if __name__ == "__main__":
    sys.exit(experiment.main(sys.modules[__name__]))
