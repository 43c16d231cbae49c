"""Issue 6 item 4: BimanualImpedance on the MuJoCo peg-in-hole scene (experiments/peg_in_hole_assembly/: scene, studies, plots).

Subset of the experiment's sweep (misalignment 1 and 3 mm; the full 0.5-3 mm sweep and the estimator
study run in the experiment's main): per misalignment one refinement pass (kappa fixed, estimator on with
alpha_s = 0.999 and the FMU's 10 ms estimator pre-filter, operator probe, W_a = 1), the Σ(x) profile encoded
with `skillfmu learn sigma-profile` from the contact-latched samples, then the autonomous run (W_a = 0 during
the insertion, raised-cosine switch to 1 before the absolute phase, the FMU re-anchoring the absolute
reference; tools given to the FMU as payloads) with fixed stiffness and with adaptation; plus, at 1 mm
with fixed stiffness, the W_a step and ramp, each with and without the FMU's re-anchoring. ~35-45 s.

Asserted, with the bounds and why:
  * completion: depth at the end of the relative phase >= 95 % of the 40 mm target and the peg tip inside
    the bore (lateral offset < corner clearance + 0.2 mm: depth alone is axial), every run;
  * the torques the FMU returns are finite and within the joint limits (it clamps; tolerance 1e-9
    relative), MuJoCo reports no BADQACC and no other warning;
  * the encoded Σ, averaged over the insertion segment (peg in the straight bore during the refinement
    pass), is larger across the insertion axis (rel x, y) than along it (rel z) by SIGMA_ALONG_FACTOR_MIN = 30
    (measured 55 / 63 at 1 / 3 mm with the FMU's 10 ms estimator pre-filter; 2 with raw wrenches), and the
    adapted K along the bore stays above K_ALONG_MIN = 600 N/m (mean in the insertion segment; measured 733 / 797);
  * with adaptation, the stiffness across the insertion axis reaches K_min = 100 N/m somewhere in the
    insertion segment and its mean there is below kappa;
  * the 10 ms-filtered steady lateral force (mean over the hold after the insertion, before the W_a switch)
    with adaptation is below the fixed-stiffness one by at least FORCE_FACTOR_MIN = 5 (measured 9.95-10.02
    = kappa / K_min at 1-3 mm; margin 2x) for misalignments >= 1 mm;
  * W_a switch (item 4c, fixed stiffness, 1 mm): the 10 ms-filtered max |qdd| in the window around the switch
    with the FMU's re-anchoring (wa_blend_time = 0.5 s, the default), after a step and after the ramp, is below
    BLEND_QDD_MAX = 10 rad/s2 and below the raw step's by BLEND_STEP_FACTOR = 20 (measured values in
    scene.py); the ramp alone stays below SWITCH_QDD_MAX = 150 rad/s2 and below the step; raw |qdd| and jerk
    ordered the same way; re-anchoring removes the absolute error at the switch (< 1 um) and does not change
    the placement (seat error within 0.1 mm of the ramp's, peak filtered fixture force within 10 %);
  * the payload parameters come from the MuJoCo inertials with principal axes = flange axes;
  * holding still with payloads and the default apparent masses drifts < 0.1 mm (measured 6.5 um).
  * the fixed-stiffness runs also complete (no jam is claimed: the chamfer guides the peg in).
"""

from __future__ import annotations

import numpy as np
import pytest
from skillfmu_validation import peg_in_hole as ph
from skillfmu_validation.experiments.peg_in_hole_assembly import scene as pia
from skillfmu_validation.experiments.peg_in_hole_assembly import studies

MIS_MM = (1.0, 3.0)


