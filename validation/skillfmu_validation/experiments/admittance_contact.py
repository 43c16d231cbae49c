"""Issue 5 item 3 "Contact": a pouring-like motion streamed from `CartesianDmp` into `AdmittanceFtc`
(two FMUs in one co-simulation, connected by name), a bottle-like mass held at the flange of the MuJoCo
WAM and an external push for one second; the end-effector yields by F/K of the learned stiffness and
returns afterwards.

Skill: a demonstration CSV generated here (t, x, y, z, qw..qz, k_x..k_rz), learned with
`skillfmu learn dmp` and packed with `skillfmu pack CartesianDmp` into a temporary .fmu: the flange
pose of the WAM at q0 = [0.2, 0.6, -0.1, 1.6, -0.3, 0.6, 0.2] (MuJoCo kinematics), tilted by TILT_DEG
about the base y axis through the flange and lifted by LIFT_M, minimum-jerk over DEMO_T s;
stiffness 500 N/m (x3), 20 N m/rad (x3).

Connection: every Real output `<base>[i]` of CartesianDmp whose `<base>_ref[i]` is a Real input of
AdmittanceFtc is connected (p, v, a, quat, omega, omegadot, K -> *_ref), derived from the two
modelDescription.xml files; value references come from them (fmu_io.RealPort).

Plant: the nominal WAM (robots/wam.json, perturbed_plant with mass_scale = 1) plus a bottle: a 0.75 kg
rigid body at the flange site frame, COM at the flange origin, solid-sphere inertia (r = 0.05 m). The
controller is not told about the bottle (its RBF network / robust terms absorb it).

Push: F(t) = F_PUSH * w(t) along base x applied in MuJoCo with xfrc_applied on the bottle body (the
moment is corrected so the line of action goes through the flange origin: zero moment about it),
w = raised-cosine ramps of RAMP_S up and down, total 1 s starting at PUSH_T0. The measured wrench
fed to AdmittanceFtc's f_ext/m_ext is the wrench applied TO the tool in the base frame, read back from
d.xfrc_applied each step (an ideal gravity-compensated F/T sensor at the flange): f_ext = F, m_ext = 0.

Measured: deflection d(t) = flange(push run) - flange(no-push run) (MuJoCo site positions, the same
DMP reference in both) against F(t)/K(t) with K(t) the DMP's streamed stiffness output, per axis;
in the plateau (F constant, from 0.15 s > 3 admittance time constants 1/sqrt(K) after the ramp) the mean
deflection along x must be within DEFLECTION_REL_TOL of F/K and the y, z components below
CROSS_TOL_M; after the push (t >= PUSH_T0 + 1 s + RETURN_WAIT_S, to the end) |d| < RETURN_TOL_M.

Hold (issue 15 item 1): after the motion the arm holds the bottle still; the flange's peak-to-peak
motion per axis for t >= HOLD_T0 must stay below HOLD_PTP_TOL_M in both runs. With the RBF network
evaluated at the measured state (the law before, parameter rbf_at_reference = false) the WAM entered a
~2.7 Hz limit cycle of 6 mm there; the ablation (hold_ablation in results.json) switches off or changes
each suspect -- adaptation in the hold, node placement, the boundary layer, the alpha-dot filter, the
network input -- and shows which one removes it (docs/methods.md §F.8, network input).

Quick and full form are the same (two 5 s runs).

    .venv/bin/python -m skillfmu_validation.experiments.admittance_contact
"""

from __future__ import annotations

import json
import re
import shutil
import sys
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np
from fmpy.fmi2 import fmi2True

from .. import cosim, experiment, figures, paths, perturbed_plant, skills
from .. import geometry as geo
from .. import robot as robot_mod
from ..fmu_io import OpenFmu, indexed
from ..plant import badqacc
from ..trajectories import min_jerk

