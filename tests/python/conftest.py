"""Shared fixtures for the Python test-suite (run from the repo root: .venv/bin/python -m pytest tests/python).

The validation package lives in validation/ and is not installed; it is put on sys.path here so
tests and experiments use the same plant, co-simulation and robot loader.
Tests that need a packaged .fmu FAIL (not skip) when target/fmu/ holds none: a missing build must
not look like a green run.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "validation"))

from skillfmu_validation import mjcf, paths, robot  # noqa: E402

NO_FMU = "no-fmu-built"


def built_fmus() -> list[Path]:
    return sorted(paths.FMU_DIR.glob("*.fmu"))


def pytest_generate_tests(metafunc):
    if "fmu_path" in metafunc.fixturenames:
        fmus = built_fmus()
        metafunc.parametrize("fmu_path", fmus or [NO_FMU], ids=[p.stem for p in fmus] or [NO_FMU], indirect=True)


@pytest.fixture
def fmu_path(request) -> Path:
    if request.param == NO_FMU:
        pytest.fail(f"no .fmu files in {paths.FMU_DIR}; build them with `cargo xtask fmus`")
    return request.param


@pytest.fixture
def pd_fmu() -> Path:
    p = paths.fmu_file("PdBaseline")
    if not p.is_file():
        pytest.fail(f"{p} is not built; run `cargo xtask fmus`")
    return p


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
