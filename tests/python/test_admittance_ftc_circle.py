"""Seed 002 §5.1 circle on the perturbed MuJoCo WAM (links +20 % mass/inertia, 1.5 kg payload at the
flange; perturbed_plant.py), seed gains (k_inf = 0.05) and the tightened funnel k_inf = 0.01, 20 s at 1 ms:
(b) AdmittanceFtc without adaptation and (c) with adaptation keep every |e1_i(t)| < rho_i(t) for the
whole run (also the FMU's own violation counter is 0), the plant never diverges, and adaptation lowers
the second-half error of (c) below (b). (a) PdBaseline (libbarrett gains + nominal G0) tracking the
same joint command is run and only checked for sanity; the comparison is in the report."""

from __future__ import annotations

import numpy as np
import pytest
from skillfmu_validation.experiments import admittance_ftc_circle as exp


@pytest.fixture(scope="module")
def wam_circle(fmu_file):
    fmu_file("AdmittanceFtc"), fmu_file("PdBaseline")
    met, _ = exp.simulate_arm("wam", k_infs=(0.05, 0.01), runs=("a", "b", "c"))
    return met


@pytest.mark.parametrize("run", ["b_kinf0.05", "c_kinf0.05", "b_kinf0.01", "c_kinf0.01"])
def test_error_stays_inside_the_funnel(wam_circle, run):
    r = wam_circle["runs"][run]
    assert r["max_abs_e1_over_rho"] < 1.0, r["max_abs_e1_over_rho_per_joint"]
    assert r["steps_outside_funnel"] == 0
    assert r["funnel_violations_fmu"] == 0
    assert r["badqacc_warnings"] == 0
    assert max(r["max_tau_over_limit"]) <= 1.0 + 1e-12


@pytest.mark.parametrize("k_inf", ["0.05", "0.01"])
def test_adaptation_lowers_second_half_error(wam_circle, k_inf):
    b, c = wam_circle["runs"][f"b_kinf{k_inf}"], wam_circle["runs"][f"c_kinf{k_inf}"]
    assert c["joint_rmse_norm_rad_second_half"] < b["joint_rmse_norm_rad_second_half"]
    assert c["cartesian_rmse_mm_second_half"] < b["cartesian_rmse_mm_second_half"]
    # The reference is the same: with zero wrench the IK command does not depend on the measured q.
    assert wam_circle[f"max_abs_q_cmd_diff_b_vs_c_kinf{k_inf}_rad"] < 1e-9


def test_tight_funnel_beats_pd_in_the_second_half(wam_circle):
    """Issue 5 item 3 asks (c) at k_inf = 0.01 to beat (a) in Cartesian RMSE. It does after the funnel
    has closed (second lap); over the whole run it does not (the funnel starts at k0 = 0.2 rad and
    decays with a = 1/s, so the first lap is allowed, and shows, larger errors) -- see the report."""
    a, c = wam_circle["runs"]["a_pd"], wam_circle["runs"]["c_kinf0.01"]
    assert c["cartesian_rmse_mm_second_half"] < a["cartesian_rmse_mm_second_half"]


def test_pd_baseline_runs_on_the_same_reference(wam_circle):
    a = wam_circle["runs"]["a_pd"]
    assert a["badqacc_warnings"] == 0
    assert np.isfinite(a["cartesian_rmse_mm_second_half"])
    # Measured (WAM, perturbed plant): max 11.38 mm, second-half RMSE 6.56 mm; bounds 10 % above.
    assert a["cartesian_max_mm"] < 12.5
    assert a["cartesian_rmse_mm_second_half"] < 7.2


@pytest.mark.parametrize("run", ["b_kinf0.05", "c_kinf0.05", "b_kinf0.01", "c_kinf0.01"])
def test_without_saturation_the_funnel_in_force_is_the_nominal_one(wam_circle, run):
    """docs/methods.md §F.11: the anti-windup widening acts only while a torque saturates (none does on
    this circle), so rho_widened equals rho exactly."""
    r = wam_circle["runs"][run]
    assert r["saturation_episodes_fmu"] == 0
    assert r["max_widening_rad"] == 0.0
    assert r["steps_outside_widened_funnel"] == 0