NAME = "admittance_contact"
Q0 = np.array([0.2, 0.6, -0.1, 1.6, -0.3, 0.6, 0.2])
BOTTLE_MASS = 0.75
DEMO_T = 4.0
TILT_DEG = 30.0
LIFT_M = 0.03
K_TRANS, K_ROT = 500.0, 20.0
T_END = 8.0
# The hold: from 1 s after the demonstration's end to T_END. Why 1 s: after the push the flange
# settles monotonically (no oscillation) onto the held pose with a ~0.7 s time constant, 0.4 mm below
# it at 4.5 s; the window measures the hold, not that approach.
HOLD_T0 = DEMO_T + 1.0
F_PUSH = np.array([10.0, 0.0, 0.0])
PUSH_T0, PUSH_LEN, RAMP_S = 1.5, 1.0, 0.2
RETURN_WAIT_S = 0.5
# Tolerances: justification in the module docstring of tests/python/test_admittance_contact.py.
DEFLECTION_REL_TOL = 0.10
CROSS_TOL_M = 2e-3
RETURN_TOL_M = 1e-3
# The bound on the hold's peak-to-peak motion.
HOLD_PTP_TOL_M = 0.5e-3
# The ablation of the hold's limit cycle: (label, parameters from t = 0, events (t, parameters)).
_MEASURED = {"rbf_at_reference": False}
_GAMMA0 = {f"Gamma_adapt[{i}]": 0.0 for i in range(1, 8)}
ABLATION = (
    ("default: network at the reference Z_r = [q_r; qd_r]", {}, ()),
    ("network at the measured Z = [q; qd] (the law before)", _MEASURED, ()),
    ("measured Z, adaptation frozen in the hold (Gamma = 0 from 3.9 s)", _MEASURED, ((3.9, _GAMMA0),)),
    ("measured Z, node placement frozen (rbf_spacing = 1e6 from 3.0 s)", _MEASURED, ((3.0, {"rbf_spacing": 1e6}),)),
    ("measured Z, boundary layer 10x wider (phi = 0.5)", {**_MEASURED, "phi": 0.5}, ()),
    ("measured Z, no boundary-layer term (beta = 0)", {**_MEASURED, **{f"beta[{i}]": 0.0 for i in range(1, 8)}}, ()),
    ("measured Z, alpha-dot unfiltered (alpha_dot_tau = 0)", {**_MEASURED, "alpha_dot_tau": 0.0}, ()),
    ("measured Z, alpha-dot filter 4x slower (alpha_dot_tau = 0.02)", {**_MEASURED, "alpha_dot_tau": 0.02}, ()),
    ("no adaptation at all (Gamma = 0)", _GAMMA0, ()),
)


def push_profile(t: np.ndarray) -> np.ndarray:
    """w(t) in [0, 1]: raised-cosine ramps of RAMP_S at both ends of [PUSH_T0, PUSH_T0 + PUSH_LEN]."""
    t = np.asarray(t, float)
    up = np.clip((t - PUSH_T0) / RAMP_S, 0.0, 1.0)
    down = np.clip((PUSH_T0 + PUSH_LEN - t) / RAMP_S, 0.0, 1.0)
    return 0.5 * (1 - np.cos(np.pi * np.minimum(up, down)))


def flange_pose(m: mujoco.MjModel, q: np.ndarray):
    d = mujoco.MjData(m)
    d.qpos[:] = q
    mujoco.mj_kinematics(m, d)
    sid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "flange")
    return d.site_xpos[sid].copy(), geo.mat_to_quat(d.site_xmat[sid].reshape(3, 3))


def demo(p0: np.ndarray, quat0: np.ndarray, dt: float = 0.01) -> tuple[np.ndarray, dict]:
    t = np.arange(int(round(DEMO_T / dt)) + 1) * dt
    s = min_jerk(t / DEMO_T).s
    p = p0 + np.outer(s, [0.0, 0.0, LIFT_M])
    q = geo.quat_mul(geo.axis_angle_quat(np.array([0.0, 1.0, 0.0]), np.radians(TILT_DEG) * s), quat0)
    cols = {"x": p[:, 0], "y": p[:, 1], "z": p[:, 2], "qw": q[:, 0], "qx": q[:, 1], "qy": q[:, 2], "qz": q[:, 3]}
    for a in ("x", "y", "z"):
        cols[f"k_{a}"] = np.full_like(t, K_TRANS)
    for a in ("rx", "ry", "rz"):
        cols[f"k_{a}"] = np.full_like(t, K_ROT)
    return t, cols


