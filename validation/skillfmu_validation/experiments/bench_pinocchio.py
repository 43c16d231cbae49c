"""Pinocchio's rnea and crba per call from Python on 1000 random WAM and LWR-4 states (issue 3 item 7:
the reference for the Rust criterion numbers, compared separately).

Method: the models are loaded from the URDF of urdf.py (armature set). For each of R repetitions, a
Python loop over the 1000 pre-built states calls the function once per state; the same loop with
a no-op call of the same arity (`_noop(model, data, q, v, a)`) is timed alongside and subtracted,
which removes the loop, indexing and Python-call overhead but not pybind11's argument conversion
(that is part of calling Pinocchio from Python, and is reported as such). Per-call time =
(t_loop - t_empty) / 1000; the median over R repetitions is reported, with the raw loop median
for reference. States: crosscheck.random_states (q uniform within the limits, v ~ N(0, 1), a ~ N(0, 9)).

Quick form: 5 repetitions instead of 21 (a median of fewer samples, same claim: every median time is finite
and positive).

    .venv/bin/python -m skillfmu_validation.experiments.bench_pinocchio [--full]
"""

from __future__ import annotations

import platform
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin

from .. import crosscheck, experiment, paths, urdf
from .. import robot as robot_mod

NAME = "bench_pinocchio"
STATES = 1000
REPEATS = 21
REPEATS_QUICK = 5


def _noop(*_args):
    return None


def _time(fn, args) -> float:
    t0 = time.perf_counter()
    for a in args:
        fn(*a)
    return time.perf_counter() - t0


def bench(name: str, repeats: int = REPEATS) -> dict:
    rob = robot_mod.load(paths.robot_file(name))
    model, _ = urdf.load_pinocchio(rob)
    data = model.createData()
    q, v, a = crosscheck.random_states(rob, STATES, 7000 + len(name))
    # Contiguous float64 copies so no state pays a conversion the others do not.
    q, v, a = ([np.ascontiguousarray(x[i]) for i in range(STATES)] for x in (q, v, a))
    cases = {
        "rnea": (pin.rnea, [(model, data, q[i], v[i], a[i]) for i in range(STATES)]),
        "crba": (pin.crba, [(model, data, q[i]) for i in range(STATES)]),
    }
    out = {}
    for label, (fn, args) in cases.items():
        _time(fn, args)  # warm-up
        per_call, raw = [], []
        for _ in range(repeats):
            t_fn = _time(fn, args)
            t_empty = _time(_noop, args)
            per_call.append((t_fn - t_empty) / STATES)
            raw.append(t_fn / STATES)
        out[label] = {
            "median_us_per_call": float(np.median(per_call) * 1e6),
            "min_us_per_call": float(np.min(per_call) * 1e6),
            "median_us_per_call_incl_loop": float(np.median(raw) * 1e6),
        }
        print(
            f"pinocchio {name:5s} {label}: {out[label]['median_us_per_call']:.3f} us/call "
            f"(loop overhead subtracted; {out[label]['median_us_per_call_incl_loop']:.3f} with it)",
            flush=True,
        )
    return out


def run(out_dir: Path, quick: bool) -> experiment.Result:
    repeats = REPEATS_QUICK if quick else REPEATS
    result = {
        "method": __doc__.split("Method: ")[1].split("\n\n")[0].replace("\n", " "),
        "states": STATES,
        "repeats": repeats,
        "pinocchio": pin.__version__,
        "python": platform.python_version(),
        "machine": platform.machine(),
        "robots": {name: bench(name, repeats) for name in ("wam", "lwr4")},
    }
    # The min of (loop - empty loop) can be negative on a loaded machine; the medians cannot be, unless broken.
    medians = [c["median_us_per_call"] for r in result["robots"].values() for c in r.values()]
    return experiment.finish(
        NAME, out_dir, result, {"median_times_finite_positive": all(0 < t < 1e6 for t in medians)}, quick
    )


if __name__ == "__main__":
    sys.exit(experiment.main(sys.modules[__name__]))
