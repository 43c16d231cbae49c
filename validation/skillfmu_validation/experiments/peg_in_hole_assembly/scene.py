"""Peg-in-hole assembly: the plan, the co-simulation of BimanualImpedance on the scene (simulate), the
refinement pass, the autonomous runs and their metrics (the experiment's docstring says what and why)."""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np
from fmpy.fmi2 import fmi2True

from ... import cosim, paths, skills
from ... import peg_in_hole as ph
from ... import rig as rig_mod
from ...fmu_io import OpenFmu, indexed
from ...plant import badqacc
from ...trajectories import min_jerk

NAME = "peg_in_hole_assembly"
STANDOFF = 0.020  # m, peg tip before the tube mouth at the start
T_INS = 3.0  # s, relative insertion (minimum jerk)
T_HOLD1 = 0.7  # s, hold after the insertion
T_SWITCH = 0.2  # s, W_a 0 -> 1 ramp, inside the hold, ends before the lowering
T_LOW = 2.0  # s, absolute lowering (minimum jerk)
T_HOLD2 = 0.8  # s
T_BLEND = 0.5  # s, the FMU's wa_blend_time: re-anchored absolute reference blended back to the plan
T_TASK = T_INS + T_HOLD1 + T_LOW + T_HOLD2
ALPHA_X = 4.0  # phase x = exp(-ALPHA_X t / T_TASK)
PRESS = 0.002  # m, nominal p_a goes this far below the fixture seat
TAU_F = 0.010  # s, report filter of the contact forces (docs/methods.md §E.5)
OP_FORCE = 20.0  # N, operator probe magnitude (refinement pass only)
OP_FREQ = 2.0  # rev/s of the probe direction
OP_ANGLE = 0.0  # rad, direction of the push in the cross plane at its start
OP_RAMP = 0.1  # s
OP_DEPTH_MARGIN = 0.002  # m past the chamfer before the probe starts
MISALIGNMENTS_MM = (0.5, 1.0, 2.0, 3.0)
COMPLETION = 0.95  # of the target depth
FORCE_FACTOR_MIN = (
    5.0  # asserted: adapted steady lateral force below fixed by this factor at >= 1 mm (measured 9.95-10.02
)
#                           = kappa / K_min, results.json; the peak, at the chamfer before the segment, drops 1.0-1.7x)
SWITCH_QDD_MAX = (
    150.0  # rad/s2, asserted bound on the 10 ms-filtered max |qdd| around the smooth W_a switch (measured 85; step 113)
)
BLEND_QDD_MAX = (
    10.0  # rad/s2, asserted bound with the FMU's re-anchoring (the master-side recipe: 1.45 fixed / 1.27 adapted)
)
BLEND_STEP_FACTOR = 20.0  # asserted: raw step's filtered max |qdd| / re-anchored one > this (master-side recipe: 78-89)
PROFILE_BASIS = 30


def phase(t):
    return np.exp(-ALPHA_X * np.asarray(t, float) / T_TASK)


@dataclass(frozen=True)
class Plan:
    """Timing and switches of one run (defaults: the task above)."""

    w_a_insertion: float = 0.0  # W_a during the relative phase (0 = seed; see module docstring)
    switch: str = "smooth"  # "smooth" (raised cosine over T_SWITCH) or "step"
    t_switch0: float = T_INS + T_HOLD1 - T_SWITCH - 0.1
    absolute_phase: bool = True  # lower onto the fixture after the insertion
    operator: bool | str = False  # refinement probe (module docstring): True = one-sided, "balanced"
    t_end: float = T_TASK
    blend_s: float = T_BLEND  # the FMU's wa_blend_time (0: no re-anchoring at the W_a switch)

    @property
    def t_anchor(self) -> float:
        """When W_a starts to rise: the ramp's start, or the step."""
        return self.t_switch0 + (0.5 * T_SWITCH if self.switch == "step" else 0.0)

    @property
    def reanchors(self) -> bool:
        return self.blend_s > 0 and self.w_a_insertion < 1.0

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
        a_r = -np.array([0, 0, self.d_rel * sdd / T_INS**2])
        u = (t - self.plan.t_low0) / T_LOW
        s, sd, sdd = min_jerk(u)
        p_a = self.p_a0 - np.array([0, 0, self.d_abs * s])
        v_a = -np.array([0, 0, self.d_abs * sd / T_LOW])
        a_a = -np.array([0, 0, self.d_abs * sdd / T_LOW**2])
        return p_a, v_a, a_a, p_r, v_r, a_r


