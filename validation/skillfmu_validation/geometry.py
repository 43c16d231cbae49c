"""Rotations on `scipy.spatial.transform.Rotation`, in this project's quaternion convention (w, x, y, z)
(scalar first, as the FMUs, the CSVs and MuJoCo use; scipy is scalar last). Every function takes one
quaternion (4,) / matrix (3, 3) / vector (3,) or a stack of them along the leading axes."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

_TO_XYZW = [1, 2, 3, 0]
_TO_WXYZ = [3, 0, 1, 2]


def _rot(q) -> Rotation:
    q = np.asarray(q, float)
    return Rotation.from_quat(q.reshape(-1, 4)[:, _TO_XYZW])


def _quat(r: Rotation, shape) -> np.ndarray:
    return r.as_quat()[:, _TO_WXYZ].reshape(shape)


def quat_mul(a, b) -> np.ndarray:
    """Hamilton product a b (the sign of the product is kept: not canonicalised)."""
    a, b = np.broadcast_arrays(np.asarray(a, float), np.asarray(b, float))
    return _quat(_rot(a) * _rot(b), a.shape)


def quat_conj(q) -> np.ndarray:
    q = np.asarray(q, float)
    return _quat(_rot(q).inv(), q.shape)


def quat_log(q) -> np.ndarray:
    """log of a unit quaternion as its vector part (theta/2) n, theta in [0, pi] (q canonicalised to w >= 0:
    q and -q are one rotation; without this the half rotation of §E.1 could take the long way)."""
    q = np.asarray(q, float)
    return 0.5 * _rot(q).as_rotvec().reshape(q.shape[:-1] + (3,))


def quat_exp(v) -> np.ndarray:
    """Inverse of quat_log: pure quaternion (0, v) -> (cos|v|, sin|v| v/|v|) (not canonicalised: |v| > pi/2
    gives w < 0)."""
    v = np.asarray(v, float)
    return _quat(Rotation.from_rotvec(2.0 * v.reshape(-1, 3)), v.shape[:-1] + (4,))


def axis_angle_quat(axis, angle) -> np.ndarray:
    """(cos(angle/2), sin(angle/2) axis) for a unit axis (3,) and angles of any shape."""
    angle = np.asarray(angle, float)
    return quat_exp(0.5 * angle[..., None] * np.asarray(axis, float))


def quat_to_mat(q) -> np.ndarray:
    q = np.asarray(q, float)
    return _rot(q).as_matrix().reshape(q.shape[:-1] + (3, 3))


def mat_to_quat(R) -> np.ndarray:
    """Quaternion of a rotation matrix, signed as MuJoCo's mju_mat2Quat signs it (w > 0 if trace(R) > 0,
    else the component of R's largest diagonal element > 0), so that poses read from the simulation and
    converted here agree in sign."""
    R = np.asarray(R, float)
    Rs = R.reshape(-1, 3, 3)
    q = Rotation.from_matrix(Rs).as_quat()[:, _TO_WXYZ]
    diag = np.diagonal(Rs, axis1=1, axis2=2)
    lead = np.where(diag.sum(axis=1) > 0, 0, 1 + np.argmax(diag, axis=1))
    q *= np.where(q[np.arange(len(q)), lead] < 0, -1.0, 1.0)[:, None]
    return q.reshape(R.shape[:-2] + (4,))


def rotvec_between(q, q_ref) -> np.ndarray:
    """2 log(q q̄_ref): the shortest rotation (base frame) that turns q_ref into q."""
    q, q_ref = np.broadcast_arrays(np.asarray(q, float), np.asarray(q_ref, float))
    return (_rot(q) * _rot(q_ref).inv()).as_rotvec().reshape(q.shape[:-1] + (3,))


def rot_error(R_target, R) -> np.ndarray:
    """Rotation vector of R_target R^T (world axes): the angular step that turns R into R_target."""
    return Rotation.from_matrix(np.asarray(R_target, float) @ np.swapaxes(np.asarray(R, float), -1, -2)).as_rotvec()
