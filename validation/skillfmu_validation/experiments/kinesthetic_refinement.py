"""Issue 6 item 3: kinesthetic refinement, simulated (seed 004 §III, equations.md §D.1-D.3, §E.1-E.4).

Plant: the two-LWR-4 peg-in-hole scene of peg_in_hole.py (misalignment 0: the tube axis is arm 2's
flange z axis, so the hole axis in relative coordinates is p_r,x = p_r,y = 0 with q_r = 1).

Nominal skill (a deliberately wrong "demonstration"): relative coordinates only move (p_a, q_a, q_r
constant at the start configuration): p_r,z decreases by STANDOFF + DEPTH (peg tip STANDOFF = 100 mm
before the tube mouth -> 25 mm deep in the bore), minimum jerk over T_DEMO; the lateral p_r,y carries a
raised-cosine detour of OFFSET = 8 mm centred at tip distance 50 mm, zero outside tip distances
90 ... 10 mm (max slope 0.31). Written per arm (inverse of §E.1, tool offset o = HOLE_OFFSET) and
learned with `skillfmu learn bimanual --offset 0,1,0,0`.

Co-simulation (1 ms, step order of cosim.run_arms): mj_step1 -> operator forces (xfrc_applied) -> nu from
the measured wrenches -> BimanualDmp outputs (at t_k) -> BimanualImpedance inputs by name, doStep ->
torques (+ payload compensation) -> BimanualDmp doStep(t_k, h) with nu -> mj_step2 -> F/T read.
  * BimanualImpedance: FMU defaults kappa = 1000 N/m / 300 N m/rad (no adaptation during refinement),
    M_d = 10 kg / 1 kg m^2, xi = 1, K_f = 1 (static deflection F/K for a measured wrench), W_a = 1.
  * Payload compensation [choice, stated]: the FMU's rig model lacks the peg (0.3 kg) and tube (0.4 kg);
    the master adds J_com^T m g for each tool (a real controller is configured with its tool load).
    Without it the unmodelled weight is a constant tracking error that §D.3 would fold into the
    nominal path every cycle.
  * Operator (two hands, one on the peg near its tip, one on the tube at its mouth, equal and opposite
    forces: a pinch, so the absolute wrench is ~0 and the relative one is the push; both are on the tool
    side of the F/T sensors, which measure them):
      - tangential push F_t = nu_des / k1 along the nominal direction of motion of the peg relative to
        the tube (u_w = -R_a t), nu_des scripted per pass (forward, backward, forward), raised-cosine
        ramps of T_RAMP when it changes;
      - lateral correction inside the pushed segment only (demo time T_SEG0 ... T_SEG1, ramped in/out
        over SEG_RAMP): a spring K_H toward the true hole axis, f = -K_H r_lat (r_lat = peg tip minus its
        projection on the hole axis), projected orthogonal to u_w (so that it does not change nu),
        saturated at F_LAT_MAX.
  * Speed factor §D.2: nu = clip(k1 F_r . t, -NU_MAX, NU_MAX), F_r = 1/2 R_a^T (f_2 - f_1) (§E.3 dual
    relative force) from the F/T wrenches of the previous step, low-passed with 10 ms (like an F/T
    filter); t = forward unit tangent of the current nominal relative path at the DMP's phase (from the
    demonstration table: at nu = 0 the DMP's own velocity has no direction); k2 = 0 (the nominal has no
    rotation, s = omega_n/|omega_n| is undefined).
  * Passes and cycles [seed 004 §III: "the cycle counter is incremented whenever the operator changes
    the direction"]: every refinement run ("cycle" in the results) consists of three monotone passes,
    forward from the start past the pushed segment (to T_SEG1), backward to before it (T_SEG0), forward
    to the end. At each direction change (nu changes sign, hysteresis NU_SWITCH) the pass just finished
    is applied with §D.3 to the demonstration samples at the phases it visited, the table is re-encoded
    with the CLI, and a new BimanualDmp instance with the new model is started and fast-forwarded
    (nu = 1) to the current phase, then continues with the current nu. After the last pass the same.
  * §D.3 [choice]: per arm (seed 004: "regarding the nominal trajectory of each robot independently"),
    at the demonstration's sample times t_j (phase x_j = exp(-alpha_x t_j / tau)) visited by the pass:
      p_{n,l+1}(x_j) = p_{n,l}(x_j) + zeta (p(x_j) - p_dmp(x_j))
      q_{n,l+1}(x_j) = exp(zeta log(q(x_j) * conj(q_dmp(x_j)))) * q_{n,l}(x_j)
    with p(x), q(x) the executed flange poses and p_dmp, q_dmp the streamed nominal (BimanualDmp output)
    at the same phase, linearly interpolated in phase. This is §D.3 with the deviation measured against
    what was commanded; it equals p_n + zeta (p - p_n) up to the DMP's reproduction error, which then is
    not folded into the table. log canonicalises w >= 0 (quaternions compared modulo sign), sign
    continuity re-applied before encoding. ZETA = 0.8 (seed 004 §V).
  * Final pass (after N_CYCLES cycles): forward only with the refined model, estimate_stiffness = true
    (§E.4 estimator of the FMU); in the bore (depth > chamfer + 2 mm) the operator also probes the walls
    with a rotating lateral push PROBE_F at arm 1's link 7 (the wrist, above the F/T sensor: seed 004 §V
    "push at the robot at the wrist ... to get non-biased force reading"). The recorded Sigma vs phase is
    encoded with `skillfmu learn sigma-profile`.

Measured: max lateral deviation |p_r,(x,y)| of the nominal (demonstration table) from the hole axis in the
pushed segment after each cycle; the change of the table outside the pushed segment (lateral and
total); the jump of the streamed nominal and of the executed pose at each model swap, and the
executed velocity jump; nu(t); Sigma(x) recorded and encoded; |tau|/limit, MuJoCo warnings.

Quick and full form are the same: the claim is the lateral error after three cycles (8 -> 1.9 -> 0.45
-> 0.11 mm against a 0.5 mm bound), which fewer cycles would not show.

    .venv/bin/python -m skillfmu_validation.experiments.kinesthetic_refinement
"""

from __future__ import annotations

import json
import math
import sys
import tempfile
import time
from contextlib import ExitStack
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np
from fmpy import read_model_description
from fmpy.fmi2 import fmi2True

from .. import experiment, paths, skills
from .. import peg_in_hole as ph
from .. import rig as rig_mod
from ..fmu_io import OpenFmu, indexed
from ..plant import badqacc

