"""Issue 3 item 6, last part: the WAM closed loop (PdBaseline, robot = wam, tau_ff = 0) on the exudyn
plant built with exudyn.robotics from robots/wam.json agrees with the MuJoCo plant
(experiments/exudyn_vs_mujoco.py states the bounds and what limits agreement)."""

from __future__ import annotations

import numpy as np
import pytest
from skillfmu_validation import exudyn_plant, paths, robot
from skillfmu_validation.experiments import exudyn_vs_mujoco as evm


@pytest.fixture(scope="module")
def runs(fmu_file):
    fmu_file(evm.FMU_MODEL)
    return evm.simulate(1), evm.simulate(evm.FINE_SUBSTEPS)


def test_plants_agree_within_bound(runs):
    (rob, mj, ex), (_, mj_f, ex_f) = runs
    d1, df = evm.compare(mj, ex), evm.compare(mj_f, ex_f)
    print(f"max |q_mujoco - q_exudyn|: 1 ms {d1.max():.2e} rad, {evm.FINE_SUBSTEPS} substeps {df.max():.2e} rad")
    assert mj.badqacc == 0 and np.isfinite(ex.q).all()
    assert d1.max() <= evm.BOUND_1MS
    assert df.max() <= evm.BOUND_FINE


def test_difference_is_integration_error(runs):
    # First order: 10x smaller physics step -> ~10x smaller difference. A modelling difference
    # (inertia transform, armature, gravity) would stay as the step shrinks.
    (_, mj, ex), (_, mj_f, ex_f) = runs
    ratio = evm.compare(mj_f, ex_f).max() / evm.compare(mj, ex).max()
    print(f"difference ratio fine / 1 ms: {ratio:.3f}")
    assert ratio <= evm.CONVERGENCE_RATIO_BOUND


def test_exudyn_plant_holds_under_fmu_gravity_compensation(runs):
    # The first 2 s are a hold at Q_A: exudyn's gravity equals the FMU's G0 (Rust model).
    (_, mj, ex), _ = runs
    hold = ex.t < 2.0
    err = np.abs(ex.q[hold] - ex.q_ref[hold]).max()
    print(f"exudyn hold error {err:.2e} rad")
    assert err <= 1e-9


def test_exudyn_detects_a_wrong_armature(pd_fmu):
    """The comparison can fail: the exudyn plant without armature tracks visibly differently."""
    rob = robot.load(paths.robot_file("wam"))
    doc = dict(rob.raw, joints=[dict(j, armature=0.0) for j in rob.raw["joints"]])
    bare = robot.parse(doc)
    _, q_ref, qd_ref = evm.wam_pd.reference(evm.H)
    with evm.cosim.open_pd(pd_fmu, "no_armature", rob, "wam", [0.0, 0.0, 0.0]) as fmu:
        ex = exudyn_plant.run(bare, fmu, evm.wam_pd.Q_A, q_ref[:3001], qd_ref[:3001])
    _, mj, _ = evm.simulate(1)
    diff = np.abs(ex.q - mj.q[:3001]).max()
    print(f"exudyn without armature vs MuJoCo with: {diff:.2e} rad")
    # Measured 1.0e-4 rad: 14x the with-armature difference (7.1e-6), 5x the bound.
    assert diff > 3 * evm.BOUND_1MS


def test_rotated_base_is_refused():
    rob = robot.load(paths.robot_file("lwr4"))
    doc = dict(rob.raw, base={"xyz": [0.0, 0.0, 0.0], "rpy": [0.0, 0.3, 0.0]})
    with pytest.raises(NotImplementedError, match="translated base only"):
        exudyn_plant.build(robot.parse(doc), np.zeros(7))
