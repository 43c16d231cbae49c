"""Lock-step co-simulation of a joint-torque controller FMU with a MuJoCo plant (fmpy low-level API).

Per communication step k (t_k = t_0 + k h, h = MuJoCo timestep):
    mj_step1                      positions/velocities at t_k, forces that do not depend on ctrl
    set q, qd (d.qpos, d.qvel), q_ref, qd_ref, tau_ff  -> fmi2SetReal (one call)
    fmi2DoStep(t_k, h)
    tau <- fmi2GetReal            the FMU's outputs are direct feed-through of the inputs at t_k
    d.ctrl[:] = tau
    mj_step2                      integrates to t_{k+1} with that torque (zero-order hold)
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import mujoco
import numpy as np
from fmpy.fmi2 import fmi2True

from .fmu_io import OpenFmu, indexed
from .plant import GravityProbe, badqacc


@dataclass
class CosimResult:
    t: np.ndarray  # (N+1,)
    q: np.ndarray  # (N+1, n) measured at t_k
    qd: np.ndarray
    q_ref: np.ndarray  # (N+1, n)
    qd_ref: np.ndarray
    tau: np.ndarray  # (N+1, n) applied on [t_k, t_k+1); last row repeats the final command
    tau_ff: np.ndarray
    badqacc: int
    wall_s: float

    @property
    def steps_per_s(self) -> float:
        return (len(self.t) - 1) / self.wall_s


def run(
    m: mujoco.MjModel,
    fmu: OpenFmu,
    q0: np.ndarray,
    q_ref: np.ndarray,
    qd_ref: np.ndarray,
    gravity_ff: bool = True,
    progress_every: float | None = None,
) -> CosimResult:
    """q_ref, qd_ref: (N+1, n) sampled at t_k = k h. The FMU must already be initialized."""
    n, h = m.nu, m.opt.timestep
    steps = q_ref.shape[0] - 1
    d = mujoco.MjData(m)
    d.qpos[:] = q0
    gravity = GravityProbe(m)

    inputs = fmu.port(
        indexed("q", n) + indexed("qd", n) + indexed("q_ref", n) + indexed("qd_ref", n) + indexed("tau_ff", n)
    )
    outputs = fmu.port(indexed("tau", n))
    u = inputs.values
    sl_q, sl_qd, sl_r, sl_rd, sl_ff = (slice(i * n, (i + 1) * n) for i in range(5))

    t_log = np.empty(steps + 1)
    q_log, qd_log = np.empty((steps + 1, n)), np.empty((steps + 1, n))
    tau_log, ff_log = np.empty((steps + 1, n)), np.zeros((steps + 1, n))
    raw, comp = fmu.fmu.fmi2DoStep, fmu.fmu.component

    t = 0.0
    wall0 = time.perf_counter()
    next_report = progress_every
    for k in range(steps):
        mujoco.mj_step1(m, d)
        u[sl_q] = d.qpos
        u[sl_qd] = d.qvel
        u[sl_r] = q_ref[k]
        u[sl_rd] = qd_ref[k]
        if gravity_ff:
            u[sl_ff] = gravity(d.qpos)
        inputs.set(fmu.fmu)
        raw(comp, t, h, fmi2True)
        tau = outputs.get(fmu.fmu)
        d.ctrl[:] = tau
        t_log[k] = t
        q_log[k], qd_log[k], tau_log[k], ff_log[k] = d.qpos, d.qvel, tau, u[sl_ff]
        mujoco.mj_step2(m, d)
        t += h
        if next_report is not None and t >= next_report - 1e-12:
            err = np.abs(q_ref[k + 1] - d.qpos).max()
            print(f"  t = {t:5.2f} s   max|q_ref - q| = {err:.3e} rad", flush=True)
            next_report += progress_every
    wall = time.perf_counter() - wall0
    t_log[steps] = t
    q_log[steps], qd_log[steps] = d.qpos, d.qvel
    tau_log[steps], ff_log[steps] = tau_log[steps - 1], ff_log[steps - 1]
    return CosimResult(t_log, q_log, qd_log, q_ref.copy(), qd_ref.copy(), tau_log, ff_log, badqacc(d), wall)