def build_dmp_fmu(work: Path, p0, quat0) -> Path:
    t, cols = demo(p0, quat0)
    csv = skills.write_demo(work / "pour_demo.csv", t, cols)
    model = work / "m.json"
    skills.run(["learn", "dmp", "--demo", csv, "--scaling", "none", "--out", model])
    fmu = work / "CartesianDmp_pour.fmu"
    skills.run(["pack", "CartesianDmp", "--model", model, "--out", fmu])
    return fmu


_IDX = re.compile(r"^(.*)\[(\d+)\]$")


def connections(src_md, dst_md) -> list[tuple[str, str]]:
    """(output of src, input of dst) pairs: Real output `b[i]` -> Real input `b_ref[i]` (scalars:
    `b` -> `b_ref`), from the two modelDescriptions only."""
    inputs = {v.name for v in dst_md.modelVariables if v.causality == "input" and v.type == "Real"}
    pairs = []
    for v in src_md.modelVariables:
        if v.causality != "output" or v.type != "Real":
            continue
        mt = _IDX.match(v.name)
        target = f"{mt.group(1)}_ref[{mt.group(2)}]" if mt else f"{v.name}_ref"
        if target in inputs:
            pairs.append((v.name, target))
    return pairs


def set_parameters(fmu: OpenFmu, params: dict) -> None:
    """Real and Boolean parameters by name."""
    by_name = {v.name: v for v in fmu.md.modelVariables}
    flags = {k: v for k, v in params.items() if by_name[k].type == "Boolean"}
    reals = {k: v for k, v in params.items() if k not in flags}
    if reals:
        port = fmu.port(list(reals))
        port.values[:] = list(reals.values())
        port.set(fmu.fmu)
    if flags:
        fmu.fmu.setBoolean([by_name[k].valueReference for k in flags], [bool(v) for v in flags.values()])