@pytest.fixture(scope="module", params=MIS_MM, ids=[f"{m:g}mm" for m in MIS_MM])
def case(request, tmp_path_factory, fmu_file):
    fmu_file("BimanualImpedance")
    c = pia.run_case(request.param, tmp_path_factory.mktemp(f"pih_{request.param:g}mm"))
    c["metrics"] = {k: pia.metrics(c[k]) for k in ("refine", "fixed", "adapted")}
    for k, m in c["metrics"].items():
        print(
            f"{request.param:g} mm {k}: depth {m['depth_end_insertion_mm']:.2f} mm, t95 {m['insertion_time_s']}, lateral "
            f"peak {m['lateral_force_peak_N']:.2f} N / steady {m['lateral_force_steady_N']:.2f} N, K across "
            f"{m['K_across_inside_mean']:.0f} (min {m['K_across_inside_min']:.0f}), along {m['K_along_inside_mean']:.0f}, "
            f"max tau/limit {m['max_tau_over_limit']:.3f}, saturation episodes {m['saturation_episodes']}"
        )
    print(f"{request.param:g} mm Σ profile: {c['sigma']}")
    return c


def test_every_run_completes_the_insertion(case):
    target = case["scene"].insertion_depth
    for k, m in case["metrics"].items():
        assert m["completed"], (
            f"{k}: depth {m['depth_end_insertion_mm']:.2f} mm (95 % of {1e3 * target} mm), "
            f"max lateral offset inside {m['lateral_offset_max_inside_mm']:.3f} mm"
        )
        assert m["insertion_time_s"] is not None and m["insertion_time_s"] < pia.T_INS + pia.T_HOLD1


def test_torques_finite_within_limits_and_mujoco_stable(case):
    for k in ("refine", "fixed", "adapted"):
        r = case[k]
        assert np.all(np.isfinite(r.tau)) and np.all(np.isfinite(r.q)) and np.all(np.isfinite(r.qd))
        assert np.all(np.abs(r.tau) <= r.tau_limit * (1 + 1e-9))
        assert r.badqacc == 0 and r.warnings == 0 and r.dostep_warnings == 0
        assert r.saturation_episodes == 0
        assert np.abs(r.qd).max() < 5.0  # rad/s: no violent episode (LWR-4 joint speed limits ~2-3 rad/s)


def test_sigma_profile_high_across_low_along(case):
    s = case["sigma"]
    ratio = s["sigma_across_mean"] / s["sigma_along_mean"]
    print(
        f"Σ across {s['sigma_across_mean']:.0f} / along {s['sigma_along_mean']:.0f} N/m = {ratio:.1f} "
        f"(asserted > {pia.SIGMA_ALONG_FACTOR_MIN})"
    )
    assert s["sigma_along_mean"] >= 0 and ratio > pia.SIGMA_ALONG_FACTOR_MIN, s
    assert case["metrics"]["adapted"]["K_along_inside_mean"] > pia.K_ALONG_MIN  # stiff along the insertion


def test_adapted_stiffness_softens_across_the_insertion_axis(case):
    m = case["metrics"]["adapted"]
    assert m["K_across_inside_min"] == pytest.approx(100.0, abs=1e-6)  # K_min reached
    assert m["K_across_inside_mean"] < 0.8 * 1000.0
    assert case["metrics"]["fixed"]["K_across_inside_mean"] == pytest.approx(1000.0)


def test_adaptation_lowers_the_steady_lateral_force(case):
    mf, ma = case["metrics"]["fixed"], case["metrics"]["adapted"]
    factor = mf["lateral_force_steady_N"] / ma["lateral_force_steady_N"]
    print(
        f"steady lateral force fixed {mf['lateral_force_steady_N']:.3f} N / adapted {ma['lateral_force_steady_N']:.3f} N"
        f" = factor {factor:.2f} (asserted >= {pia.FORCE_FACTOR_MIN})"
    )
    assert factor > pia.FORCE_FACTOR_MIN


