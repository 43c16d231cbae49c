"""Writes symmetric_reach/arm{1,2}_{01..08}.csv: the example skill packed into SymmetricProMp.fmu.

A synthetic plane-symmetric two-arm demonstration set (not recorded), seed 000 style, in the frame of
the two-WAM rig (robots/rig_wam2.json: bases at y = +0.4 and -0.4 m): arm 1 reaches from beside its
base towards the middle, over a 6 cm bump, and arm 2 mirrors it about the plane y = 0
(n = (0, 1, 0) pointing to arm 1, d = 0; docs/methods.md H.2). Each of the 8 demonstrations adds a
smooth random deformation (about 1 cm) to arm 1; arm 2 is the exact mirror image of its partner
plus 0.3 mm white noise on both arms, so the pair is symmetric up to sensor noise. 4 s at 50 Hz.
Deterministic (random.Random(2026)); `python3 examples/demos/make_symmetric_reach.py`
(standard library only).
"""

import math
import random
from pathlib import Path

N, T, K = 201, 4.0, 8
NOISE, VAR = 3e-4, 0.01
rng = random.Random(2026)
out = Path(__file__).resolve().parent / "symmetric_reach"
out.mkdir(exist_ok=True)


def mj(u):
    return u**3 * (10 - 15 * u + 6 * u * u)


def base(s):
    u = mj(s)
    return (0.40 + 0.15 * u, 0.35 - 0.25 * u, 0.30 + 0.15 * u + 0.06 * math.sin(math.pi * s))


for k in range(1, K + 1):
    a = [VAR * rng.gauss(0, 1) for _ in range(3)]
    b = [VAR * rng.gauss(0, 1) for _ in range(3)]
    rows1, rows2 = ["t,x,y,z"], ["t,x,y,z"]
    for i in range(N):
        s = i / (N - 1)
        p = [x + a[d] * math.sin(math.pi * s) + b[d] * math.sin(2 * math.pi * s) ** 2 for d, x in enumerate(base(s))]
        q = [p[0], -p[1], p[2]]  # reflection about y = 0
        t = T * s
        rows1.append(f"{t!r}," + ",".join(repr(x + NOISE * rng.gauss(0, 1)) for x in p))
        rows2.append(f"{t!r}," + ",".join(repr(x + NOISE * rng.gauss(0, 1)) for x in q))
    (out / f"arm1_{k:02d}.csv").write_text("\n".join(rows1) + "\n")
    (out / f"arm2_{k:02d}.csv").write_text("\n".join(rows2) + "\n")
print(f"wrote {2 * K} files to {out}")
