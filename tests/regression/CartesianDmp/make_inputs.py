"""Deterministic inputs of the CartesianDmp regression cases (the FMU's shipped skill, resources/model.json:
reach_and_tilt, τ = 2 s, start (0.45, 0, 0.4) m, goal (0.7, 0.05, 0.3) m, a 90° tilt about y).
Usage and recording: tests/regression/README.md.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import case_inputs as ci  # noqa: E402


def nominal():
    """3 s at 5 ms (five 1 ms RK4 sub-steps per step): the demonstrated rollout until done."""
    t = ci.grid(0.005, 600)
    return t, {"nu": np.ones_like(t)}, {}


def overrides():
    """Start override at the first step, goal (pose and stiffness) override from 0.8 s, τ scaled by 1.25
    from 1.2 s (tunable tau_scale), 4 ms steps."""
    t = ci.grid(0.004, 600)
    c: dict = {}
    ci.vector(c, "start.p", ci.constant(t, [0.47, -0.03, 0.42]))
    ci.vector(c, "start.quat", ci.constant(t, ci.quat_axis_angle([0, 0, 1], np.radians(10))))
    c["start_override"] = np.ones_like(t)
    ci.vector(c, "goal.p", ci.constant(t, [0.66, 0.09, 0.27]))
    goal_q = ci.quat_mul(ci.quat_axis_angle([0, 1, 0], np.radians(80)), ci.quat_axis_angle([1, 0, 0], np.radians(15)))
    ci.vector(c, "goal.quat", ci.constant(t, goal_q))
    ci.vector(c, "goal.K", ci.constant(t, [800.0, 600.0, 500.0, 40.0, 30.0, 20.0]))
    c["goal_override"] = ci.step_at(t, 0.8, 0.0, 1.0)
    c["tau_scale"] = ci.step_at(t, 1.2, 1.0, 1.25)
    return t, c, {}


def speed_reversal():
    """ν: 1, 1.6 from 0.5 s, 0 (stand still) from 0.8 s, −1 (retrace, §D.1) from 1.0 s, 1 again from
    1.6 s; step sizes cycle 2, 3, 7.5 ms (7.5 ms is not a multiple of dt_internal)."""
    t = ci.steps([0.002, 0.003, 0.0075], 600)
    nu = np.select([t < 0.5, t < 0.8, t < 1.0, t < 1.6], [1.0, 1.6, 0.0, -1.0], 1.0)
    return t, {"nu": nu}, {}


if __name__ == "__main__":
    ci.main({"nominal": nominal, "overrides": overrides, "speed_reversal": speed_reversal})
