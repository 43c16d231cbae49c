"""Reference trajectories with analytic derivatives."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class MinJerk(NamedTuple):
    s: np.ndarray  # s(u)
    ds: np.ndarray  # ds/du
    dds: np.ndarray  # d²s/du²


def min_jerk(u) -> MinJerk:
    """The minimum-jerk blend s(u) = 10u³ - 15u⁴ + 6u⁵ = u³(10 - 15u + 6u²) and its first two
    derivatives in u, with u clipped to [0, 1]: s rises from 0 to 1 with zero velocity and acceleration
    at both ends and stays constant outside (the derivatives are exactly 0 there)."""
    u = np.clip(np.asarray(u, float), 0.0, 1.0)
    return MinJerk(u**3 * (10 - 15 * u + 6 * u**2), 30 * u**2 * (1 - u) ** 2, 60 * u * (1 - u) * (1 - 2 * u))


def quintic(q0, q1, t0: float, duration: float, t):
    """Minimum-jerk quintic from q0 to q1 over [t0, t0+duration] (`min_jerk` of tau = (t - t0) /
    duration), zero velocity and acceleration at both ends; constant q0 before and q1 after. Returns
    (q, qd, qdd), each shaped (len(t), n) for array t or (n,) for scalar t."""
    q0, q1 = np.asarray(q0, float), np.asarray(q1, float)
    s, ds, dds = min_jerk((np.asarray(t, float) - t0) / duration)
    dq = q1 - q0
    return (
        q0 + np.multiply.outer(s, dq),
        np.multiply.outer(ds / duration, dq),
        np.multiply.outer(dds / duration**2, dq),
    )