def payload_params(m: mujoco.MjModel) -> dict:
    """`armN.payload_*` of BimanualImpedance from the MuJoCo model's inertials of the tool bodies
    (`arm1.peg`, `arm2.tube`: the parts beyond the F/T sensors): mass, COM and principal moments, in the
    tool body frame. The tool body is welded at the flange pose (peg_in_hole._tool_body), so its frame IS
    the flange frame; checked here, like the FMU's principal-axes assumption (body_iquat = identity: the
    principal axes are the flange axes), so that the values are exact and not a diagonal approximation."""
    out = {}
    for arm, tool in (("arm1", "peg"), ("arm2", "tube")):
        b = m.body(f"{arm}.{tool}").id
        flange = m.site(f"{arm}.flange").id
        if m.body_parentid[b] != m.site_bodyid[flange] or not (
            np.allclose(m.body_pos[b], m.site_pos[flange], atol=1e-12)
            and np.allclose(m.body_quat[b], m.site_quat[flange], atol=1e-12)
        ):
            raise ValueError(f"{arm}.{tool}: the tool body is not at the flange pose (payload frame mismatch)")
        if not np.allclose(m.body_iquat[b], [1.0, 0.0, 0.0, 0.0], atol=1e-12):
            raise ValueError(
                f"{arm}.{tool}: body_iquat = {m.body_iquat[b]} is not the identity; the FMU's "
                "payload_inertia are principal moments about the flange axes"
            )
        out[f"{arm}.payload_mass"] = float(m.body_mass[b])
        for i in range(3):
            out[f"{arm}.payload_com[{i + 1}]"] = float(m.body_ipos[b][i])
            out[f"{arm}.payload_inertia[{i + 1}]"] = float(m.body_inertia[b][i])
    return out


def fmu_params(profile: Path | None = None, payload: dict | None = None, **extra) -> dict:
    p = {"rig": ph.RIG, **(payload or {})}
    for i, v in enumerate(ph.HOLE_OFFSET, 1):
        p[f"tool_offset[{i}]"] = float(v)
    if profile is not None:
        p["sigma_profile"] = str(Path(profile).resolve())
    p.update(extra)
    return p


REAL_INPUTS = (
    ph.IMPEDANCE_MEASURED
    + indexed("abs.p_ref", 3)
    + indexed("abs.quat_ref", 4)
    + indexed("abs.v_ref", 3)
    + indexed("abs.omega_ref", 3)
    + indexed("abs.a_ref", 3)
    + indexed("abs.omegadot_ref", 3)
    + indexed("rel.p_ref", 3)
    + indexed("rel.quat_ref", 4)
    + indexed("rel.v_ref", 3)
    + indexed("rel.omega_ref", 3)
    + indexed("rel.a_ref", 3)
    + indexed("rel.omegadot_ref", 3)
    + indexed("W_a", 6)
    + ["phase"]
)
OUTPUTS = ph.IMPEDANCE_OUTPUTS
SL = {
    n: slice(a, a + k)
    for n, a, k in (
        ("q1", 0, 7),
        ("qd1", 7, 7),
        ("q2", 14, 7),
        ("qd2", 21, 7),
        ("w1", 28, 6),
        ("w2", 34, 6),
        ("p_a", 40, 3),
        ("q_a", 43, 4),
        ("v_a", 47, 3),
        ("w_a", 50, 3),
        ("a_a", 53, 3),
        ("al_a", 56, 3),
        ("p_r", 59, 3),
        ("q_r", 62, 4),
        ("v_r", 66, 3),
        ("w_r", 69, 3),
        ("a_r", 72, 3),
        ("al_r", 75, 3),
        ("W_a", 78, 6),
        ("x", 84, 1),
    )
}
assert SL["x"].stop == len(REAL_INPUTS)


@dataclass
class Run:
    """Logs of one co-simulation (rows per 1 ms step, at t_k)."""

    label: str
    scene: ph.Scene
    t: np.ndarray
    x: np.ndarray
    q: np.ndarray  # (N, 14) arm 1 then arm 2
    qd: np.ndarray
    tau: np.ndarray  # (N, 14) applied (FMU output, clamped by the FMU)
    K: np.ndarray  # (N, 12) abs then rel
    sigma: np.ndarray  # (N, 12) online estimate
    e: np.ndarray  # (N, 12)
    w_a: np.ndarray  # (N,)
    w1: np.ndarray  # (N, 6) wrench on the peg, world, about arm 1's flange
    axis: np.ndarray  # (N, 3) unit vector into the bore
    depth: np.ndarray
    lateral: np.ndarray  # peg tip distance from the tube axis
    coords_pa: np.ndarray  # actual p_a
    nominal_pa: np.ndarray
    fixture_f: np.ndarray  # (N, 3) contact force of the fixture on the tube
    op_force: np.ndarray  # (N, 3) operator force on arm 1 (arm 2 gets its opposite)
    tau_limit: np.ndarray
    saturation_episodes: int
    warnings: int
    badqacc: int
    dostep_warnings: int
    wall_s: float
    w2: np.ndarray | None = None  # (N, 6) wrench on the tube, world, about arm 2's flange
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