def simulate(
    m: mujoco.MjModel,
    dmp_fmu: Path,
    push: bool,
    ftc_params: dict | None = None,
    events: tuple[tuple[float, dict], ...] = (),
) -> dict:
    """One run; `events` = ((t, {parameter: value}), ...) changes tunable parameters from time t on
    (the ablation of the hold's limit cycle)."""
    n, h = m.nu, m.opt.timestep
    steps = int(round(T_END / h))
    t = np.arange(steps + 1) * h
    w = push_profile(t) if push else np.zeros_like(t)
    force = np.outer(w, F_PUSH)
    with (
        OpenFmu(dmp_fmu, instance_name="dmp") as dmp,
        OpenFmu(paths.fmu_file("AdmittanceFtc"), instance_name="ftc") as ftc,
    ):
        pairs = connections(dmp.md, ftc.md)
        src, dst = dmp.port([a for a, _ in pairs]), ftc.port([b for _, b in pairs])
        k_out = dmp.port(indexed("K", 6))
        dmp.initialize(0.0, None, {"dt_internal": h})
        f = ftc.fmu
        set_parameters(ftc, {"dt": h, **(ftc_params or {})})
        by_name = {v.name: v for v in ftc.md.modelVariables}
        f.setString([by_name["robot"].valueReference], ["wam"])
        meas = ftc.port(indexed("q", n) + indexed("qd", n) + indexed("f_ext", 3) + indexed("m_ext", 3))
        u = meas.values
        u[:] = 0.0
        u[:n] = Q0
        f.setupExperiment(startTime=0.0, stopTime=None)
        f.enterInitializationMode()
        dst.values[:] = src.get(dmp.fmu)
        dst.set(f)
        meas.set(f)
        f.exitInitializationMode()
        ftc.initialized = True
        outs = ftc.port(indexed("tau", n) + indexed("p_cmd", 3) + indexed("e1", n) + indexed("rho", n))
        d = mujoco.MjData(m)
        d.qpos[:] = Q0
        mujoco.mj_forward(m, d)
        sid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "flange")
        bid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "payload")
        flange = np.empty((steps + 1, 3))
        p_ref = np.empty((steps + 1, 3))
        K = np.empty((steps + 1, 6))
        p_cmd = np.empty((steps + 1, 3))
        f_meas = np.zeros((steps + 1, 3))
        tau = np.empty((steps + 1, n))
        e1_rho = np.empty((steps + 1, n))
        i_p = [a for a, _ in pairs].index("p[1]")
        warnings = 0
        pending = sorted(events, key=lambda ev: ev[0])
        e1 = np.empty((steps + 1, n))

        def control(k: int) -> None:
            nonlocal warnings, pending
            while pending and k * h >= pending[0][0] - 0.5 * h:
                set_parameters(ftc, pending[0][1])
                pending = pending[1:]
            flange[k] = d.site_xpos[sid]
            # external push at the flange origin: force F, moment (p_flange - p_com) x F about the COM
            d.xfrc_applied[bid, :3] = force[k]
            d.xfrc_applied[bid, 3:] = np.cross(d.site_xpos[sid] - d.xipos[bid], force[k])
            # "measured" wrench on the tool, referred to the flange origin, base frame
            fe = d.xfrc_applied[bid, :3].copy()
            me = d.xfrc_applied[bid, 3:] - np.cross(d.site_xpos[sid] - d.xipos[bid], fe)
            f_meas[k] = fe
            y_dmp = src.get(dmp.fmu)
            p_ref[k] = y_dmp[i_p : i_p + 3]
            K[k] = k_out.get(dmp.fmu)
            dst.values[:] = y_dmp
            dst.set(f)
            u[:n], u[n : 2 * n] = d.qpos, d.qvel
            u[2 * n : 2 * n + 3], u[2 * n + 3 : 2 * n + 6] = fe, me
            meas.set(f)
            status = f.fmi2DoStep(f.component, k * h, h, fmi2True)
            if status == 1:
                warnings += 1
            elif status != 0:
                raise RuntimeError(f"AdmittanceFtc doStep returned {status} at t = {k * h}")
            y = outs.get(f)
            d.ctrl[:] = y[:n]
            tau[k], p_cmd[k] = y[:n], y[n : n + 3]
            e1[k] = y[n + 3 : 2 * n + 3]
            e1_rho[k] = np.abs(e1[k]) / y[2 * n + 3 : 3 * n + 3]
            dmp.fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)

        wall0 = time.perf_counter()
        cosim.lockstep(m, d, steps, control)
        wall = time.perf_counter() - wall0
        mujoco.mj_kinematics(m, d)
        flange[steps] = d.site_xpos[sid]
        p_ref[steps], K[steps] = src.get(dmp.fmu)[i_p : i_p + 3], k_out.get(dmp.fmu)
        p_cmd[steps], tau[steps], e1_rho[steps] = p_cmd[steps - 1], tau[steps - 1], e1_rho[steps - 1]
        e1[steps] = e1[steps - 1]
        f_meas[steps] = force[steps]
        viol, sat = f.getInteger(
            [by_name["funnel_violations"].valueReference, by_name["saturation_episodes"].valueReference]
        )
    return {
        "t": t,
        "flange": flange,
        "p_ref": p_ref,
        "K": K,
        "p_cmd": p_cmd,
        "f": f_meas,
        "tau": tau,
        "e1": e1,
        "max_e1_over_rho": float(e1_rho.max()),
        "funnel_violations": int(viol),
        "saturation_episodes": int(sat),
        "badqacc": badqacc(d),
        "warnings": warnings,
        "wall_s": wall,
        "connections": pairs,
    }


def hold_metrics(r: dict) -> dict:
    """The hold (t >= HOLD_T0) of one run: flange peak-to-peak per axis, its dominant frequency, the
    static offset from the command and the largest joint-error peak-to-peak."""
    w = r["t"] >= HOLD_T0
    x = r["flange"][w]
    axis = int(np.argmax(np.ptp(x, axis=0)))
    spec = np.abs(np.fft.rfft(x[:, axis] - x[:, axis].mean()))
    freq = np.fft.rfftfreq(len(x), r["t"][1] - r["t"][0])
    return {
        "peak_to_peak_mm": (1e3 * np.ptp(x, axis=0)).tolist(),
        "dominant_frequency_hz": float(freq[1 + np.argmax(spec[1:])]),
        "mean_abs_flange_minus_p_cmd_mm": 1e3 * float(np.linalg.norm(x - r["p_cmd"][w], axis=1).mean()),
        "max_joint_e1_peak_to_peak_mrad": 1e3 * float(np.ptp(r["e1"][w], axis=0).max()),
        "funnel_violations_fmu": r["funnel_violations"],
    }