NAME = "kinesthetic_refinement"
STANDOFF = 0.100  # m, peg tip before the tube mouth at the start
DEPTH = 0.025  # m, final depth of the peg tip in the bore
T_DEMO = 5.0  # s, duration of the demonstration (tau)
DT_DEMO = 0.01  # s, demonstration sample period (the D.3 table)
OFFSET = 0.008  # m, lateral detour of the nominal (p_r,y)
BUMP_CENTRE = 0.050  # m, tip distance before the mouth of the detour's centre
BUMP_HALF = 0.040  # m, half width (support 10 ... 90 mm)
SEG_MARGIN = 0.005  # m, the pushed segment extends this far beyond the detour's support
SEG_RAMP = 0.15  # s (demo time), operator lateral gain ramp at the segment ends, inside it
ZETA = 0.8  # §D.3 update rate (seed 004 §V)
K1 = 4.0  # 1/N, §D.2: nu = 1 at 0.25 N along the path
NU_MAX = 1.5
NU_UPDATE_MIN = 0.2  # §D.3 uses only samples where |nu| is at least this
DEBUG = False
NUDOT_FEEDFORWARD = True  # master-side workaround, see simulate()
T_SWAP_SETTLE = 0.3  # s after a model swap not used by §D.3 (the robot settles onto the new nominal)
NU_SWITCH = 0.02  # |nu| beyond which a sign change counts as a direction change
NU_FWD, NU_BWD = 1.0, -0.8
NU_END = 0.3  # operator slows down towards the end of the path
T_RAMP = 0.6  # s, operator's nu_des changes: first-order lag of T_RAMP / 4
TAU_F = 0.010  # s, F/T low-pass (equations.md §E.5 note)
K_H = 1000.0  # N/m, operator's lateral spring towards the hole axis
F_LAT_MAX = 15.0  # N
N_CYCLES = 3
PROBE_F = 8.0  # N, final pass: lateral probe at arm 1's wrist in the bore
PROBE_FREQ = 2.0  # rev/s
PROBE_RAMP = 0.1  # s
NU_PROBE = 0.5  # operator's speed in the bore during the final pass
T_SETTLE = 0.3  # s after the end of the path before a run stops
TOL_SEGMENT = 0.0005  # m, asserted: pushed segment within this of the hole axis after 3 cycles
TOL_OUTSIDE_LAT = 0.0003  # m, asserted: lateral change outside the pushed segment
SIGMA_BASIS = 30


# ---------------------------------------------------------------- geometry of the nominal


def min_jerk(u):
    u = np.clip(u, 0.0, 1.0)
    return 10 * u**3 - 15 * u**4 + 6 * u**5


def tip_distance(t):
    """Nominal distance of the peg tip before the tube mouth (negative: inside), demo time t."""
    return STANDOFF - (STANDOFF + DEPTH) * min_jerk(np.asarray(t, float) / T_DEMO)


def time_at_distance(dist: float) -> float:
    tt = np.linspace(0, T_DEMO, 200001)
    return float(tt[np.argmin(np.abs(tip_distance(tt) - dist))])


T_SEG0 = time_at_distance(BUMP_CENTRE + BUMP_HALF + SEG_MARGIN)  # pushed segment, demo time
T_SEG1 = time_at_distance(BUMP_CENTRE - BUMP_HALF - SEG_MARGIN)


def bump(dist):
    u = (np.asarray(dist, float) - BUMP_CENTRE) / BUMP_HALF
    return np.where(np.abs(u) < 1, 0.5 * OFFSET * (1 + np.cos(np.pi * u)), 0.0)


def segment_mask(t):
    t = np.asarray(t, float)
    return (t >= T_SEG0) & (t <= T_SEG1)


@dataclass
class Table:
    """The nominal trajectory as demonstration samples (flange poses per arm, world frame)."""

    t: np.ndarray
    p1: np.ndarray
    q1: np.ndarray
    p2: np.ndarray
    q2: np.ndarray

    def copy(self) -> Table:
        return Table(*(np.array(a) for a in (self.t, self.p1, self.q1, self.p2, self.q2)))

    def rel(self) -> np.ndarray:
        """p_r (§E.1, arm 2's hole frame) per sample."""
        return np.array(
            [
                ph.absolute_relative(a, b, c, ph.hole_frame(d))["p_r"]
                for a, b, c, d in zip(self.p1, self.q1, self.p2, self.q2)
            ]
        )

    def rel_tangent(self) -> np.ndarray:
        """Forward unit tangent of p_r (nu = 1 velocity direction); where the speed is ~0 (the ends)
        the nearest defined direction."""
        v = np.gradient(self.rel(), self.t, axis=0)
        n = np.linalg.norm(v, axis=1)
        ok = n > 1e-4 * n.max()
        idx = np.arange(len(n))
        good = idx[ok]
        nearest = good[np.abs(idx[:, None] - good[None, :]).argmin(axis=1)]
        return v[nearest] / n[nearest][:, None]


def nominal_table(init: ph.InitialConfiguration) -> Table:
    c = init.coords
    t = np.arange(0.0, T_DEMO + 0.5 * DT_DEMO, DT_DEMO)
    pr = np.tile(c["p_r"], (len(t), 1))
    dist = tip_distance(t)
    pr[:, 2] = c["p_r"][2] - (STANDOFF - dist)
    pr[:, 1] += bump(dist)
    Ra = ph.quat_to_mat(c["q_a"])
    p1 = c["p_a"] - 0.5 * pr @ Ra.T
    p2 = c["p_a"] + 0.5 * pr @ Ra.T
    q1 = np.tile(c["q_a"], (len(t), 1))  # q_r = 1: q1 = q_a, hole frame = q_a
    q2 = np.tile(ph.quat_mul(c["q_a"], ph.quat_conj(ph.HOLE_OFFSET)), (len(t), 1))
    return Table(t, p1, q1, p2, q2)


def _sign_continuous(q: np.ndarray) -> np.ndarray:
    q = np.array(q)
    for i in range(1, len(q)):
        if q[i] @ q[i - 1] < 0:
            q[i] = -q[i]
    return q


def encode(table: Table, out_dir: Path, tag: str) -> Path:
    """Demonstration CSVs of the table and `skillfmu learn bimanual`; returns the model path."""
    out_dir.mkdir(parents=True, exist_ok=True)
    files = []
    for side, p, q in (("L", table.p1, table.q1), ("R", table.p2, table.q2)):
        q = _sign_continuous(q)
        cols = {"x": p[:, 0], "y": p[:, 1], "z": p[:, 2], "qw": q[:, 0], "qx": q[:, 1], "qy": q[:, 2], "qz": q[:, 3]}
        files.append(skills.write_demo(out_dir / f"{tag}_{side}.csv", table.t, cols))
    model = out_dir / f"{tag}_model.json"
    skills.run(
        [
            "learn",
            "bimanual",
            "--left",
            files[0],
            "--right",
            files[1],
            "--offset",
            ",".join(f"{v:g}" for v in ph.HOLE_OFFSET),
            "--out",
            model,
        ]
    )
    return model


# ---------------------------------------------------------------- §D.3