def simulate(
    scene: ph.Scene,
    plan: Plan,
    adapt: bool,
    estimate: bool,
    profile: Path | None = None,
    label: str = "",
    params: dict | None = None,
    init: ph.InitialConfiguration | None = None,
    progress: bool = True,
    params_phase2: dict | None = None,
    hold: bool = False,
    payload: bool = True,
) -> Run:
    """One co-simulation. hold=True: the nominal stays at the start pose (no motion). payload=False: the
    tools are not given to the FMU (its nominal model lacks them; reproduction of the old drift). The
    FMU's wa_blend_time is plan.blend_s (it re-anchors the absolute reference at the W_a switch); the
    raw F/T wrenches are fed to it (its estimator low-passes them, estimator_filter in params)."""
    init = init or ph.initial_configuration(scene, STANDOFF)
    m, d = ph.load_model(scene, init.q1, init.q2)
    r = rig_mod.load(ph.RIG)
    dof = np.concatenate([rig_mod.dof_index(m, a) for a in r.arms])
    act = np.concatenate([rig_mod.actuator_index(m, a) for a in r.arms])
    tau_limit = np.concatenate([a.robot.array("torque_limit") for a in r.arms])
    link7 = (m.body("arm1.link7").id, m.body("arm2.link7").id)
    tip = m.site("arm1.peg_tip").id
    tube_b, fix_b = m.body("arm2.tube").id, m.body("fixture").id
    mouth = m.site("arm2.tube_mouth").id
    nom = Nominal(scene, init, plan)
    h = m.opt.timestep
    steps = int(round(plan.t_end / h))
    with OpenFmu(paths.fmu_file("BimanualImpedance"), instance_name=label or "bimanual") as fmu:
        fmu_p = fmu_params(
            profile if adapt else None,
            payload_params(m) if payload else None,
            **{"wa_blend_time": plan.blend_s, **(params or {})},
        )
        fmu.initialize(0.0, None, fmu_p)
        f = fmu.fmu
        by_name = {v.name: v for v in fmu.md.modelVariables}
        f.setBoolean(
            [by_name["adapt_stiffness"].valueReference, by_name["estimate_stiffness"].valueReference],
            [bool(adapt), bool(estimate)],
        )
        inp, out = fmu.port(REAL_INPUTS), fmu.port(OUTPUTS)
        u = inp.values
        u[SL["q_a"]], u[SL["q_r"]] = nom.q_a, nom.q_r
        u[SL["w_a"]] = u[SL["al_a"]] = u[SL["w_r"]] = u[SL["al_r"]] = 0.0
        logs = {
            k: np.zeros((steps, n))
            for k, n in (
                ("q", 14),
                ("qd", 14),
                ("tau", 14),
                ("K", 12),
                ("sigma", 12),
                ("e", 12),
                ("w1", 6),
                ("axis", 3),
                ("pa", 3),
                ("pa_n", 3),
                ("ffix", 3),
                ("op", 3),
                ("w2", 6),
                ("mouth", 3),
            )
        }
        t_log = np.arange(steps) * h
        w_a_log, depth, lat = np.zeros(steps), np.zeros(steps), np.zeros(steps)
        w1 = w2 = np.zeros(6)
        p2_port = fmu.port(list(params_phase2)) if params_phase2 else None
        op_on = None
        dostep_warn = 0

        def control(k: int) -> None:
            nonlocal op_on, dostep_warn
            t = t_log[k]
            if p2_port is not None and abs(t - plan.t_low0) < 0.5 * h:
                p2_port.values[:] = list(params_phase2.values())
                p2_port.set(f)
            # operator probe (refinement only), on link 7: not seen by the F/T sensor
            fop = np.zeros(3)
            if plan.operator:
                dep = ph.insertion_depth(m, d)
                if op_on is None and dep > scene.chamfer_depth + OP_DEPTH_MARGIN:
                    op_on = t
                t_off = plan.t_switch0  # probe (ramped out) until the W_a switch starts
                if op_on is not None and t < t_off:
                    ramp = min(1.0, (t - op_on) / OP_RAMP, max(0.0, (t_off - t) / OP_RAMP))
                    ax = -d.site_xmat[mouth].reshape(3, 3)[:, 2]
                    e1 = np.cross(ax, [1.0, 0, 0])
                    e1 /= np.linalg.norm(e1)
                    e2 = np.cross(ax, e1)
                    ang = 2 * math.pi * OP_FREQ * (t - op_on) + OP_ANGLE
                    fop = OP_FORCE * ramp * (math.cos(ang) * e1 + math.sin(ang) * e2)
                # balanced push: +fop on arm 1's link 7, -fop on arm 2's, both with the line of action
                # through the peg tip (zero net force and moment on the pair: loads only the relative
                # coordinates; with W_a = 0 a one-sided push carries the free pair away)
                pt = d.site_xpos[tip]
                pairs = zip(link7, (1.0, -1.0)) if plan.operator == "balanced" else ((link7[0], 1.0),)
                if plan.operator != "balanced":  # one-sided push at arm 1's flange origin
                    pt = d.site_xpos[m.site("arm1.flange").id]
                for body, sign in pairs:
                    d.xfrc_applied[body, :3] = sign * fop
                    d.xfrc_applied[body, 3:] = np.cross(pt - d.xipos[body], sign * fop)
            p_a, v_a, a_a, p_r, v_r, a_r = nom.at(0.0 if hold else t)
            q_a_ref, w_a_ref, al_a_ref = nom.q_a, np.zeros(3), np.zeros(3)
            u[SL["q_a"]], u[SL["w_a"]], u[SL["al_a"]] = q_a_ref, w_a_ref, al_a_ref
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
            logs["mouth"][k] = d.site_xpos[mouth]
            depth[k], lat[k] = ph.insertion_depth(m, d), ph.lateral_offset(m, d)
            logs["op"][k] = fop
            w_a_log[k] = wa

        def after(k: int) -> None:  # state at t_{k+1}
            nonlocal w1, w2
            t = t_log[k]
            w1, w2 = ph.ft_wrenches(m, d)  # fed at the next step (one-sample sensor delay)
            logs["w1"][k], logs["w2"][k] = w1, w2
            logs["ffix"][k] = _fixture_force(m, d, tube_b, fix_b)
            if progress and (k + 1) % 1000 == 0:
                print(
                    f"    {label}: t = {t + h:4.1f} s  depth {depth[k] * 1e3:6.2f} mm  W_a {w_a_log[k]:.2f}", flush=True
                )

        wall0 = time.perf_counter()
        cosim.lockstep(m, d, steps, control, after)
        wall = time.perf_counter() - wall0
        sat = f.getInteger([by_name["saturation_episodes"].valueReference])[0]
    return Run(
        label,
        scene,
        t_log,
        phase(t_log),
        logs["q"],
        logs["qd"],
        logs["tau"],
        logs["K"],
        logs["sigma"],
        logs["e"],
        w_a_log,
        logs["w1"],
        logs["axis"],
        depth,
        lat,
        logs["pa"],
        logs["pa_n"],
        logs["ffix"],
        logs["op"],
        tau_limit,
        int(sat),
        sum(int(w.number) for w in d.warning),
        badqacc(d),
        dostep_warn,
        wall,
        w2=logs["w2"],
        extra={
            "mouth": logs["mouth"],
            "estimator_filter": float(fmu_p.get("estimator_filter", ESTIMATOR_FILTER_DEFAULT)),
        },
    )


