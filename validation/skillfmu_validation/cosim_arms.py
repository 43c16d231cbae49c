"""Lock-step co-simulation of one MuJoCo plant with one PdBaseline FMU instance per arm.

Same step order as cosim.run (mj_step1 -> every FMU: set inputs, doStep, get tau -> ctrl -> mj_step2),
but each FMU sees only its arm's joints (index arrays from rig.py, or 0..n-1 for a single arm) and
tau_ff = 0: gravity compensation is the FMU's own nominal model (parameter `robot`). References are
given in plant dof order, shape (N+1, nv). The flange position of every arm is logged per step
(from mj_step1's kinematics, i.e. at t_k) for the drift measurements.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import mujoco
import numpy as np
from fmpy.fmi2 import fmi2True

from .fmu_io import OpenFmu, indexed
from .plant import badqacc


@dataclass
class ArmIo:
    fmu: OpenFmu  # initialized
    dof: np.ndarray  # qpos = qvel indices (hinge joints) of this arm
    actuators: np.ndarray
    site: int  # flange site id


@dataclass
class ArmsResult:
    t: np.ndarray  # (N+1,)
    q: np.ndarray  # (N+1, nv)
    qd: np.ndarray
    q_ref: np.ndarray
    qd_ref: np.ndarray
    tau: np.ndarray  # (N+1, nu) by actuator id; last row repeats the final command
    flange: np.ndarray  # (N+1, arms, 3) world flange positions
    badqacc: int
    wall_s: float

    @property
    def steps_per_s(self) -> float:
        return (len(self.t) - 1) / self.wall_s


def run(
    m: mujoco.MjModel,
    arms: list[ArmIo],
    q0: np.ndarray,
    q_ref: np.ndarray,
    qd_ref: np.ndarray,
    progress_every: float | None = None,
    label: str = "",
    substeps: int = 1,
) -> ArmsResult:
    """substeps > 1: the plant integrates `substeps` MuJoCo steps of m.opt.timestep per controller
    step h = substeps * m.opt.timestep with the torque held (to measure the integrator's share of a
    plant-to-plant difference)."""
    h, steps = substeps * m.opt.timestep, q_ref.shape[0] - 1
    d = mujoco.MjData(m)
    d.qpos[:] = q0
    io = []
    for a in arms:
        n = len(a.dof)
        inp = a.fmu.port(
            indexed("q", n) + indexed("qd", n) + indexed("q_ref", n) + indexed("qd_ref", n) + indexed("tau_ff", n)
        )
        inp.values[:] = 0.0  # tau_ff stays 0 for the whole run
        io.append((a, n, inp, a.fmu.port(indexed("tau", n))))

    t_log = np.arange(steps + 1) * h
    q_log, qd_log = np.empty((steps + 1, m.nv)), np.empty((steps + 1, m.nv))
    tau_log = np.empty((steps + 1, m.nu))
    fl_log = np.empty((steps + 1, len(arms), 3))
    wall0 = time.perf_counter()
    next_report = progress_every
    for k in range(steps):
        mujoco.mj_step1(m, d)
        t = t_log[k]
        for a, n, inp, out in io:
            u = inp.values
            u[:n], u[n : 2 * n] = d.qpos[a.dof], d.qvel[a.dof]
            u[2 * n : 3 * n], u[3 * n : 4 * n] = q_ref[k, a.dof], qd_ref[k, a.dof]
            inp.set(a.fmu.fmu)
            a.fmu.fmu.fmi2DoStep(a.fmu.fmu.component, t, h, fmi2True)
            d.ctrl[a.actuators] = out.get(a.fmu.fmu)
        q_log[k], qd_log[k], tau_log[k] = d.qpos, d.qvel, d.ctrl
        fl_log[k] = [d.site_xpos[a.site] for a in arms]
        mujoco.mj_step2(m, d)
        for _ in range(substeps - 1):
            mujoco.mj_step(m, d)
        if next_report is not None and t + h >= next_report - 1e-12:
            print(
                f"  {label}t = {t + h:5.2f} s   max|q_ref - q| = {np.abs(q_ref[k + 1] - d.qpos).max():.3e} rad",
                flush=True,
            )
            next_report += progress_every
    wall = time.perf_counter() - wall0
    q_log[steps], qd_log[steps], tau_log[steps] = d.qpos, d.qvel, tau_log[steps - 1]
    mujoco.mj_kinematics(m, d)
    fl_log[steps] = [d.site_xpos[a.site] for a in arms]
    return ArmsResult(t_log, q_log, qd_log, q_ref.copy(), qd_ref.copy(), tau_log, fl_log, badqacc(d), wall)


def open_pd(fmu_path, name: str, rob, robot_param: str, base_rpy) -> OpenFmu:
    """A PdBaseline instance with the description's gains and torque limits, nominal model `robot_param`
    mounted with `base_rpy` (the FMU's gravity is -z in the world; only the base orientation matters).
    Initialized; use it as the context manager that ends it."""
    fmu = OpenFmu(fmu_path, instance_name=name)
    params = dict(zip(indexed("kp", rob.n), rob.kp))
    params.update(zip(indexed("kd", rob.n), rob.kd))
    params.update(zip(indexed("tau_max", rob.n), rob.array("torque_limit")))
    params.update(zip(indexed("base_rpy", 3), map(float, base_rpy)))
    params["robot"] = robot_param
    fmu.initialize(0.0, None, params)
    return fmu
