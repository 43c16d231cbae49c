"""Reference trajectories with analytic derivatives."""

from __future__ import annotations

import numpy as np


def quintic(q0, q1, t0: float, duration: float, t):
    """Minimum-jerk quintic from q0 to q1 over [t0, t0+duration], zero velocity and acceleration at
    both ends; constant q0 before and q1 after. Returns (q, qd, qdd), each shaped (len(t), n) for
    array t or (n,) for scalar t.

    s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5,  tau = (t - t0) / duration in [0, 1]
    """
    q0, q1 = np.asarray(q0, float), np.asarray(q1, float)
    t = np.asarray(t, float)
    tau = np.clip((t - t0) / duration, 0.0, 1.0)
    inside = ((t > t0) & (t < t0 + duration)).astype(float)
    s = tau**3 * (10 - 15 * tau + 6 * tau**2)
    ds = inside * 30 * tau**2 * (1 - tau) ** 2 / duration
    dds = inside * 60 * tau * (1 - tau) * (1 - 2 * tau) / duration**2
    dq = q1 - q0
    return (q0 + np.multiply.outer(s, dq), np.multiply.outer(ds, dq), np.multiply.outer(dds, dq))