# ---------------------------------------------------------------- controller configuration
# The FMU's defaults (kappa 1000 / 300, K_min 100 / 30, apparent masses 2 kg / 0.05 kg m2, K_n 5, ...) and the
# tools given to it as payloads (payload_params: peg and tube inertials read from the MuJoCo model), except:
#   contact_threshold / release_threshold 2 / 1 N (the estimator latches the light wall contacts);
#   k_jl = 0 [choice]: the task is short and starts mid-range (IK limit margin in results.json), so no
#   joint-limit motion is needed; FINDINGS[1] for what the default 0.5 does to the free pair.
PARAMS_INSERTION = {"contact_threshold": 2.0, "release_threshold": 1.0, "k_jl": 0.0}
PARAMS_ABSOLUTE: dict = {}
FINDINGS = [
    "Tool payloads (the FMU's armN.payload_* from the MuJoCo inertials) remove the hold drift: holding the start "
    "pose with W_a = 1, K = kappa and the default apparent masses 2 kg / 0.05 kg m2 the largest task error is "
    "microns (hold_drift in results.json; without the payloads: 21 mm relative, and 101 mm with the old 10 kg / "
    "1 kg m2 defaults). The colleague's workaround (0.2 kg / 0.004 kg m2 during the insertion) is dropped.",
    "W_a = 0 with payloads compensated: the absolute pose stays put when nothing drives the null space "
    "(k_jl = 0: zero drift to 1e-10 m). With the earlier joint-limit velocity theta_dot_0 = -k_jl grad c "
    "(k_jl = 0.5 default) the pair moved ~116 mm in 2 s; with docs/methods.md E.6's theta_dot_0 = -k_jl N H^-1 "
    "grad c (N: the self-motion of the whole abs/rel task) it moves 0.07 mm (w_a_zero in results.json).",
    "The refinement pass runs with W_a = 1 (execution: W_a = 0 during the insertion, the seed's scheme). The "
    "operator probe pushes arm 1 only; with W_a = 0 that push carries the free pair away (56 mm of absolute "
    "error, the W_a switch then pulls it back at up to 45 rad/s). A balanced push (+f on arm 1, -f on arm 2, "
    "line of action through the peg tip; Plan(operator='balanced')) keeps W_a = 0 but wedges the peg "
    "(lateral force 60-150 N filtered from a 10-20 N push, joint speeds up to 27 rad/s at 2 rev/s).",
    "Sigma along the bore (item 4b): with the raw F/T wrenches fed to the FMU, Sigma along is 7600-7700 N/m in "
    "the insertion segment (across ~15 000, ratio ~2) and K along drops to ~K_min (179-192 N/m). Hypothesis "
    "tested: the estimator's short window (alpha_s = 0.995, 0.2 s). Rejected: alpha_s 0.999 and 0.9995 leave "
    "Sigma along unchanged (7682 / 7685 / 7686 N/m at 1 mm, 7657-7669 at 3 mm; sigma_study in results.json). What "
    "changes it is the flicker of the raw friction contact forces: the same pass with both wrenches low-passed at "
    "10 ms before the FMU (refinement pass only) gives Sigma along 500-610 and across 56 500-58 600 N/m (ratio "
    "93-113 at every alpha_s and misalignment), so K along stays ~760-810 N/m (stiff along, compliant across, "
    "seed 004 Fig. 7) while the steady lateral force reduction stays 10x. Refinement setting: filter 10 ms, "
    "alpha_s 0.999 (a 1 s window); with the filter, alpha_s 0.995 / 0.999 / 0.9995 give the same adapted "
    "insertion (t95 2.516 s at 1 mm, 2.528 s at 3 mm), and every run of the study completes (t95 2.52-2.72 s). "
    "The filter is now the FMU's own (estimator_filter, default 10 ms; the law keeps the raw wrench): at 3 mm, "
    "alpha_s 0.999, Sigma along 852 / across 53 800 N/m with it, 7659 / 15 578 N/m with estimator_filter = 0.",
    "W_a switch (item 4c, 1 mm, adapted): a raised-cosine ramp over 0.2 s alone lowers the 10 ms-filtered max "
    "|qdd| only from 113 to 85 rad/s2 (max |qd| 1.95 -> 1.85 rad/s): J_e = [W_a J_a; J_r] and the absolute error "
    "is weighted by W_a too, so the absolute task's authority is scale-invariant in W_a once W_a^2 J_a H^-1 J_a^T "
    "exceeds lambda = 1e-3, and the ramp acts like a step at W_a of a few percent, removing at once the 7.3 mm / "
    "0.012 rad the free absolute pose drifted during the W_a = 0 insertion. Re-anchoring (first a master-side "
    "recipe, 1.3 rad/s2; now inside the FMU, wa_blend_time = 0.5 s: at each step W_a changes the absolute "
    "reference is set to the actual absolute pose, the offset then decays to the plan by minimum jerk with "
    "consistent v/omega/a references) removes the error step: fixed stiffness, 1 mm, filtered max |qdd| 1.48 "
    "rad/s2 after a step of W_a and 1.47 after the ramp (113 and 85 without), max |qd| 0.19 / 0.09 rad/s, jerk "
    "408 / 398 vs 3.8e4 / 8.2e3 rad/s3; the placement is unchanged (seat error 0.15-0.17 mm, filtered peak "
    "fixture force 2.26-2.27 N in all four). Default: ramp + the FMU's re-anchoring.",
    "The previous 0.5 mm adapted result (20x the lateral force, 340 saturation episodes) was a peg knocked out of "
    "the bore: with unmodelled tool weights, 0.2 kg / 0.004 kg m2 apparent masses (force-feedback gain "
    "1/M_d) and that profile's K dropping to ~150-400 N/m already in the chamfer, a jolt at t = 1.6 s saturated "
    "shoulder/elbow joints 1-4 of both arms (119 steps, 20 rad/s) and the tip ended 37 mm off the tube axis, "
    "outside the tube, at 'full depth' (depth is axial). Completion now also requires the tip to stay in the "
    "bore (in_bore). With payloads, default masses and latched-only samples: 0 saturation episodes.",
]


