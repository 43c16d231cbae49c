"""Issue 6 item 4: bimanual peg-in-hole with `BimanualImpedance` on the two-LWR-4 MuJoCo scene
(validation/skillfmu_validation/peg_in_hole.py), seed 004 §V simplified.

Task (both phases in one run, one BimanualImpedance instance, 1 ms lock-step, step order of
cosim.run_arms: mj_step1 -> set inputs -> fmi2DoStep(t, h) -> get torques -> ctrl -> mj_step2):
  1. relative insertion: from the scene's initial configuration (peg tip STANDOFF before the tube
     mouth, flanges coaxial; the tube axis itself is `misalignment` off that axis, along arm 2's flange x
     = world z), a minimum-jerk decrease of p_r,z by STANDOFF + insertion_depth over T_INS, the absolute
     pose held at its start value; then a hold;
  2. absolute placement: p_a lowered (minimum jerk over T_LOW) by fixture_drop + PRESS onto
     `fixture_seat` (PRESS = 2 mm below the seat: the tube's flat then presses on the slot floor with
     ~ K_a PRESS), then a hold. W_a is 0 during phase 1 (seed 004 §V: "only the relative part of the
     task") and is switched to 1 before the lowering starts, i.e. before any absolute contact (issue 6
     item 4c); the switch is a raised-cosine ramp of T_SWITCH = 0.2 s (or, for comparison, a step), and the
     FMU re-anchors the absolute reference to the actual absolute pose at each step W_a changes and blends
     it back to the planned path by minimum jerk over wa_blend_time = T_BLEND = 0.5 s (its default;
     FINDINGS[4]: without it the ramp removes the absolute drift of the W_a = 0 phase almost as abruptly
     as a step).
     The peg and tube are given to the FMU as payloads (payload_params, from the MuJoCo inertials), so
     their weights are compensated and the free absolute pose does not sink (FINDINGS).

Phase [choice, the same mapping in refinement and execution]: x(t) = exp(-4 t / T_TASK) (the decay
of the DMP phase, for which `skillfmu learn sigma-profile`'s basis is evenly spaced in time: centres
exp(-4 i/(N-1))), T_TASK = the whole task duration, so x runs from 1 to e^-4 = 0.018.

Refinement pass (simplified, stated): the same nominal motion with fixed stiffness kappa and
`estimate_stiffness = true` (the FMU's online §E.4 estimator, alpha_s = REFINE_ALPHA_S = 0.999, and the
FMU's estimator pre-filter estimator_filter = REFINE_WRENCH_TAU = 10 ms, its default: FINDINGS[3]; the raw
wrenches' friction flicker made Σ along the bore high), W_a = 1 throughout (FINDINGS[2]: the
one-sided probe would carry a free pair away). Seed 004 has a
person push the robot along the nominal path during refinement; here the nominal motion drives the
insertion and an OPERATOR model probes the constraint: once the peg is inside the straight bore (depth
> chamfer depth + 2 mm, detected by the master from the MuJoCo state, like the person seeing it), a
lateral push of constant magnitude OP_FORCE whose direction rotates in the plane across the insertion
axis (OP_FREQ revolutions per second) is applied with xfrc_applied to arm 1's link 7 (the body above
the F/T sensor, so the sensor measures the walls' reaction, not the push; an operator pushing on the
arm). It ramps in/out over 0.1 s and stops 0.15 s before the absolute phase; the peg stays in the bore to the
end, so the relative Σ of the later rows (peg past the chamfer) is the mean of the last 0.5 s of full-force
probing (scene.extend_after_probe, issue 15 item 3d: without it K across returned towards kappa after the
switch with the peg still in the hole). Without the probe, an estimate from
the insertion alone is dominated by the chamfer (Σ negative laterally, large axially; docs/methods.md
§E.4 note), so the probe is part of the method here, not decoration. The recorded Σ(x) (FMU outputs
abs.Sigma, rel.Sigma; rows where an engaged coordinate set is not contact-latched are left out as missing,
sample_mask) is encoded with `skillfmu learn sigma-profile` (30 basis functions, ridge 1e-6),
then the autonomous runs use `adapt_stiffness = true` and `sigma_profile` = that file.

Measurements (per run): the 10 ms low-pass (peg_in_hole.lowpass, §E.5 note) of the wrench the tube
applies to the peg (ft_wrenches, arm 1), split into the component along the bore axis and the
lateral magnitude; insertion depth and time to 95 % of the target depth; the K in use (FMU outputs)
across (rel x, y) and along (rel z) the insertion axis; joint velocities and accelerations (finite
differences of MuJoCo's qvel) around the W_a switch for a step, the ramp and the ramp + re-anchoring, with
the fixture placement outcome (switch_metrics, placement_metrics); max |tau|/limit, saturation episodes,
MuJoCo warnings. sigma_study (full run, 1 and 3 mm): Σ across / along and the adapted insertion per
refinement estimator setting (alpha_s 0.995 / 0.999 / 0.9995, raw or 10 ms-filtered wrenches).

Quick form: misalignments 1 and 3 mm (of MISALIGNMENTS_MM) without the Σ estimator study; every bound is
per misalignment (the force factor over those >= 1 mm), so the bounds stay the same.

    .venv/bin/python -m skillfmu_validation.experiments.peg_in_hole_assembly [--full]
"""

