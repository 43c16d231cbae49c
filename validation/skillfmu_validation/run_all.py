"""Run the default validation experiments, then write the report; non-zero exit if any fails.

PYTHONPATH=validation .venv/bin/python -m skillfmu_validation.run_all
"""

from __future__ import annotations

import sys
import traceback

from . import bench_pinocchio, report
from .experiments import (
    admittance_contact,
    admittance_ftc_circle,
    admittance_robustness,
    exudyn_vs_mujoco,
    gravity_hold,
    kinesthetic_refinement,
    lasa_reproduction,
    peg_in_hole_assembly,
    pouring_skill,
    rig_hold_track,
    symmetric_rl,
    wam_pd,
)

# Each writes target/report/<name>/ (benchmarks: target/report/benchmarks/); seconds to a minute each,
# except symmetric_rl (the full REPS campaign, ~17 min on this 2-core machine).
EXPERIMENTS = {
    "wam_pd": wam_pd.main,
    "gravity_hold": gravity_hold.main,
    "rig_hold_track": rig_hold_track.main,
    "exudyn_vs_mujoco": exudyn_vs_mujoco.main,
    "bench_pinocchio": bench_pinocchio.main,
    # skill CLI (target/release/skillfmu): LASA 30 shapes ~35 s, pouring ~3 s
    "lasa_reproduction": lasa_reproduction.main,
    "pouring_skill": pouring_skill.main,
    # AdmittanceFtc vs PdBaseline on the seed 002 circle, WAM + LWR-4, perturbed plants: ~15 s
    "admittance_ftc_circle": lambda: admittance_ftc_circle.main([]),
    # the same circle with sensor noise on q, qd and the wrench, 3 seeds x 2 k_inf: ~15 s
    "admittance_robustness": admittance_robustness.main,
    "admittance_contact": admittance_contact.main,  # CartesianDmp -> AdmittanceFtc, 10 N push: ~2 s
    # BimanualDmp driven by an operator's speed factor, 3 refinement cycles (§D.2-D.3): ~35 s
    "kinesthetic_refinement": kinesthetic_refinement.main,
    "peg_in_hole_assembly": lambda: peg_in_hole_assembly.main([]),  # BimanualImpedance, 4 misalignments: ~30 s
    # DL/SL/RSL REPS on the two-WAM rig through Dask, 8 cases x 10 seeds x 30 iterations: ~15-25 min
    "symmetric_rl": lambda: symmetric_rl.main([]),
}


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