def test_profile_eval_matches_the_fmu(case):
    """The Python evaluation of the profile JSON (used for the report) equals the K the FMU used:
    K = clip(kappa - Σ(x), K_min, kappa) at the logged phases of the adapted run."""
    r = case["adapted"]
    sg = pia.profile_eval(case["profile"], r.x[::50])
    kappa = np.array([1000.0] * 3 + [300.0] * 3)
    kmin = np.array([100.0] * 3 + [30.0] * 3)
    k = np.clip(np.tile(kappa, 2) - sg, np.tile(kmin, 2), np.tile(kappa, 2))
    np.testing.assert_allclose(k, r.K[::50], rtol=1e-9, atol=1e-6)


def test_adapted_stiffness_reaches_k_min_in_the_hold(case):
    """The lateral K in the insertion segment approaches K_min (issue 6 item 4a): in the hold after the
    insertion (probed during refinement) it is K_min."""
    m = case["metrics"]["adapted"]
    assert m["K_across_hold_mean"] == pytest.approx(100.0, rel=0.05), m["K_across_hold_mean"]


def test_adapted_stiffness_lasts_while_the_peg_is_in_the_bore(case):
    """Issue 15 item 3d: after the probe stops (before the W_a switch) the peg stays in the bore; the profile keeps
    the relative Σ there (scene.extend_after_probe), so K across stays at K_min through the switch, the lowering
    and the final hold, and the lateral force with it. Measured (adapted, rows from the W_a switch to the end):
    K across mean 100.0 N/m at 2 and 3 mm (before the extension 473 at 2 mm, 102 at 3 mm; the earlier
    master-filtered refinement 222 / 360); lateral force mean 0.28 / 0.29 N vs 1.62 / 2.54 N fixed (before: 1.35
    N at 2 mm), final 0.3 s 0.52 / 0.37 N vs 1.87 / 2.62 N fixed (before: 1.86 N at 2 mm)."""
    mf, ma = case["metrics"]["fixed"], case["metrics"]["adapted"]
    print(
        f"later phases: K across {ma['K_across_later_mean']:.1f} N/m; lateral mean {ma['lateral_force_mean_later_N']:.3f}"
        f" N (fixed {mf['lateral_force_mean_later_N']:.3f}), final {ma['lateral_force_final_N']:.3f} N (fixed "
        f"{mf['lateral_force_final_N']:.3f}), max {ma['lateral_force_max_later_N']:.3f} N (fixed "
        f"{mf['lateral_force_max_later_N']:.3f})"
    )
    assert ma["K_across_later_mean"] < 120.0
    if case["scene"].misalignment >= 2e-3:  # a lateral force worth reducing (fixed >= 1.6 N)
        assert 3.0 * ma["lateral_force_mean_later_N"] < mf["lateral_force_mean_later_N"]
        assert 3.0 * ma["lateral_force_final_N"] < mf["lateral_force_final_N"]


def test_a_free_pair_holds_with_the_default_joint_limit_gain():
    """Issue 15 item 3c on the MuJoCo plant: W_a = 0, the nominal held at the start pose, no contact, 2 s. With
    theta_dot_0 = -k_jl N H^-1 grad c (docs/methods.md E.6) the default k_jl = 0.5 moves the absolute position by
    0.066 mm at most (measured; 116 mm with theta_dot_0 = -k_jl grad c); k_jl = 0 does not move it at all."""
    rows = studies.w_a_zero_diagnostic(ph.Scene(misalignment=0.001))
    for r in rows:
        print(
            f"W_a = 0, k_jl = {r['k_jl']}: max |p_a drift| {max(r['max_abs_position_drift_mm']):.3g} mm, max |qd| {r['max_abs_qd']:.3g}"
        )
    default = next(r for r in rows if r["k_jl"] == 0.5)
    assert max(default["max_abs_position_drift_mm"]) < 0.5
    assert default["saturation_episodes"] == 0 and default["badqacc"] == 0