def reproduce_hold_drift(
    cases=((2.0, 0.05, True), (10.0, 1.0, True), (2.0, 0.05, False), (10.0, 1.0, False)), t_end: float = 1.0
) -> list[dict]:
    """Hold drift (FINDINGS[0]): both arms hold the scene's start pose (nominal = actual at t = 0, zero
    velocity), no contact, W_a = 1, K = kappa; with and without the tool payloads given to the FMU. Returns
    the max |task error| per case."""
    scene = ph.Scene(misalignment=0.001)
    init = ph.initial_configuration(scene, STANDOFF)
    out = []
    for m_t, m_r, payload in cases:
        plan = Plan(w_a_insertion=1.0, absolute_phase=False, t_end=t_end)
        r = simulate(
            scene,
            plan,
            adapt=False,
            estimate=False,
            init=init,
            label=f"hold_{m_t}",
            progress=False,
            params={"mass[1]": m_t, "mass[2]": m_r},
            hold=True,
            payload=payload,
        )
        out.append(
            {
                "mass": [m_t, m_r],
                "payload": payload,
                "max_rel_pos_err_mm": 1e3 * float(np.abs(r.e[:, 6:9]).max()),
                "max_rel_rot_err_rad": float(np.abs(r.e[:, 9:12]).max()),
                "max_abs_pos_err_mm": 1e3 * float(np.abs(r.e[:, 0:3]).max()),
                "max_abs_rot_err_rad": float(np.abs(r.e[:, 3:6]).max()),
            }
        )
    return out


# ---------------------------------------------------------------- refinement, profile, metrics


