"""Issue 6 item 4: bimanual peg-in-hole with `BimanualImpedance` on the two-LWR-4 MuJoCo scene
(validation/skillfmu_validation/peg_in_hole.py), seed 004 §V simplified.

Task (both phases in one run, one BimanualImpedance instance, 1 ms lock-step, step order of
cosim_arms: mj_step1 -> set inputs -> fmi2DoStep(t, h) -> get torques -> ctrl -> mj_step2):
  1. relative insertion: from the scene's initial configuration (peg tip STANDOFF before the tube
     mouth, flanges coaxial; the tube axis itself is `misalignment` off that axis, along arm 2's flange x
     = world z), a minimum-jerk decrease of p_r,z by STANDOFF + insertion_depth over T_INS, the absolute
     pose held at its start value; then a hold;
  2. absolute placement: p_a lowered (minimum jerk over T_LOW) by fixture_drop + PRESS onto
     `fixture_seat` (PRESS = 2 mm below the seat: the tube's flat then presses on the slot floor with
     ~ K_a PRESS), then a hold. W_a is 0 during phase 1 (seed 004 §V: "only the relative part of the
     task") and is switched to 1 before the lowering starts, i.e. before any absolute contact (issue 6
     item 4c); the switch is a raised-cosine ramp of T_SWITCH (or, for comparison, a step).
     [choice] W_a = 0 during the insertion, as in the seed; see `absolute drift` in results.json for
     what the absolute pose does meanwhile (the controller's nominal model lacks the peg and tube
     masses, 0.3 + 0.4 kg, which the plant has: with W_a = 0 nothing holds their weight in absolute
     coordinates except the null-space damping, so the pair sinks; measured and reported).

Phase [choice, the same mapping in refinement and execution]: x(t) = exp(-4 t / T_TASK) (the decay
of the DMP phase, for which `skillfmu learn sigma-profile`'s basis is evenly spaced in time: centres
exp(-4 i/(N-1))), T_TASK = the whole task duration, so x runs from 1 to e^-4 = 0.018.

Refinement pass (simplified, stated): the same nominal motion with fixed stiffness kappa and
`estimate_stiffness = true` (the FMU's online §E.4 estimator), W_a as in execution. Seed 004 has a
person push the robot along the nominal path during refinement; here the nominal motion drives the
insertion and an OPERATOR model probes the constraint: once the peg is inside the straight bore (depth
> chamfer depth + 2 mm, detected by the master from the MuJoCo state, like the person seeing it), a
lateral push of constant magnitude OP_FORCE whose direction rotates in the plane across the insertion
axis (OP_FREQ revolutions per second) is applied with xfrc_applied to arm 1's link 7 (the body above
the F/T sensor, so the sensor measures the walls' reaction, not the push; an operator pushing on the
arm). It ramps in/out over 0.1 s and stops before the absolute phase. Without the probe, an estimate from
the insertion alone is dominated by the chamfer (Σ negative laterally, large axially; equations.md
§E.4 note), so the probe is part of the method here, not decoration. The recorded Σ(x) (FMU outputs
abs.Sigma, rel.Sigma) is encoded with `skillfmu learn sigma-profile` (30 basis functions, ridge 1e-6),
then the autonomous runs use `adapt_stiffness = true` and `sigma_profile` = that file.

Measurements (per run): the 10 ms low-pass (peg_in_hole.lowpass, §E.5 note) of the wrench the tube
applies to the peg (ft_wrenches, arm 1), split into the component along the bore axis and the
lateral magnitude; insertion depth and time to 95 % of the target depth; the K in use (FMU outputs)
across (rel x, y) and along (rel z) the insertion axis; joint velocities and accelerations (finite
differences of MuJoCo's qvel) around the W_a switch; max |tau|/limit, saturation episodes, MuJoCo
warnings.

    PYTHONPATH=validation .venv/bin/python -m skillfmu_validation.experiments.peg_in_hole_assembly [--quick]
"""
from __future__ import annotations