def d3_update(
    table: Table,
    te: np.ndarray,
    exec_p1,
    exec_q1,
    exec_p2,
    exec_q2,
    dmp_p1,
    dmp_q1,
    dmp_p2,
    dmp_q2,
    zeta: float = ZETA,
    orthogonal: bool = True,
    nu=None,
    tangent=None,
    valid=None,
) -> tuple[Table, np.ndarray]:
    """Apply §D.3 (module docstring) with one pass's samples (demo-time te per sample, monotone
    direction) to the table samples inside [min te, max te] of the samples with |nu| >= NU_UPDATE_MIN
    (nu given; the turning points, where the DMP stands nearly still while the robot's transient
    settles, carry no information about where the operator wants the path). orthogonal: the position deviation's
    component along the path tangent is dropped (module docstring). Returns the new table and the
    mask of updated samples."""
    new = table.copy()
    if nu is not None:  # only where the operator moved along the path (not the turning points)
        keep = np.abs(nu) >= NU_UPDATE_MIN
        if valid is not None:
            keep &= np.asarray(valid, bool)
        if not keep.any():
            return new, np.zeros(len(table.t), bool)
        te, exec_p1, exec_q1, exec_p2, exec_q2, dmp_p1, dmp_q1, dmp_p2, dmp_q2 = (
            np.asarray(a)[keep] for a in (te, exec_p1, exec_q1, exec_p2, exec_q2, dmp_p1, dmp_q1, dmp_p2, dmp_q2)
        )
        if tangent is not None:
            tangent = np.asarray(tangent)[keep]
    order = np.argsort(te, kind="stable")
    te_s = te[order]
    lo, hi = te_s[0], te_s[-1]
    mask = (table.t >= lo) & (table.t <= hi)
    if not mask.any():
        return new, mask
    tj = table.t[mask]

    def interp(a):
        a = np.asarray(a)[order]
        return np.column_stack([np.interp(tj, te_s, a[:, i]) for i in range(a.shape[1])])

    if orthogonal:
        # world direction of the streamed nominal path (both arms move along it), from the DMP's own
        # velocity in the pass (smooth; not differences of the table, whose small wiggles would tilt
        # the tangent and leak the large along-path deviation of the turning points into the lateral
        # update, a positive feedback seen in a prototype), sign-aligned before interpolation
        tg = np.asarray(tangent, float)
        tg = tg / np.linalg.norm(tg, axis=1, keepdims=True)
        tg *= np.where(tg @ tg[len(tg) // 2] < 0, -1.0, 1.0)[:, None]
        uw = interp(tg)
        uw /= np.linalg.norm(uw, axis=1, keepdims=True)
    for arm, (ep, eq, dp, dq) in enumerate(((exec_p1, exec_q1, dmp_p1, dmp_q1), (exec_p2, exec_q2, dmp_p2, dmp_q2))):
        dpos = interp(np.asarray(ep) - np.asarray(dp))
        if orthogonal:
            dpos -= np.einsum("ij,ij->i", dpos, uw)[:, None] * uw
        # rotation deviation as the half-angle log of q * conj(q_dmp), compared modulo sign (quat_log
        # canonicalises w >= 0), interpolated as a vector (small angles)
        dlog = interp(np.array([ph.quat_log(ph.quat_mul(a, ph.quat_conj(b))) for a, b in zip(eq, dq)]))
        P = new.p1 if arm == 0 else new.p2
        Q = new.q1 if arm == 0 else new.q2
        P[mask] += zeta * dpos
        Q[mask] = np.array([ph.quat_mul(ph.quat_exp(zeta * v), q) for v, q in zip(dlog, Q[mask])])
        Q[:] = _sign_continuous(Q / np.linalg.norm(Q, axis=1, keepdims=True))
    return new, mask


# ---------------------------------------------------------------- co-simulation

IMP_MEAS = (
    indexed("arm1.q", 7)
    + indexed("arm1.qd", 7)
    + indexed("arm2.q", 7)
    + indexed("arm2.qd", 7)
    + indexed("arm1.f_ext", 3)
    + indexed("arm1.m_ext", 3)
    + indexed("arm2.f_ext", 3)
    + indexed("arm2.m_ext", 3)
    + indexed("W_a", 6)
    + ["phase"]
)
IMP_OUT = (
    indexed("arm1.tau", 7)
    + indexed("arm2.tau", 7)
    + indexed("abs.K", 6)
    + indexed("rel.K", 6)
    + indexed("abs.Sigma", 6)
    + indexed("rel.Sigma", 6)
    + indexed("abs.e", 6)
    + indexed("rel.e", 6)
)
DMP_POSE = (
    indexed("arm1.p", 3)
    + indexed("arm1.quat", 4)
    + indexed("arm2.p", 3)
    + indexed("arm2.quat", 4)
    + indexed("rel.p", 3)
    + indexed("rel.v", 3)
    + indexed("abs.quat", 4)
    + ["phase"]
)


def _connections(dmp_md, imp_md) -> tuple[list[str], list[str]]:
    """Real outputs `<base>[i]` of BimanualDmp whose `<base>_ref[i]` is a Real input of BimanualImpedance."""
    ins = {v.name for v in imp_md.modelVariables if v.causality == "input" and v.type == "Real"}
    src, dst = [], []
    for v in dmp_md.modelVariables:
        if v.causality != "output" or v.type != "Real" or "[" not in v.name:
            continue
        base, idx = v.name.split("[", 1)
        target = f"{base}_ref[{idx}"
        if target in ins:
            src.append(v.name)
            dst.append(target)
    return src, dst


def snapshot_fmus(dest: Path, names=("BimanualDmp", "BimanualImpedance"), tries: int = 20) -> Path:
    """Copy the FMUs into dest (a run must not see a concurrent `cargo xtask fmus` rewrite them: one
    did, mid-run, BadZipFile); retried while a file is not a complete zip."""
    import shutil
    import zipfile

    dest.mkdir(parents=True, exist_ok=True)
    for n in names:
        for _ in range(tries):
            shutil.copyfile(paths.fmu_file(n), dest / f"{n}.fmu")
            try:
                with zipfile.ZipFile(dest / f"{n}.fmu") as z:
                    if z.testzip() is None:
                        break
            except zipfile.BadZipFile:
                pass
            time.sleep(1.0)
        else:
            raise RuntimeError(f"{paths.fmu_file(n)} stayed unreadable for {tries} s")
    return dest


class Dmp:
    """One BimanualDmp instance with its own FMU time (so that a fresh instance can be fast-forwarded)."""

    def __init__(self, model: Path, src: list[str], label: str, fmu_dir: Path):
        self.fmu = OpenFmu(fmu_dir / "BimanualDmp.fmu", instance_name=label)
        self.fmu.initialize(0.0, None, {"model": str(Path(model).resolve())})  # frees it on failure
        by = {v.name: v for v in self.fmu.md.modelVariables}
        self.nu = self.fmu.port(["nu"])
        self.out = self.fmu.port(src)
        self.pose = self.fmu.port(DMP_POSE)
        self.t = 0.0
        self._vr_nu = by["nu"].valueReference

    def step(self, nu: float, h: float):
        self.nu.values[0] = nu
        self.nu.set(self.fmu.fmu)
        status = self.fmu.fmu.fmi2DoStep(self.fmu.fmu.component, self.t, h, fmi2True)
        if status not in (0, 1):
            raise RuntimeError(f"BimanualDmp fmi2DoStep({self.t}, {h}) returned {status} (nu = {nu})")
        self.t += h

    def fast_forward(self, t_demo: float, h: float):
        """Run with nu = 1 to demo time t_demo (whole internal steps of h)."""
        n = int(round(t_demo / h))
        if n > 0:
            self.step(1.0, n * h)

    def close(self):
        self.fmu.close()


@dataclass
class Operator:
    """Script of one run: the sequence of pass directions and where each pass turns."""

    passes: tuple  # e.g. ((+1, T_SEG1), (-1, T_SEG0), (+1, None)): direction, demo time to turn at
    lateral: bool = True  # correction spring in the pushed segment
    probe: bool = False  # final pass: wall probe at the wrist in the bore
    at_wrist: bool = False  # tangential push at both wrists (link 7, above the F/T sensors) and nu from the
    #                          operator's hand force (a handle sensor) instead of the tool F/T sensors


@dataclass
class RunLog:
    label: str
    t: np.ndarray
    te: np.ndarray  # demo time of the DMP phase
    nu: np.ndarray
    nu_des: np.ndarray
    pass_id: np.ndarray
    exec_p1: np.ndarray
    exec_q1: np.ndarray
    exec_p2: np.ndarray
    exec_q2: np.ndarray
    dmp_p1: np.ndarray
    dmp_q1: np.ndarray
    dmp_p2: np.ndarray
    dmp_q2: np.ndarray
    rel_exec: np.ndarray
    rel_dmp: np.ndarray
    tip_lateral: np.ndarray
    depth: np.ndarray
    f_op: np.ndarray
    sigma: np.ndarray
    K: np.ndarray
    tau: np.ndarray
    tau_limit: np.ndarray
    qd: np.ndarray
    swaps: list = field(default_factory=list)
    tables: list = field(default_factory=list)
    masks: list = field(default_factory=list)
    warnings: int = 0
    badqacc: int = 0
    saturation_episodes: int = 0
    wall_s: float = 0.0


def _payload_torque(m, d, bodies, dof) -> np.ndarray:
    """J_com^T (m g_up) of the tool bodies: the joint torque that holds their weight."""
    tau = np.zeros(m.nv)
    jp = np.zeros((3, m.nv))
    g = -m.opt.gravity
    for b in bodies:
        mujoco.mj_jacBodyCom(m, d, jp, None, b)
        tau += jp.T @ (m.body_mass[b] * g)
    return tau[dof]


def _apply_point_force(d, body: int, point, f):
    d.xfrc_applied[body, :3] += f
    d.xfrc_applied[body, 3:] += np.cross(np.asarray(point) - d.xipos[body], f)


def simulate(
    scene: ph.Scene,
    init: ph.InitialConfiguration,
    table: Table,
    op: Operator,
    work: Path,
    label: str,
    estimate: bool = False,
    progress: bool = True,
    t_max: float = 40.0,
    orthogonal: bool = True,
) -> RunLog:
    """One run (module docstring). Returns the logs; for refinement runs also the tables after each
    pass (log.tables[i] = table after pass i) and the updated masks."""
    m, d = ph.load_model(scene, init.q1, init.q2)
    r = rig_mod.load(ph.RIG)
    dof = np.concatenate([rig_mod.dof_index(m, a) for a in r.arms])
    act = np.concatenate([rig_mod.actuator_index(m, a) for a in r.arms])
    tau_limit = np.concatenate([a.robot.array("torque_limit") for a in r.arms])
    peg, tube, link7 = m.body("arm1.peg").id, m.body("arm2.tube").id, m.body("arm1.link7").id
    link7_2, fl2 = m.body("arm2.link7").id, m.site("arm2.flange").id
    tip_s, mouth_s, fl1 = m.site("arm1.peg_tip").id, m.site("arm2.tube_mouth").id, m.site("arm1.flange").id
    h = m.opt.timestep
    alpha_x = None
    tan_table = table.rel_tangent()
    fmu_dir = work / "fmu"
    if not (fmu_dir / "BimanualDmp.fmu").is_file():
        snapshot_fmus(fmu_dir)
    # Every instance is ended by the stack (abort on an exception); a DMP replaced at a direction
    # change is closed there and then, which makes the stack's close of it a no-op.
    with ExitStack() as fmus:
        imp = fmus.enter_context(OpenFmu(fmu_dir / "BimanualImpedance.fmu", instance_name=f"{label}_imp"))
        params = {"rig": ph.RIG}
        for i, v in enumerate(ph.HOLE_OFFSET, 1):
            params[f"tool_offset[{i}]"] = float(v)
        imp.initialize(0.0, None, params)
        f = imp.fmu
        by = {v.name: v for v in imp.md.modelVariables}
        f.setBoolean(
            [by["adapt_stiffness"].valueReference, by["estimate_stiffness"].valueReference], [False, bool(estimate)]
        )
        model = encode(table, work, f"{label}_p0")
        alpha_x = json.loads(model.read_text())["model"]["config"]["params"]["alpha_x"]
        src, dst = _connections(read_model_description(str(fmu_dir / "BimanualDmp.fmu")), imp.md)
        dmp = Dmp(model, src, f"{label}_dmp0", fmu_dir)
        fmus.enter_context(dmp.fmu)
        ref, meas, outs = imp.port(dst), imp.port(IMP_MEAS), imp.port(IMP_OUT)
        # nu-dot feed-forward (problem found: BimanualDmp's a / omegadot outputs omit the (nu-dot / nu) v
        # term of equations.md §D.1 when the INPUT nu changes; measured 8 vs 255 mm/s^2 during a
        # 0.3 s reversal ramp): the master adds nu-dot * (v / nu) to each streamed acceleration
        pairs = []
        for vel, acc in (
            ("abs.v", "abs.a"),
            ("abs.omega", "abs.omegadot"),
            ("rel.v", "rel.a"),
            ("rel.omega", "rel.omegadot"),
        ):
            for i in range(1, 4):
                pairs.append((src.index(f"{vel}[{i}]"), src.index(f"{acc}[{i}]")))
        iv, ia = np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs])
        v_per_nu = np.zeros(len(iv))
        nu_prev = 0.0
        u = meas.values
        u[28 + 12 : 28 + 18] = 1.0  # W_a
        steps = int(round(t_max / h))
        L = {
            k: np.zeros((steps, n))
            for k, n in (
                ("p1", 3),
                ("q1", 4),
                ("p2", 3),
                ("q2", 4),
                ("dp1", 3),
                ("dq1", 4),
                ("dp2", 3),
                ("dq2", 4),
                ("rel", 3),
                ("reld", 3),
                ("fop", 6),
                ("tw", 3),
                ("sigma", 12),
                ("K", 12),
                ("tau", 14),
                ("qd", 14),
            )
        }
        S = {k: np.zeros(steps) for k in ("t", "te", "nu", "nud", "pass", "lat", "depth")}
        w1 = w2 = np.zeros(6)
        Fr_f = np.zeros(3)
        kf = h / (TAU_F + h)
        nu = 0.0
        nu_des_f = 0.0
        pass_i = 0
        pass_start = 0
        t_end_reached = None
        probe_on = None
        swaps, tables, masks = [], [table.copy()], []
        wall0 = time.perf_counter()
        n = 0

        def finish_pass(k_end: int, tab: Table):
            sl = slice(pass_start, k_end)
            new, mask = d3_update(
                tab,
                S["te"][sl],
                L["p1"][sl],
                L["q1"][sl],
                L["p2"][sl],
                L["q2"][sl],
                L["dp1"][sl],
                L["dq1"][sl],
                L["dp2"][sl],
                L["dq2"][sl],
                orthogonal=orthogonal,
                nu=S["nu"][sl],
                tangent=L["tw"][sl],
                valid=S["t"][sl] >= S["t"][pass_start] + (T_SWAP_SETTLE if pass_start > 0 else 0.0),
            )
            tables.append(new)
            masks.append(mask)
            return new

        for k in range(steps):
            t = k * h
            mujoco.mj_step1(m, d)
            dp = dmp.pose.get(dmp.fmu.fmu).copy()
            x = dp[-1]
            te = -T_DEMO / alpha_x * math.log(max(x, 1e-300))
            # forward tangent of the nominal relative path at this phase (demo table), in world: the
            # direction the peg moves relative to the tube
            tr = np.array([np.interp(te, table.t, tan_table[:, i]) for i in range(3)])
            tr /= np.linalg.norm(tr)
            poses = ph.tool_poses(m, d)
            co = ph.scene_absolute_relative(poses)
            Ra = ph.quat_to_mat(co["q_a"])
            u_w = -Ra @ tr
            # ---- operator
            d.xfrc_applied[:] = 0.0
            target, turn = op.passes[pass_i]
            if target > 0 and turn is None:  # last forward pass: slow down towards the end
                nu_des = NU_FWD + (NU_END - NU_FWD) * min(max((te - (T_DEMO - 1.0)) / 0.5, 0.0), 1.0)
                if te >= T_DEMO:
                    t_end_reached = t if t_end_reached is None else t_end_reached
                    nu_des = 0.0
            else:
                nu_des = NU_FWD if target > 0 else NU_BWD
                if (target > 0 and turn is not None and te >= turn) or (target < 0 and te <= turn):
                    nu_des = op.passes[pass_i + 1][0] * (NU_FWD if op.passes[pass_i + 1][0] > 0 else -NU_BWD)
            tip, mouth = d.site_xpos[tip_s].copy(), d.site_xpos[mouth_s].copy()
            into = -d.site_xmat[mouth_s].reshape(3, 3)[:, 2]
            rvec = tip - mouth
            depth = float(rvec @ into)
            if op.probe and depth > scene.chamfer_depth + 0.002 and t_end_reached is None:
                nu_des = min(nu_des, NU_PROBE)
            # raised-cosine-like smoothing of the operator's intent: second-order critically damped
            nu_des_f += (h / (T_RAMP / 4)) * (nu_des - nu_des_f)
            f_peg = (nu_des_f / K1) * u_w
            if op.lateral:
                w = np.clip(min(te - T_SEG0, T_SEG1 - te) / SEG_RAMP, 0.0, 1.0)
                w = 0.5 * (1 - math.cos(math.pi * w))
                r_lat = rvec - depth * into
                fl = -K_H * w * r_lat
                fl -= (fl @ u_w) * u_w
                nf = np.linalg.norm(fl)
                if nf > F_LAT_MAX:
                    fl *= F_LAT_MAX / nf
                f_peg = f_peg + fl
            if op.at_wrist:
                _apply_point_force(d, link7, d.site_xpos[fl1], f_peg)
                _apply_point_force(d, link7_2, d.site_xpos[fl2], -f_peg)
            else:
                _apply_point_force(d, peg, tip, f_peg)
                _apply_point_force(d, tube, mouth, -f_peg)
            fw = np.zeros(3)
            if op.probe and t_end_reached is None:
                if probe_on is None and depth > scene.chamfer_depth + 0.002:
                    probe_on = t
                if probe_on is not None:
                    ramp = min(1.0, (t - probe_on) / PROBE_RAMP)
                    e1 = np.cross(into, [1.0, 0, 0])
                    e1 /= np.linalg.norm(e1)
                    e2 = np.cross(into, e1)
                    ang = 2 * math.pi * PROBE_FREQ * (t - probe_on)
                    fw = PROBE_F * ramp * (math.cos(ang) * e1 + math.sin(ang) * e2)
                    _apply_point_force(d, link7, d.site_xpos[fl1], fw)
            # ---- nu (§D.2) from the measured wrenches of the last step
            Fr = 0.5 * Ra.T @ (w2[:3] - w1[:3])
            Fr_f += kf * (Fr - Fr_f)
            if op.at_wrist:  # hand force: f on arm 1, -f on arm 2 -> relative force -R_a^T f (E.3)
                nu_new = float(np.clip(K1 * (-Ra.T @ f_peg) @ tr, -NU_MAX, NU_MAX))
            else:
                nu_new = float(np.clip(K1 * Fr_f @ tr, -NU_MAX, NU_MAX))
            # ---- direction change: finish the pass, re-encode, new DMP at the current phase
            if pass_i + 1 < len(op.passes) and np.sign(nu_new) == op.passes[pass_i + 1][0] and abs(nu_new) > NU_SWITCH:
                table = finish_pass(k, table)
                model = encode(table, work, f"{label}_p{pass_i + 1}")
                tan_table = table.rel_tangent()
                old_pose = dp
                new = Dmp(model, src, f"{label}_dmp{pass_i + 1}", fmu_dir)
                fmus.enter_context(new.fmu)
                new.fast_forward(te, h)
                dmp.close()
                dmp = new
                dp = dmp.pose.get(dmp.fmu.fmu).copy()
                swaps.append(
                    {
                        "t": t,
                        "te_old": te,
                        "te_new": -T_DEMO / alpha_x * math.log(dp[-1]),
                        "nu": nu_new,
                        "nominal_jump_m": float(np.linalg.norm(dp[14:17] - old_pose[14:17])),
                        "nominal_jump_arm1_m": float(np.linalg.norm(dp[0:3] - old_pose[0:3])),
                        "k": k,
                    }
                )
                pass_i += 1
                pass_start = k
            nu = nu_new
            # ---- impedance
            ref.values[:] = dmp.out.get(dmp.fmu.fmu)
            if NUDOT_FEEDFORWARD:
                if abs(nu) > 0.05:
                    v_per_nu = ref.values[iv] / nu
                ref.values[ia] += (nu - nu_prev) / h * v_per_nu
            nu_prev = nu
            ref.set(f)
            u[0:7], u[7:14] = d.qpos[dof[:7]], d.qvel[dof[:7]]
            u[14:21], u[21:28] = d.qpos[dof[7:]], d.qvel[dof[7:]]
            u[28:34], u[34:40] = w1, w2
            u[46] = x
            meas.set(f)
            status = f.fmi2DoStep(f.component, t, h, fmi2True)
            if status not in (0, 1):
                raise RuntimeError(f"{label}: BimanualImpedance fmi2DoStep returned {status} at t = {t}")
            y = outs.get(f)
            d.ctrl[act] = y[:14] + _payload_torque(m, d, (peg, tube), dof)
            # ---- logs (t_k)
            S["t"][k], S["te"][k], S["nu"][k], S["nud"][k], S["pass"][k] = t, te, nu, nu_des_f, pass_i
            S["depth"][k] = depth
            S["lat"][k] = np.linalg.norm(rvec - depth * into)
            (L["p1"][k], L["q1"][k]), (L["p2"][k], L["q2"][k]) = poses
            L["dp1"][k], L["dq1"][k], L["dp2"][k], L["dq2"][k] = dp[0:3], dp[3:7], dp[7:10], dp[10:14]
            L["rel"][k], L["reld"][k] = co["p_r"], dp[14:17]
            L["tw"][k] = ph.quat_to_mat(dp[20:24]) @ dp[17:20] + 1e-12 * u_w  # nominal rel velocity, world
            L["fop"][k, :3], L["fop"][k, 3:] = f_peg, fw
            L["sigma"][k], L["K"][k], L["tau"][k] = y[26:38], y[14:26], y[:14]
            L["qd"][k] = d.qvel[dof]
            dmp.step(nu, h)
            mujoco.mj_step2(m, d)
            w1, w2 = ph.ft_wrenches(m, d)
            n = k + 1
            if not np.all(np.isfinite(d.qacc)):
                raise RuntimeError(f"{label}: MuJoCo state not finite at t = {t}")
            if DEBUG and n % 100 == 0:
                print(
                    f"t {t:.2f} te {te:.3f} nu {nu:+.3f} nud {nu_des_f:+.2f} depth {depth * 1e3:6.2f} lat {S['lat'][k] * 1e3:5.2f} "
                    f"Fr {np.round(Fr_f, 3)} tr {np.round(tr, 3)} fw {np.round(fw, 2)}"
                )
            if progress and n % 2000 == 0:
                print(
                    f"    {label}: t = {t + h:5.1f} s  demo time {te:5.2f} s  nu {nu:+.2f}  pass {pass_i}  "
                    f"|p_r,lat| {np.linalg.norm(co['p_r'][:2]) * 1e3:5.2f} mm",
                    flush=True,
                )
            if t_end_reached is not None and t - t_end_reached >= T_SETTLE:
                break
        else:
            raise RuntimeError(
                f"{label}: the operator did not reach the end of the path in {t_max} s "
                f"(demo time {te:.2f} s, pass {pass_i})"
            )
        if pass_i + 1 != len(op.passes):
            raise RuntimeError(f"{label}: {pass_i + 1} passes instead of {len(op.passes)}")
        table = finish_pass(n, table)
        wall = time.perf_counter() - wall0
        sat = f.getInteger([by["saturation_episodes"].valueReference])[0]
    cut = {k: v[:n] for k, v in L.items()}
    s = {k: v[:n] for k, v in S.items()}
    return RunLog(
        label,
        s["t"],
        s["te"],
        s["nu"],
        s["nud"],
        s["pass"].astype(int),
        cut["p1"],
        cut["q1"],
        cut["p2"],
        cut["q2"],
        cut["dp1"],
        cut["dq1"],
        cut["dp2"],
        cut["dq2"],
        cut["rel"],
        cut["reld"],
        s["lat"],
        s["depth"],
        cut["fop"],
        cut["sigma"],
        cut["K"],
        cut["tau"],
        tau_limit,
        cut["qd"],
        swaps,
        tables,
        masks,
        sum(int(w.number) for w in d.warning),
        badqacc(d),
        int(sat),
        wall,
    )