def contact_latched(run: Run, on: float | None = None, off: float | None = None) -> np.ndarray:
    """(N, 2) [absolute, relative] contact flags of the FMU's §E.4 estimator, reconstructed from the wrenches
    the FMU was given (one-sample delay: row k used the wrenches logged at k-1), low-passed like its
    estimator_filter (the recursion of wrench_filter.rs, started at the first sample), with its hysteresis
    (contact when ‖F‖ > on, release when ‖F‖ < off). F_a = f1 + f2, F_r = ½ R_aᵀ(f2 − f1) (§E.3; the FMU
    filters F_r after the rotation, here the rotation is left out: R_a barely turns over the 10 ms filter).
    The FMU does not output its flags."""
    on = PARAMS_INSERTION["contact_threshold"] if on is None else on
    off = PARAMS_INSERTION["release_threshold"] if off is None else off
    f1 = np.vstack([np.zeros(3), run.w1[:-1, :3]])
    f2 = np.vstack([np.zeros(3), run.w2[:-1, :3]])
    fa, fr = f1 + f2, 0.5 * (f2 - f1)
    tau = run.extra.get("estimator_filter", ESTIMATOR_FILTER_DEFAULT)
    if tau > 0:
        kf = run.h / (tau + run.h)
        for k in range(1, len(fa)):
            fa[k] = fa[k - 1] + kf * (fa[k] - fa[k - 1])
            fr[k] = fr[k - 1] + kf * (fr[k] - fr[k - 1])
    norms = np.column_stack([np.linalg.norm(fa, axis=1), np.linalg.norm(fr, axis=1)])
    out = np.zeros(norms.shape, bool)
    state = [False, False]
    for k, nk in enumerate(norms):
        for j in range(2):
            state[j] = nk[j] >= off if state[j] else nk[j] > on
        out[k] = state
    return out


def sample_mask(run: Run) -> np.ndarray:
    """Rows of the refinement pass that enter the Σ(x) fit [choice]: a coordinate set that is engaged
    (relative: the operator probe is pushing; absolute: the tube touches the fixture) but whose estimator
    contact is not latched has no estimate (the FMU outputs Σ = 0 there and clears its sums), so the row
    is treated as missing instead of as 'Σ = 0' (the profile fit's ridge pulls basis functions without
    samples to 0, i.e. K = kappa there). Rows of free motion keep their Σ = 0 (no environment)."""
    lat = contact_latched(run)
    engaged_rel = np.linalg.norm(run.op_force, axis=1) > 0
    engaged_abs = np.linalg.norm(run.fixture_f, axis=1) > 0
    return ~((engaged_rel & ~lat[:, 1]) | (engaged_abs & ~lat[:, 0]))


def write_samples(run: Run, path: Path, mask: np.ndarray | None = None) -> Path:
    mask = np.ones(len(run.x), bool) if mask is None else mask
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["phase"] + indexed("abs.Sigma", 6) + indexed("rel.Sigma", 6))
        for x, sg in zip(run.x[mask], run.sigma[mask]):
            w.writerow([repr(float(x))] + [repr(float(v)) for v in sg])
    return path


EXTEND_WINDOW = 0.5  # s, the last full-force probing whose mean relative Σ the later phases keep


