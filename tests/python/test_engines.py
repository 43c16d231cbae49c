"""The three engines of skillfmu_validation.engines on the SSP packages of `cargo xtask ssp`:
- libcosim and the fmpy fixed-step master run the same algorithm on the same FMUs: their traces are equal
  (measured: bit for bit, max difference 0.0, on circle_reference and, over 1 s, on circle and wam_hold);
- the fixed-step engines delay a sampled controller's output by one step and a state unit's not: on
  circle_reference (CartesianDmp -> AdmittanceFtc, open loop) the skill's outputs are the same in both
  masters and the controller's torque of the lock-step master at row k is the fixed-step engines' at
  row k + 1, exactly;
- the lock-step master with the MujocoPlant FMU equals the same master with validation's Python MuJoCo
  plant (the existing experiments' master, cosim.lockstep's mj_step1 -> FMUs -> mj_step2) within the
  bound below (measured value next to it), on the circle over 2 s;
- with the Python plant, the lock-step master over pouring_contact.ssp reproduces the existing
  experiment admittance_contact's own loop (its push run) to round-off."""

from __future__ import annotations

import numpy as np
import pytest
from skillfmu_validation import paths
from skillfmu_validation.engines import fixed_step, libcosim, lockstep
from skillfmu_validation.engines.plant_python import PythonPlant

N = 7


def ssp_file(name: str):
    p = paths.REPO / "target" / "ssp" / f"{name}.ssp"
    if not p.is_file():
        pytest.fail(f"{p} is not built; run `cargo xtask ssp`")
    return p


def names(comp: str, base: str, n: int) -> list[str]:
    return [f"{comp}.{base}[{i}]" for i in range(1, n + 1)]


def max_diff(a, b, rec) -> float:
    return max(float(np.abs(a.values[r] - b.values[r]).max()) for r in rec)


OPEN_LOOP = names("dmp", "p", 3) + names("dmp", "quat", 4) + names("ftc", "tau", N) + names("ftc", "q_cmd", N)


@pytest.fixture(scope="module")
def open_loop():
    ssp = ssp_file("circle_reference")
    return {e: m.run(ssp, OPEN_LOOP) for e, m in (("libcosim", libcosim), ("fmpy", fixed_step), ("lockstep", lockstep))}


def test_libcosim_equals_fmpy_on_two_connected_fmus(open_loop):
    assert np.array_equal(open_loop["libcosim"].t, open_loop["fmpy"].t)
    assert max_diff(open_loop["libcosim"], open_loop["fmpy"], OPEN_LOOP) <= 1e-12  # measured 0.0


def test_fixed_step_engines_delay_the_controller_by_one_step(open_loop):
    fixed, lock = open_loop["fmpy"], open_loop["lockstep"]
    for r in names("dmp", "p", 3) + names("dmp", "quat", 4):
        np.testing.assert_array_equal(fixed.values[r], lock.values[r])
    for r in names("ftc", "tau", N) + names("ftc", "q_cmd", N):
        np.testing.assert_array_equal(fixed.values[r][1:], lock.values[r][:-1])
    assert max_diff(fixed, lock, names("ftc", "tau", N)) > 1e-3  # the shift is visible


CLOSED = names("plant", "q", N) + names("plant", "qd", N)


@pytest.mark.parametrize("scenario,ctrl", [("wam_hold", "pd"), ("circle", "ftc")])
def test_libcosim_equals_fmpy_in_the_closed_loop(scenario, ctrl):
    ssp = ssp_file(scenario)
    rec = CLOSED + names(ctrl, "tau", N)
    a, b = libcosim.run(ssp, rec, stop_time=1.0), fixed_step.run(ssp, rec, stop_time=1.0)
    assert max_diff(a, b, rec) <= 1e-12  # measured 0.0


def test_lockstep_with_the_plant_fmu_equals_the_python_plant_master():
    ssp = ssp_file("circle")
    rec = CLOSED + names("ftc", "tau", N)
    fmu = lockstep.run(ssp, rec, stop_time=2.0)
    py = lockstep.run(ssp, rec, stop_time=2.0, python_plant=("plant", lambda unit: PythonPlant(unit, "wam")))
    assert max_diff(fmu, py, CLOSED) <= 1e-12  # measured 1.3e-14 rad (q, qd)


def test_lockstep_over_the_pouring_package_is_admittance_contacts_own_loop(tmp_path):
    """With the Python plant (the package's scheduled push applied as that experiment applies its push)
    and the skill learned from examples/demos/pour.csv, the lock-step master over pouring_contact.ssp is
    experiments/admittance_contact.py's loop."""
    from skillfmu_validation import perturbed_plant, robot
    from skillfmu_validation.experiments import admittance_contact as contact

    m = perturbed_plant.load_model(
        robot.load(paths.robot_file("wam")), mass_scale=1.0, payload_mass=contact.BOTTLE_MASS
    )
    p0, quat0 = contact.flange_pose(m, contact.Q0)
    ex = contact.simulate(m, contact.build_dmp_fmu(tmp_path, p0, quat0), push=True)
    tr = lockstep.run(
        ssp_file("pouring_contact"),
        names("plant", "p", 3) + names("ftc", "tau", N),
        python_plant=("plant", lambda unit: PythonPlant(unit, "wam")),
    )
    # The package stops at its 5 s; the experiment runs on to its hold's end (T_END = 8 s): the first 5 s.
    # The master's last row is read after the last step, without a further exchange of inputs (the
    # experiment's row at 5 s has them: 5.7e-6 N m apart there), so the torques are compared before it.
    p, tau = tr.array("plant", "p", 3), tr.array("ftc", "tau", N)
    n = len(p)
    assert n == 5001 and len(ex["flange"]) > n
    assert np.abs(p - ex["flange"][:n]).max() <= 1e-12  # measured 8.3e-16 m
    assert np.abs(tau[:-1] - ex["tau"][: n - 1]).max() <= 1e-8  # measured 7.3e-12 N m
