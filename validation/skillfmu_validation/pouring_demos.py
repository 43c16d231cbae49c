"""Four synthetic demonstrations of a water-pouring skill in the style of seed 002 §5.2 (position,
a large tilt of the orientation, raw 8-channel sEMG at the MYO armband's 200 Hz).

Not human data: a generator with fixed seeds, so that the test is reproducible and every number in it
is known. Each demonstration i (normalised time s ∈ [0, 1], time warp s(u) = u + a_i sin(2πu)/(2π)
with |a_i| ≤ 0.15, duration T_i = 4 s · (1 ± 8 %)):

- **Position** (m): a reach from the start p₀ (≈ (0.40, −0.15, 0.20)) towards the cup with a lift
  (minimum-jerk, s ∈ [0, 0.45]), then a 3 cm advance during the pour, still at the end (last 10 %).
- **Orientation**: q(s) = exp(½ θ(s) a) * q₀, q₀ a 20° yaw, the tilt axis a horizontal (the base
  x-axis turned by a few degrees of yaw per demonstration), θ rising to θ_max ≈ 120° (±6°) over
  s ∈ [0.15, 0.45], held (the pour), and brought back partly to θ_end ≈ 45° (±5°) over [0.6, 0.9].
- **sEMG** (8 channels): raw = envelope · N(0, 1) · √(π/2) (so that E|raw| = envelope), envelope
  = baseline 0.01 + gain_c · amplitude_i · A(s), A rising over s ∈ [0.12, 0.30] and falling over
  [0.62, 0.80] — the tutor stiffens the arm while holding the tilted bottle.
- Small offsets of start and end (≤ 1 cm), lift height 8 cm ± 1 cm.

`stiffness_g` is an independent numpy implementation of docs/methods.md §G (rectified moving average,
κ̄ = κ/max κ, c_κ, k) used only to draw the demonstrations' stiffness; the CLI does its own.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import skills
from .trajectories import min_jerk

FS = 200.0  # Hz (MYO armband, seed 002 §5)
T_NOMINAL = 4.0  # s
N_DEMOS = 4
N_EMG = 8
SEED = 20020502  # fixed: seed 002, §5.2
K_MIN = np.array([200.0, 200.0, 200.0, 10.0, 10.0, 10.0])  # seed 002 §5.2
K_MAX = np.array([500.0, 500.0, 500.0, 20.0, 20.0, 20.0])
ETA = 15.0
WINDOW = 40  # samples (0.2 s at 200 Hz), the CLI's default
EMG_OPTIONS = {"window": WINDOW, "eta": ETA, "kmin": K_MIN, "kmax": K_MAX}
Q0 = np.array([np.cos(np.radians(10.0)), 0.0, 0.0, np.sin(np.radians(10.0))])  # 20° yaw


@dataclass
class PourDemo:
    t: np.ndarray  # (n,)
    p: np.ndarray  # (n, 3) m
    q: np.ndarray  # (n, 4) w, x, y, z
    emg: np.ndarray  # (n, 8)
    tilt: np.ndarray  # (n,) rad, the generating tilt angle θ
    axis: np.ndarray  # (3,) the tilt axis


# The demonstrations keep their own quaternion arithmetic (not geometry's scipy one): the pouring study's
# headline numbers move by up to 70 % (orientation error at tau) under last-ulp changes of its demos.
def qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    return np.stack(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ],
        axis=-1,
    )


def axis_angle_quat(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    angle = np.asarray(angle, float)[..., None]
    return np.concatenate([np.cos(angle / 2), np.sin(angle / 2) * axis], axis=-1)


def generate(seed: int = SEED, n_demos: int = N_DEMOS) -> list[PourDemo]:
    rng = np.random.default_rng(seed)
    gains = rng.uniform(0.6, 1.0, N_EMG)  # per channel (same armband placement for all demos)
    out = []
    for _ in range(n_demos):
        T = T_NOMINAL * (1 + rng.uniform(-0.08, 0.08))
        n = int(round(T * FS)) + 1
        t = np.arange(n) / FS
        u = t / t[-1]
        a = rng.uniform(-0.15, 0.15)
        s = u + a * np.sin(2 * np.pi * u) / (2 * np.pi)
        p0 = np.array([0.40, -0.15, 0.20]) + rng.uniform(-0.01, 0.01, 3)
        p1 = np.array([0.55, 0.05, 0.32]) + rng.uniform(-0.01, 0.01, 3)
        lift = 0.08 + rng.uniform(-0.01, 0.01)
        reach = min_jerk(s / 0.45).s[:, None]
        p = p0 + reach * (p1 - p0)
        p[:, 2] += lift * 4 * reach[:, 0] * (1 - reach[:, 0])  # an arc over the reach
        p[:, 0] += 0.03 * min_jerk((s - 0.45) / 0.35).s
        th_max = np.radians(120.0 + rng.uniform(-6, 6))
        th_end = np.radians(45.0 + rng.uniform(-5, 5))
        theta = th_max * min_jerk((s - 0.15) / 0.30).s - (th_max - th_end) * min_jerk((s - 0.60) / 0.30).s
        phi = np.radians(rng.uniform(-3, 3))
        axis = np.array([np.cos(phi), np.sin(phi), 0.0])
        q = qmul(axis_angle_quat(axis, theta), np.broadcast_to(Q0, (n, 4)))
        activation = min_jerk((s - 0.12) / 0.18).s - min_jerk((s - 0.62) / 0.18).s
        amp = rng.uniform(0.8, 1.2)
        envelope = 0.01 + amp * gains[None, :] * activation[:, None]
        emg = envelope * rng.standard_normal((n, N_EMG)) * np.sqrt(np.pi / 2)
        out.append(PourDemo(t, p, q, emg, theta, axis))
    return out


def write(demos: list[PourDemo], directory: Path) -> list[Path]:
    paths = []
    for i, d in enumerate(demos):
        cols = {
            "x": d.p[:, 0],
            "y": d.p[:, 1],
            "z": d.p[:, 2],
            "qw": d.q[:, 0],
            "qx": d.q[:, 1],
            "qy": d.q[:, 2],
            "qz": d.q[:, 3],
        }
        cols.update({f"emg{c + 1}": d.emg[:, c] for c in range(N_EMG)})
        paths.append(skills.write_demo(Path(directory) / f"pour_demo{i + 1}.csv", d.t, cols))
    return paths


def stiffness_g(emg: np.ndarray, window: int = WINDOW, eta: float = ETA, k_min=K_MIN, k_max=K_MAX) -> np.ndarray:
    """docs/methods.md §G from raw sEMG (n × D) → k (n × 6); the first W−1 samples average what exists."""
    a = np.abs(emg)
    c = np.cumsum(a, axis=0)
    n = len(a)
    env = np.empty_like(a)
    for k in range(n):
        lo = max(0, k - window + 1)
        env[k] = (c[k] - (c[lo - 1] if lo > 0 else 0.0)) / (k - lo + 1)
    kappa = env.mean(axis=1)
    kb = kappa / kappa.max()
    ck = (1 - np.exp(-eta * kb)) / (1 + np.exp(-eta * kb))
    return ck[:, None] * (np.asarray(k_max) - np.asarray(k_min)) + np.asarray(k_min)
