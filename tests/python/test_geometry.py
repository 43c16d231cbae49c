"""skillfmu_validation.geometry (scipy Rotation, (w, x, y, z) at the boundary) against the hand-written
quaternion algebra it replaced (pouring_demos keeps its product and axis-angle form; the log is reproduced
here) and MuJoCo's conversions, on random inputs. Bound: twice the largest measured difference (8.9e-16, rotvec_between; the others ≤ 6.7e-16)."""

import math

import mujoco
import numpy as np
import pytest
from skillfmu_validation import geometry as geo
from skillfmu_validation.pouring_demos import axis_angle_quat as ref_axis_angle
from skillfmu_validation.pouring_demos import qmul as ref_mul  # the product geometry replaced

N = 2000
TOL = 2e-15


def ref_log(q):
    q = -q if q[0] < 0 else q
    s = np.linalg.norm(q[1:])
    return np.zeros(3) if s < 1e-15 else math.atan2(s, q[0]) * q[1:] / s


def mju_quat(R):
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.asarray(R, float).flatten())
    return q


def mju_mat(q):
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, q)
    return R.reshape(3, 3)


@pytest.fixture(scope="module")
def quats():
    q = np.random.default_rng(11).normal(size=(N, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def test_product_and_conjugate_keep_the_hamilton_sign(quats):
    a, b = quats[: N // 2], quats[N // 2 :]
    np.testing.assert_allclose(geo.quat_mul(a, b), ref_mul(a, b), rtol=0, atol=TOL)
    np.testing.assert_allclose(geo.quat_mul(a[0], b[0]), ref_mul(a[0], b[0]), rtol=0, atol=TOL)
    np.testing.assert_allclose(geo.quat_conj(a), a * [1, -1, -1, -1], rtol=0, atol=TOL)


def test_log_canonicalises_and_exp_inverts_it(quats):
    for q in quats[:500]:
        np.testing.assert_allclose(geo.quat_log(q), ref_log(q), rtol=0, atol=TOL)
        assert geo.quat_exp(geo.quat_log(q))[0] >= 0
        np.testing.assert_allclose(geo.quat_exp(geo.quat_log(q)), q if q[0] >= 0 else -q, rtol=0, atol=TOL)
    v = np.random.default_rng(12).normal(size=(N, 3)) * 2.0  # |v| past pi/2: w < 0, not canonicalised
    a = np.linalg.norm(v, axis=1, keepdims=True)
    np.testing.assert_allclose(geo.quat_exp(v), np.hstack([np.cos(a), np.sin(a) * v / a]), rtol=0, atol=TOL)
    np.testing.assert_array_equal(geo.quat_log([1.0, 0.0, 0.0, 0.0]), 0.0)
    np.testing.assert_array_equal(geo.quat_exp(np.zeros(3)), [1.0, 0.0, 0.0, 0.0])


def test_matrices_match_mujoco_including_the_quaternion_sign(quats):
    R = geo.quat_to_mat(quats)
    for q, Rq in zip(quats, R):
        np.testing.assert_allclose(Rq, mju_mat(q), rtol=0, atol=TOL)
    q = geo.mat_to_quat(R)
    for qq, Rq in zip(q, R):
        np.testing.assert_allclose(qq, mju_quat(Rq), rtol=0, atol=TOL)
    np.testing.assert_allclose(geo.mat_to_quat(R[0]), mju_quat(R[0]), rtol=0, atol=TOL)


def test_rotation_vectors(quats):
    a, b = quats[: N // 2], quats[N // 2 :]
    rv = geo.rotvec_between(a, b)
    for x, y, r in zip(a, b, rv):
        np.testing.assert_allclose(r, 2.0 * ref_log(ref_mul(x, y * [1, -1, -1, -1])), rtol=0, atol=TOL)
    Ra, Rb = geo.quat_to_mat(a), geo.quat_to_mat(b)
    np.testing.assert_allclose(
        geo.rot_error(Ra, Rb), 2.0 * np.array([ref_log(mju_quat(x @ y.T)) for x, y in zip(Ra, Rb)]), rtol=0, atol=TOL
    )
    th = np.linspace(-3.0, 3.0, 101)
    axis = np.array([0.0, 0.6, 0.8])
    np.testing.assert_allclose(geo.axis_angle_quat(axis, th), ref_axis_angle(axis, th), rtol=0, atol=TOL)
