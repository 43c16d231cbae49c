"""Issue 3 item 6: PdBaseline with robot = the arm (model-based gravity compensation, tau_ff = 0) holds
a pose for 10 s on the MuJoCo plant of the same arm (experiments/gravity_hold.py)."""

from __future__ import annotations

import numpy as np
import pytest
from skillfmu_validation.experiments import gravity_hold

# The bound is 1 mm (gravity_hold.DRIFT_BOUND_M, what the experiment reports against). Measured
# drift: 1.24e-17 mm (WAM) and 2.5e-29 mm (LWR-4), i.e. the FMU's G0 and the plant's gravity agree to
# round-off: only flange coordinates near 0 moved, by less than one ulp of a 1 m coordinate (2.2e-16 m).
# The test bound is 1e-15 m = 1e-12 mm: a drift of a few ulp in any coordinate fails it. The control
# case without compensation sags by 4.9 mm (WAM) and 15.3 mm (LWR-4), beyond even the bound.
DRIFT_BOUND_M = gravity_hold.DRIFT_BOUND_M
HOLD_DRIFT_BOUND_M = 1e-15


@pytest.fixture(scope="module", params=["wam", "lwr4"])
def hold(request, fmu_file):
    return request.param, gravity_hold.simulate(request.param, fmu_path=fmu_file(gravity_hold.FMU_MODEL))


def test_flange_drift_is_round_off(hold):
    arm, (rob, res) = hold
    drift = gravity_hold.drift_m(res)
    print(f"{arm}: max flange drift over {res.t[-1]:.1f} s: {drift.max() * 1e3:.3e} mm")
    assert res.t[-1] == pytest.approx(10.0)
    assert drift.max() <= HOLD_DRIFT_BOUND_M


def test_no_divergence_and_torques_unsaturated(hold):
    arm, (rob, res) = hold
    assert res.badqacc == 0
    ratio = np.abs(res.tau).max(axis=0) / rob.array("torque_limit")
    print(f"{arm}: max |tau|/limit {ratio.max():.3f}")
    assert ratio.max() < 1.0  # strictly: the FMU's saturation must not be what keeps tau in range


@pytest.mark.parametrize("arm", ["wam", "lwr4"])
def test_bound_fails_without_compensation(arm, pd_fmu):
    rob, res = gravity_hold.simulate(arm, compensation=False, fmu_path=pd_fmu)
    drift = gravity_hold.drift_m(res).max()
    print(f"{arm}, robot = 'none': max flange drift {drift * 1e3:.3f} mm")
    assert drift > 2 * DRIFT_BOUND_M
