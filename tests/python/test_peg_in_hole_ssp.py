"""The peg_in_hole SSP packages (scenarios/peg_in_hole.json, built by `cargo xtask ssp` from ssp_assets.py):
- the plant scene in the MujocoPlant conventions is the experiment's scene with each part's mass moved
  from the sensed tool body to the payload body beside it: the same mass matrix and bias forces
  (mj_fullM, qfrc_bias) at the start configuration, and its raw F/T sensor reads the force that the
  experiment's Newton-Euler compensated reading (ph.ft_wrenches) gives;
- the plan the skill is learned from is the experiment's nominal: ssp_assets.flange_poses inverts
  ph.scene_absolute_relative;
- engines_peg's depth/lateral offset from the flange poses equal ph.insertion_depth/ph.lateral_offset;
- the lock-step master runs the adapted and fixed packages to the experiment's claim (insertion completed,
  steady lateral force reduced >= S.FORCE_FACTOR_MIN by the Σ profile), and libcosim equals fmpy."""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest
from skillfmu_validation import geometry as geo
from skillfmu_validation import paths
from skillfmu_validation import peg_in_hole as ph
from skillfmu_validation import rig as rig_mod
from skillfmu_validation.experiments import engines_peg as E
from skillfmu_validation.experiments.peg_in_hole_assembly import scene as S
from skillfmu_validation.experiments.peg_in_hole_assembly import ssp_assets

BUILD = paths.REPO / "target" / "ssp" / "peg_in_hole"


def ssp_file(name: str):
    p = paths.REPO / "target" / "ssp" / f"{name}.ssp"
    if not p.is_file():
        pytest.fail(f"{p} is not built; run `cargo xtask ssp`")
    return p


@pytest.fixture(scope="module")
def models():
    init = ph.initial_configuration(ssp_assets.SCENE, S.STANDOFF)
    exp_m, exp_d = ph.load_model(ssp_assets.SCENE, init.q1, init.q2)
    plant_m = mujoco.MjModel.from_xml_string(ssp_assets.plant_scene(ssp_assets.SCENE))
    plant_d = mujoco.MjData(plant_m)
    return init, (exp_m, exp_d), (plant_m, plant_d)


def _set(m, d, q):
    arms = rig_mod.load(ph.RIG).arms
    d.qpos[np.concatenate([rig_mod.qpos_index(m, a) for a in arms])] = q
    mujoco.mj_forward(m, d)


def _dofs(m):
    return np.concatenate([rig_mod.dof_index(m, a) for a in rig_mod.load(ph.RIG).arms])


def test_plant_scene_has_the_experiments_dynamics(models):
    init, (em, ed), (pm, pd) = models
    q = np.concatenate([init.q1, init.q2])
    _set(em, ed, q)
    _set(pm, pd, q)
    de, dp = _dofs(em), _dofs(pm)
    Me, Mp = np.zeros((em.nv, em.nv)), np.zeros((pm.nv, pm.nv))
    mujoco.mj_fullM(em, ed, Me)
    mujoco.mj_fullM(pm, pd, Mp)
    # measured 0.0 and 0.0 (MuJoCo composes the welded bodies' inertias into link 7 the same way)
    assert np.abs(Me[np.ix_(de, de)] - Mp[np.ix_(dp, dp)]).max() <= 1e-13
    assert np.abs(ed.qfrc_bias[de] - pd.qfrc_bias[dp]).max() <= 1e-11
    for prefix in ("arm1.", "arm2."):
        assert pm.body_mass[pm.body(prefix + "tool").id] == 0.0
        assert pm.body(prefix + "payload").id != pm.body(prefix + "tool").id


def test_plant_sensor_reads_the_experiments_compensated_wrench(models):
    """A 5 N push on the tool body at rest: the plant scene's raw F/T sensor (massless tool) against the
    experiment's Newton-Euler compensated reading (the tool with the part's mass), same state."""
    init, (em, ed), (pm, pd) = models
    q = np.concatenate([init.q1, init.q2])
    results = []
    for m, d, tool in ((em, ed, "arm1.peg"), (pm, pd, "arm1.tool")):
        mujoco.mj_resetData(m, d)
        _set(m, d, q)
        d.xfrc_applied[m.body(tool).id, :3] = [0.0, 0.0, 5.0]  # up, 5 N: no contact yet, a pure push
        mujoco.mj_forward(m, d)
        results.append((m, d))
    (m1, d1), (m2, d2) = results
    w_exp = ph.ft_wrenches(m1, d1)[0]
    site = m2.site("arm1.ft").id
    R = d2.site_xmat[site].reshape(3, 3)
    w_plant = -np.concatenate([R @ d2.sensor("arm1.flange_force").data, R @ d2.sensor("arm1.flange_torque").data])
    # the push on the tool body at its COM (experiment: the peg's COM 50 mm out; plant: the massless tool's
    # origin) differs in its moment arm, so only the force is the same: measured 2.2e-16 N
    assert np.abs(w_exp[:3] - w_plant[:3]).max() <= 1e-10
    assert np.abs(w_plant[:3] - [0.0, 0.0, 5.0]).max() <= 1e-10


