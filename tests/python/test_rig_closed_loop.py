"""Issue 3 item 6: the two-arm rigs run with two PdBaseline instances (one per arm, robot = arm,
base_rpy = its mount) on one MuJoCo plant: hold, then a quintic per arm (experiments/rig_hold_track.py)."""

from __future__ import annotations

from contextlib import ExitStack

import numpy as np
import pytest
from skillfmu_validation.experiments import rig_hold_track as rht

# Measured (MuJoCo 4.0.1, 1 ms, tau_ff = 0): worst joint tracking error 4.31e-4 rad (rig_wam2) and
# 2.86e-4 rad (rig_lwr2); worst flange error while tracking 0.537 mm / 0.306 mm; final errors after
# the 1 s hold <= 5.6e-7 rad; initial-hold drift exactly 0. The single-arm wam_pd run with the
# plant's own gravity as feed-forward tracks to 4.3e-4 rad: the rig with model-based compensation
# must be no worse. Bounds leave ~2x margin on the tracking figures (PD without inertial
# feed-forward: error ~ M q̈_ref / kp) and ~20x on the final error (residual ringing of j1).
BOUNDS = {
    "rig_wam2": {"track_rad": 1e-3, "flange_mm": 1.2, "final_rad": 1e-5},
    "rig_lwr2": {"track_rad": 7e-4, "flange_mm": 0.7, "final_rad": 1e-5},
}
HOLD_DRIFT_BOUND_MM = 1e-9  # both arms start at rest at the reference with G0 = plant gravity


@pytest.fixture(scope="module", params=list(rht.RIGS))
def run(request, fmu_file):
    r, m, ios, res = rht.simulate(request.param, fmu_path=fmu_file(rht.FMU_MODEL))
    return request.param, r, m, ios, res, rht.metrics(r, m, ios, res)


def test_two_instances_track_within_bounds(run):
    name, r, m, ios, res, met = run
    b = BOUNDS[name]
    for prefix, a in met["arms"].items():
        print(
            f"{name} {prefix}: track {max(a['max_abs_error_tracking_rad']):.2e} rad, flange "
            f"{a['max_flange_error_tracking_mm']:.3f} mm, final {max(a['final_error_rad']):.2e} rad, "
            f"hold drift {a['max_flange_drift_initial_hold_mm']:.1e} mm"
        )
        assert max(a["max_abs_error_tracking_rad"]) <= b["track_rad"]
        assert a["max_flange_error_tracking_mm"] <= b["flange_mm"]
        assert max(a["final_error_rad"]) <= b["final_rad"]
        assert a["max_flange_drift_initial_hold_mm"] <= HOLD_DRIFT_BOUND_MM


def test_no_divergence_and_torques_unsaturated(run):
    name, r, m, ios, res, met = run
    assert met["badqacc_warnings"] == 0
    assert met["max_tau_over_limit"] < 1.0


def test_arms_moved_and_mirror_each_other(run):
    # Arm 2's poses mirror arm 1's in the xz plane, so its flange must be arm 1's with y negated;
    # this also checks that each FMU drove its own arm (a swapped index map would break it).
    name, r, m, ios, res, met = run
    a1, a2 = met["arms"].values()
    for key in ("flange_start_m", "flange_target_m"):
        np.testing.assert_allclose(a2[key], np.array(a1[key]) * [1, -1, 1], atol=1e-12)
    assert np.linalg.norm(np.subtract(a1["flange_target_m"], a1["flange_start_m"])) > 0.2
    np.testing.assert_allclose(res.flange[-1, 1], res.flange[-1, 0] * [1, -1, 1], atol=1e-6)


def test_wrong_mount_orientation_is_detected(pd_fmu):
    """The base_rpy parameter matters: arm 2 of rig_lwr2 given arm 1's mount rpy gets the wrong
    gravity direction and sags far beyond the hold bound."""
    r = rht.rig_mod.load("rig_lwr2")
    m = rht.rig_mod.load_model(r)
    arm = r.arms[1]
    steps = 1000
    ios, q0 = [], np.zeros(m.nv)
    q_ref = np.zeros((steps + 1, m.nv))
    with ExitStack() as fmus:
        for i, a in enumerate(r.arms):
            dof = rht.rig_mod.dof_index(m, a)
            q0[dof] = q_ref[:, dof] = rht.poses("rig_lwr2", i)[0]
            rpy = r.arms[0].doc["base"]["rpy"]  # arm 2 deliberately gets arm 1's rpy
            ios.append(
                rht.cosim.ArmIo(
                    fmus.enter_context(rht.cosim.open_pd(pd_fmu, a.prefix, a.robot, a.robot.name, rpy)),
                    dof,
                    rht.rig_mod.actuator_index(m, a),
                    rht.rig_mod.site_id(m, a),
                )
            )
        res = rht.cosim.run_arms(m, ios, q0, q_ref, np.zeros_like(q_ref))
    drift = np.linalg.norm(res.flange[:, 1] - res.flange[0, 1], axis=1).max() * 1e3
    drift_ok = np.linalg.norm(res.flange[:, 0] - res.flange[0, 0], axis=1).max() * 1e3
    print(f"{arm.prefix} with the wrong base_rpy: drift {drift:.2f} mm (arm1, right rpy: {drift_ok:.1e} mm)")
    assert drift_ok <= HOLD_DRIFT_BOUND_MM and drift > 1.0