def extend_after_probe(run: Run, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The relative Σ of the later phases [choice, issue 15 item 3d: the adapted stiffness must last as long
    as the contact that caused it]: the probe stops before the W_a switch (pushing on through the switch and
    the lowering saturated the refinement's torques, 3-5 episodes, and pulled the peg 1.7 mm out), while the
    peg stays in the bore to the end. Rows after the full-force probing with the peg tip past the chamfer
    get the mean relative Σ of the last EXTEND_WINDOW of full-force probing (the bore's lateral constraint
    does not change while the peg is in it) and enter the fit; without this the later rows were Σ = 0 or
    missing, and at 2 mm K across rose back to ~kappa (mean 473 N/m after the switch, lateral force
    1.86 N at the end vs 1.87 fixed). The absolute Σ is left as recorded. Returns (Σ, mask)."""
    full = np.linalg.norm(run.op_force, axis=1) >= OP_FORCE * (1 - 1e-9)
    if not full.any():
        return run.sigma, mask
    k_end = int(np.where(full)[0][-1])
    window = full & (run.t > run.t[k_end] - EXTEND_WINDOW) & mask
    later = (np.arange(len(run.t)) > k_end) & (run.depth > run.scene.chamfer_depth)
    sigma, mask = run.sigma.copy(), mask.copy()
    sigma[later, 6:12] = run.sigma[window, 6:12].mean(axis=0)
    mask[later] = True
    return sigma, mask


def encode_profile(run: Run, work: Path, extend: bool = True) -> Path:
    mask = sample_mask(run)
    if extend:
        sigma, mask = extend_after_probe(run, mask)
        run = dataclasses.replace(run, sigma=sigma)
    samples = write_samples(run, work / "sigma_samples.csv", mask)
    out = work / "sigma_profile.json"
    skills.run(["learn", "sigma-profile", "--samples", samples, "--basis", str(PROFILE_BASIS), "--out", out])
    return out


def profile_eval(profile: Path, x) -> np.ndarray:
    """Σ(x) of a profile JSON (the normalised Gaussian RBF form of controllers::bimanual_impedance::profile)."""
    doc = json.loads(Path(profile).read_text())["sigma"]
    c, hw = np.array(doc["basis"]["centres"]), np.array(doc["basis"]["widths"])
    W = np.array(doc["weights"])  # (12, n)
    x = np.atleast_1d(np.asarray(x, float))
    e = hw[None, :] * (x[:, None] - c[None, :]) ** 2
    psi = np.exp(-(e - e.min(axis=1, keepdims=True)))
    return (psi @ W.T) / psi.sum(axis=1, keepdims=True)


def metrics(run: Run) -> dict:
    s, h = run.scene, run.h
    along, lat = run.forces()
    t = run.t
    ins = t < T_INS + T_HOLD1  # the relative phase (insertion + hold)
    hold = (t >= T_INS + 0.2) & (t < Plan().t_switch0 - SWITCH_WINDOW[0])  # steady window: after the
    #                                                 insertion motion, before the W_a switch
    inside = ins & (run.depth > s.chamfer_depth)  # peg in the straight bore
    later = t >= Plan().t_switch0  # from the W_a switch to the end (W_a switch, lowering, final hold)
    target = s.insertion_depth
    reached = np.where(run.depth >= COMPLETION * target)[0]
    tau_ratio = np.abs(run.tau) / run.tau_limit
    k_rel = run.K[:, 6:9]
    res = {
        "misalignment_mm": 1e3 * s.misalignment,
        "depth_end_insertion_mm": 1e3 * float(run.depth[ins][-1]),
        "depth_final_mm": 1e3 * float(run.depth[-1]),
        "completed": bool(run.depth[ins][-1] >= COMPLETION * target and in_bore(run)),
        "lateral_offset_max_inside_mm": 1e3 * float(run.lateral[inside].max()) if inside.any() else None,
        "K_across_hold_mean": float(k_rel[hold][:, :2].mean()),
        "K_along_hold_mean": float(k_rel[hold][:, 2].mean()),
        "insertion_time_s": float(t[reached[0]]) if len(reached) else None,
        "lateral_force_peak_N": float(lat[ins].max()),
        "lateral_force_steady_N": float(lat[hold].mean()),
        "axial_force_peak_N": float(along[ins].max()),
        "lateral_force_peak_placement_N": float(lat[~ins].max()) if (~ins).any() else None,
        "lateral_force_mean_later_N": float(lat[later].mean()) if later.any() else None,
        "lateral_force_max_later_N": float(lat[later].max()) if later.any() else None,
        "lateral_force_final_N": float(lat[-300:].mean()),
        "lateral_force_mean_whole_run_N": float(lat.mean()),
        "K_across_later_mean": float(k_rel[later][:, :2].mean()) if later.any() else None,
        "K_across_inside_mean": float(k_rel[inside][:, :2].mean()) if inside.any() else None,
        "K_across_inside_min": float(k_rel[inside][:, :2].min()) if inside.any() else None,
        "K_along_inside_mean": float(k_rel[inside][:, 2].mean()) if inside.any() else None,
        "max_tau_over_limit": float(tau_ratio.max()),
        "saturation_episodes": run.saturation_episodes,
        "badqacc": run.badqacc,
        "mujoco_warnings": run.warnings,
        "finite": bool(np.all(np.isfinite(run.tau)) and np.all(np.isfinite(run.q))),
        "fixture_force_final_N": float(np.linalg.norm(run.fixture_f[-300:].mean(axis=0))),
        "abs_pos_error_final_mm": (1e3 * (run.coords_pa[-1] - run.nominal_pa[-1])).tolist(),
        "wall_s": run.wall_s,
    }
    if (~ins).any():
        qd = run.qd[~ins]
        qdd = np.diff(qd, axis=0) / h
        res["placement_max_abs_qd"] = float(np.abs(qd).max())
        res["placement_max_abs_qdd_filtered"] = float(np.abs(ph.lowpass(qdd, TAU_F, h)).max())
    return res


REFINE_W_A = 1.0
# Refinement-pass estimator settings [choice, from sigma_study; FINDINGS[3]]: the FMU's estimator pre-filter
# (estimator_filter) at its default 10 ms (the report filter, §E.5 note; an F/T sensor's own filter) and
# alpha_s = 0.999 (a 1 s window instead of the FMU default 0.995 = 0.2 s). The filter is what matters: with raw
# wrenches Σ along is ~7.7e3 N/m at every alpha_s tried (0.995-0.9995); filtered it is 500-610.
REFINE_ALPHA_S = 0.999
REFINE_WRENCH_TAU = 0.010  # s, the FMU's estimator_filter in the refinement pass (0: raw)
ESTIMATOR_FILTER_DEFAULT = 0.010  # s, the FMU's start value of estimator_filter
SIGMA_STUDY_SETTINGS = (
    (0.995, 0.0),
    (0.999, 0.0),
    (0.9995, 0.0),
    (0.995, 0.010),
    (0.999, 0.010),
    (0.9995, 0.010),
)  # (alpha_s, estimator_filter)
SIGMA_ALONG_FACTOR_MIN = 30.0  # asserted: Σ across > this x Σ along (measured 55 / 63 at 1 / 3 mm)
K_ALONG_MIN = 600.0  # N/m, asserted: adapted K along the bore, mean in the insertion segment (733 / 797 at 1 / 3 mm)


def in_bore(run: Run) -> bool:
    """The peg tip stays inside the bore once past the chamfer: lateral offset below the 12-gon's corner
    clearance plus 0.2 mm of contact penetration. Depth alone is axial and cannot tell a peg that was
    knocked out over the tube wall (the previous 0.5 mm adapted run: 37 mm off axis at 'full depth')."""
    s = run.scene
    inside = run.depth > s.chamfer_depth
    limit = s.bore_radius / math.cos(math.pi / s.n_sides) - s.peg_radius + 2e-4
    return bool(not inside.any() or run.lateral[inside].max() < limit)


def refinement(
    scene: ph.Scene,
    init,
    work: Path,
    operator: bool | str = True,
    alpha_s: float | None = None,
    wrench_tau: float | None = None,
    extend: bool = True,
) -> tuple[Run, Path]:
    """The refinement pass (module docstring) with the estimator's forgetting factor alpha_s (default
    REFINE_ALPHA_S) and its pre-filter estimator_filter = wrench_tau (default REFINE_WRENCH_TAU; 0 = raw);
    then the encoding (extend: extend_after_probe, False = the earlier profile)."""
    alpha_s = REFINE_ALPHA_S if alpha_s is None else alpha_s
    wrench_tau = REFINE_WRENCH_TAU if wrench_tau is None else wrench_tau
    run = simulate(
        scene,
        Plan(operator=operator, w_a_insertion=REFINE_W_A),
        adapt=False,
        estimate=True,
        init=init,
        label=f"refine_{1e3 * scene.misalignment:g}mm",
        params={**PARAMS_INSERTION, "alpha_s": alpha_s, "estimator_filter": wrench_tau},
        params_phase2=PARAMS_ABSOLUTE,
    )
    run.extra["alpha_s"] = alpha_s
    return run, encode_profile(run, work, extend)


def execute(scene: ph.Scene, init, adapt: bool, profile: Path | None, plan: Plan | None = None) -> Run:
    return simulate(
        scene,
        plan or Plan(),
        adapt=adapt,
        estimate=False,
        profile=profile,
        init=init,
        label=f"{'adapted' if adapt else 'fixed'}_{1e3 * scene.misalignment:g}mm",
        params=PARAMS_INSERTION,
        params_phase2=PARAMS_ABSOLUTE,
    )


def sigma_summary(profile: Path, refine: Run) -> dict:
    """Encoded Σ across (rel x, y) and along (rel z) the insertion axis in the insertion segment (peg in
    the straight bore during the refinement pass, operator probing)."""
    s = refine.scene
    seg = (refine.depth > s.chamfer_depth + OP_DEPTH_MARGIN) & (refine.t <= T_INS)
    xs = refine.x[seg]
    sg = profile_eval(profile, xs)
    return {
        "phase_range": [float(xs.min()), float(xs.max())] if len(xs) else None,
        "sigma_across_mean": float(sg[:, 6:8].mean()),
        "sigma_across_min": float(sg[:, 6:8].min()),
        "sigma_along_mean": float(sg[:, 8].mean()),
        "sigma_along_max": float(sg[:, 8].max()),
        "recorded_across_mean": float(refine.sigma[seg][:, 6:8].mean()),
        "recorded_along_mean": float(refine.sigma[seg][:, 8].mean()),
    }


# ---------------------------------------------------------------- figures and main


SWITCH_WINDOW = (0.1, 0.1)  # s before the switch starts / after it ends: the window of item 4c


def run_case(mis_mm: float, work: Path) -> dict:
    scene = ph.Scene(misalignment=mis_mm * 1e-3)
    init = ph.initial_configuration(scene, STANDOFF)
    wd = work / f"{mis_mm:g}mm"
    wd.mkdir(parents=True, exist_ok=True)
    refine, profile = refinement(scene, init, wd)
    fixed = execute(scene, init, False, None)
    adapted = execute(scene, init, True, profile)
    return {
        "scene": scene,
        "refine": refine,
        "profile": profile,
        "fixed": fixed,
        "adapted": adapted,
        "sigma": sigma_summary(profile, refine),
    }


def summarize(cases: dict) -> dict:
    rows, per = (
        [
            [
                "misalignment mm",
                "mode",
                "lat peak N",
                "lat steady N",
                "t95 s",
                "depth mm",
                "K across",
                "K along",
                "Σ across",
                "Σ along",
                "max tau/lim",
                "K across hold",
                "sat episodes",
            ]
        ],
        {},
    )
    for mis, c in cases.items():
        mf, ma = metrics(c["fixed"]), metrics(c["adapted"])
        per[f"{mis:g}mm"] = {
            "fixed": mf,
            "adapted": ma,
            "refinement": metrics(c["refine"]),
            "sigma_profile": c["sigma"],
            "lateral_steady_reduction_factor": mf["lateral_force_steady_N"] / max(ma["lateral_force_steady_N"], 1e-9),
            "lateral_peak_reduction_factor": mf["lateral_force_peak_N"] / max(ma["lateral_force_peak_N"], 1e-9),
        }
        for mode, mm in (("fixed", mf), ("adapted", ma)):
            rows.append(
                [
                    mis,
                    mode,
                    mm["lateral_force_peak_N"],
                    mm["lateral_force_steady_N"],
                    mm["insertion_time_s"],
                    mm["depth_end_insertion_mm"],
                    mm["K_across_inside_mean"],
                    mm["K_along_inside_mean"],
                    c["sigma"]["sigma_across_mean"],
                    c["sigma"]["sigma_along_mean"],
                    mm["max_tau_over_limit"],
                    mm["K_across_hold_mean"],
                    mm["saturation_episodes"],
                ]
            )
    return {"cases": per, "table": rows}