import csv
import dataclasses
import json
import math
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np
from fmpy.fmi2 import fmi2True

from .. import figures, paths, report, skills
from .. import peg_in_hole as ph
from .. import rig as rig_mod
from ..fmu_io import OpenFmu, indexed
from ..plant import badqacc

NAME = "peg_in_hole_assembly"
STANDOFF = 0.020          # m, peg tip before the tube mouth at the start
T_INS = 3.0               # s, relative insertion (minimum jerk)
T_HOLD1 = 0.7             # s, hold after the insertion
T_SWITCH = 0.5            # s, W_a 0 -> 1 ramp, inside the hold, ends before the lowering
T_LOW = 2.0               # s, absolute lowering (minimum jerk)
T_HOLD2 = 0.8             # s
T_TASK = T_INS + T_HOLD1 + T_LOW + T_HOLD2
ALPHA_X = 4.0             # phase x = exp(-ALPHA_X t / T_TASK)
PRESS = 0.002             # m, nominal p_a goes this far below the fixture seat
TAU_F = 0.010             # s, report filter of the contact forces (equations.md §E.5)
OP_FORCE = 8.0            # N, operator probe magnitude (refinement pass only)
OP_FREQ = 2.0             # rev/s of the probe direction
OP_RAMP = 0.1             # s
OP_DEPTH_MARGIN = 0.002   # m past the chamfer before the probe starts
MISALIGNMENTS_MM = (0.5, 1.0, 2.0, 3.0)
COMPLETION = 0.95         # of the target depth
FORCE_FACTOR_MIN = 2.0    # asserted lateral-force reduction factor (adapted vs fixed), misalignment >= 1 mm
PROFILE_BASIS = 30


def min_jerk(s):
    """s(u), s'(u), s''(u) of 10u^3 - 15u^4 + 6u^5 (u clipped to [0, 1])."""
    u = np.clip(s, 0.0, 1.0)
    return (10 * u ** 3 - 15 * u ** 4 + 6 * u ** 5, 30 * u ** 2 - 60 * u ** 3 + 30 * u ** 4,
            60 * u - 180 * u ** 2 + 120 * u ** 3)


def phase(t):
    return np.exp(-ALPHA_X * np.asarray(t, float) / T_TASK)


@dataclass(frozen=True)
class Plan:
    """Timing and switches of one run (defaults: the task above)."""
    w_a_insertion: float = 0.0      # W_a during the relative phase
    switch: str = "smooth"          # "smooth" (raised cosine over T_SWITCH) or "step"
    t_switch0: float = T_INS + T_HOLD1 - T_SWITCH - 0.1
    absolute_phase: bool = True     # lower onto the fixture after the insertion
    operator: bool = False          # refinement probe (module docstring)
    t_end: float = T_TASK

    @property
    def t_low0(self) -> float:
        return T_INS + T_HOLD1

    def w_a(self, t: float) -> float:
        if self.switch == "step":
            s = 1.0 if t >= self.t_switch0 + 0.5 * T_SWITCH else 0.0
        else:
            u = min(max((t - self.t_switch0) / T_SWITCH, 0.0), 1.0)
            s = 0.5 * (1 - math.cos(math.pi * u))
        return self.w_a_insertion + (1.0 - self.w_a_insertion) * s


class Nominal:
    """Nominal absolute/relative pose, velocity and acceleration (§E.1-E.2 conventions; q_a and q_r
    constant, so v_r = dp_r/dt in the absolute frame)."""

    def __init__(self, scene: ph.Scene, init: ph.InitialConfiguration, plan: Plan):
        c = init.coords
        self.p_a0, self.q_a, self.p_r0, self.q_r = (np.asarray(c[k], float) for k in ("p_a", "q_a", "p_r", "q_r"))
        self.d_rel = STANDOFF + scene.insertion_depth
        self.d_abs = (self.p_a0[2] - ph.fixture_seat(scene)[2] + PRESS) if plan.absolute_phase else 0.0
        self.plan = plan

    def at(self, t: float):
        s, sd, sdd = min_jerk(t / T_INS)
        p_r = self.p_r0 - np.array([0, 0, self.d_rel * s])
        v_r = -np.array([0, 0, self.d_rel * sd / T_INS])
        a_r = -np.array([0, 0, self.d_rel * sdd / T_INS ** 2])
        u = (t - self.plan.t_low0) / T_LOW
        s, sd, sdd = min_jerk(u)
        if u <= 0 or u >= 1:
            sd = sdd = 0.0
        p_a = self.p_a0 - np.array([0, 0, self.d_abs * s])
        v_a = -np.array([0, 0, self.d_abs * sd / T_LOW])
        a_a = -np.array([0, 0, self.d_abs * sdd / T_LOW ** 2])
        return p_a, v_a, a_a, p_r, v_r, a_r


