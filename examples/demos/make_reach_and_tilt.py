"""Writes reach_and_tilt.csv: the example skill packed into target/fmu/CartesianDmp.fmu.

A synthetic demonstration (not recorded): a 2 s minimum-jerk reach of 25 cm forward, 5 cm left (on a
5 cm sideways arc) and 10 cm down, a 90 deg tilt about the tool's y axis, and a translational stiffness that softens mid-motion
(400 -> 250 -> 400 N/m) with constant rotational stiffness. Deterministic; run with
`python3 examples/demos/make_reach_and_tilt.py` (standard library only).
"""

import math
from pathlib import Path

N, T = 1001, 2.0
rows = ["t,x,y,z,qw,qx,qy,qz,k_x,k_y,k_z,k_rx,k_ry,k_rz"]
for k in range(N):
    t = T * k / (N - 1)
    u = t / T
    s = u**3 * (10 - 15 * u + 6 * u * u)  # minimum-jerk progress 0 -> 1
    x, y, z = 0.45 + 0.25 * s, 0.05 * math.sin(math.pi * s) + 0.05 * s, 0.40 - 0.10 * s
    half = 0.5 * (math.pi / 2) * s  # rotation about y by 90 deg * s
    qw, qx, qy, qz = math.cos(half), 0.0, math.sin(half), 0.0
    soft = 400.0 - 150.0 * math.sin(math.pi * s)
    rows.append(",".join(repr(v) for v in (t, x, y, z, qw, qx, qy, qz, soft, soft, 400.0, 20.0, 20.0, 20.0)))
Path(__file__).with_name("reach_and_tilt.csv").write_text("\n".join(rows) + "\n")
