"""Issue 6 item 3: kinesthetic refinement, simulated (seed 004 §III, docs/methods.md §D.1-D.3, §E.1-E.4).

Plant: the two-LWR-4 peg-in-hole scene of peg_in_hole.py (misalignment 0: the tube axis is arm 2's
flange z axis, so the hole axis in relative coordinates is p_r,x = p_r,y = 0 with q_r = 1).

Nominal skill (a deliberately wrong "demonstration"): relative coordinates only move (p_a, q_a, q_r
constant at the start configuration): p_r,z decreases by STANDOFF + DEPTH (peg tip STANDOFF = 100 mm
before the tube mouth -> 25 mm deep in the bore), minimum jerk over T_DEMO; the lateral p_r,y carries a
raised-cosine detour of OFFSET = 8 mm centred at tip distance 50 mm, zero outside tip distances
90 ... 10 mm (max slope 0.31). Written per arm (inverse of §E.1, tool offset o = HOLE_OFFSET) and
learned with `skillfmu learn bimanual --offset 0,1,0,0`.

Co-simulation (1 ms, step order of cosim.run_arms): mj_step1 -> operator forces (xfrc_applied) -> nu from
the measured wrenches -> BimanualDmp outputs (at t_k) -> BimanualImpedance inputs by name, doStep ->
torques (+ payload compensation) -> BimanualDmp doStep(t_k, h) with nu -> mj_step2 -> F/T read.
  * BimanualImpedance: FMU defaults kappa = 1000 N/m / 300 N m/rad (no adaptation during refinement),
    M_d = 10 kg / 1 kg m^2, xi = 1, K_f = 1 (static deflection F/K for a measured wrench), W_a = 1.
  * Payload compensation [choice, stated]: the FMU's rig model lacks the peg (0.3 kg) and tube (0.4 kg);
    the master adds J_com^T m g for each tool (a real controller is configured with its tool load).
    Without it the unmodelled weight is a constant tracking error that §D.3 would fold into the
    nominal path every cycle.
  * Operator (two hands, one on the peg near its tip, one on the tube at its mouth, equal and opposite
    forces: a pinch, so the absolute wrench is ~0 and the relative one is the push; both are on the tool
    side of the F/T sensors, which measure them):
      - tangential push F_t = nu_des / k1 along the nominal direction of motion of the peg relative to
        the tube (u_w = -R_a t), nu_des scripted per pass (forward, backward, forward), raised-cosine
        ramps of T_RAMP when it changes;
      - lateral correction inside the pushed segment only (demo time T_SEG0 ... T_SEG1, ramped in/out
        over SEG_RAMP): a spring K_H toward the true hole axis, f = -K_H r_lat (r_lat = peg tip minus its
        projection on the hole axis), projected orthogonal to u_w (so that it does not change nu),
        saturated at F_LAT_MAX.
  * Speed factor §D.2: nu = clip(k1 F_r . t, -NU_MAX, NU_MAX), F_r = 1/2 R_a^T (f_2 - f_1) (§E.3 dual
    relative force) from the F/T wrenches of the previous step, low-passed with 10 ms (like an F/T
    filter); t = forward unit tangent of the current nominal relative path at the DMP's phase (from the
    demonstration table: at nu = 0 the DMP's own velocity has no direction); k2 = 0 (the nominal has no
    rotation, s = omega_n/|omega_n| is undefined).
  * Passes and cycles [seed 004 §III: "the cycle counter is incremented whenever the operator changes
    the direction"]: every refinement run ("cycle" in the results) consists of three monotone passes,
    forward from the start past the pushed segment (to T_SEG1), backward to before it (T_SEG0), forward
    to the end. At each direction change (nu changes sign, hysteresis NU_SWITCH) the pass just finished
    is applied with §D.3 to the demonstration samples at the phases it visited, the table is re-encoded
    with the CLI, and a new BimanualDmp instance with the new model is started and fast-forwarded
    (nu = 1) to the current phase, then continues with the current nu. After the last pass the same.
  * §D.3 [choice]: per arm (seed 004: "regarding the nominal trajectory of each robot independently"),
    at the demonstration's sample times t_j (phase x_j = exp(-alpha_x t_j / tau)) visited by the pass:
      p_{n,l+1}(x_j) = p_{n,l}(x_j) + zeta (p(x_j) - p_dmp(x_j))
      q_{n,l+1}(x_j) = exp(zeta log(q(x_j) * conj(q_dmp(x_j)))) * q_{n,l}(x_j)
    with p(x), q(x) the executed flange poses and p_dmp, q_dmp the streamed nominal (BimanualDmp output)
    at the same demonstration time, linearly interpolated in demonstration time (`skillfmu refine`). This is §D.3 with the deviation measured against
    what was commanded; it equals p_n + zeta (p - p_n) up to the DMP's reproduction error, which then is
    not folded into the table. log canonicalises w >= 0 (quaternions compared modulo sign), sign
    continuity re-applied before encoding. ZETA = 0.8 (seed 004 §V).
  * Final pass (after N_CYCLES cycles): forward only with the refined model, estimate_stiffness = true
    (§E.4 estimator of the FMU); in the bore (depth > chamfer + 2 mm) the operator also probes the walls
    with a rotating lateral push PROBE_F at arm 1's link 7 (the wrist, above the F/T sensor: seed 004 §V
    "push at the robot at the wrist ... to get non-biased force reading"). The recorded Sigma vs phase is
    encoded with `skillfmu learn sigma-profile`.

Measured: max lateral deviation |p_r,(x,y)| of the nominal (demonstration table) from the hole axis in the
pushed segment after each cycle; the change of the table outside the pushed segment (lateral and
total); the jump of the streamed nominal and of the executed pose at each model swap, and the
executed velocity jump; nu(t); Sigma(x) recorded and encoded; |tau|/limit, MuJoCo warnings.

Quick and full form are the same: the claim is the lateral error after three cycles (8 -> 1.9 -> 0.45
-> 0.11 mm against a 0.5 mm bound), which fewer cycles would not show.

    .venv/bin/python -m skillfmu_validation.experiments.kinesthetic_refinement
"""

