"""Shared fixtures for the Python test-suite (run from the repo root: .venv/bin/python -m pytest tests/python).

The validation package (validation/, installed editable into .venv by `cargo xtask venv`) gives the
tests the same plant, co-simulation and robot loader as the experiments.
Tests that need a packaged .fmu FAIL (not skip) when target/fmu/ does not hold it: a missing build must
not look like a green run. `fmu_file(model)` is the one way a test gets an FMU.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from skillfmu_validation import mjcf, paths, robot

NO_FMU = "no-fmu-built"


def built_fmus() -> list[Path]:
    return sorted(paths.FMU_DIR.glob("*.fmu"))


def pytest_generate_tests(metafunc):
    if "fmu_path" in metafunc.fixturenames:
        fmus = built_fmus()
        metafunc.parametrize("fmu_path", fmus or [NO_FMU], ids=[p.stem for p in fmus] or [NO_FMU], indirect=True)


@pytest.fixture
def fmu_path(request) -> Path:
    """Every built .fmu in turn (tests that hold for any FMU)."""
    if request.param == NO_FMU:
        pytest.fail(f"no .fmu files in {paths.FMU_DIR}; build them with `cargo xtask fmus`")
    return request.param


@pytest.fixture(scope="session")
def fmu_file():
    """fmu_file("PdBaseline") -> target/fmu/PdBaseline.fmu; fails the test when it is not built."""

    def get(model: str) -> Path:
        p = paths.fmu_file(model)
        if not p.is_file():
            pytest.fail(f"{p} is not built; run `cargo xtask fmus`")
        return p

    return get


@pytest.fixture
def pd_fmu(fmu_file) -> Path:
    return fmu_file("PdBaseline")


@pytest.fixture(scope="session")
def wam() -> robot.Robot:
    return robot.load(paths.robot_file("wam"))


@pytest.fixture(scope="session")
def wam_xml(wam) -> str:
    return mjcf.generate(wam)


@pytest.fixture(scope="session")
def wam_model(wam_xml):
    import mujoco

    return mujoco.MjModel.from_xml_string(wam_xml)