REFINE = Operator(passes=((+1, T_SEG1), (-1, T_SEG0), (+1, None)))
FINAL = Operator(passes=((+1, None),), lateral=False, probe=True, at_wrist=True)


# ---------------------------------------------------------------- Σ(x) encoding


def write_sigma_samples(log: RunLog, path: Path, alpha_x: float) -> Path:
    """CSV `phase,abs.Sigma[1..6],rel.Sigma[1..6]` of the final pass (one row per 10 ms, phases strictly
    decreasing: the pass is forward-only)."""
    x = np.exp(-alpha_x * log.te / T_DEMO)
    keep = np.arange(0, len(x), 10)
    keep = keep[np.concatenate([[True], np.diff(x[keep]) < 0])]
    header = ",".join(["phase"] + indexed("abs.Sigma", 6) + indexed("rel.Sigma", 6))
    np.savetxt(
        path, np.column_stack([x[keep], log.sigma[keep]]), delimiter=",", header=header, comments="", fmt="%.17g"
    )
    return path


def eval_sigma_profile(profile: dict, x: np.ndarray) -> np.ndarray | None:
    """Σ(x) (len(x) x 12) from a `skillfmu learn sigma-profile` file: normalised Gaussian RBFs
    (equations.md A.3 form without the factor x, as §D.1), clipped >= 0. None if the format is not
    understood (the report then says so)."""
    try:
        p = profile.get("sigma", profile)
        basis = p["basis"]
        c, w = np.asarray(basis["centres"], float), np.asarray(basis["widths"], float)
        W = np.asarray(p["weights"], float)
    except (KeyError, TypeError):
        return None
    psi = np.exp(-w[None, :] * (np.asarray(x, float)[:, None] - c[None, :]) ** 2)
    psi /= psi.sum(axis=1, keepdims=True)
    if W.shape[0] != len(c):
        W = W.T
    return np.maximum(psi @ W, 0.0)