def test_payload_params_from_the_model():
    s = ph.Scene(misalignment=0.002)
    m, _ = ph.load_model(s)
    p = pia.payload_params(m)
    assert p["arm1.payload_mass"] == pytest.approx(0.3) and p["arm2.payload_mass"] == pytest.approx(0.4)
    assert [p[f"arm1.payload_com[{i}]"] for i in (1, 2, 3)] == pytest.approx([0.0, 0.0, 0.05])
    assert [p[f"arm2.payload_com[{i}]"] for i in (1, 2, 3)] == pytest.approx([0.002, 0.0, s.tube_length / 2])
    ixx = 0.3 / 12 * (3 * 0.015**2 + 0.1**2)
    assert [p[f"arm1.payload_inertia[{i}]"] for i in (1, 2, 3)] == pytest.approx([ixx, ixx, 0.5 * 0.3 * 0.015**2])


def test_hold_drift_vanishes_with_payloads():
    (r,) = pia.reproduce_hold_drift(cases=((2.0, 0.05, True),), t_end=0.5)
    print(f"hold drift with payloads, 2 kg / 0.05 kg m2: {r}")
    assert r["max_rel_pos_err_mm"] < 0.1 and r["max_abs_pos_err_mm"] < 0.1 and r["max_rel_rot_err_rad"] < 1e-4


def test_w_a_switch_is_smooth():
    scene = ph.Scene(misalignment=0.001)
    init = ph.initial_configuration(scene, pia.STANDOFF)
    assert pia.Plan().reanchors  # the experiment's default: the FMU re-anchors (wa_blend_time)
    cmp = studies.switch_comparison(scene, init, None, adapt=False)
    st, rp, sb, rb = (cmp[k]["metrics"] for k in ("step", "ramp", "step_blend", "ramp_blend"))
    for k, c in cmp.items():
        m = c["metrics"]
        print(
            f"W_a switch {k}: max |qd| {m['max_abs_qd']:.3f} rad/s, max |qdd| filtered {m['max_abs_qdd_filtered']:.2f} "
            f"(raw {m['max_abs_qdd_raw']:.1f}) rad/s2, jerk {m['max_abs_jerk_filtered']:.0f} rad/s3, abs error at "
            f"switch {m['abs_pos_error_at_switch_mm']:.3g} mm; placement {m['placement']}"
        )
    # the FMU's re-anchoring, for a step and for the ramp
    for b, raw in ((sb, st), (rb, rp)):
        assert b["max_abs_qdd_filtered"] < pia.BLEND_QDD_MAX
        assert b["max_abs_qdd_filtered"] * pia.BLEND_STEP_FACTOR < st["max_abs_qdd_filtered"]
        assert (
            b["max_abs_qdd_raw"] < raw["max_abs_qdd_raw"] and b["max_abs_jerk_filtered"] < raw["max_abs_jerk_filtered"]
        )
        assert b["max_abs_qd"] < 0.5 * raw["max_abs_qd"]
        assert b["abs_pos_error_at_switch_mm"] < 1e-3 and raw["abs_pos_error_at_switch_mm"] > 1.0
    # the ramp alone (kept from before)
    assert rp["max_abs_qdd_filtered"] < pia.SWITCH_QDD_MAX
    assert rp["max_abs_qdd_filtered"] < st["max_abs_qdd_filtered"]
    assert rp["max_abs_qdd_raw"] < st["max_abs_qdd_raw"] and rp["max_abs_jerk_filtered"] < st["max_abs_jerk_filtered"]
    # placement unchanged by re-anchoring
    pa, pr = rb["placement"], rp["placement"]
    assert abs(pa["seat_error_norm_mm"] - pr["seat_error_norm_mm"]) < 0.1 and pa["seat_error_norm_mm"] < 1.0
    assert pa["fixture_force_peak_filtered_N"] == pytest.approx(pr["fixture_force_peak_filtered_N"], rel=0.1)
    for c in cmp.values():
        r = c["run"]
        assert r.badqacc == 0 and r.warnings == 0 and r.saturation_episodes == 0