from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path

import numpy as np

from ... import experiment
from ... import peg_in_hole as ph
from .plots import fig_depth, fig_k, fig_lateral, fig_qd, fig_sigma, fig_switch
from .scene import (
    ALPHA_X,
    BLEND_QDD_MAX,
    BLEND_STEP_FACTOR,
    FINDINGS,
    FORCE_FACTOR_MIN,
    K_ALONG_MIN,
    MISALIGNMENTS_MM,
    NAME,
    OP_FORCE,
    OP_FREQ,
    PARAMS_ABSOLUTE,
    PARAMS_INSERTION,
    PRESS,
    PROFILE_BASIS,
    REFINE_ALPHA_S,
    REFINE_W_A,
    REFINE_WRENCH_TAU,
    SIGMA_ALONG_FACTOR_MIN,
    STANDOFF,
    T_BLEND,
    T_HOLD1,
    T_HOLD2,
    T_INS,
    T_LOW,
    T_SWITCH,
    T_TASK,
    TAU_F,
    Plan,
    payload_params,
    reproduce_hold_drift,
    run_case,
    summarize,
)
from .studies import sigma_study, switch_comparison, w_a_zero_diagnostic


def run(out_dir: Path, quick: bool) -> experiment.Result:
    out_dir.mkdir(parents=True, exist_ok=True)
    wall0 = time.perf_counter()
    mis_list = (1.0, 3.0) if quick else MISALIGNMENTS_MM
    cases = {}
    with tempfile.TemporaryDirectory(prefix="pih_") as tmp:
        for mis in mis_list:
            print(f"[{NAME}] misalignment {mis:g} mm: refinement, fixed, adapted", flush=True)
            cases[mis] = run_case(mis, Path(tmp))
            for p in ("profile",):
                (out_dir / f"sigma_profile_{mis:g}mm.json").write_text(Path(cases[mis][p]).read_text())
        res = summarize(cases)
        first = next(iter(cases.values()))
        figs = [
            fig_lateral(cases, out_dir / "lateral_force.png").name,
            fig_sigma(first["profile"], first["refine"], out_dir / "sigma_profile.png").name,
            fig_k(first["adapted"], out_dir / "stiffness_in_use.png").name,
            fig_qd(first["adapted"], out_dir / "joint_velocities.png").name,
            fig_depth(cases, out_dir / "insertion_depth.png").name,
        ]
        print(
            f"[{NAME}] W_a switch: step, raised cosine over {T_SWITCH:g} s, each with the FMU's {T_BLEND:g} s re-anchoring "
            "(adapted, 1 mm)",
            flush=True,
        )
        c1 = cases.get(1.0) or first
        cmp = switch_comparison(c1["scene"], ph.initial_configuration(c1["scene"], STANDOFF), c1["profile"])
        res["w_a_switch"] = {k: v["metrics"] for k, v in cmp.items()}
        res["w_a_switch"]["misalignment_mm"] = 1e3 * c1["scene"].misalignment
        res["w_a_switch"]["default"] = "ramp_blend" if Plan().reanchors else "ramp"
        figs.append(fig_switch(cmp, out_dir / "w_a_switch.png").name)
        if not quick:
            print(
                f"[{NAME}] Σ along the bore: refinement estimator settings (alpha_s, wrench filter) at 1 and 3 mm",
                flush=True,
            )
            res["sigma_study"] = [
                row
                for mis in (1.0, 3.0)
                if mis in cases
                for row in sigma_study(cases[mis], Path(tmp) / f"study_{mis:g}mm")
            ]
    print(f"[{NAME}] W_a = 0 drift (diagnostic) and the hold drift", flush=True)
    s1 = ph.Scene(misalignment=0.001)
    res["w_a_zero"] = w_a_zero_diagnostic(s1)
    res["hold_drift"] = reproduce_hold_drift()
    m1, _ = ph.load_model(s1)
    res["payloads"] = payload_params(m1)
    res["payloads_principal_axes_identity"] = True  # payload_params raises otherwise
    init1 = ph.initial_configuration(s1, STANDOFF)
    res["ik_joint_limit_margin_rad"] = [init1.ik[0].limit_margin, init1.ik[1].limit_margin]
    res["findings"] = FINDINGS
    res["settings"] = {
        "standoff_m": STANDOFF,
        "T_ins_s": T_INS,
        "T_hold1_s": T_HOLD1,
        "T_low_s": T_LOW,
        "T_hold2_s": T_HOLD2,
        "phase": f"x = exp(-{ALPHA_X} t / {T_TASK})",
        "press_m": PRESS,
        "force_filter_s": TAU_F,
        "operator": {
            "force_N": OP_FORCE,
            "rev_per_s": OP_FREQ,
            "start": "depth > chamfer_depth + 2 mm",
            "applied_to": "arm1.link7 (not seen by the F/T sensor)",
        },
        "params_insertion": PARAMS_INSERTION,
        "params_absolute": PARAMS_ABSOLUTE,
        "kappa": [1000, 300],
        "K_min": [100, 30],
        "mass": [2.0, 0.05],
        "profile_basis": PROFILE_BASIS,
        "W_a": {
            "insertion": Plan().w_a_insertion,
            "refinement_pass": REFINE_W_A,
            "switch": "raised cosine",
            "T_switch_s": T_SWITCH,
            "t_switch0_s": Plan().t_switch0,
            "lowering_starts_s": Plan().t_low0,
            "wa_blend_time_s": Plan().blend_s,
            "reanchor": "inside the FMU: at each step W_a changes the absolute reference is set to the actual "
            "absolute pose, the offset decays by minimum jerk over wa_blend_time",
        },
        "refinement_estimator": {
            "alpha_s": REFINE_ALPHA_S,
            "estimator_filter_s": REFINE_WRENCH_TAU,
            "estimator_filter": "the FMU's first-order low-pass of the abs/rel wrench fed to its estimator "
            "(the law gets the raw wrenches)",
        },
        "sigma_samples": "rows where an engaged coordinate set's estimator contact is not latched are "
        "missing (sample_mask)",
        "controller_model": "rig_lwr2 + payloads (peg 0.3 kg on arm 1, tube 0.4 kg on arm 2) from the MuJoCo inertials",
    }
    big = [k for k, v in res["cases"].items() if v["fixed"]["misalignment_mm"] >= 1.0]
    res["lateral_steady_reduction_factor_min_ge_1mm"] = (
        min(res["cases"][k]["lateral_steady_reduction_factor"] for k in big) if big else None
    )
    allc = [v[m] for v in res["cases"].values() for m in ("fixed", "adapted")]
    res["all_completed"] = all(c["completed"] for c in allc)
    res["badqacc_warnings"] = sum(c["badqacc"] for c in allc)
    res["max_tau_over_limit"] = max(c["max_tau_over_limit"] for c in allc)
    res["sigma_across_gt_along"] = all(
        v["sigma_profile"]["sigma_across_mean"] > SIGMA_ALONG_FACTOR_MIN * v["sigma_profile"]["sigma_along_mean"]
        for v in res["cases"].values()
    )
    res["figures"] = figs
    res["wall_total_s"] = time.perf_counter() - wall0
    sw = res.get("w_a_switch")
    res["switch_smoother"] = bool(
        sw
        and sw["ramp_blend"]["max_abs_qdd_filtered"]
        < sw["ramp"]["max_abs_qdd_filtered"]
        < sw["step"]["max_abs_qdd_filtered"]
    )
    res["sigma_across_over_along_min"] = min(
        v["sigma_profile"]["sigma_across_mean"] / max(v["sigma_profile"]["sigma_along_mean"], 1e-9)
        for v in res["cases"].values()
    )
    # Every bound the constants above call "asserted" (the pytest asserts them too).
    k_along_ok = all(v["adapted"]["K_along_inside_mean"] > K_ALONG_MIN for v in res["cases"].values())
    force_ok = big == [] or res["lateral_steady_reduction_factor_min_ge_1mm"] > FORCE_FACTOR_MIN
    reanchor_ok = bool(sw) and (
        sw["ramp_blend"]["max_abs_qdd_filtered"] < BLEND_QDD_MAX
        and sw["step_blend"]["max_abs_qdd_filtered"] < BLEND_QDD_MAX
        and sw["step"]["max_abs_qdd_filtered"] > BLEND_STEP_FACTOR * sw["step_blend"]["max_abs_qdd_filtered"]
    )
    checks = {
        "all_completed": res["all_completed"],
        "no_badqacc": res["badqacc_warnings"] == 0,
        "sigma_across_gt_along": res["sigma_across_gt_along"],
        "tau_finite_within_limits": all(
            np.isfinite(c["max_tau_over_limit"]) and c["max_tau_over_limit"] <= 1.0 + 1e-12 for c in allc
        ),
        "switch_smoother": res["switch_smoother"],
        "k_along_above_min": k_along_ok,
        "lateral_force_reduced": force_ok,
        "reanchor_qdd": reanchor_ok,
    }
    for row in res["table"]:
        print("  " + " | ".join(f"{v:.3g}" if isinstance(v, float) else str(v) for v in row))
    for row in res.get("sigma_study", []):
        print("  Σ study " + " | ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in row.items()))
    print(
        json.dumps(
            {
                k: res.get(k)
                for k in (
                    "lateral_steady_reduction_factor_min_ge_1mm",
                    "all_completed",
                    "badqacc_warnings",
                    "sigma_across_gt_along",
                    "sigma_across_over_along_min",
                    "w_a_switch",
                    "w_a_zero",
                    "hold_drift",
                    "wall_total_s",
                )
            },
            indent=1,
            default=float,
        )
    )
    return experiment.finish(NAME, out_dir, res, checks, quick)