from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path

import numpy as np
from fmpy import read_model_description

from ... import experiment, paths, skills
from ... import peg_in_hole as ph
from ...fmu_io import indexed
from .nominal import (
    K1,
    K_H,
    N_CYCLES,
    NAME,
    NU_MAX,
    OFFSET,
    PROBE_F,
    SIGMA_BASIS,
    STANDOFF,
    T_DEMO,
    T_SEG0,
    T_SEG1,
    TOL_OUTSIDE_LAT,
    TOL_SEGMENT,
    ZETA,
    Table,
    encode,
    nominal_table,
    segment_mask,
)
from .plots import make_figures
from .refinement import d3_update as d3_update  # the §D.3 update, importable as kinesthetic_refinement.d3_update
from .simulation import FINAL, REFINE, RunLog, simulate

# ---------------------------------------------------------------- Σ(x) encoding


def write_sigma_samples(log: RunLog, path: Path, alpha_x: float) -> Path:
    """CSV `phase,abs.Sigma[1..6],rel.Sigma[1..6]` of the final pass (one row per 10 ms, phases strictly
    decreasing: the pass is forward-only)."""
    x = np.exp(-alpha_x * log.te / T_DEMO)
    keep = np.arange(0, len(x), 10)
    keep = keep[np.concatenate([[True], np.diff(x[keep]) < 0])]
    header = ",".join(["phase"] + indexed("abs.Sigma", 6) + indexed("rel.Sigma", 6))
    np.savetxt(
        path, np.column_stack([x[keep], log.sigma[keep]]), delimiter=",", header=header, comments="", fmt="%.17g"
    )
    return path