# ---------------------------------------------------------------- experiment


def lateral_metrics(table: Table, table0: Table) -> dict:
    pr, pr0 = table.rel(), table0.rel()
    seg = segment_mask(table.t)
    lat = np.linalg.norm(pr[:, :2], axis=1)
    d_lat = np.linalg.norm(pr[:, :2] - pr0[:, :2], axis=1)
    d_all = np.linalg.norm(pr - pr0, axis=1)
    return {
        "segment_max_lateral_mm": float(lat[seg].max() * 1e3),
        "outside_max_lateral_change_mm": float(d_lat[~seg].max() * 1e3),
        "outside_max_total_change_mm": float(d_all[~seg].max() * 1e3),
        "outside_max_lateral_mm": float(lat[~seg].max() * 1e3),
    }


def reversal_metrics(log: RunLog) -> list[dict]:
    """At each model swap: jump of the streamed nominal (relative p) and of the executed relative p and
    joint velocities between the steps before and after the swap."""
    out = []
    h = log.t[1] - log.t[0]
    for s in log.swaps:
        k = s["k"]
        if k < 1 or k + 1 >= len(log.t):
            continue
        d_exec = np.linalg.norm(log.rel_exec[k + 1] - 2 * log.rel_exec[k] + log.rel_exec[k - 1])  # 2nd difference
        v_before = (log.rel_exec[k] - log.rel_exec[k - 1]) / h
        v_after = (log.rel_exec[k + 1] - log.rel_exec[k]) / h
        out.append(
            {
                "t_s": float(s["t"]),
                "demo_time_s": float(s["te_old"]),
                "nu": float(s["nu"]),
                "nominal_rel_jump_mm": s["nominal_jump_m"] * 1e3,
                "nominal_arm1_jump_mm": s["nominal_jump_arm1_m"] * 1e3,
                "executed_rel_second_difference_um": float(d_exec * 1e6),
                "executed_rel_velocity_jump_mm_s": float(np.linalg.norm(v_after - v_before) * 1e3),
                "joint_velocity_jump_rad_s": float(np.abs(log.qd[k + 1] - log.qd[k]).max()),
            }
        )
    return out


