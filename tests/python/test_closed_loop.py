"""PdBaseline FMU in lock-step with the MuJoCo WAM plant (the wam_pd experiment): hold, quintic,
hold. Bounds are measured values with margin (see the constants)."""

from __future__ import annotations

import numpy as np
import pytest
from skillfmu_validation import figures
from skillfmu_validation.experiments import wam_pd

# Bounds from measurement (PD law at 1 ms, MuJoCo 4.0.1, implicitfast): worst final error after the
# 1 s hold was 4.9e-7 rad (j1; the underdamped base joint still rings), worst tracking error
# 4.3e-4 rad (j1). The bounds leave 20x and 2.3x margin. Without gravity feed-forward the
# steady-state error is G/kp ~ 6e-3 rad on j2 (see test_bounds_detect_missing_gravity_feedforward),
# so the bounds separate a working loop from a broken one by orders of magnitude.
FINAL_ERROR_BOUND = 1e-5
TRACKING_ERROR_BOUND = 1e-3


@pytest.fixture(scope="module")
def closed_loop(fmu_file):
    return wam_pd.simulate(fmu_file(wam_pd.FMU_MODEL))


def test_no_divergence(closed_loop):
    _, res = closed_loop
    assert res.badqacc == 0
    assert np.isfinite(res.q).all() and np.isfinite(res.tau).all()


def test_torque_within_continuous_limits(closed_loop):
    rob, res = closed_loop
    assert (np.abs(res.tau) <= rob.array("torque_limit")).all()


def test_final_error_after_hold(closed_loop):
    rob, res = closed_loop
    err = np.abs(res.q_ref[-1] - res.q[-1])
    print("final |error| [rad]:", err)
    assert err.max() <= FINAL_ERROR_BOUND


def test_tracking_error(closed_loop):
    rob, res = closed_loop
    m = wam_pd.metrics(rob, res)
    print("max |error| while tracking [rad]:", m["max_abs_error_tracking_rad"])
    assert max(m["max_abs_error_tracking_rad"]) <= TRACKING_ERROR_BOUND


def test_initial_hold_stays_put(closed_loop):
    # The arm starts at the reference with exact gravity feed-forward: any drift in the first
    # hold is an FMU or master-loop error, not physics.
    rob, res = closed_loop
    hold = res.t < wam_pd.T_HOLD
    assert np.abs(res.q_ref[hold] - res.q[hold]).max() <= 1e-9


def test_writes_joint_figure(closed_loop, tmp_path):
    rob, res = closed_loop
    png = figures.joints(res, tmp_path / "wam_pd_joints.png", "test: WAM + PdBaseline")
    print("figure:", png)
    # Read it back: 8 x 11.2 in at 110 dpi, one panel per joint. Measured on the wam_pd figure: 5.7 % of the
    # pixels are not white (axes, text, curves), 0.69 % are the blue measured curves (C0). A blank or
    # curve-less figure has ~0 of the latter; the bounds are half / twice those values.
    img = figures.plt.imread(png)
    assert img.shape == (1232, 880, 4)
    rgb = img[..., :3]
    nonwhite = (rgb.min(axis=2) < 0.9).mean()
    blue = ((rgb[..., 2] - rgb[..., 0]) > 0.3).mean()
    print(f"non-white {nonwhite:.4f}, blue (measured q) {blue:.4f}")
    assert 0.028 < nonwhite < 0.11
    assert 0.0035 < blue < 0.014


def test_bounds_detect_missing_gravity_feedforward(pd_fmu):
    # The same run with tau_ff = 0 must violate the final-error bound: the bound can fail.
    rob, res = wam_pd.simulate(pd_fmu, gravity_ff=False)
    err = np.abs(res.q_ref[-1] - res.q[-1])
    print("final |error| without gravity feed-forward [rad]:", err)
    assert err.max() > 100 * FINAL_ERROR_BOUND