def eval_sigma_profile(profile: dict, x: np.ndarray) -> np.ndarray | None:
    """Σ(x) (len(x) x 12) from a `skillfmu learn sigma-profile` file: normalised Gaussian RBFs
    (docs/methods.md A.3 form without the factor x, as §D.1), clipped >= 0. None if the format is not
    understood (the report then says so)."""
    try:
        p = profile.get("sigma", profile)
        basis = p["basis"]
        c, w = np.asarray(basis["centres"], float), np.asarray(basis["widths"], float)
        W = np.asarray(p["weights"], float)
    except (KeyError, TypeError):
        return None
    psi = np.exp(-w[None, :] * (np.asarray(x, float)[:, None] - c[None, :]) ** 2)
    psi /= psi.sum(axis=1, keepdims=True)
    if W.shape[0] != len(c):
        W = W.T
    return np.maximum(psi @ W, 0.0)


# ---------------------------------------------------------------- experiment


def lateral_metrics(table: Table, table0: Table) -> dict:
    pr, pr0 = table.rel(), table0.rel()
    seg = segment_mask(table.t)
    lat = np.linalg.norm(pr[:, :2], axis=1)
    d_lat = np.linalg.norm(pr[:, :2] - pr0[:, :2], axis=1)
    d_all = np.linalg.norm(pr - pr0, axis=1)
    return {
        "segment_max_lateral_mm": float(lat[seg].max() * 1e3),
        "outside_max_lateral_change_mm": float(d_lat[~seg].max() * 1e3),
        "outside_max_total_change_mm": float(d_all[~seg].max() * 1e3),
        "outside_max_lateral_mm": float(lat[~seg].max() * 1e3),
    }


def reversal_metrics(log: RunLog) -> list[dict]:
    """At each model swap: jump of the streamed nominal (relative p) and of the executed relative p and
    joint velocities between the steps before and after the swap."""
    out = []
    h = log.t[1] - log.t[0]
    for s in log.swaps:
        k = s["k"]
        if k < 1 or k + 1 >= len(log.t):
            continue
        d_exec = np.linalg.norm(log.rel_exec[k + 1] - 2 * log.rel_exec[k] + log.rel_exec[k - 1])  # 2nd difference
        v_before = (log.rel_exec[k] - log.rel_exec[k - 1]) / h
        v_after = (log.rel_exec[k + 1] - log.rel_exec[k]) / h
        out.append(
            {
                "t_s": float(s["t"]),
                "demo_time_s": float(s["te_old"]),
                "nu": float(s["nu"]),
                "nominal_rel_jump_mm": s["nominal_jump_m"] * 1e3,
                "nominal_arm1_jump_mm": s["nominal_jump_arm1_m"] * 1e3,
                "executed_rel_second_difference_um": float(d_exec * 1e6),
                "executed_rel_velocity_jump_mm_s": float(np.linalg.norm(v_after - v_before) * 1e3),
                "joint_velocity_jump_rad_s": float(np.abs(log.qd[k + 1] - log.qd[k]).max()),
            }
        )
    return out