def fmu_params(profile: Path | None = None, **extra) -> dict:
    p = {"rig": ph.RIG}
    for i, v in enumerate(ph.HOLE_OFFSET, 1):
        p[f"tool_offset[{i}]"] = float(v)
    if profile is not None:
        p["sigma_profile"] = str(Path(profile).resolve())
    p.update(extra)
    return p


REAL_INPUTS = (indexed("arm1.q", 7) + indexed("arm1.qd", 7) + indexed("arm2.q", 7) + indexed("arm2.qd", 7)
               + indexed("arm1.f_ext", 3) + indexed("arm1.m_ext", 3) + indexed("arm2.f_ext", 3) + indexed("arm2.m_ext", 3)
               + indexed("abs.p_ref", 3) + indexed("abs.quat_ref", 4) + indexed("abs.v_ref", 3) + indexed("abs.omega_ref", 3)
               + indexed("abs.a_ref", 3) + indexed("abs.omegadot_ref", 3)
               + indexed("rel.p_ref", 3) + indexed("rel.quat_ref", 4) + indexed("rel.v_ref", 3) + indexed("rel.omega_ref", 3)
               + indexed("rel.a_ref", 3) + indexed("rel.omegadot_ref", 3)
               + indexed("W_a", 6) + ["phase"])
OUTPUTS = (indexed("arm1.tau", 7) + indexed("arm2.tau", 7) + indexed("abs.K", 6) + indexed("rel.K", 6)
           + indexed("abs.Sigma", 6) + indexed("rel.Sigma", 6) + indexed("abs.e", 6) + indexed("rel.e", 6))
SL = {n: slice(a, a + k) for n, a, k in (("q1", 0, 7), ("qd1", 7, 7), ("q2", 14, 7), ("qd2", 21, 7), ("w1", 28, 6),
                                          ("w2", 34, 6), ("p_a", 40, 3), ("q_a", 43, 4), ("v_a", 47, 3), ("w_a", 50, 3),
                                          ("a_a", 53, 3), ("al_a", 56, 3), ("p_r", 59, 3), ("q_r", 62, 4),
                                          ("v_r", 66, 3), ("w_r", 69, 3), ("a_r", 72, 3), ("al_r", 75, 3),
                                          ("W_a", 78, 6), ("x", 84, 1))}
assert SL["x"].stop == len(REAL_INPUTS)


@dataclass
class Run:
    """Logs of one co-simulation (rows per 1 ms step, at t_k)."""
    label: str
    scene: ph.Scene
    t: np.ndarray
    x: np.ndarray
    q: np.ndarray          # (N, 14) arm 1 then arm 2
    qd: np.ndarray
    tau: np.ndarray        # (N, 14) applied (FMU output, clamped by the FMU)
    K: np.ndarray          # (N, 12) abs then rel
    sigma: np.ndarray      # (N, 12) online estimate
    e: np.ndarray          # (N, 12)
    w_a: np.ndarray        # (N,)
    w1: np.ndarray         # (N, 6) wrench on the peg, world, about arm 1's flange
    axis: np.ndarray       # (N, 3) unit vector into the bore
    depth: np.ndarray
    lateral: np.ndarray    # peg tip distance from the tube axis
    coords_pa: np.ndarray  # actual p_a
    nominal_pa: np.ndarray
    fixture_f: np.ndarray  # (N, 3) contact force of the fixture on the tube
    op_force: np.ndarray   # (N, 3)
    tau_limit: np.ndarray
    saturation_episodes: int
    warnings: int
    badqacc: int
    dostep_warnings: int
    wall_s: float
    extra: dict = field(default_factory=dict)

    @property
    def h(self) -> float:
        return float(self.t[1] - self.t[0])

    def forces(self):
        """10 ms-filtered force of the tube on the peg: (along the bore, pushing the peg out: >0;
        lateral magnitude)."""
        f = ph.lowpass(self.w1[:, :3], TAU_F, self.h)
        along = -np.einsum("ij,ij->i", f, self.axis)
        lat = np.linalg.norm(f + along[:, None] * self.axis, axis=1)
        return along, lat