def evaluate(work: Path | None = None) -> tuple[dict, dict]:
    rob = robot_mod.load(paths.robot_file("wam"))
    m = perturbed_plant.load_model(rob, mass_scale=1.0, payload_mass=BOTTLE_MASS)
    p0, quat0 = flange_pose(m, Q0)
    own = work is None
    work = Path(tempfile.mkdtemp(prefix="admittance_contact_")) if own else work
    try:
        dmp_fmu = build_dmp_fmu(work, p0, quat0)
        free = simulate(m, dmp_fmu, push=False)
        pushed = simulate(m, dmp_fmu, push=True)
        ablation = [
            {"case": label, **hold_metrics(simulate(m, dmp_fmu, push=False, ftc_params=p, events=ev))}
            for label, p, ev in ABLATION
        ]
    finally:
        if own:
            shutil.rmtree(work, ignore_errors=True)
    t = free["t"]
    defl = pushed["flange"] - free["flange"]
    defl_cmd = pushed["p_cmd"] - free["p_cmd"]
    f_over_k = pushed["f"] / pushed["K"][:, :3]
    plateau = (t >= PUSH_T0 + RAMP_S + 0.15) & (t <= PUSH_T0 + PUSH_LEN - RAMP_S)
    after = t >= PUSH_T0 + PUSH_LEN + RETURN_WAIT_S
    free_err = np.linalg.norm(free["flange"] - free["p_cmd"], axis=1)
    mean_d, mean_fk = defl[plateau].mean(axis=0), f_over_k[plateau].mean(axis=0)
    ax = int(np.argmax(np.abs(F_PUSH)))
    res = {
        "plant": {
            **perturbed_plant.description(mass_scale=1.0, payload_mass=BOTTLE_MASS),
            "note": "nominal WAM links (mass_scale 1); a 0.75 kg bottle at the flange site frame (solid "
            "sphere r = 0.05 m, COM at the flange origin) unknown to AdmittanceFtc",
        },
        "q0": Q0.tolist(),
        "flange_start_m": p0.tolist(),
        "flange_start_quat_wxyz": quat0.tolist(),
        "skill": {
            "demo_duration_s": DEMO_T,
            "tilt_deg_about_base_y": TILT_DEG,
            "lift_m": LIFT_M,
            "stiffness_demo": [K_TRANS] * 3 + [K_ROT] * 3,
            "learned_K_range": [pushed["K"].min(axis=0).tolist(), pushed["K"].max(axis=0).tolist()],
        },
        "connections": [f"{a} -> {b}" for a, b in pushed["connections"]],
        "push": {
            "force_N": F_PUSH.tolist(),
            "t0_s": PUSH_T0,
            "duration_s": PUSH_LEN,
            "ramp_s": RAMP_S,
            "applied": "xfrc_applied on the bottle body, line of action through the flange origin",
        },
        "plateau_window_s": [PUSH_T0 + RAMP_S + 0.15, PUSH_T0 + PUSH_LEN - RAMP_S],
        "plateau_mean_deflection_mm": (1e3 * mean_d).tolist(),
        "plateau_mean_F_over_K_mm": (1e3 * mean_fk).tolist(),
        "plateau_mean_command_deflection_mm": (1e3 * defl_cmd[plateau].mean(axis=0)).tolist(),
        "plateau_deflection_over_F_over_K_push_axis": float(mean_d[ax] / mean_fk[ax]),
        "plateau_max_abs_deflection_minus_F_over_K_mm": (1e3 * np.abs(defl - f_over_k)[plateau].max(axis=0)).tolist(),
        "max_deflection_mm": (1e3 * np.abs(defl).max(axis=0)).tolist(),
        "return_error_max_mm_after": 1e3 * float(np.linalg.norm(defl[after], axis=1).max()),
        "return_error_final_mm": 1e3 * float(np.linalg.norm(defl[-1])),
        "return_window_s": [PUSH_T0 + PUSH_LEN + RETURN_WAIT_S, T_END],
        "free_run_limit_cycle_mm": 1e3 * float(free_err[t >= 4.0].max()),
        "hold_window_s": [HOLD_T0, T_END],
        "hold_peak_to_peak_mm": {
            key: hold_metrics(r)["peak_to_peak_mm"] for key, r in (("no_push", free), ("push", pushed))
        },
        "hold_ablation": ablation,
        "free_run_flange_minus_p_cmd_mm_at_3_5s": 1e3 * float(free_err[np.argmin(np.abs(t - 3.5))]),
        "free_run_tracking_max_mm": 1e3 * float(np.linalg.norm(free["flange"] - free["p_ref"], axis=1).max()),
        "tolerances": {"deflection_rel": DEFLECTION_REL_TOL, "cross_axis_m": CROSS_TOL_M, "return_m": RETURN_TOL_M},
    }
    for key, r in (("no_push", free), ("push", pushed)):
        res[key] = {
            "funnel_violations_fmu": r["funnel_violations"],
            "max_abs_e1_over_rho": r["max_e1_over_rho"],
            "saturation_episodes_fmu": r["saturation_episodes"],
            "badqacc_warnings": r["badqacc"],
            "dostep_warning_returns": r["warnings"],
            "wall_s": r["wall_s"],
            "max_tau_over_limit": float((np.abs(r["tau"]) / rob.array("torque_limit")).max()),
        }
    res["badqacc_warnings"] = free["badqacc"] + pushed["badqacc"]
    cross = [i for i in range(3) if i != ax]
    res["plateau_max_abs_cross_axis_deflection_mm"] = 1e3 * float(np.abs(defl[plateau][:, cross]).max())
    res["checks"] = {
        "yields_by_F_over_K": abs(mean_d[ax] / mean_fk[ax] - 1.0) <= DEFLECTION_REL_TOL,
        "cross_axis_small": np.abs(defl[plateau][:, cross]).max() <= CROSS_TOL_M,
        "returns": res["return_error_max_mm_after"] <= 1e3 * RETURN_TOL_M,
        "holds_still": max(max(v) for v in res["hold_peak_to_peak_mm"].values()) <= 1e3 * HOLD_PTP_TOL_M,
        "no_funnel_violation": free["funnel_violations"] == 0 and pushed["funnel_violations"] == 0,
        "no_badqacc": res["badqacc_warnings"] == 0,
    }
    res["passed"] = all(res["checks"].values())
    return res, {"t": t, "defl": defl, "defl_cmd": defl_cmd, "f_over_k": f_over_k}


