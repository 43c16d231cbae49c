"""Issue 15 item 8: DMP reproduction side by side with movement_primitives 0.9.1 (pinned in
requirements.txt), in ONE run: the 30 LASA shapes (demo 0, 50 basis functions) and an analytic 2-D
demo (30 basis functions); `--scaling none`, 1 ms integration in both (mp_side_by_side.py). ~50 s.

Measured (RMS over t ≤ T; ratio = skillfmu / movement_primitives):
- `--forcing rollout` (the default: the weights whose rollout from rest is closest to the
  demonstration, f(1) fitted exactly; docs/methods.md §A.4): median ratio 0.165, max 0.310 (RShape:
  7.0e-6 vs 2.26e-5 m); < 1 on all 30. On the 10 demonstrations that do not start at rest (Snake,
  Spoon, Saeghe, JShape_2, Sharpc, Zshape, CShape, Line, LShape, WShape) 0.08–0.12: the cause of the
  gap there was the start — both DMPs start at rest (movement_primitives' open_loop too: start_yd = 0)
  while the demonstration moves, and the forcing-space fits cannot compensate for it (the homogeneous
  error −ẏ(0) t e^(−α_z t/2τ), peaking at t ≈ 0.08 T, is the same for both); the rollout fit does.
  Start-up step |ÿ_rollout(0) − ÿ_demo(0)| ≤ 7.0e-16 m/s² on every demo. Analytic demo 5.1e-6 m.
- `--forcing ls` (ridge least squares of the forcing targets, ridge 1e-12): median ratio 0.45, max
  1.064 (Snake: 8.30e-4 vs 7.80e-4 m); above 1 on Snake 1.06, Spoon 1.04, Saeghe 1.03, JShape_2 1.02,
  Sharpc 1.02 (demos that start moving: first-sample speed 7–66 % of the largest). Analytic 2.7e-6 m
  (better than the rollout fit there: it pays a 0.055 m/s² start-up step instead).
- `--forcing lwr`: median ratio 5.5, max 18.1 (Leaf_2: 3.17e-4 vs 1.75e-5 m).
- LS ≤ LWR on every shape; rollout ≤ LS on every LASA shape.
- Start-up step: median LS 0.0076 m/s², LWR 0.038 m/s²; the analytic demo (at rest at t = 0) LS
  0.055 m/s², LWR 1.23 m/s².
- movement_primitives, analytic demo, 30 bases: 4.3e-4 m.
Bounds: rollout median ≤ 0.25 (0.165) and every shape ≤ 0.5 (0.310), start step ≤ 1e-9 m/s²; median LS
ratio ≤ 0.5 (0.45), every shape LS ratio ≤ 1.07 (1.064), median LWR ratio ≥ 4 (5.5), LS ≤ LWR on every
shape, LS start-up step median ≤ half of LWR's, analytic LS ≤ mp.
"""

from __future__ import annotations

import numpy as np
import pytest
from skillfmu_validation import lasa
from skillfmu_validation import mp_side_by_side as side

ROLLOUT_MEDIAN_RATIO = 0.25  # measured 0.165
ROLLOUT_MAX_RATIO = 0.5  # measured 0.310 (RShape)
ROLLOUT_START_STEP_MPS2 = 1e-9  # measured ≤ 7.0e-16 m/s² (the value at x = 1 is fitted exactly)
LS_MEDIAN_RATIO = 0.5  # measured 0.45
LS_MAX_RATIO = 1.07  # measured 1.064 (Snake)
LWR_MEDIAN_RATIO = 4.0  # measured 5.5
START_STEP_MEDIAN_FRACTION = 0.5  # measured 0.0076 / 0.038 = 0.20 (LS / LWR, LASA + analytic)
START_STEP_ANALYTIC_MPS2 = 0.1  # measured 0.055 m/s² (LWR 1.23 m/s²)


