"""Writes bimanual_left.csv / bimanual_right.csv: the example skill packed into BimanualDmp.fmu.

A synthetic two-arm demonstration (not recorded), seed 004 style: both grippers approach an object
from either side (the relative distance closes from 0.40 m to 0.30 m while the relative rotation
stays 150 deg, below the 180 deg singularity of docs/methods.md E.1), then carry it 0.20 m forward and
0.10 m up while turning the absolute orientation by 30 deg about z. 3 s, minimum-jerk, 1 kHz.
Deterministic; `python3 examples/demos/make_bimanual_carry.py` (standard library only).
"""

import math
from pathlib import Path

N, T = 3001, 3.0


def mj(u):
    u = min(max(u, 0.0), 1.0)
    return u**3 * (10 - 15 * u + 6 * u * u)


def qmul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def qaxis(axis, angle):
    n = math.sqrt(sum(a * a for a in axis))
    s = math.sin(angle / 2) / n
    return (math.cos(angle / 2), axis[0] * s, axis[1] * s, axis[2] * s)


def rotate(q, v):
    w, x, y, z = qmul(qmul(q, (0.0, *v)), (q[0], -q[1], -q[2], -q[3]))
    return (x, y, z)


rows = {"left": ["t,x,y,z,qw,qx,qy,qz"], "right": ["t,x,y,z,qw,qx,qy,qz"]}
for k in range(N):
    t = T * k / (N - 1)
    approach, carry = mj(t / 1.2), mj((t - 1.2) / 1.8)
    p_a = (0.50 + 0.20 * carry, 0.0, 0.30 + 0.10 * carry)
    q_a = qaxis((0, 0, 1), math.radians(30) * carry)
    half_gap = 0.5 * (0.40 - 0.10 * approach)
    # Grippers rotated +-75 deg about x from the absolute frame: 150 deg apart.
    for side, sign in (("left", 1.0), ("right", -1.0)):
        d = rotate(q_a, (0.0, sign * half_gap, 0.0))
        p = tuple(pa + di for pa, di in zip(p_a, d))
        q = qmul(q_a, qaxis((1, 0, 0), sign * math.radians(75)))
        rows[side].append(",".join(repr(v) for v in (t, *p, *q)))
for side in rows:
    Path(__file__).with_name(f"bimanual_{side}.csv").write_text("\n".join(rows[side]) + "\n")
