"""Deterministic inputs of the BimanualDmp regression cases (the FMU's shipped skill, resources/model.json:
bimanual carry, τ = 3 s; absolute coordinates (0.5, 0, 0.3) → (0.7, 0, 0.4) m turning 30° about z,
relative (0, −0.4, 0) → (0, −0.3, 0) m at a constant 150° about x).
Usage and recording: tests/regression/README.md.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import case_inputs as ci  # noqa: E402

# The demonstrated relative goal orientation (model.json relative.forward.orientation.goal).
REL_GOAL_Q = np.array([0.2588190451025207, -0.9659258262890683, 0.0, 0.0])


def nominal():
    """3.5 s at 7 ms (500 steps), default inputs: the demonstrated carry until done."""
    t = ci.grid(0.007, 500)
    return t, {"nu": np.ones_like(t)}, {}


def goal_override():
    """Goals replaced from the first step, moved again at 1.5 s (absolute and relative), tau_scale 0.8."""
    t = ci.grid(0.007, 500)
    c: dict = {}
    late = t >= 1.5
    abs_p = np.where(late[:, None], [0.68, -0.04, 0.45], [0.72, 0.05, 0.38])
    ci.vector(c, "goal.abs.p", abs_p)
    qa0 = ci.quat_axis_angle([0, 0, 1], np.radians(40))
    qa1 = ci.quat_mul(ci.quat_axis_angle([0, 0, 1], np.radians(20)), ci.quat_axis_angle([0, 1, 0], np.radians(10)))
    ci.vector(c, "goal.abs.quat", np.where(late[:, None], qa1, qa0))
    rel_p = np.where(late[:, None], [-0.02, -0.25, 0.03], [0.02, -0.28, 0.01])
    ci.vector(c, "goal.rel.p", rel_p)
    qr0 = ci.quat_mul(ci.quat_axis_angle([0, 0, 1], np.radians(10)), REL_GOAL_Q)
    qr1 = ci.quat_mul(ci.quat_axis_angle([0, 1, 0], np.radians(-8)), REL_GOAL_Q)
    ci.vector(c, "goal.rel.quat", np.where(late[:, None], qr1, qr0))
    c["goal_override"] = np.ones_like(t)
    return t, c, {"tau_scale": 0.8}


def reversal():
    """ν = 1, −1 from 1.2 s (retrace towards the start, §D.1), 0 from 2.0 s, 1.5 from 2.3 s; step sizes
    cycle 4, 6, 11 ms (500 steps, 3.5 s)."""
    t = ci.steps([0.004, 0.006, 0.011], 500)
    nu = np.select([t < 1.2, t < 2.0, t < 2.3], [1.0, -1.0, 0.0], 1.5)
    return t, {"nu": nu}, {}


if __name__ == "__main__":
    ci.main({"nominal": nominal, "goal_override": goal_override, "reversal": reversal})
