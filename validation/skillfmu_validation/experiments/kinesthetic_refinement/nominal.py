"""Kinesthetic refinement: the constants, the nominal relative path (demonstration table) with its
lateral detour, and its encoding with `skillfmu learn dmp`."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ... import geometry as geo
from ... import peg_in_hole as ph
from ... import skills
from ...trajectories import min_jerk

NAME = "kinesthetic_refinement"
STANDOFF = 0.100  # m, peg tip before the tube mouth at the start
DEPTH = 0.025  # m, final depth of the peg tip in the bore
T_DEMO = 5.0  # s, duration of the demonstration (tau)
DT_DEMO = 0.01  # s, demonstration sample period (the D.3 table)
OFFSET = 0.008  # m, lateral detour of the nominal (p_r,y)
BUMP_CENTRE = 0.050  # m, tip distance before the mouth of the detour's centre
BUMP_HALF = 0.040  # m, half width (support 10 ... 90 mm)
SEG_MARGIN = 0.005  # m, the pushed segment extends this far beyond the detour's support
SEG_RAMP = 0.15  # s (demo time), operator lateral gain ramp at the segment ends, inside it
ZETA = 0.8  # §D.3 update rate (seed 004 §V)
K1 = 4.0  # 1/N, §D.2: nu = 1 at 0.25 N along the path
NU_MAX = 1.5
NU_UPDATE_MIN = 0.2  # §D.3 uses only samples where |nu| is at least this
DEBUG = False
# BimanualDmp's speed-input filter (docs/methods.md §D.1): nu is already low-passed here (TAU_F), so the FMU's
# filter only makes the held input continuous with its derivative; 2 ms. Measured: the FMU default 10 ms
# delays the direction changes so that the nominal jumps by 0.32 mm at the last swap (2 ms: 0.245, held: 0.216;
# with the corrected §E.6 posture term; before it 0.24 / 0.18 / 0.17).
NU_FILTER = 0.002  # s
T_SWAP_SETTLE = 0.3  # s after a model swap not used by §D.3 (the robot settles onto the new nominal)
NU_SWITCH = 0.02  # |nu| beyond which a sign change counts as a direction change
NU_FWD, NU_BWD = 1.0, -0.8
NU_END = 0.3  # operator slows down towards the end of the path
T_RAMP = 0.6  # s, operator's nu_des changes: first-order lag of T_RAMP / 4
TAU_F = 0.010  # s, F/T low-pass (docs/methods.md §E.5 note)
K_H = 1000.0  # N/m, operator's lateral spring towards the hole axis
F_LAT_MAX = 15.0  # N
N_CYCLES = 3
PROBE_F = 8.0  # N, final pass: lateral probe at arm 1's wrist in the bore
PROBE_FREQ = 2.0  # rev/s
PROBE_RAMP = 0.1  # s
NU_PROBE = 0.5  # operator's speed in the bore during the final pass
T_SETTLE = 0.3  # s after the end of the path before a run stops
TOL_SEGMENT = 0.0005  # m, asserted: pushed segment within this of the hole axis after 3 cycles
TOL_OUTSIDE_LAT = 0.0003  # m, asserted: lateral change outside the pushed segment
SIGMA_BASIS = 30


# ---------------------------------------------------------------- geometry of the nominal


def tip_distance(t):
    """Nominal distance of the peg tip before the tube mouth (negative: inside), demo time t."""
    return STANDOFF - (STANDOFF + DEPTH) * min_jerk(np.asarray(t, float) / T_DEMO).s


def time_at_distance(dist: float) -> float:
    tt = np.linspace(0, T_DEMO, 200001)
    return float(tt[np.argmin(np.abs(tip_distance(tt) - dist))])


T_SEG0 = time_at_distance(BUMP_CENTRE + BUMP_HALF + SEG_MARGIN)  # pushed segment, demo time
T_SEG1 = time_at_distance(BUMP_CENTRE - BUMP_HALF - SEG_MARGIN)


def bump(dist):
    u = (np.asarray(dist, float) - BUMP_CENTRE) / BUMP_HALF
    return np.where(np.abs(u) < 1, 0.5 * OFFSET * (1 + np.cos(np.pi * u)), 0.0)


def segment_mask(t):
    t = np.asarray(t, float)
    return (t >= T_SEG0) & (t <= T_SEG1)


@dataclass
class Table:
    """The nominal trajectory as demonstration samples (flange poses per arm, world frame)."""

    t: np.ndarray
    p1: np.ndarray
    q1: np.ndarray
    p2: np.ndarray
    q2: np.ndarray

    def copy(self) -> Table:
        return Table(*(np.array(a) for a in (self.t, self.p1, self.q1, self.p2, self.q2)))

    def rel(self) -> np.ndarray:
        """p_r (§E.1, arm 2's hole frame) per sample."""
        return np.array(
            [
                ph.absolute_relative(a, b, c, ph.hole_frame(d))["p_r"]
                for a, b, c, d in zip(self.p1, self.q1, self.p2, self.q2)
            ]
        )

    def rel_tangent(self) -> np.ndarray:
        """Forward unit tangent of p_r (nu = 1 velocity direction); where the speed is ~0 (the ends)
        the nearest defined direction."""
        v = np.gradient(self.rel(), self.t, axis=0)
        n = np.linalg.norm(v, axis=1)
        ok = n > 1e-4 * n.max()
        idx = np.arange(len(n))
        good = idx[ok]
        nearest = good[np.abs(idx[:, None] - good[None, :]).argmin(axis=1)]
        return v[nearest] / n[nearest][:, None]


def nominal_table(init: ph.InitialConfiguration) -> Table:
    c = init.coords
    t = np.arange(0.0, T_DEMO + 0.5 * DT_DEMO, DT_DEMO)
    pr = np.tile(c["p_r"], (len(t), 1))
    dist = tip_distance(t)
    pr[:, 2] = c["p_r"][2] - (STANDOFF - dist)
    pr[:, 1] += bump(dist)
    Ra = geo.quat_to_mat(c["q_a"])
    p1 = c["p_a"] - 0.5 * pr @ Ra.T
    p2 = c["p_a"] + 0.5 * pr @ Ra.T
    q1 = np.tile(c["q_a"], (len(t), 1))  # q_r = 1: q1 = q_a, hole frame = q_a
    q2 = np.tile(geo.quat_mul(c["q_a"], geo.quat_conj(ph.HOLE_OFFSET)), (len(t), 1))
    return Table(t, p1, q1, p2, q2)


def _sign_continuous(q: np.ndarray) -> np.ndarray:
    q = np.array(q)
    for i in range(1, len(q)):
        if q[i] @ q[i - 1] < 0:
            q[i] = -q[i]
    return q


def encode(table: Table, out_dir: Path, tag: str) -> Path:
    """Demonstration CSVs of the table and `skillfmu learn bimanual`; returns the model path."""
    out_dir.mkdir(parents=True, exist_ok=True)
    files = []
    for side, p, q in (("L", table.p1, table.q1), ("R", table.p2, table.q2)):
        q = _sign_continuous(q)
        cols = {"x": p[:, 0], "y": p[:, 1], "z": p[:, 2], "qw": q[:, 0], "qx": q[:, 1], "qy": q[:, 2], "qz": q[:, 3]}
        files.append(skills.write_demo(out_dir / f"{tag}_{side}.csv", table.t, cols))
    model = out_dir / f"{tag}_model.json"
    skills.run(
        [
            "learn",
            "bimanual",
            "--left",
            files[0],
            "--right",
            files[1],
            "--offset",
            ",".join(f"{v:g}" for v in ph.HOLE_OFFSET),
            "--out",
            model,
        ]
    )
    return model
