"""Kinesthetic refinement co-simulation: BimanualDmp driven by nu from the measured wrenches,
BimanualImpedance on the two-LWR-4 rig, the operator model (simulate)."""

from __future__ import annotations

import json
import math
import time
from contextlib import ExitStack
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np
from fmpy import read_model_description
from fmpy.fmi2 import fmi2True

from ... import geometry as geo
from ... import paths
from ... import peg_in_hole as ph
from ... import rig as rig_mod
from ...fmu_io import OpenFmu, indexed
from ...plant import badqacc
from .nominal import (
    DEBUG,
    F_LAT_MAX,
    K1,
    K_H,
    NU_BWD,
    NU_END,
    NU_FILTER,
    NU_FWD,
    NU_MAX,
    NU_PROBE,
    NU_SWITCH,
    PROBE_F,
    PROBE_FREQ,
    PROBE_RAMP,
    SEG_RAMP,
    T_DEMO,
    T_RAMP,
    T_SEG0,
    T_SEG1,
    T_SETTLE,
    T_SWAP_SETTLE,
    TAU_F,
    Table,
    encode,
)
from .refinement import d3_update

IMP_MEAS = ph.IMPEDANCE_MEASURED + indexed("W_a", 6) + ["phase"]
IMP_OUT = ph.IMPEDANCE_OUTPUTS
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

    def __init__(self, model: Path, src: list[str], label: str, fmu_dir: Path, nu0: float = 1.0):
        self.fmu = OpenFmu(fmu_dir / "BimanualDmp.fmu", instance_name=label)
        # nu0: the speed input at initialization, where the FMU's speed filter starts (§D.1)
        params = {"model": str(Path(model).resolve()), "nu": nu0, "nu_filter": NU_FILTER}
        self.fmu.initialize(0.0, None, params)  # frees it on failure
        by = {v.name: v for v in self.fmu.md.modelVariables}
        self.nu = self.fmu.port(["nu"])
        self.out = self.fmu.port(src)
        self.pose = self.fmu.port(DMP_POSE)
        self.t = 0.0
        self._vr_nu = by["nu"].valueReference
        self._vr_filter = by["nu_filter"].valueReference
        self._nu_filter = NU_FILTER
        self._filter_off = False

    def step(self, nu: float, h: float):
        self.nu.values[0] = nu
        self.nu.set(self.fmu.fmu)
        status = self.fmu.fmu.fmi2DoStep(self.fmu.fmu.component, self.t, h, fmi2True)
        if status not in (0, 1):
            raise RuntimeError(f"BimanualDmp fmi2DoStep({self.t}, {h}) returned {status} (nu = {nu})")
        self.t += h
        if self._filter_off:
            self.fmu.fmu.setReal([self._vr_filter], [self._nu_filter])
            self._filter_off = False

    def fast_forward(self, t_demo: float, h: float):
        """Run with nu = 1 to demo time t_demo (whole internal steps of h). The speed input's filter
        (nu_filter, docs/methods.md §D.1) is off for this and the next step, so that the new instance
        continues at the operator's current nu instead of filtering from 1 towards it."""
        n = int(round(t_demo / h))
        if n > 0:
            self.fmu.fmu.setReal([self._vr_filter], [0.0])
            self.step(1.0, n * h)
            self._filter_off = True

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
        dmp = Dmp(model, src, f"{label}_dmp0", fmu_dir, nu0=0.0)  # the operator has not pushed yet
        fmus.enter_context(dmp.fmu)
        ref, meas, outs = imp.port(dst), imp.port(IMP_MEAS), imp.port(IMP_OUT)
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
            Ra = geo.quat_to_mat(co["q_a"])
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
            L["tw"][k] = geo.quat_to_mat(dp[20:24]) @ dp[17:20] + 1e-12 * u_w  # nominal rel velocity, world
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
