"""Deterministic inputs of the JointQuintic regression cases (docs/methods.md §I.8: no inputs, the quintic is
fixed by its parameters). Usage and recording: tests/regression/README.md.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import case_inputs as ci  # noqa: E402
import numpy as np  # noqa: E402

# wam_pd's poses Q_A -> Q_B (validation/skillfmu_validation/experiments/wam_pd.py)
Q_A = [0.0, -0.6, 0.0, 1.8, 0.0, 0.4, 0.0]
Q_B = [0.7, 0.4, -0.6, 1.2, -1.0, -0.5, 0.8]


def vector_params(name: str, values) -> dict:
    return {f"{name}[{i + 1}]": v for i, v in enumerate(values)}


def wam_move():
    """wam_pd's move: hold Q_A until 2 s, minimum jerk to Q_B over 3 s, hold; 6 s at 10 ms (600 steps)."""
    t = ci.grid(0.01, 600)
    return t, {}, {**vector_params("q_start", Q_A), **vector_params("q_goal", Q_B), "t_start": 2.0, "duration": 3.0}


def late_start_variable_steps():
    """Started at t0 = 1 s (setupExperiment) with steps of 3, 7 and 11 ms in turn, the move from 1.2 s over
    0.5 s (starts and ends between communication points): 500 steps."""
    t = np.round(1.0 + ci.steps([0.003, 0.007, 0.011], 500), 12)
    q_goal = [-0.5, 0.25, 1.0, -1.5, 0.75, -0.25, 2.0]
    return t, {}, {**vector_params("q_start", Q_B), **vector_params("q_goal", q_goal), "t_start": 1.2, "duration": 0.5}


if __name__ == "__main__":
    ci.main({"wam_move": wam_move, "late_start_variable_steps": late_start_variable_steps})