def analytic_demo() -> tuple[np.ndarray, np.ndarray]:
    """2 s, 2001 samples, at rest at both ends: a minimum-jerk line with a sine across it [m]."""
    t = np.linspace(0.0, 2.0, 2001)
    s = t / t[-1]
    mj = 10 * s**3 - 15 * s**4 + 6 * s**5
    return t, np.column_stack([0.3 * mj, 0.1 * np.sin(3 * np.pi * mj)])


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    work = tmp_path_factory.mktemp("mp_side_by_side")
    cases = {n: (lasa.demos(n)[0].t, lasa.demos(n)[0].p, 50) for n in lasa.NAMES}
    cases["analytic"] = (*analytic_demo(), 30)
    out = {}
    for name, (t, y, basis) in cases.items():
        out[name] = {
            "rollout": side.skillfmu(t, y, work, name, "rollout", basis),
            "ls": side.skillfmu(t, y, work, name, "ls", basis),
            "lwr": side.skillfmu(t, y, work, name, "lwr", basis),
            "mp": side.movement_primitives(t, y, basis),
        }
        r = out[name]
        print(
            f"{name:16s} mp {r['mp']['rms_m']:.2e}  rollout {r['rollout']['rms_m']:.2e} "
            f"({r['rollout']['rms_m'] / r['mp']['rms_m']:.3f}×, step {r['rollout']['start_acc_step']:.1e})  ls {r['ls']['rms_m']:.2e} ({r['ls']['rms_m'] / r['mp']['rms_m']:.3f}×)"
            f"  lwr {r['lwr']['rms_m']:.2e} ({r['lwr']['rms_m'] / r['mp']['rms_m']:.2f}×)  start step ls "
            f"{r['ls']['start_acc_step']:.2e} lwr {r['lwr']['start_acc_step']:.2e} m/s²"
        )
    return out


def ratios(results, fit):
    return {n: r[fit]["rms_m"] / r["mp"]["rms_m"] for n, r in results.items() if n != "analytic"}


def check_ratios(results, fit, median_bound, max_bound):
    """The fit's RMS / movement_primitives' over the LASA shapes: median and every shape bounded."""
    r = ratios(results, fit)
    print(f"{fit}/mp: median {np.median(list(r.values())):.3f}, max {max(r.values()):.3f} ({max(r, key=r.get)})")
    assert np.median(list(r.values())) <= median_bound
    worst = {n: v for n, v in r.items() if v > max_bound}
    assert not worst, f"{fit}/mp above {max_bound}: {worst}"


def test_the_default_rollout_fit_beats_movement_primitives_on_every_shape(results):
    check_ratios(results, "rollout", ROLLOUT_MEDIAN_RATIO, ROLLOUT_MAX_RATIO)
    for name, r in results.items():
        # Not on the analytic demo (rollout 5.1e-6 m, forcing-space LS 2.7e-6 m: the pinned start costs it).
        assert name == "analytic" or r["rollout"]["rms_m"] <= r["ls"]["rms_m"], name
        assert r["rollout"]["start_acc_step"] <= ROLLOUT_START_STEP_MPS2, (name, r["rollout"]["start_acc_step"])
    assert results["analytic"]["rollout"]["rms_m"] <= results["analytic"]["mp"]["rms_m"]


def test_least_squares_matches_movement_primitives_on_lasa(results):
    check_ratios(results, "ls", LS_MEDIAN_RATIO, LS_MAX_RATIO)


def test_lwr_is_the_gap_and_least_squares_closes_it(results):
    lwr = ratios(results, "lwr")
    print(f"LWR/mp: median {np.median(list(lwr.values())):.2f}, max {max(lwr.values()):.2f} ({max(lwr, key=lwr.get)})")
    assert np.median(list(lwr.values())) >= LWR_MEDIAN_RATIO
    for name, r in results.items():
        assert r["ls"]["rms_m"] <= r["lwr"]["rms_m"], name


def test_start_up_step(results):
    step = {f: np.array([r[f]["start_acc_step"] for r in results.values()]) for f in ("ls", "lwr")}
    larger = [n for n, r in results.items() if r["ls"]["start_acc_step"] > r["lwr"]["start_acc_step"]]
    print(
        f"start-up step median: ls {np.median(step['ls']):.2e}, lwr {np.median(step['lwr']):.2e} m/s²; ls larger on {larger}"
    )
    assert np.median(step["ls"]) <= START_STEP_MEDIAN_FRACTION * np.median(step["lwr"])
    assert results["analytic"]["ls"]["start_acc_step"] <= START_STEP_ANALYTIC_MPS2


def test_analytic_demo(results):
    r = results["analytic"]
    print(f"analytic (30 bases): ls {r['ls']['rms_m']:.2e}, lwr {r['lwr']['rms_m']:.2e}, mp {r['mp']['rms_m']:.2e} m")
    assert r["ls"]["rms_m"] <= r["mp"]["rms_m"]
