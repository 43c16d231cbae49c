"""Peg-in-hole assembly studies: the Σ estimator settings (sigma_study), the W_a switch variants
(switch_comparison) and the W_a = 0 drift diagnostic."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ... import peg_in_hole as ph
from .scene import (
    PARAMS_INSERTION,
    REFINE_ALPHA_S,
    REFINE_WRENCH_TAU,
    SIGMA_STUDY_SETTINGS,
    STANDOFF,
    SWITCH_WINDOW,
    T_BLEND,
    T_SWITCH,
    TAU_F,
    Plan,
    Run,
    execute,
    metrics,
    refinement,
    sigma_summary,
    simulate,
)


def sigma_study(case: dict, work: Path, settings=SIGMA_STUDY_SETTINGS) -> list[dict]:
    """Item 4b: the refinement pass and the adapted run per estimator setting (alpha_s, estimator_filter) at one
    misalignment; the experiment's own setting is taken from the case (not rerun). Σ across / along (encoded,
    insertion segment), t95, steady and peak lateral force, K across / along in the insertion segment."""
    scene = case["scene"]
    init = ph.initial_configuration(scene, STANDOFF)
    mf = metrics(case["fixed"])
    out = []
    for alpha_s, tau in settings:
        if (alpha_s, tau) == (REFINE_ALPHA_S, REFINE_WRENCH_TAU):
            sg, ma, mr = case["sigma"], metrics(case["adapted"]), metrics(case["refine"])
        else:
            wd = work / f"sigma_{alpha_s:g}_{tau}"
            wd.mkdir(parents=True, exist_ok=True)
            ref, prof = refinement(scene, init, wd, alpha_s=alpha_s, wrench_tau=tau)
            sg, mr = sigma_summary(prof, ref), metrics(ref)
            ma = metrics(execute(scene, init, True, prof))
        out.append(
            {
                "misalignment_mm": 1e3 * scene.misalignment,
                "alpha_s": alpha_s,
                "estimator_filter_s": tau,
                "default": (alpha_s, tau) == (REFINE_ALPHA_S, REFINE_WRENCH_TAU),
                "sigma_across_mean": sg["sigma_across_mean"],
                "sigma_along_mean": sg["sigma_along_mean"],
                "across_over_along": sg["sigma_across_mean"] / max(sg["sigma_along_mean"], 1e-9),
                "t95_s": ma["insertion_time_s"],
                "t95_fixed_s": mf["insertion_time_s"],
                "completed": ma["completed"],
                "lateral_steady_N": ma["lateral_force_steady_N"],
                "lateral_steady_fixed_N": mf["lateral_force_steady_N"],
                "lateral_peak_N": ma["lateral_force_peak_N"],
                "K_across_inside_mean": ma["K_across_inside_mean"],
                "K_along_inside_mean": ma["K_along_inside_mean"],
                "saturation_episodes": ma["saturation_episodes"],
                "refinement_completed": mr["completed"],
            }
        )
    return out


def switch_window(plan: Plan, t: np.ndarray) -> np.ndarray:
    t_end = plan.t_switch0 + T_SWITCH
    return (t >= plan.t_switch0 - SWITCH_WINDOW[0]) & (t < min(t_end + SWITCH_WINDOW[1], plan.t_low0))


def placement_metrics(run: Run) -> dict:
    """Fixture placement outcome: the tube's mid-axis point (mouth site + tube_length/2 into the bore; the
    seat is defined for it, ph.fixture_seat) minus the seat, mean over the last 0.3 s, world axes (x across
    the slot, y along it, z vertical: ~0 when the tube rests on the floor); the peak of the 10 ms-filtered
    fixture contact force norm and its final mean."""
    s, h = run.scene, run.h
    mid = run.extra["mouth"] + 0.5 * s.tube_length * run.axis
    err = mid[-300:].mean(axis=0) - ph.fixture_seat(s)
    ff = np.linalg.norm(ph.lowpass(run.fixture_f, TAU_F, h), axis=1)
    return {
        "seat_error_mm": (1e3 * err).tolist(),
        "seat_error_norm_mm": 1e3 * float(np.linalg.norm(err)),
        "seat_error_cross_mm": 1e3 * float(np.hypot(err[0], err[2])),
        "fixture_force_peak_filtered_N": float(ff.max()),
        "fixture_force_final_N": float(ff[-300:].mean()),
        "placement_max_abs_qd": float(np.abs(run.qd[run.t >= Plan().t_low0]).max()),
    }


def _joint_motion(run: Run, w: np.ndarray) -> dict:
    h = run.h
    qdd = np.vstack([np.zeros((1, 14)), np.diff(run.qd, axis=0) / h])
    qdd_f = ph.lowpass(qdd, TAU_F, h)
    jerk = np.vstack([np.zeros((1, 14)), np.diff(qdd_f, axis=0) / h])
    return {
        "window_s": [float(run.t[w][0]), float(run.t[w][-1])],
        "max_abs_qd": float(np.abs(run.qd[w]).max()),
        "max_abs_qdd_raw": float(np.abs(qdd[w]).max()),
        "max_abs_qdd_filtered": float(np.abs(qdd_f[w]).max()),
        "max_abs_jerk_filtered": float(np.abs(jerk[w]).max()),
        "max_tau_over_limit": float((np.abs(run.tau[w]) / run.tau_limit).max()),
    }


def switch_metrics(run: Run, plan: Plan) -> dict:
    """Item 4c: joint motion in the window around the W_a switch (before the lowering starts): max |qd|,
    max |qdd| (finite differences of MuJoCo's qvel: raw, and after the 10 ms low-pass), max |jerk|
    (difference of the filtered qdd), and the absolute-pose error the switch has to remove (FMU output
    abs.e at the switch's start, to the FMU's re-anchored reference: ~0 with re-anchoring). 'blend_window':
    the same over the switch window extended to 0.1 s past the end of the latest blend (the step's:
    t_switch0 + T_SWITCH/2 + T_BLEND; a ramp re-anchors at each of its steps and blends after it ends, to
    t_switch0 + T_SWITCH + T_BLEND), the same window for every variant; plus the fixture placement outcome
    (placement_metrics)."""
    w = switch_window(plan, run.t)
    # the first row with W_a > 0 (a ramp is 0 at its start): the FMU re-anchors there
    k0 = int(np.argmax(run.t >= plan.t_anchor - 0.5 * run.h)) + (0 if plan.switch == "step" else 1)
    wb = (run.t >= plan.t_switch0 - SWITCH_WINDOW[0]) & (
        run.t < plan.t_switch0 + T_SWITCH + T_BLEND + SWITCH_WINDOW[1]
    )  # same for every variant
    return {
        "switch": plan.switch,
        "T_switch_s": T_SWITCH if plan.switch == "smooth" else 0.0,
        "wa_blend_time_s": plan.blend_s,
        **_joint_motion(run, w),
        "abs_pos_error_at_switch_mm": 1e3 * float(np.linalg.norm(run.e[k0, 0:3])),
        "abs_rot_error_at_switch_rad": float(np.linalg.norm(run.e[k0, 3:6])),
        "abs_pos_error_max_after_switch_mm": 1e3
        * float(np.linalg.norm(run.e[w & (run.t >= run.t[k0]), 0:3], axis=1).max()),
        "blend_window": _joint_motion(run, wb),
        "placement": placement_metrics(run),
    }


SWITCH_VARIANTS = {
    "step": Plan(switch="step", blend_s=0.0),
    "ramp": Plan(switch="smooth", blend_s=0.0),
    "step_blend": Plan(switch="step", blend_s=T_BLEND),
    "ramp_blend": Plan(switch="smooth", blend_s=T_BLEND),
}


def switch_comparison(
    scene: ph.Scene, init, profile: Path | None, adapt: bool = True, variants=tuple(SWITCH_VARIANTS)
) -> dict:
    """The same execution with an abrupt 0 -> 1 W_a step (at the ramp's midpoint) and the raised-cosine ramp
    (T_SWITCH), each without (wa_blend_time = 0) and with the FMU's re-anchoring (wa_blend_time = T_BLEND);
    returns the runs and their switch_metrics."""
    out = {}
    for name in variants:
        plan = SWITCH_VARIANTS[name]
        run = execute(scene, init, adapt, profile, plan)
        out[name] = {"run": run, "plan": plan, "metrics": switch_metrics(run, plan)}
    return out


def w_a_zero_diagnostic(scene: ph.Scene, t_end: float = 2.0) -> list[dict]:
    """FINDINGS[1]: W_a = 0, the nominal held at the start pose, payloads given: how far the free absolute
    pose moves with the FMU's default joint-limit gain and with k_jl = 0."""
    out = []
    for k_jl in (0.5, 0.0):
        wz = simulate(
            scene,
            Plan(w_a_insertion=0.0, t_switch0=1e9, absolute_phase=False, t_end=t_end),
            adapt=False,
            estimate=False,
            label="w_a_zero",
            progress=False,
            params={**PARAMS_INSERTION, "k_jl": k_jl},
            hold=True,
        )
        out.append(
            {
                "k_jl": k_jl,
                "t_end_s": t_end,
                "max_abs_position_drift_mm": (1e3 * np.abs(wz.coords_pa - wz.nominal_pa).max(axis=0)).tolist(),
                "max_rel_pos_err_mm": 1e3 * float(np.abs(wz.e[:, 6:9]).max()),
                "max_abs_qd": float(np.abs(wz.qd).max()),
                "saturation_episodes": wz.saturation_episodes,
                "badqacc": wz.badqacc,
            }
        )
    return out