def evaluate(out_dir: Path | None = None, progress: bool = True) -> dict:
    wall0 = time.perf_counter()
    out_dir = out_dir or paths.REPORT_DIR / NAME
    out_dir.mkdir(parents=True, exist_ok=True)
    scene = ph.Scene(misalignment=0.0)
    init = ph.initial_configuration(scene, STANDOFF)
    table0 = nominal_table(init)
    tables = [table0]
    logs = []
    cycles = []
    with tempfile.TemporaryDirectory(prefix="kinref_") as tmp:
        work = Path(tmp)
        for c in range(N_CYCLES):
            print(f"  cycle {c + 1}/{N_CYCLES}", flush=True)
            log = simulate(scene, init, tables[-1], REFINE, work, f"cycle{c + 1}", progress=progress)
            logs.append(log)
            tables.append(log.tables[-1])
            per_pass = [lateral_metrics(tb, table0)["segment_max_lateral_mm"] for tb in log.tables[1:]]
            met = lateral_metrics(tables[-1], table0)
            met.update(
                {
                    "cycle": c + 1,
                    "passes": len(log.tables) - 1,
                    "segment_max_lateral_after_each_pass_mm": per_pass,
                    "sim_s": float(log.t[-1]),
                    "wall_s": log.wall_s,
                    "reversals": reversal_metrics(log),
                    "max_tau_over_limit": float(np.abs(log.tau / log.tau_limit).max()),
                    "mujoco_warnings": log.warnings,
                    "badqacc": log.badqacc,
                    "saturation_episodes": log.saturation_episodes,
                    "nu_min": float(log.nu.min()),
                    "nu_max": float(log.nu.max()),
                    "max_operator_lateral_force_N": float(
                        np.linalg.norm(log.f_op[:, :3] - 0 * log.f_op[:, :3], axis=1).max()
                    ),
                }
            )
            cycles.append(met)
            print(
                f"    -> pushed segment max |p_r,lat| {met['segment_max_lateral_mm']:.3f} mm, outside change "
                f"{met['outside_max_lateral_change_mm']:.3f} mm lateral / {met['outside_max_total_change_mm']:.3f} mm total",
                flush=True,
            )
        print("  final pass (Σ estimation)", flush=True)
        final = simulate(scene, init, tables[-1], FINAL, work, "final", estimate=True, progress=progress)
        model = encode(tables[-1], out_dir, "refined")
        alpha_x = json.loads(model.read_text())["model"]["config"]["params"]["alpha_x"]
        samples = write_sigma_samples(final, out_dir / "sigma_samples.csv", alpha_x)
        prof_path = out_dir / "sigma_profile.json"
        skills.run(["learn", "sigma-profile", "--samples", samples, "--basis", SIGMA_BASIS, "--out", prof_path])
        profile = json.loads(prof_path.read_text())
    seg0 = lateral_metrics(table0, table0)
    x_in = final.depth > scene.chamfer_depth + 0.004  # well inside the bore, probe running
    xs = np.exp(-alpha_x * final.te / T_DEMO)
    enc = eval_sigma_profile(profile, xs)
    sig = {
        "recorded_rel_Sigma_in_bore_mean_N_per_m": final.sigma[x_in, 6:9].mean(axis=0).tolist() if x_in.any() else None,
        "recorded_rel_Sigma_in_bore_p95_N_per_m": np.percentile(final.sigma[x_in, 6:9], 95, axis=0).tolist()
        if x_in.any()
        else None,
        "recorded_rel_Sigma_in_bore_fraction_nonzero": (final.sigma[x_in, 6:9] > 0).mean(axis=0).tolist()
        if x_in.any()
        else None,
        "recorded_rel_Sigma_in_bore_median_N_per_m": np.median(final.sigma[x_in, 6:9], axis=0).tolist()
        if x_in.any()
        else None,
        "recorded_rel_Sigma_free_median_N_per_m": np.median(final.sigma[final.depth < -0.01, 6:9], axis=0).tolist(),
    }
    if enc is not None:
        sig["encoded_rel_Sigma_in_bore_mean_N_per_m"] = enc[x_in, 6:9].mean(axis=0).tolist() if x_in.any() else None
        sig["encoding_rms_error_N_per_m"] = float(np.sqrt(np.mean((enc - final.sigma) ** 2)))
    else:
        sig["encoded"] = "profile format not evaluated here (see sigma_profile.json)"
    res = {
        "experiment": NAME,
        "initial_segment_max_lateral_mm": seg0["segment_max_lateral_mm"],
        "cycles": cycles,
        "final_segment_max_lateral_mm": cycles[-1]["segment_max_lateral_mm"],
        "final_outside_max_lateral_change_mm": cycles[-1]["outside_max_lateral_change_mm"],
        "final_outside_max_total_change_mm": cycles[-1]["outside_max_total_change_mm"],
        "final_pass": {
            "sim_s": float(final.t[-1]),
            "max_depth_mm": float(final.depth.max() * 1e3),
            "max_tip_lateral_in_bore_mm": float(final.tip_lateral[x_in].max() * 1e3) if x_in.any() else None,
            "max_tau_over_limit": float(np.abs(final.tau / final.tau_limit).max()),
            "mujoco_warnings": final.warnings,
            "badqacc": final.badqacc,
            **sig,
        },
        "tolerances": {"segment_mm": TOL_SEGMENT * 1e3, "outside_lateral_mm": TOL_OUTSIDE_LAT * 1e3},
        "parameters": {
            "zeta": ZETA,
            "k1_per_N": K1,
            "k2": 0.0,
            "nu_max": NU_MAX,
            "operator_K_H_N_per_m": K_H,
            **impedance_defaults(),
            "W_a": 1.0,
            "offset_mm": OFFSET * 1e3,
            "pushed_segment_demo_time_s": [T_SEG0, T_SEG1],
            "demo_T_s": T_DEMO,
            "orthogonal_update": True,
            "probe_N": PROBE_F,
        },
        "max_tau_over_limit": float(max(c["max_tau_over_limit"] for c in cycles)),
        "badqacc_warnings": int(sum(c["badqacc"] for c in cycles) + final.badqacc),
    }
    res["table"] = [
        ["after", "pushed segment max |p_r,lat| [mm]", "outside: lateral change [mm]", "outside: total change [mm]"],
        ["demonstration", seg0["segment_max_lateral_mm"], 0.0, 0.0],
    ] + [
        [
            f"cycle {c['cycle']}",
            c["segment_max_lateral_mm"],
            c["outside_max_lateral_change_mm"],
            c["outside_max_total_change_mm"],
        ]
        for c in cycles
    ]
    res["figures"] = _figures(out_dir, tables, logs, final, enc, xs, scene)
    res["runtime_s"] = time.perf_counter() - wall0
    failures = []
    if not res["final_segment_max_lateral_mm"] < TOL_SEGMENT * 1e3:
        failures.append(f"pushed segment {res['final_segment_max_lateral_mm']:.3f} mm >= {TOL_SEGMENT * 1e3} mm")
    if not res["final_outside_max_lateral_change_mm"] < TOL_OUTSIDE_LAT * 1e3:
        failures.append(
            f"outside lateral change {res['final_outside_max_lateral_change_mm']:.3f} mm >= {TOL_OUTSIDE_LAT * 1e3} mm"
        )
    if res["badqacc_warnings"] or any(c["mujoco_warnings"] for c in cycles) or final.warnings:
        failures.append("MuJoCo warnings")
    res["failures"] = failures
    return res