def evaluate(out_dir: Path | None = None, progress: bool = True) -> dict:
    wall0 = time.perf_counter()
    out_dir = out_dir or paths.REPORT_DIR / NAME
    out_dir.mkdir(parents=True, exist_ok=True)
    scene = ph.Scene(misalignment=0.0)
    init = ph.initial_configuration(scene, STANDOFF)
    table0 = nominal_table(init)
    tables = [table0]
    logs = []
    cycles = []
    with tempfile.TemporaryDirectory(prefix="kinref_") as tmp:
        work = Path(tmp)
        for c in range(N_CYCLES):
            print(f"  cycle {c + 1}/{N_CYCLES}", flush=True)
            log = simulate(scene, init, tables[-1], REFINE, work, f"cycle{c + 1}", progress=progress)
            logs.append(log)
            tables.append(log.tables[-1])
            per_pass = [lateral_metrics(tb, table0)["segment_max_lateral_mm"] for tb in log.tables[1:]]
            met = lateral_metrics(tables[-1], table0)
            met.update(
                {
                    "cycle": c + 1,
                    "passes": len(log.tables) - 1,
                    "segment_max_lateral_after_each_pass_mm": per_pass,
                    "sim_s": float(log.t[-1]),
                    "wall_s": log.wall_s,
                    "reversals": reversal_metrics(log),
                    "max_tau_over_limit": float(np.abs(log.tau / log.tau_limit).max()),
                    "mujoco_warnings": log.warnings,
                    "badqacc": log.badqacc,
                    "saturation_episodes": log.saturation_episodes,
                    "nu_min": float(log.nu.min()),
                    "nu_max": float(log.nu.max()),
                    "max_operator_lateral_force_N": float(
                        np.linalg.norm(log.f_op[:, :3] - 0 * log.f_op[:, :3], axis=1).max()
                    ),
                }
            )
            cycles.append(met)
            print(
                f"    -> pushed segment max |p_r,lat| {met['segment_max_lateral_mm']:.3f} mm, outside change "
                f"{met['outside_max_lateral_change_mm']:.3f} mm lateral / {met['outside_max_total_change_mm']:.3f} mm total",
                flush=True,
            )
        print("  final pass (Σ estimation)", flush=True)
        final = simulate(scene, init, tables[-1], FINAL, work, "final", estimate=True, progress=progress)
        model = encode(tables[-1], out_dir, "refined")
        alpha_x = json.loads(model.read_text())["model"]["config"]["params"]["alpha_x"]
        samples = write_sigma_samples(final, out_dir / "sigma_samples.csv", alpha_x)
        prof_path = out_dir / "sigma_profile.json"
        skills.run(["learn", "sigma-profile", "--samples", samples, "--basis", SIGMA_BASIS, "--out", prof_path])
        profile = json.loads(prof_path.read_text())
    seg0 = lateral_metrics(table0, table0)
    x_in = final.depth > scene.chamfer_depth + 0.004  # well inside the bore, probe running
    xs = np.exp(-alpha_x * final.te / T_DEMO)
    enc = eval_sigma_profile(profile, xs)
    sig = {
        "recorded_rel_Sigma_in_bore_mean_N_per_m": final.sigma[x_in, 6:9].mean(axis=0).tolist() if x_in.any() else None,
        "recorded_rel_Sigma_in_bore_p95_N_per_m": np.percentile(final.sigma[x_in, 6:9], 95, axis=0).tolist()
        if x_in.any()
        else None,
        "recorded_rel_Sigma_in_bore_fraction_nonzero": (final.sigma[x_in, 6:9] > 0).mean(axis=0).tolist()
        if x_in.any()
        else None,
        "recorded_rel_Sigma_in_bore_median_N_per_m": np.median(final.sigma[x_in, 6:9], axis=0).tolist()
        if x_in.any()
        else None,
        "recorded_rel_Sigma_free_median_N_per_m": np.median(final.sigma[final.depth < -0.01, 6:9], axis=0).tolist(),
    }
    if enc is not None:
        sig["encoded_rel_Sigma_in_bore_mean_N_per_m"] = enc[x_in, 6:9].mean(axis=0).tolist() if x_in.any() else None
        sig["encoding_rms_error_N_per_m"] = float(np.sqrt(np.mean((enc - final.sigma) ** 2)))
    else:
        sig["encoded"] = "profile format not evaluated here (see sigma_profile.json)"
    res = {
        "experiment": NAME,
        "initial_segment_max_lateral_mm": seg0["segment_max_lateral_mm"],
        "cycles": cycles,
        "final_segment_max_lateral_mm": cycles[-1]["segment_max_lateral_mm"],
        "final_outside_max_lateral_change_mm": cycles[-1]["outside_max_lateral_change_mm"],
        "final_outside_max_total_change_mm": cycles[-1]["outside_max_total_change_mm"],
        "final_pass": {
            "sim_s": float(final.t[-1]),
            "max_depth_mm": float(final.depth.max() * 1e3),
            "max_tip_lateral_in_bore_mm": float(final.tip_lateral[x_in].max() * 1e3) if x_in.any() else None,
            "max_tau_over_limit": float(np.abs(final.tau / final.tau_limit).max()),
            "mujoco_warnings": final.warnings,
            "badqacc": final.badqacc,
            **sig,
        },
        "tolerances": {"segment_mm": TOL_SEGMENT * 1e3, "outside_lateral_mm": TOL_OUTSIDE_LAT * 1e3},
        "parameters": {
            "zeta": ZETA,
            "k1_per_N": K1,
            "k2": 0.0,
            "nu_max": NU_MAX,
            "operator_K_H_N_per_m": K_H,
            **impedance_defaults(),
            "W_a": 1.0,
            "offset_mm": OFFSET * 1e3,
            "pushed_segment_demo_time_s": [T_SEG0, T_SEG1],
            "demo_T_s": T_DEMO,
            "orthogonal_update": True,
            "probe_N": PROBE_F,
        },
        "max_tau_over_limit": float(max(c["max_tau_over_limit"] for c in cycles)),
        "badqacc_warnings": int(sum(c["badqacc"] for c in cycles) + final.badqacc),
    }
    res["table"] = [
        ["after", "pushed segment max |p_r,lat| [mm]", "outside: lateral change [mm]", "outside: total change [mm]"],
        ["demonstration", seg0["segment_max_lateral_mm"], 0.0, 0.0],
    ] + [
        [
            f"cycle {c['cycle']}",
            c["segment_max_lateral_mm"],
            c["outside_max_lateral_change_mm"],
            c["outside_max_total_change_mm"],
        ]
        for c in cycles
    ]
    res["figures"] = make_figures(out_dir, tables, logs, final, enc, xs, scene)
    res["runtime_s"] = time.perf_counter() - wall0
    failures = []
    if not res["final_segment_max_lateral_mm"] < TOL_SEGMENT * 1e3:
        failures.append(f"pushed segment {res['final_segment_max_lateral_mm']:.3f} mm >= {TOL_SEGMENT * 1e3} mm")
    if not res["final_outside_max_lateral_change_mm"] < TOL_OUTSIDE_LAT * 1e3:
        failures.append(
            f"outside lateral change {res['final_outside_max_lateral_change_mm']:.3f} mm >= {TOL_OUTSIDE_LAT * 1e3} mm"
        )
    if res["badqacc_warnings"] or any(c["mujoco_warnings"] for c in cycles) or final.warnings:
        failures.append("MuJoCo warnings")
    res["failures"] = failures
    return res


