"""Issue 3 item 3: the Rust robot model (through `skillfmu robot eval`, one CLI call per robot) against
MuJoCo on the MJCF and Pinocchio on the URDF, both generated from the same robots/*.json.

Relative error per state and quantity: ||Rust - ref||_F / max(||ref||_F, floor), floor = 1 % of the
median ||ref||_F of that quantity over the states (crosscheck.relative_errors says why). Bound 1e-9
(the issue's); the measured worst cases are ~1e-14, printed by each test.
"""

from __future__ import annotations

import copy

import mujoco
import numpy as np
import pytest
from skillfmu_validation import crosscheck, mjcf, paths, rig, robot, rust_model
from skillfmu_validation.plant import full_mass_matrix

BOUND = 1e-9
STATES = 1000
SEEDS = {"wam": 3001, "lwr4": 3002, "rig_wam2": 3003, "rig_lwr2": 3004}


@pytest.fixture(scope="module", params=["wam", "lwr4"])
def case(request):
    name = request.param
    rob = robot.load(paths.robot_file(name))
    q, qd, qdd = crosscheck.random_states(rob, STATES, SEEDS[name])
    rust = crosscheck.with_bias(rust_model.eval_file(paths.robot_file(name), q, qd, qdd))
    refs = {
        "mujoco": crosscheck.mujoco_reference(mjcf.load_model(rob), rob, q, qd, qdd),
        "pinocchio": crosscheck.pinocchio_reference(rob, q, qd, qdd),
    }
    return name, rob, (q, qd, qdd), rust, refs


def _report(name, ref_name, errs):
    for key, e in errs.items():
        print(f"{name} vs {ref_name}: {key:10s} worst rel {e.max():.2e} (state {int(e.argmax())})")


@pytest.mark.parametrize("ref_name", ["mujoco", "pinocchio"])
def test_rust_model_matches_reference(case, ref_name):
    name, rob, _, rust, refs = case
    assert len(rust["mass"]) == STATES
    errs = crosscheck.relative_errors(rust, refs[ref_name])
    _report(name, ref_name, errs)
    worst = {k: float(e.max()) for k, e in errs.items()}
    assert max(worst.values()) <= BOUND, worst


def test_references_agree_with_each_other(case):
    # MuJoCo and Pinocchio are independent of each other too; if they disagreed the Rust check
    # above would be against an ambiguous truth.
    name, _, _, _, refs = case
    errs = crosscheck.relative_errors(refs["pinocchio"], refs["mujoco"])
    _report(name, "mujoco (pinocchio as 'got')", errs)
    assert max(float(e.max()) for e in errs.values()) <= BOUND


def test_mass_matrix_symmetric_positive_definite(case):
    _, _, _, rust, _ = case
    M = rust["mass"]
    assert np.abs(M - M.transpose(0, 2, 1)).max() <= 1e-15 * np.abs(M).max()
    assert np.linalg.eigvalsh(M).min() > 0


@pytest.mark.parametrize("mutation", ["link mass +1 %", "d of joint 3 +1 um"])
def test_perturbed_description_fails_the_comparison(mutation):
    """The comparison can fail: a Rust model built from a slightly wrong description is detected."""
    rob = robot.load(paths.robot_file("wam"))
    doc = copy.deepcopy(rob.raw)
    if mutation == "link mass +1 %":
        doc["joints"][2]["link"]["mass"] *= 1.01
        keys = ("mass", "gravity", "bias", "rnea")
    else:
        doc["joints"][2]["d"] += 1e-6
        keys = ("tool", "frames", "jacobian")
    q, qd, qdd = crosscheck.random_states(rob, 50, 3099)
    rust = crosscheck.with_bias(rust_model.eval_doc(doc, q, qd, qdd))
    ref = crosscheck.mujoco_reference(mjcf.load_model(rob), rob, q, qd, qdd)
    errs = crosscheck.relative_errors(rust, ref, keys)
    worst = {k: float(e.max()) for k, e in errs.items()}
    print(f"{mutation}: worst rel errors {worst}")
    for k in keys:
        assert worst[k] > 100 * BOUND, (mutation, k, worst[k])


@pytest.mark.parametrize("rig_name", ["rig_wam2", "rig_lwr2"])
def test_rig_plant_is_block_diagonal_and_matches_rust_per_arm(rig_name):
    r = rig.load(rig_name)
    m = rig.load_model(r)
    d = mujoco.MjData(m)
    assert m.nv == sum(a.robot.n for a in r.arms)
    k = 500
    rng_states = [crosscheck.random_states(a.robot, k, SEEDS[rig_name] + i) for i, a in enumerate(r.arms)]
    dofs = [rig.dof_index(m, a) for a in r.arms]
    # Both arms move at once so the off-diagonal blocks would show any coupling.
    Ms, biases = [], []
    for s in range(k):
        for (q, qd, _), dof in zip(rng_states, dofs):
            d.qpos[dof], d.qvel[dof] = q[s], qd[s]
        mujoco.mj_forward(m, d)
        Ms.append(full_mass_matrix(m, d))
        biases.append(d.qfrc_bias.copy())
    Ms, biases = np.array(Ms), np.array(biases)
    worst = {}
    for i, (arm, (q, qd, qdd), dof) in enumerate(zip(r.arms, rng_states, dofs)):
        rust = crosscheck.with_bias(rust_model.eval_doc(arm.doc, q, qd, qdd))
        got = {"mass": Ms[:, dof][:, :, dof], "bias": biases[:, dof]}
        e = crosscheck.relative_errors(rust, got, ("mass", "bias"))
        # The flange pose of each arm at its mount, from the rig model.
        bodies = [
            mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"{arm.prefix}link{j}") for j in range(1, arm.robot.n + 1)
        ]
        single = crosscheck.mujoco_reference(m, arm.robot, q[:50], qd[:50], qdd[:50], dof, bodies, rig.site_id(m, arm))
        e.update(
            crosscheck.relative_errors(
                {kk: rust[kk][:50] for kk in ("tool", "frames", "jacobian")}, single, ("tool", "frames", "jacobian")
            )
        )
        for key, v in e.items():
            worst[f"{arm.prefix}{key}"] = float(v.max())
        for other in dofs[i + 1 :]:
            assert np.abs(Ms[:, dof][:, :, other]).max() == 0.0, "arms coupled in the rig mass matrix"
    print(f"{rig_name}: worst rel errors {worst}")
    assert max(worst.values()) <= BOUND