def _figures(out_dir: Path, tables, logs, final, enc, xs, scene) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = []
    # nominal path per cycle vs hole axis (relative coordinates: p_r,y against the tip distance)
    fig, ax = plt.subplots(figsize=(9, 4.5))
    span0 = tables[0].rel()[0, 2]
    for i, tb in enumerate(tables):
        pr = tb.rel()
        dist = STANDOFF - (span0 - pr[:, 2])
        ax.plot(dist * 1e3, pr[:, 1] * 1e3, lw=1.2, label="demonstration" if i == 0 else f"after cycle {i}")
    ax.axhline(0, color="k", lw=1.5, ls="--", label="hole axis")
    ax.axvspan(tip_distance(T_SEG1) * 1e3, tip_distance(T_SEG0) * 1e3, color="C1", alpha=0.08, label="pushed segment")
    ax.axvline(0, color="grey", lw=0.8)
    ax.text(1, ax.get_ylim()[1] * 0.9, "tube mouth", fontsize=8)
    ax.invert_xaxis()
    ax.set_xlabel("peg tip distance before the tube mouth along the nominal [mm]")
    ax.set_ylabel("nominal lateral p_r,y [mm]")
    ax.set_title(f"Kinesthetic refinement: nominal relative path per cycle (§D.3, zeta = {ZETA:.1f})")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out_dir / "nominal_per_cycle.png", dpi=110)
    plt.close(fig)
    names.append("nominal_per_cycle.png")
    # nu(t)
    fig, axes = plt.subplots(len(logs) + 1, 1, figsize=(9, 2.0 * (len(logs) + 1)), sharex=False)
    for ax, log in zip(axes, logs + [final]):
        ax.plot(log.t, log.nu, "C0", lw=1, label="nu (§D.2, measured)")
        ax.plot(log.t, log.nu_des, "k--", lw=0.8, label="operator intent")
        ax2 = ax.twinx()
        ax2.plot(log.t, log.te, "C2", lw=0.8)
        ax2.set_ylabel("demo time [s]", color="C2", fontsize=8)
        for s in log.swaps:
            ax.axvline(s["t"], color="r", lw=0.8)
        ax.set_ylabel(log.label, fontsize=8)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="lower left")
    axes[-1].set_xlabel("t [s] (red: direction change, model re-encoded and swapped)")
    fig.tight_layout()
    fig.savefig(out_dir / "nu.png", dpi=100)
    plt.close(fig)
    names.append("nu.png")
    # Σ(x)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for i, lab in enumerate(("rel x (lateral)", "rel y (lateral)", "rel z (insertion)")):
        a1.plot(xs, final.sigma[:, 6 + i], f"C{i}", lw=0.8, label=f"recorded {lab}")
        if enc is not None:
            a1.plot(xs, enc[:, 6 + i], f"C{i}--", lw=1.5, label=f"encoded {lab}")
    a1.set_ylabel("Sigma_r [N/m]")
    a1.invert_xaxis()
    a1.legend(fontsize=7)
    a1.grid(alpha=0.3)
    a1.set_title("Final pass: effective stiffness (§E.4) vs phase x, and its RBF encoding")
    a2.plot(xs, final.depth * 1e3, "k", lw=1)
    a2.set_ylabel("insertion depth [mm]")
    a2.set_xlabel("phase x")
    a2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out_dir / "sigma.png", dpi=110)
    plt.close(fig)
    names.append("sigma.png")
    return names


