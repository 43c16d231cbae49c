"""Run every registered experiment (quick form by default, `--full` for the full studies), then write
the report from their results; non-zero exit if any check fails.

    .venv/bin/python -m skillfmu_validation.run_all [--full] [--only NAME ...]
"""

from __future__ import annotations

import argparse
import importlib
import sys
import traceback

from . import experiment, paths, report
from .experiments import REGISTRY


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--full", action="store_true", help="the full studies (default: every quick form)")
    ap.add_argument("--only", nargs="+", choices=REGISTRY, metavar="NAME", help="run these experiments only")
    args = ap.parse_args(sys.argv[1:] if argv is None else argv)
    results, failed = [], []
    for name in args.only or REGISTRY:
        module = importlib.import_module(f".experiments.{name}", __package__)
        print(f"[{name}] {'full' if args.full else 'quick'} form", flush=True)
        try:
            res = experiment.run_timed(module, paths.REPORT_DIR / module.NAME, quick=not args.full)
        except Exception:  # report every experiment, then fail
            traceback.print_exc()
            failed.append(name)
            continue
        print(experiment.summary_line(res), flush=True)
        results.append(res)
        if not res.passed:
            failed.append(name)
    report.write_index(results)
    for res in results:
        print(f"  {res.name:24s} {res.wall_s:7.1f} s  {'passed' if res.passed else 'FAILED'}")
    if failed:
        print(f"FAILED: {', '.join(failed)}", file=sys.stderr)
        return 1
    print("all experiments passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
