"""The experiment protocol: an experiment is one module in `experiments/` (plus one line in
`experiments.REGISTRY`) with

    NAME: str                                   # target/report/<NAME>/
    def run(out_dir: Path, quick: bool) -> Result

`run` writes its figures into out_dir and returns a Result: the metrics (written as results.json, the
report's headline numbers among them), the figure file names and the checks (named pass/fail of the
claims it asserts). `quick` is the reduced form the main job runs by default (`cargo xtask validate`);
`quick=False` is the full study (`cargo xtask validate --full`). Both forms assert the same claims.

`main(module)` is the command line of one experiment:
    .venv/bin/python -m skillfmu_validation.experiments.<name> [--full] [--out DIR]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType

from . import paths


@dataclass
class Result:
    name: str
    metrics: dict  # results.json
    figures: list[str] = field(default_factory=list)
    checks: dict[str, bool] = field(default_factory=dict)
    wall_s: float = 0.0

    @property
    def passed(self) -> bool:
        return bool(self.checks) and all(self.checks.values())

    @property
    def failed_checks(self) -> list[str]:
        return [k for k, ok in self.checks.items() if not ok]


def finish(name: str, out_dir: Path, metrics: dict, checks: dict[str, bool], quick: bool) -> Result:
    """Writes out_dir/results.json (the metrics, the form that ran and the checks) and returns the Result.
    The figures are the metrics' "figures" list (the report shows them in that order)."""
    if not checks:
        raise ValueError(f"{name}: an experiment must assert at least one check")
    checks = {k: bool(v) for k, v in checks.items()}
    metrics = {**metrics, "form": "quick" if quick else "full", "checks": checks, "passed": all(checks.values())}
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "results.json").write_text(json.dumps(metrics, indent=2, default=float) + "\n")
    return Result(name, metrics, list(metrics.get("figures", [])), checks)


def run_timed(module: ModuleType, out_dir: Path, quick: bool) -> Result:
    t0 = time.perf_counter()
    res = module.run(out_dir, quick)
    res.wall_s = time.perf_counter() - t0
    return res


def summary_line(res: Result) -> str:
    state = "passed" if res.passed else f"FAILED ({', '.join(res.failed_checks)})"
    return f"[{res.name}] {state} in {res.wall_s:.1f} s"


def main(module: ModuleType, argv: list[str] | None = None) -> int:
    from . import report

    ap = argparse.ArgumentParser(description=(module.__doc__ or module.NAME).split("\n")[0])
    ap.add_argument("--full", action="store_true", help="the full study (default: the quick form)")
    ap.add_argument("--out", type=Path, default=None, help=f"output directory (default target/report/{module.NAME})")
    args = ap.parse_args(sys.argv[1:] if argv is None else argv)
    res = run_timed(module, args.out or paths.REPORT_DIR / module.NAME, quick=not args.full)
    if args.out is None:
        report.write_index()
    print(summary_line(res), flush=True)
    return 0 if res.passed else 1
