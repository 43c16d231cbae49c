"""Run the default validation experiments, then write the report; non-zero exit if any fails.

    PYTHONPATH=validation .venv/bin/python -m skillfmu_validation.run_all
"""
from __future__ import annotations

import sys
import traceback

from . import report
from .experiments import wam_pd

EXPERIMENTS = {"wam_pd": wam_pd.main}


def main() -> int:
    failed = []
    for name, fn in EXPERIMENTS.items():
        try:
            rc = fn()
        except Exception:  # report every experiment, then fail
            traceback.print_exc()
            rc = 1
        if rc != 0:
            failed.append(name)
    report.write_index()
    if failed:
        print(f"FAILED: {', '.join(failed)}", file=sys.stderr)
        return 1
    print("all experiments passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
