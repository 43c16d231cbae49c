"""URDF from a skillfmu-robot/1 description, and a Pinocchio model loaded from it.

Same body layout as mjcf.py (so body i's frame is frame_{i-1} Rz(q_i) in both): link<i> is the
child of revolute joint j<i> about its local z; the joint origin places link<i> at DH frame i-1
inside link<i-1> (xyz = (a, 0, d), rpy = (alpha, 0, 0) of link i-1; the base pose for joint 1).
Inertials are written in the link frame (origin rpy = 0, full tensor re-expressed by the constant
Rx(alpha_i) of mjcf.body_inertial), so no rpy round-off enters the inertias. A fixed joint carries
a massless `flange` link at DH frame n times the flange offset.

URDF has no armature (reflected rotor inertia); `load_pinocchio` sets `model.armature` from the
description, which Pinocchio's crba and rnea (3.x and later) add to the joint-space inertia.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from .dh import rot_x, rpy_matrix
from .mjcf import body_inertial
from .robot import Robot


def _f(x) -> str:
    return " ".join(repr(float(v)) for v in np.atleast_1d(x))


def _rpy(R: np.ndarray) -> np.ndarray:
    """Fixed-axis roll-pitch-yaw of R = Rz(y) Ry(p) Rx(r), as URDF reads it (|p| < pi/2 branch)."""
    p = np.arctan2(-R[2, 0], np.hypot(R[0, 0], R[1, 0]))
    r = np.arctan2(R[2, 1], R[2, 2])
    y = np.arctan2(R[1, 0], R[0, 0])
    rpy = np.array([r, p, y])
    if not np.allclose(rpy_matrix(rpy), R, rtol=0, atol=1e-14):
        raise ValueError(f"rotation near gimbal lock, rpy round trip fails: {R}")
    return rpy


# URDF attribute -> tensor entry (URDF stores the entries themselves, as the description does).
_TENSOR = (("ixx", 0, 0), ("iyy", 1, 1), ("izz", 2, 2), ("ixy", 0, 1), ("ixz", 0, 2), ("iyz", 1, 2))


def generate(robot: Robot) -> str:
    if any(j.theta_offset != 0.0 for j in robot.joints):
        raise NotImplementedError(f"{robot.name}: theta_offset != 0 is not supported by the URDF generator")
    base = robot.raw["base"]
    out = [f'<robot name="{robot.name}">', '  <link name="base"/>']
    parent, xyz, rpy = "base", np.array(base["xyz"], float), np.array(base["rpy"], float)
    for i, j in enumerate(robot.joints, start=1):
        ipos, I = body_inertial(j)
        out += [
            f'  <link name="link{i}">',
            "    <inertial>",
            f'      <origin xyz="{_f(ipos)}" rpy="0 0 0"/>',
            f'      <mass value="{j.link.mass!r}"/>',
            "      <inertia " + " ".join(f'{k}="{float(I[a, b])!r}"' for k, a, b in _TENSOR) + "/>",
            "    </inertial>",
            "  </link>",
            f'  <joint name="{j.name}" type="revolute">',
            f'    <parent link="{parent}"/>',
            f'    <child link="link{i}"/>',
            f'    <origin xyz="{_f(xyz)}" rpy="{_f(rpy)}"/>',
            '    <axis xyz="0 0 1"/>',
            f'    <limit lower="{j.lower!r}" upper="{j.upper!r}" effort="{j.torque_limit!r}" velocity="0"/>',
            "  </joint>",
        ]
        parent, xyz, rpy = f"link{i}", np.array([j.a, 0.0, j.d]), np.array([j.alpha, 0.0, 0.0])
    last = robot.joints[-1]
    R_fl = rot_x(last.alpha) @ rpy_matrix(robot.flange_rpy)
    p_fl = xyz + rot_x(last.alpha) @ robot.flange_xyz
    out += [
        '  <link name="flange"/>',
        '  <joint name="flange_joint" type="fixed">',
        f'    <parent link="{parent}"/>',
        '    <child link="flange"/>',
        f'    <origin xyz="{_f(p_fl)}" rpy="{_f(_rpy(R_fl))}"/>',
        "  </joint>",
        "</robot>",
    ]
    return "\n".join(out) + "\n"


def load_pinocchio(robot: Robot):
    """(model, flange frame id). Gravity is Pinocchio's default (0, 0, -9.81), the same as the MJCF."""
    import pinocchio as pin

    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / f"{robot.name}.urdf"
        f.write_text(generate(robot))
        model = pin.buildModelFromUrdf(str(f))
    if model.nq != robot.n:
        raise RuntimeError(f"{robot.name}: URDF model has nq = {model.nq}, expected {robot.n}")
    # urdfdom drops an unparsable <inertial> with only a log line; a massless chain must not pass.
    masses = np.array([model.inertias[i].mass for i in range(1, model.njoints)])
    if not np.array_equal(masses, [j.link.mass for j in robot.joints]):
        raise RuntimeError(f"{robot.name}: URDF link masses {masses} differ from the description")
    model.armature = robot.array("armature")
    return model, model.getFrameId("flange", pin.FrameType.BODY)
