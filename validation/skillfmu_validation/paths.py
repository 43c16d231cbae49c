"""Repository locations, resolved from this file so the package works from any working directory."""

import os
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
ROBOTS = REPO / "robots"
# SKILLFMU_FMU_DIR lets the tests and experiments run against .fmu files built elsewhere.
FMU_DIR = Path(os.environ.get("SKILLFMU_FMU_DIR", REPO / "target" / "fmu"))
REPORT_DIR = REPO / "target" / "report"


def robot_file(name: str) -> Path:
    return ROBOTS / f"{name}.json"


def fmu_file(model: str) -> Path:
    return FMU_DIR / f"{model}.fmu"
