"""Deterministic inputs of the SymmetricProMp regression cases (the FMU's shipped model, resources/model.json:
symmetric reach, 15 basis functions, duration 4 s, mirror plane y ≈ 0; arm 1 moves in x ∈ [0.40, 0.55],
y ∈ [0.10, 0.35], z ∈ [0.30, 0.48] m).
Usage and recording: tests/regression/README.md.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import case_inputs as ci  # noqa: E402


def mean():
    """5 s at 10 ms (500 steps): the ProMP mean to phase 1 at 4 s, then holding."""
    t = ci.grid(0.01, 500)
    return t, {"surface_override": np.zeros_like(t)}, {}


def seeded_sample():
    """A weight vector sampled with seed 7 (parameters), `duration` 4 → 3 s at 1 s (tunable column);
    4 s at 10 ms (400 steps)."""
    t = ci.grid(0.01, 400)
    return t, {"duration": ci.step_at(t, 1.0, 4.0, 3.0)}, {"sample": 1, "seed": 7}


def surface_override():
    """The model's plane until 1 s, then `surface_override` with a tilted plane, a sphere from 2 s and a
    vertical cylinder from 3 s (surface_kind is a tunable Integer column); 4.5 s at 10 ms (450 steps)."""
    t = ci.grid(0.01, 450)
    c: dict = {}
    c["surface_override"] = ci.step_at(t, 1.0, 0.0, 1.0)
    c["surface_kind"] = np.select([t < 2.0, t < 3.0], [1.0, 2.0], 3.0)
    ci.vector(c, "surface.n", ci.constant(t, [0.1, 1.0, -0.05]))
    c["surface.d"] = np.full_like(t, -0.02)
    ci.vector(c, "surface.c", np.where((t < 3.0)[:, None], [0.45, -0.2, 0.2], [0.5, -0.3, 0.0]))
    c["surface.r"] = np.where(t < 3.0, 0.45, 0.5)
    return t, c, {}


if __name__ == "__main__":
    ci.main({"mean": mean, "seeded_sample": seeded_sample, "surface_override": surface_override})