def figure(tr: dict, path: Path) -> Path:
    plt = figures.plt
    t = tr["t"]
    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    for i, (a, lab) in enumerate(zip(axes, "xyz")):
        a.plot(t, 1e3 * tr["f_over_k"][:, i], "k--", lw=1.2, label="F/K (learned K)")
        a.plot(t, 1e3 * tr["defl_cmd"][:, i], "C1", lw=0.8, label="command p_cmd deflection")
        a.plot(t, 1e3 * tr["defl"][:, i], "C0", lw=1.0, label="measured flange deflection")
        a.axvspan(PUSH_T0, PUSH_T0 + PUSH_LEN, color="0.92")
        a.set_ylabel(f"{lab} [mm]")
        a.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="upper right")
    axes[0].set_title("WAM + 0.75 kg bottle, CartesianDmp -> AdmittanceFtc: push vs no-push flange deflection")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def run(out_dir: Path, quick: bool) -> experiment.Result:
    out_dir.mkdir(parents=True, exist_ok=True)
    wall0 = time.perf_counter()
    res, tr = evaluate()
    figure(tr, out_dir / "deflection.png")
    res["figures"] = ["deflection.png"]
    res["wall_total_s"] = time.perf_counter() - wall0
    print(
        json.dumps(
            {
                k: res[k]
                for k in (
                    "plateau_mean_deflection_mm",
                    "plateau_mean_F_over_K_mm",
                    "plateau_deflection_over_F_over_K_push_axis",
                    "return_error_max_mm_after",
                    "hold_peak_to_peak_mm",
                    "badqacc_warnings",
                    "passed",
                    "wall_total_s",
                )
            },
            indent=1,
        )
    )
    return experiment.finish(NAME, out_dir, res, res.pop("checks"), quick)


if __name__ == "__main__":
    sys.exit(experiment.main(sys.modules[__name__]))