def _fixture_force(m, d, tube_body: int, fixture_body: int) -> np.ndarray:
    f, local = np.zeros(3), np.zeros(6)
    for i in range(d.ncon):
        c = d.contact[i]
        b = (m.geom_bodyid[c.geom1], m.geom_bodyid[c.geom2])
        if c.efc_address < 0 or set(b) != {tube_body, fixture_body}:
            continue
        mujoco.mj_contactForce(m, d, i, local)
        fw = c.frame.reshape(3, 3).T @ local[:3]
        f += fw if b[1] == tube_body else -fw
    return f


def simulate(scene: ph.Scene, plan: Plan, adapt: bool, estimate: bool, profile: Path | None = None,
             label: str = "", params: dict | None = None, init: ph.InitialConfiguration | None = None,
             progress: bool = True) -> Run:
    init = init or ph.initial_configuration(scene, STANDOFF)
    m, d = ph.load_model(scene, init.q1, init.q2)
    r = rig_mod.load(ph.RIG)
    dof = np.concatenate([rig_mod.dof_index(m, a) for a in r.arms])
    act = np.concatenate([rig_mod.actuator_index(m, a) for a in r.arms])
    tau_limit = np.concatenate([a.robot.array("torque_limit") for a in r.arms])
    link7 = m.body("arm1.link7").id
    tube_b, fix_b = m.body("arm2.tube").id, m.body("fixture").id
    mouth = m.site("arm2.tube_mouth").id
    nom = Nominal(scene, init, plan)
    h = m.opt.timestep
    steps = int(round(plan.t_end / h))
    fmu = OpenFmu(paths.fmu_file("BimanualImpedance"), instance_name=label or "bimanual")
    try:
        fmu.initialize(0.0, None, fmu_params(profile if adapt else None, **(params or {})))
        f = fmu.fmu
        by_name = {v.name: v for v in fmu.md.modelVariables}
        f.setBoolean([by_name["adapt_stiffness"].valueReference, by_name["estimate_stiffness"].valueReference],
                     [bool(adapt), bool(estimate)])
        inp, out = fmu.port(REAL_INPUTS), fmu.port(OUTPUTS)
        u = inp.values
        u[SL["q_a"]], u[SL["q_r"]] = nom.q_a, nom.q_r
        u[SL["w_a"]] = u[SL["al_a"]] = u[SL["w_r"]] = u[SL["al_r"]] = 0.0
        logs = {k: np.zeros((steps, n)) for k, n in (("q", 14), ("qd", 14), ("tau", 14), ("K", 12), ("sigma", 12),
                                                     ("e", 12), ("w1", 6), ("axis", 3), ("pa", 3), ("pa_n", 3),
                                                     ("ffix", 3), ("op", 3))}
        t_log = np.arange(steps) * h
        w_a_log, depth, lat = np.zeros(steps), np.zeros(steps), np.zeros(steps)
        w1 = w2 = np.zeros(6)
        op_on = None
        dostep_warn = 0
        wall0 = time.perf_counter()
        for k in range(steps):
            t = t_log[k]
            mujoco.mj_step1(m, d)
            # operator probe (refinement only), on link 7: not seen by the F/T sensor
            fop = np.zeros(3)
            if plan.operator:
                dep = ph.insertion_depth(m, d)
                if op_on is None and dep > scene.chamfer_depth + OP_DEPTH_MARGIN:
                    op_on = t
                t_off = T_INS + 0.2
                if op_on is not None and t < t_off:
                    ramp = min(1.0, (t - op_on) / OP_RAMP, max(0.0, (t_off - t) / OP_RAMP))
                    ax = -d.site_xmat[mouth].reshape(3, 3)[:, 2]
                    e1 = np.cross(ax, [1.0, 0, 0])
                    e1 /= np.linalg.norm(e1)
                    e2 = np.cross(ax, e1)
                    ang = 2 * math.pi * OP_FREQ * (t - op_on)
                    fop = OP_FORCE * ramp * (math.cos(ang) * e1 + math.sin(ang) * e2)
                # force at the flange origin (no moment about it)
                fl = d.site_xpos[m.site("arm1.flange").id]
                d.xfrc_applied[link7, :3] = fop
                d.xfrc_applied[link7, 3:] = np.cross(fl - d.xipos[link7], fop)
            p_a, v_a, a_a, p_r, v_r, a_r = nom.at(t)
            u[SL["q1"]], u[SL["qd1"]] = d.qpos[dof[:7]], d.qvel[dof[:7]]
            u[SL["q2"]], u[SL["qd2"]] = d.qpos[dof[7:]], d.qvel[dof[7:]]
            u[SL["w1"]], u[SL["w2"]] = w1, w2
            u[SL["p_a"]], u[SL["v_a"]], u[SL["a_a"]] = p_a, v_a, a_a
            u[SL["p_r"]], u[SL["v_r"]], u[SL["a_r"]] = p_r, v_r, a_r
            wa = plan.w_a(t)
            u[SL["W_a"]] = wa
            u[SL["x"]] = phase(t)
            inp.set(f)
            status = f.fmi2DoStep(f.component, t, h, fmi2True)
            if status == 1:
                dostep_warn += 1
            elif status != 0:
                raise RuntimeError(f"{label}: BimanualImpedance fmi2DoStep returned {status} at t = {t}")
            y = out.get(f)
            d.ctrl[act] = y[:14]
            logs["q"][k], logs["qd"][k], logs["tau"][k] = d.qpos[dof], d.qvel[dof], y[:14]
            logs["K"][k], logs["sigma"][k], logs["e"][k] = y[14:26], y[26:38], y[38:50]
            logs["pa"][k] = ph.scene_absolute_relative(ph.tool_poses(m, d))["p_a"]
            logs["pa_n"][k] = p_a
            logs["axis"][k] = -d.site_xmat[mouth].reshape(3, 3)[:, 2]
            depth[k], lat[k] = ph.insertion_depth(m, d), ph.lateral_offset(m, d)
            logs["op"][k] = fop
            w_a_log[k] = wa
            mujoco.mj_step2(m, d)
            w1, w2 = ph.ft_wrenches(m, d)  # fed at the next step (one-sample sensor delay)
            logs["w1"][k] = w1
            logs["ffix"][k] = _fixture_force(m, d, tube_b, fix_b)
            if progress and (k + 1) % 1000 == 0:
                print(f"    {label}: t = {t + h:4.1f} s  depth {depth[k] * 1e3:6.2f} mm  W_a {wa:.2f}", flush=True)
        wall = time.perf_counter() - wall0
        sat = f.getInteger([by_name["saturation_episodes"].valueReference])[0]
    except BaseException:
        fmu.abort()
        raise
    fmu.close()
    return Run(label, scene, t_log, phase(t_log), logs["q"], logs["qd"], logs["tau"], logs["K"], logs["sigma"],
               logs["e"], w_a_log, logs["w1"], logs["axis"], depth, lat, logs["pa"], logs["pa_n"], logs["ffix"],
               logs["op"], tau_limit, int(sat), sum(int(w.number) for w in d.warning), badqacc(d), dostep_warn, wall)
