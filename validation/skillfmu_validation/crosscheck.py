"""Reference values of a robot model from MuJoCo (the MJCF plant) and Pinocchio (the URDF), in the
layout of rust_model.eval_* so the three can be compared key by key, plus the error measure.

Keys: tool (4x4 world flange pose), frames (world poses of DH frames 1..n), jacobian (6 x n, world
axes, linear rows first, at the flange origin), jdot_qdot (classical flange acceleration at qdd = 0),
mass (incl. armature), coriolis (C qd), gravity (G), bias (C qd + G), rnea (M qdd + C qd + G).

Frame i (i < n) of the DH chain is the origin of body i+1 before its joint rotates: body i+1's pose
times Rz(-q_{i+1}) (mjcf.py / urdf.py body layout); frame n is body n times its constant child
placement Tz(d_n) Tx(a_n) Rx(alpha_n).
"""

from __future__ import annotations

import mujoco
import numpy as np

from . import dh, urdf
from .plant import full_mass_matrix

KEYS = ("tool", "frames", "jacobian", "jdot_qdot", "mass", "coriolis", "gravity", "bias", "rnea")


def random_states(rob, k: int, seed: int):
    """q uniform within the joint limits, qd ~ N(0, 1 rad/s), qdd ~ N(0, (3 rad/s^2)^2)."""
    rng = np.random.default_rng(seed)
    q = rng.uniform(rob.array("lower"), rob.array("upper"), size=(k, rob.n))
    return q, rng.normal(0.0, 1.0, size=(k, rob.n)), rng.normal(0.0, 3.0, size=(k, rob.n))


def with_bias(rust: dict) -> dict:
    out = dict(rust)
    out["bias"] = rust["coriolis"] + rust["gravity"]
    return out


def _last_placement(rob) -> np.ndarray:
    j = rob.joints[-1]
    return dh.link_transform(0.0, j.d, j.a, j.alpha)


def _pose(R, p) -> np.ndarray:
    return dh.homogeneous(np.asarray(R).reshape(3, 3), p)


def mujoco_reference(m: mujoco.MjModel, rob, q, qd, qdd, dof=None, bodies=None, site: int | None = None) -> dict:
    """dof: the arm's qvel indices in m (all of m for a single arm); bodies: its n body ids base to
    tip; site: its flange site id. Other arms (rig) stay at q = 0, qd = 0."""
    n, k = rob.n, len(q)
    dof = np.arange(n) if dof is None else np.asarray(dof)
    bodies = np.arange(1, n + 1) if bodies is None else np.asarray(bodies)
    site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "flange") if site is None else site
    d = mujoco.MjData(m)
    out = {key: [] for key in KEYS}
    last = _last_placement(rob)
    jacp, jacr, jdp, jdr = (np.zeros((3, m.nv)) for _ in range(4))
    for i in range(k):
        d.qpos[:], d.qvel[:] = 0.0, 0.0
        d.qpos[dof], d.qvel[dof] = q[i], 0.0
        mujoco.mj_forward(m, d)
        gravity = d.qfrc_bias[dof].copy()
        d.qvel[dof] = qd[i]
        mujoco.mj_forward(m, d)
        bias = d.qfrc_bias[dof].copy()
        M = full_mass_matrix(m, d)[np.ix_(dof, dof)]
        X = [_pose(d.xmat[b], d.xpos[b]) for b in bodies]
        frames = [X[j + 1] @ dh.homogeneous(dh.rot_z(-q[i, j + 1]), np.zeros(3)) for j in range(n - 1)]
        frames.append(X[-1] @ last)
        mujoco.mj_jacSite(m, d, jacp, jacr, site)
        mujoco.mj_jacDot(m, d, jdp, jdr, d.site_xpos[site], m.site_bodyid[site])
        out["tool"].append(_pose(d.site_xmat[site], d.site_xpos[site]))
        out["frames"].append(np.array(frames))
        out["jacobian"].append(np.vstack([jacp[:, dof], jacr[:, dof]]))
        out["jdot_qdot"].append(np.concatenate([jdp[:, dof] @ qd[i], jdr[:, dof] @ qd[i]]))
        out["mass"].append(M)
        out["gravity"].append(gravity)
        out["coriolis"].append(bias - gravity)
        out["bias"].append(bias)
        out["rnea"].append(M @ qdd[i] + bias)
    return {key: np.array(v) for key, v in out.items()}


def pinocchio_reference(rob, q, qd, qdd) -> dict:
    import pinocchio as pin

    model, fid = urdf.load_pinocchio(rob)
    data = model.createData()
    n, k = rob.n, len(q)
    zero = np.zeros(n)
    last = _last_placement(rob)
    out = {key: [] for key in KEYS}
    for i in range(k):
        # forwardKinematics(q, v, a = 0): placements, velocities and the q̈ = 0 accelerations that
        # getFrameClassicalAcceleration turns into J̇q̇ (spatial acceleration + ω × v).
        pin.forwardKinematics(model, data, q[i], qd[i], zero)
        pin.updateFramePlacements(model, data)
        acc = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
        X = [data.oMi[j].homogeneous for j in range(1, n + 1)]
        frames = [X[j + 1] @ dh.homogeneous(dh.rot_z(-q[i, j + 1]), np.zeros(3)) for j in range(n - 1)]
        frames.append(X[-1] @ last)
        out["tool"].append(data.oMf[fid].homogeneous.copy())
        out["frames"].append(np.array(frames))
        out["jacobian"].append(pin.computeFrameJacobian(model, data, q[i], fid, pin.LOCAL_WORLD_ALIGNED).copy())
        out["jdot_qdot"].append(np.concatenate([acc.linear, acc.angular]))
        M = pin.crba(model, data, q[i])
        out["mass"].append(np.triu(M) + np.triu(M, 1).T)  # crba fills the upper triangle only
        g = pin.computeGeneralizedGravity(model, data, q[i]).copy()
        b = pin.rnea(model, data, q[i], qd[i], zero).copy()
        out["gravity"].append(g)
        out["bias"].append(b)
        out["coriolis"].append(b - g)
        out["rnea"].append(pin.rnea(model, data, q[i], qd[i], qdd[i]).copy())  # adds armature * qdd
    return {key: np.array(v) for key, v in out.items()}


FLOOR_FRACTION = 1e-2


def relative_errors(got: dict, ref: dict, keys=KEYS) -> dict[str, np.ndarray]:
    """Per state and key: ||got - ref||_F / max(||ref||_F, floor), floor = FLOOR_FRACTION x the median
    ||ref||_F of that key over the state set.

    Why a floor: a reference that is nearly zero in one state (G at a balanced pose, J̇q̇ when qd is
    small, C qd) is the difference of terms of typical size, so its round-off is ~1e-16 x typical, not
    x itself; dividing by ||ref|| alone would report round-off as a large relative error. 1 % of the
    median keeps the measure relative for every ordinary state (all but the near-zero ones)."""
    out = {}
    for key in keys:
        g, r = got[key].reshape(len(got[key]), -1), ref[key].reshape(len(ref[key]), -1)
        norm = np.linalg.norm(r, axis=1)
        floor = FLOOR_FRACTION * np.median(norm)
        out[key] = np.linalg.norm(g - r, axis=1) / np.maximum(norm, floor)
    return out