def impedance_defaults() -> dict:
    """κ, K_min and the apparent mass the run used: BimanualImpedance's start values (this experiment keeps
    the FMU's defaults), read from its modelDescription so that results.json cannot drift from the FMU."""
    md = read_model_description(str(paths.fmu_file("BimanualImpedance")))
    start = {v.name: float(v.start) for v in md.modelVariables if v.name.split("[")[0] in ("kappa", "K_min", "mass")}
    return {
        "kappa": [start["kappa[1]"], start["kappa[2]"]],
        "K_min": [start["K_min[1]"], start["K_min[2]"]],
        "apparent_mass": [start["mass[1]"], start["mass[2]"]],
    }


def run(out_dir: Path, quick: bool) -> experiment.Result:
    res = evaluate(out_dir)
    print(
        json.dumps(
            {
                k: res[k]
                for k in (
                    "initial_segment_max_lateral_mm",
                    "final_segment_max_lateral_mm",
                    "final_outside_max_lateral_change_mm",
                    "final_outside_max_total_change_mm",
                    "runtime_s",
                )
            },
            indent=1,
        )
    )
    if res["failures"]:
        print("FAILED: " + "; ".join(res["failures"]))
    return experiment.finish(NAME, out_dir, res, {"bounds_hold": not res["failures"]}, quick)
