"""MuJoCo plant helpers shared by the co-simulation and the tests."""

from __future__ import annotations

import mujoco
import numpy as np


class GravityProbe:
    """The plant's own gravity torque G(q) = qfrc_bias(q, qvel=0).

    Evaluated on a second MjData so the simulated state is never touched: qpos is copied from the
    plant, qvel is zero, then mj_fwdPosition + mj_fwdVelocity compute qfrc_bias = C(q,0)*0 + G(q).
    """

    def __init__(self, m: mujoco.MjModel):
        self.m = m
        self.d = mujoco.MjData(m)

    def __call__(self, qpos: np.ndarray) -> np.ndarray:
        self.d.qpos[:] = qpos
        self.d.qvel[:] = 0.0
        mujoco.mj_fwdPosition(self.m, self.d)
        mujoco.mj_fwdVelocity(self.m, self.d)
        return self.d.qfrc_bias


def badqacc(d: mujoco.MjData) -> int:
    """Number of 'bad qacc' warnings; MuJoCo silently resets the state when it diverges."""
    return int(d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number)


def full_mass_matrix(m: mujoco.MjModel, d: mujoco.MjData) -> np.ndarray:
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)  # MuJoCo 4.x signature (m, d, dst)
    return M
