"""The MuJoCo plant generated from robots/wam.json against independent references:
numpy DH kinematics (dh.py, written from the definition) and Pinocchio models built (a) from the
same MJCF and (b) directly from the JSON with Pinocchio's own SE3/inertia algebra."""

from __future__ import annotations

import tempfile

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from skillfmu_validation import dh
from skillfmu_validation.plant import GravityProbe, full_mass_matrix

RNG_SEED = 20240611


def random_configs(wam, k):
    rng = np.random.default_rng(RNG_SEED)
    return rng.uniform(wam.array("lower"), wam.array("upper"), size=(k, wam.n))


def test_body_masses_equal_json(wam, wam_model):
    np.testing.assert_array_equal(wam_model.body_mass[1:], [j.link.mass for j in wam.joints])
    assert wam_model.body_mass[0] == 0.0


def test_joint_and_actuator_data_equal_json(wam, wam_model):
    m = wam_model
    np.testing.assert_array_equal(m.jnt_range, np.c_[wam.array("lower"), wam.array("upper")])
    assert m.jnt_limited.all()
    np.testing.assert_array_equal(m.dof_armature, wam.array("armature"))
    np.testing.assert_array_equal(m.dof_damping, 0.0)
    np.testing.assert_array_equal(m.dof_frictionloss, 0.0)
    lim = wam.array("torque_limit")
    np.testing.assert_array_equal(m.actuator_ctrlrange, np.c_[-lim, lim])
    np.testing.assert_array_equal(m.actuator_forcerange, np.c_[-lim, lim])
    assert m.opt.timestep == 0.001 and m.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    np.testing.assert_array_equal(m.opt.gravity, [0, 0, -9.81])


def test_flange_and_link_frames_match_dh(wam, wam_model):
    m, d = wam_model, mujoco.MjData(wam_model)
    site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "flange")
    for q in random_configs(wam, 50):
        d.qpos[:] = q
        mujoco.mj_kinematics(m, d)
        frames = dh.forward(wam, q)
        T = dh.flange(wam, q)
        np.testing.assert_allclose(d.site_xpos[site], T[:3, 3], rtol=0, atol=1e-12)
        np.testing.assert_allclose(d.site_xmat[site].reshape(3, 3), T[:3, :3], rtol=0, atol=1e-12)
        for i, j in enumerate(wam.joints, start=1):
            # Body i carries joint i: its origin is frame i-1 and its z axis is frame i-1's z axis.
            np.testing.assert_allclose(d.xpos[i], frames[i - 1][:3, 3], rtol=0, atol=1e-12)
            np.testing.assert_allclose(d.xaxis[i - 1], frames[i - 1][:3, 2], rtol=0, atol=1e-12)
            # Link i's COM is given in frame i.
            com_world = frames[i][:3, :3] @ j.link.com + frames[i][:3, 3]
            np.testing.assert_allclose(d.xipos[i], com_world, rtol=0, atol=1e-12)
            # Inertia about the COM in world axes agrees with R_i I_i R_i^T.
            I_world = frames[i][:3, :3] @ j.link.inertia @ frames[i][:3, :3].T
            R_body = d.ximat[i].reshape(3, 3)
            I_mj = R_body @ np.diag(m.body_inertia[i]) @ R_body.T
            np.testing.assert_allclose(I_mj, I_world, rtol=0, atol=1e-12)


def pinocchio_from_mjcf(xml):
    with tempfile.NamedTemporaryFile("w", suffix=".xml") as f:
        f.write(xml)
        f.flush()
        return pin.buildModelFromMJCF(f.name)


def pinocchio_from_json(wam):
    """Joint i at frame i-1 rotating about z; link i's inertia moved from frame i into the joint
    frame with SE3.act (Pinocchio's algebra, not ours)."""
    model = pin.Model()
    parent, placement = 0, pin.SE3.Identity()
    for j in wam.joints:
        jid = model.addJoint(parent, pin.JointModelRZ(), placement, j.name)
        joint_M_frame_i = pin.SE3(pin.utils.rotate("x", j.alpha), np.array([j.a, 0.0, j.d]))
        model.appendBodyToJoint(
            jid, joint_M_frame_i.act(pin.Inertia(j.link.mass, j.link.com, j.link.inertia)), pin.SE3.Identity()
        )
        parent, placement = jid, joint_M_frame_i
    model.armature = wam.array("armature")
    return model


def rel(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


@pytest.mark.parametrize("builder", ["mjcf", "json"])
def test_mass_matrix_and_bias_match_pinocchio(wam, wam_xml, wam_model, builder):
    pm = pinocchio_from_mjcf(wam_xml) if builder == "mjcf" else pinocchio_from_json(wam)
    np.testing.assert_array_equal(pm.armature, wam.array("armature"))
    pd = pm.createData()
    m, d = wam_model, mujoco.MjData(wam_model)
    rng = np.random.default_rng(RNG_SEED + 1)
    worst_M = worst_b = 0.0
    for q in random_configs(wam, 8):
        v = rng.normal(scale=1.0, size=wam.n)
        d.qpos[:], d.qvel[:] = q, v
        mujoco.mj_forward(m, d)
        M_mj = full_mass_matrix(m, d)
        M_pin = pin.crba(pm, pd, q)
        M_pin = np.triu(M_pin) + np.triu(M_pin, 1).T  # crba fills the upper triangle
        b_pin = pin.rnea(pm, pd, q, v, np.zeros(wam.n))  # C(q,v) v + G(q)
        worst_M, worst_b = max(worst_M, rel(M_mj, M_pin)), max(worst_b, rel(d.qfrc_bias, b_pin))
    print(f"pinocchio({builder}) vs MuJoCo: M rel {worst_M:.2e}, qfrc_bias rel {worst_b:.2e}")
    assert worst_M <= 1e-9 and worst_b <= 1e-9


def test_gravity_probe_is_pinocchio_gravity_and_leaves_state_alone(wam, wam_model):
    pm = pinocchio_from_json(wam)
    pd = pm.createData()
    probe = GravityProbe(wam_model)
    d = mujoco.MjData(wam_model)
    for q in random_configs(wam, 5):
        d.qpos[:], d.qvel[:] = q, 1.0
        before = (d.qpos.copy(), d.qvel.copy())
        g = probe(d.qpos)
        assert rel(g, pin.computeGeneralizedGravity(pm, pd, q)) <= 1e-9
        np.testing.assert_array_equal(d.qpos, before[0])
        np.testing.assert_array_equal(d.qvel, before[1])


def test_plant_holds_still_under_exact_gravity_compensation(wam, wam_model):
    # A sanity check of the plant alone: tau = G(q) at a pose keeps it at rest (no spurious forces),
    # and no BADQACC warnings appear.
    m, d = wam_model, mujoco.MjData(wam_model)
    probe = GravityProbe(m)
    q0 = random_configs(wam, 1)[0] * 0.5
    d.qpos[:] = q0
    for _ in range(1000):
        mujoco.mj_step1(m, d)
        d.ctrl[:] = np.clip(probe(d.qpos), -wam.array("torque_limit"), wam.array("torque_limit"))
        mujoco.mj_step2(m, d)
    assert d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number == 0
    assert np.abs(d.qpos - q0).max() < 1e-9
