"""Generate a MuJoCo MJCF plant from a skillfmu-robot/1 description.

Body layout (plain nested <body>, no <frame>: Pinocchio's MJCF reader ignores <frame>):
  body i sits at DH frame i-1 and carries hinge joint i about its local z axis, so its frame is
  frame_{i-1} * Rz(q_i). The child body i+1 is placed at Tz(d_i) Tx(a_i) Rx(alpha_i) inside body i,
  i.e. at frame_i. Link i's inertial data is given in frame i, so inside body i it is re-expressed
  through the same constant transform: pos = (a_i, 0, d_i) + Rx(alpha_i) com_i, I = R I_i R^T.
  The flange site sits in body n at frame n (times the flange offset).

Physics choices:
  * integrator implicitfast: the co-simulation master uses mj_step1/mj_step2, which RK4 does not
    support (mj_step2 integrates with Euler for RK4); implicitfast is MuJoCo's recommended
    Euler-family integrator and treats joint damping implicitly if a caller adds any.
  * timestep 1 ms, gravity -9.81 z.
  * contact disabled globally: the arm has no collision geometry of interest; capsules are visual
    (contype = conaffinity = 0) and massless (inertiafromgeom=false).
  * armature = reflected rotor inertia; joint damping 0; frictionless unless `frictionloss` is given
    (the WAM manual states only an arm-level 'total joint friction 3 Nm', no per-joint split).
  * <motor> actuators with gear 1, ctrlrange = forcerange = +-continuous torque limit.
"""

from __future__ import annotations

import numpy as np

from . import geometry as geo
from .dh import rot_x, rpy_matrix
from .robot import Robot


def _f(x) -> str:
    return " ".join(repr(float(v)) for v in np.atleast_1d(x))


def body_inertial(j) -> tuple[np.ndarray, np.ndarray]:
    """Link inertial (COM position, full inertia about COM) in body coordinates (frame_{i-1} Rz(q_i))."""
    R = rot_x(j.alpha)
    pos = np.array([j.a, 0.0, j.d]) + R @ j.link.com
    I = R @ j.link.inertia @ R.T
    return pos, I


def arm_lines(robot: Robot, prefix: str = "", frictionloss=None, indent: str = "    ") -> list[str]:
    """The nested <body> chain of one arm, its base at robot.raw["base"]; names carry `prefix`
    (bodies {prefix}link<i>, joints {prefix}<joint name>, site {prefix}flange) so several arms can share
    one <worldbody> (see rig.py)."""
    n = robot.n
    if any(j.theta_offset != 0.0 for j in robot.joints):
        # Would need Rz(theta_offset) folded into each child placement; no robot needs it yet.
        raise NotImplementedError(f"{robot.name}: theta_offset != 0 is not supported by the MJCF generator")
    fl = np.zeros(n) if frictionloss is None else np.broadcast_to(np.asarray(frictionloss, float), (n,))
    base = robot.raw["base"]
    lines = []
    # Body 1 sits at frame 0 (the base pose); body i+1 at Tz(d_i)Tx(a_i)Rx(alpha_i) inside body i.
    pos, quat = np.array(base["xyz"], float), geo.mat_to_quat(rpy_matrix(base["rpy"]))
    for i, j in enumerate(robot.joints):
        lines.append(f'{indent}<body name="{prefix}link{i + 1}" pos="{_f(pos)}" quat="{_f(quat)}">')
        ipos, I = body_inertial(j)
        full = [I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]]
        lines.append(f'{indent}  <inertial pos="{_f(ipos)}" mass="{j.link.mass!r}" fullinertia="{_f(full)}"/>')
        lines.append(
            f'{indent}  <joint name="{prefix}{j.name}" type="hinge" axis="0 0 1" pos="0 0 0" '
            f'range="{_f([j.lower, j.upper])}" limited="true" armature="{j.armature!r}" '
            f'damping="0" frictionloss="{float(fl[i])!r}"/>'
        )
        end = np.array([j.a, 0.0, j.d])
        if np.linalg.norm(end) > 1e-9:
            lines.append(f'{indent}  <geom type="capsule" fromto="0 0 0 {_f(end)}" size="0.03"/>')
        else:
            lines.append(f'{indent}  <geom type="sphere" size="0.04"/>')
        pos, quat = end, geo.axis_angle_quat([1.0, 0.0, 0.0], j.alpha)
        indent += "  "
    R_fl = rot_x(robot.joints[-1].alpha) @ rpy_matrix(robot.flange_rpy)
    p_fl = pos + rot_x(robot.joints[-1].alpha) @ robot.flange_xyz
    lines.append(
        f'{indent}<site name="{prefix}flange" pos="{_f(p_fl)}" quat="{_f(geo.mat_to_quat(R_fl))}" size="0.01"/>'
    )
    for _ in range(n):
        indent = indent[:-2]
        lines.append(f"{indent}</body>")
    return lines


def actuator_lines(robot: Robot, prefix: str = "") -> list[str]:
    lines = []
    for j in robot.joints:
        lim = j.torque_limit
        lines.append(
            f'    <motor name="{prefix}m_{j.name}" joint="{prefix}{j.name}" gear="1" ctrllimited="true" '
            f'ctrlrange="{_f([-lim, lim])}" forcelimited="true" forcerange="{_f([-lim, lim])}"/>'
        )
    return lines


def header(name: str, timestep: float) -> list[str]:
    return [
        f'<mujoco model="{name}">',
        '  <compiler angle="radian" inertiafromgeom="false" autolimits="false"/>',
        f'  <option timestep="{timestep!r}" gravity="0 0 -9.81" integrator="implicitfast">',
        '    <flag contact="disable"/>',
        "  </option>",
        "  <default>",
        '    <geom contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.75 1"/>',
        "  </default>",
    ]


def generate(robot: Robot, frictionloss=None, timestep: float = 0.001) -> str:
    lines = header(robot.name, timestep) + ["  <worldbody>"]
    lines += arm_lines(robot, "", frictionloss)
    lines += ["  </worldbody>", "  <actuator>"] + actuator_lines(robot) + ["  </actuator>", "</mujoco>"]
    return "\n".join(lines) + "\n"


def load_model(robot: Robot, **kw):
    import mujoco

    return mujoco.MjModel.from_xml_string(generate(robot, **kw))