def test_flange_poses_invert_the_absolute_relative_map():
    rng = np.random.default_rng(3)
    for _ in range(20):
        p1, p2 = rng.normal(size=3), rng.normal(size=3)
        q1, q2 = (geo.quat_exp(0.5 * rng.normal(size=3)) for _ in range(2))
        c = ph.scene_absolute_relative(((p1, q1), (p2, q2)))
        (a, qa), (b, qb) = ssp_assets.flange_poses(c["p_a"], c["q_a"], c["p_r"], c["q_r"])
        assert np.abs(a - p1).max() <= 1e-12 and np.abs(b - p2).max() <= 1e-12
        assert (
            min(np.abs(qa - q1).max(), np.abs(qa + q1).max()) <= 1e-12
        )  # measured 1.8e-15 (positions and quaternions)
        assert min(np.abs(qb - q2).max(), np.abs(qb + q2).max()) <= 1e-12


def test_depth_and_lateral_from_flange_poses_are_the_scenes(models):
    init, (em, ed), _ = models
    rng = np.random.default_rng(5)
    for _ in range(10):
        q = np.concatenate([init.q1, init.q2]) + 0.02 * rng.normal(size=14)
        _set(em, ed, q)
        (p1, q1), (p2, q2) = ph.tool_poses(em, ed)
        rel, into = E.tip_in_tube(ssp_assets.SCENE, [p1], [q1], [p2], [q2])
        depth = float(rel[0] @ into[0])
        lateral = float(np.linalg.norm(rel[0] - depth * into[0]))
        assert abs(depth - ph.insertion_depth(em, ed)) <= 1e-14  # measured 7.6e-17 m (depth and lateral)
        assert abs(lateral - ph.lateral_offset(em, ed)) <= 1e-14


def test_the_plan_skill_uses_the_phase_the_profile_was_encoded_on():
    model = BUILD / "plan_skill.json"
    if not model.is_file():
        pytest.fail(f"{model} is not built; run `cargo xtask ssp`")
    x = ssp_assets.skill_phase(model, [0.0, S.T_TASK])
    assert x[0] == 1.0 and abs(x[1] - 0.01) <= 1e-12  # alpha_x = -ln 0.01 over tau = the plan's 6.5 s


@pytest.fixture(scope="module")
def lockstep_runs():
    return {
        mode: E.as_run(E.run_engine("lockstep", ssp_file(name)), ssp_assets.SCENE, mode)
        for mode, name in E.PACKAGES.items()
    }


def test_lockstep_runs_the_experiments_claim(lockstep_runs):
    m = {mode: E.metrics(r) for mode, r in lockstep_runs.items()}
    c = E.claim(m["adapted"], m["fixed"])
    assert m["adapted"]["completed"] and m["fixed"]["completed"]
    # measured 10.0 (0.4994 N fixed / 0.0499 N adapted, = kappa / K_min); the experiment asserts >= 5
    assert c["lateral_steady_fixed_over_adapted"] >= S.FORCE_FACTOR_MIN
    for r in lockstep_runs.values():
        assert np.all(np.isfinite(r.tau)) and (np.abs(r.tau) / r.tau_limit).max() < 1.0  # measured 0.34


def test_libcosim_equals_fmpy_on_the_peg_package():
    rec = E.record()
    ssp = ssp_file("peg_in_hole")
    a = E.libcosim.run(ssp, rec, stop_time=0.5)
    b = E.fixed_step.run(ssp, rec, stop_time=0.5)
    assert max(float(np.abs(a.values[r] - b.values[r]).max()) for r in rec) <= 1e-12  # measured 0.0


def test_the_scenarios_parameter_files_are_the_experiments():
    imp = json.loads((BUILD / "impedance.json").read_text())
    for k, v in S.PARAMS_INSERTION.items():
        assert imp[k] == v
    plant = json.loads((BUILD / "plant.json").read_text())
    init = ph.initial_configuration(ssp_assets.SCENE, S.STANDOFF)
    assert plant["arm1.q0"] == init.q1.tolist() and plant["arm2.q0"] == init.q2.tolist()
