"""Standard-DH homogeneous transforms in plain numpy: the independent reference for the MJCF plant.

T_i = Rz(q_i + theta_offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i)
"""

from __future__ import annotations

import numpy as np


def rot_x(t: float) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_z(t: float) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rpy_matrix(rpy) -> np.ndarray:
    """Fixed-axis roll-pitch-yaw (URDF convention): R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    cp, sp = np.cos(p), np.sin(p)
    ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    return rot_z(y) @ ry @ rot_x(r)


def homogeneous(R: np.ndarray, p) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def link_transform(theta: float, d: float, a: float, alpha: float) -> np.ndarray:
    """Rz(theta) Tz(d) Tx(a) Rx(alpha), multiplied out from the definition."""
    return (
        homogeneous(rot_z(theta), np.zeros(3))
        @ homogeneous(np.eye(3), [0.0, 0.0, d])
        @ homogeneous(np.eye(3), [a, 0.0, 0.0])
        @ homogeneous(rot_x(alpha), np.zeros(3))
    )


def forward(robot, q) -> list[np.ndarray]:
    """World transforms of DH frames 0..n (frame 0 = base)."""
    T = homogeneous(rpy_matrix(robot.raw["base"]["rpy"]), robot.raw["base"]["xyz"])
    frames = [T]
    for j, qi in zip(robot.joints, q):
        T = T @ link_transform(qi + j.theta_offset, j.d, j.a, j.alpha)
        frames.append(T)
    return frames


def flange(robot, q) -> np.ndarray:
    return forward(robot, q)[-1] @ homogeneous(rpy_matrix(robot.flange_rpy), robot.flange_xyz)