def impedance_defaults() -> dict:
    """κ, K_min and the apparent mass the run used: BimanualImpedance's start values (this experiment keeps
    the FMU's defaults), read from its modelDescription so that results.json cannot drift from the FMU."""
    md = read_model_description(str(paths.fmu_file("BimanualImpedance")))
    start = {v.name: float(v.start) for v in md.modelVariables if v.name.split("[")[0] in ("kappa", "K_min", "mass")}
    return {
        "kappa": [start["kappa[1]"], start["kappa[2]"]],
        "K_min": [start["K_min[1]"], start["K_min[2]"]],
        "apparent_mass": [start["mass[1]"], start["mass[2]"]],
    }


def run(out_dir: Path, quick: bool) -> experiment.Result:
    res = evaluate(out_dir)
    print(
        json.dumps(
            {
                k: res[k]
                for k in (
                    "initial_segment_max_lateral_mm",
                    "final_segment_max_lateral_mm",
                    "final_outside_max_lateral_change_mm",
                    "final_outside_max_total_change_mm",
                    "runtime_s",
                )
            },
            indent=1,
        )
    )
    if res["failures"]:
        print("FAILED: " + "; ".join(res["failures"]))
    return experiment.finish(NAME, out_dir, res, {"bounds_hold": not res["failures"]}, quick)


if __name__ == "__main__":
    sys.exit(experiment.main(sys.modules[__name__]))
