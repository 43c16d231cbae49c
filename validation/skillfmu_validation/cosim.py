"""The lock-step co-simulation master: one MuJoCo plant, one joint-torque controller FMU per arm
(fmpy low-level API). Per communication step k (t_k, h = substeps x MuJoCo timestep):

    mj_step1                      positions/velocities at t_k, forces that do not depend on ctrl
    every arm: set q, qd (its dofs), q_ref, qd_ref, tau_ff   -> fmi2SetReal (one call)
               fmi2DoStep(t_k, h)
               tau <- fmi2GetReal  the FMU's outputs are direct feed-through of the inputs at t_k
               d.ctrl[actuators] = tau
    mj_step2                      integrates to t_{k+1} with that torque (zero-order hold)

Each FMU sees only its arm's joints (index arrays from rig.py, or 0..n-1 for a single arm). tau_ff is 0
unless the arm has a `feedforward` hook (e.g. plant.GravityProbe: the plant's own gravity at the
measured q). References are given in plant dof order, shape (N+1, nv). The flange position of every arm
is logged per step (from mj_step1's kinematics, i.e. at t_k) for the drift measurements.
`run` is the single-arm form (one PdBaseline-like FMU on a one-arm plant).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np
from fmpy.fmi2 import fmi2True

from .fmu_io import OpenFmu, indexed
from .plant import GravityProbe, badqacc


@dataclass
class ArmIo:
    fmu: OpenFmu  # initialized
    dof: np.ndarray  # qpos = qvel indices (hinge joints) of this arm
    actuators: np.ndarray
    site: int  # flange site id
    feedforward: Callable[[np.ndarray], np.ndarray] | None = None  # tau_ff(q of this arm); None: 0


@dataclass
class ArmsResult:
    t: np.ndarray  # (N+1,)
    q: np.ndarray  # (N+1, nv)
    qd: np.ndarray
    q_ref: np.ndarray
    qd_ref: np.ndarray
    tau: np.ndarray  # (N+1, nu) by actuator id; last row repeats the final command
    tau_ff: np.ndarray  # (N+1, nu) by actuator id; last row repeats the final one
    flange: np.ndarray  # (N+1, arms, 3) world flange positions
    badqacc: int
    wall_s: float

    @property
    def steps_per_s(self) -> float:
        return (len(self.t) - 1) / self.wall_s


# The single-arm result has the same fields (dof = actuator order).
CosimResult = ArmsResult


def lockstep(
    m: mujoco.MjModel,
    d: mujoco.MjData,
    steps: int,
    control: Callable[[int], None],
    after: Callable[[int], None] | None = None,
    substeps: int = 1,
) -> None:
    """The master loop every experiment steps its plant with. Per communication step k:
    mj_step1 (positions/velocities at t_k, site poses); control(k): the experiment's hook that reads the
    measurements, applies pushes/probes, steps its FMUs, sets d.ctrl and logs step k; mj_step2 and
    substeps - 1 further mj_step with the torque held (zero-order hold to t_{k+1}); after(k): a hook
    that sees the state at t_{k+1} (progress reports)."""
    for k in range(steps):
        mujoco.mj_step1(m, d)
        control(k)
        mujoco.mj_step2(m, d)
        for _ in range(substeps - 1):
            mujoco.mj_step(m, d)
        if after is not None:
            after(k)


def run_arms(
    m: mujoco.MjModel,
    arms: list[ArmIo],
    q0: np.ndarray,
    q_ref: np.ndarray,
    qd_ref: np.ndarray,
    progress_every: float | None = None,
    label: str = "",
    substeps: int = 1,
    times: np.ndarray | None = None,
) -> ArmsResult:
    """substeps > 1: the plant integrates `substeps` MuJoCo steps of m.opt.timestep per controller
    step h = substeps * m.opt.timestep with the torque held (to measure the integrator's share of a
    plant-to-plant difference). times: the communication points t_k (default k h)."""
    h, steps = substeps * m.opt.timestep, q_ref.shape[0] - 1
    d = mujoco.MjData(m)
    d.qpos[:] = q0
    io = []
    for a in arms:
        n = len(a.dof)
        if a.feedforward is not None and n != m.nv:
            # the hooks there are (plant.GravityProbe) evaluate the whole model at this arm's q
            raise ValueError(f"a feedforward hook needs a single-arm model ({n} arm joints, model nv = {m.nv})")
        inp = a.fmu.port(
            indexed("q", n) + indexed("qd", n) + indexed("q_ref", n) + indexed("qd_ref", n) + indexed("tau_ff", n)
        )
        inp.values[:] = 0.0  # tau_ff stays 0 unless the arm has a feedforward hook
        io.append((a, n, inp, a.fmu.port(indexed("tau", n))))

    t_log = np.arange(steps + 1) * h if times is None else times
    q_log, qd_log = np.empty((steps + 1, m.nv)), np.empty((steps + 1, m.nv))
    tau_log, ff_log = np.empty((steps + 1, m.nu)), np.zeros((steps + 1, m.nu))
    fl_log = np.empty((steps + 1, len(arms), 3))
    wall0 = time.perf_counter()
    next_report = progress_every

    def control(k: int) -> None:
        t = t_log[k]
        for a, n, inp, out in io:
            u = inp.values
            u[:n], u[n : 2 * n] = d.qpos[a.dof], d.qvel[a.dof]
            u[2 * n : 3 * n], u[3 * n : 4 * n] = q_ref[k, a.dof], qd_ref[k, a.dof]
            if a.feedforward is not None:
                u[4 * n :] = a.feedforward(d.qpos[a.dof])
                ff_log[k, a.actuators] = u[4 * n :]
            inp.set(a.fmu.fmu)
            a.fmu.fmu.fmi2DoStep(a.fmu.fmu.component, t, h, fmi2True)
            d.ctrl[a.actuators] = out.get(a.fmu.fmu)
        q_log[k], qd_log[k], tau_log[k] = d.qpos, d.qvel, d.ctrl
        fl_log[k] = [d.site_xpos[a.site] for a in arms]

    def report(k: int) -> None:
        nonlocal next_report
        t = t_log[k]
        if next_report is not None and t + h >= next_report - 1e-12:
            print(
                f"  {label}t = {t + h:5.2f} s   max|q_ref - q| = {np.abs(q_ref[k + 1] - d.qpos).max():.3e} rad",
                flush=True,
            )
            next_report += progress_every

    lockstep(m, d, steps, control, report, substeps)
    wall = time.perf_counter() - wall0
    q_log[steps], qd_log[steps], tau_log[steps], ff_log[steps] = d.qpos, d.qvel, tau_log[steps - 1], ff_log[steps - 1]
    mujoco.mj_kinematics(m, d)
    fl_log[steps] = [d.site_xpos[a.site] for a in arms]
    return ArmsResult(t_log, q_log, qd_log, q_ref.copy(), qd_ref.copy(), tau_log, ff_log, fl_log, badqacc(d), wall)


def run(
    m: mujoco.MjModel,
    fmu: OpenFmu,
    q0: np.ndarray,
    q_ref: np.ndarray,
    qd_ref: np.ndarray,
    gravity_ff: bool = True,
    progress_every: float | None = None,
) -> ArmsResult:
    """One arm (dofs = actuators = 0..n-1); q_ref, qd_ref: (N+1, n) sampled at t_k. gravity_ff: tau_ff =
    the plant's own gravity at the measured q. The FMU must already be initialized. The communication
    points are accumulated (t_{k+1} = t_k + h), as this loop has always passed them."""
    n, h = m.nu, m.opt.timestep
    steps = q_ref.shape[0] - 1
    times = np.concatenate([[0.0], np.cumsum(np.full(steps, h))])  # sequential sums: t += h
    probe = GravityProbe(m) if gravity_ff else None
    arm = ArmIo(fmu, np.arange(n), np.arange(n), 0, probe)
    return run_arms(m, [arm], q0, q_ref, qd_ref, progress_every=progress_every, times=times)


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
