"""Issue 4 item 4: seed 002 §5.2-style pouring skill (validation/skillfmu_validation/pouring_demos.py,
experiments/pouring_skill.py): 4 synthetic demonstrations (reach + lift, ~115° tilt back to ~45°,
8-channel raw sEMG at 200 Hz), `learn dmp --forcing gpr` with §G (k ∈ [200, 500] N/m, [10, 20] N·m/rad,
η = 15, W = 40), reproduced and generalised to a new goal (position + (−10, 15, −5) cm, orientation
turned by 30° yaw).

Measured (fixed seed), at t = τ (3.905 s, the medoid's duration):
- position error 0.24 mm (reproduction), 0.11 mm (generalisation) → bound 2 mm (the LASA LWR end-point
  errors reach 1.1 mm; the phase is still 0.01 at τ);
- orientation error 1.24° both → bound 2° (the demonstrations' final tilts differ by up to 8°);
- ‖q‖ − 1 ≤ 2.2e-16 → bound 1e-12 (issue 4);
- stiffness for t ≤ τ in [223, 469] N/m and [10.8, 18.9] N·m/rad, inside §G's [200, 500], [10, 20];
- largest tilt reproduced 113.6° (demos 114.7–117.4°), generalised 116.2°;
- shape (time-normalised, vs the demos' mean): position RMS 10.9 mm vs the farthest demo's 11.3 mm
  (spread 8.6 mm), orientation 0.079 rad vs 0.101 rad (spread 0.065 rad) → bound: ≤ the farthest demo.
Known defect (strict xfail, reported): the stiffness reproduction is smoothed by the GPR (ML picks
σ_n/σ_f ≈ 8: peak 469 instead of ~500 N/m, fall ~0.8 s early; RMS vs demos' mean 111 N/m vs a spread
of 14 N/m — LWR on the same demos reproduces the plateau). After τ the GPR DMP converges to the goal
(it did not before the GPR forcing term was gated beyond the demonstration).
"""

from __future__ import annotations

import numpy as np
import pytest
from skillfmu_validation import geometry as geo
from skillfmu_validation import pouring_demos as pd
from skillfmu_validation.experiments import pouring_skill as exp


@pytest.fixture(scope="module")
def res(tmp_path_factory):
    return exp.evaluate(tmp_path_factory.mktemp("pour"))


def test_demonstrations_are_as_specified():
    ds = pd.generate()
    assert len(ds) == 4
    tilts = [np.degrees(d.tilt.max()) for d in ds]
    assert all(100 < a < 130 for a in tilts)
    assert len({len(d.t) for d in ds}) == 4  # different durations
    for d in ds:
        assert d.emg.shape[1] == 8
        assert np.allclose(np.linalg.norm(d.q, axis=1), 1, atol=1e-14)
        # the generating tilt is the rotation from the start (no sign or axis mix-up in the generator)
        assert np.allclose(np.linalg.norm(geo.rotvec_between(d.q, d.q[0]), axis=1), d.tilt, atol=1e-9)
        k = pd.stiffness_g(d.emg)
        assert np.all(k.min(axis=0) >= pd.K_MIN - 1e-9) and np.all(k.max(axis=0) <= pd.K_MAX + 1e-9)
    assert pd.generate()[0].emg[5, 3] == ds[0].emg[5, 3]  # fixed seed


@pytest.mark.parametrize("case", ["reproduction", "generalisation"])
def test_goal_reached_at_tau(res, case):
    g = res["metrics"][case]
    print(
        f"{case}: |Δp(τ)| {g['position_error_at_tau_m'] * 1e3:.3f} mm, angle {np.degrees(g['orientation_error_at_tau_rad']):.3f}°"
    )
    assert g["position_error_at_tau_m"] <= exp.GOAL_POS_TOL_M
    assert g["orientation_error_at_tau_rad"] <= exp.GOAL_ANG_TOL_RAD


@pytest.mark.parametrize("case", ["reproduction", "generalisation"])
def test_unit_quaternion_large_tilt_and_stiffness_range(res, case):
    g = res["metrics"][case]
    assert g["max_unit_norm_error"] <= exp.UNIT_NORM_TOL
    assert g["max_tilt_from_start_deg"] > 100.0
    slack = exp.K_REL_TOL * (pd.K_MAX - pd.K_MIN)
    assert np.all(np.array(g["stiffness_min_to_tau"]) >= pd.K_MIN - slack)
    assert np.all(np.array(g["stiffness_max_to_tau"]) <= pd.K_MAX + slack)


@pytest.mark.parametrize("part", exp.SHAPE_PARTS)
def test_reproduction_close_to_demos_mean(res, part):
    v = res["metrics"]["shape"][part]
    print(
        f"{part}: rms vs mean {v['rms_vs_mean']:.4g}, farthest demo {v['max_demo_rms_to_mean']:.4g}, spread {v['inter_demo_spread']:.4g}"
    )
    assert v["rms_vs_mean"] <= v["max_demo_rms_to_mean"]


def test_generalisation_really_moves_the_goal(res):
    """Failing variant of the goal check: the generalised rollout measured against the OLD goal."""
    a = exp.approach_dir(res["demos"])
    wrong = exp.goal_metrics(res["generalisation"], res["tau"], *res["goal"], a)
    assert wrong["position_error_at_tau_m"] > 50 * exp.GOAL_POS_TOL_M
    assert wrong["orientation_error_at_tau_rad"] > 10 * exp.GOAL_ANG_TOL_RAD


def test_shape_bound_fails_with_a_reversed_demo(tmp_path):
    """Failing variant: one demonstration's position played backwards (a shuffled demo set); the model
    learned from it is compared with the clean demonstrations."""
    ds = pd.generate()
    ds[3].p = ds[3].p[::-1].copy()
    r = exp.evaluate(tmp_path, ds, reference=pd.generate())
    v = r["metrics"]["shape"]["position"]
    ok = exp.checks(r["metrics"])
    print(
        f"reversed demo 4: position rms vs mean {v['rms_vs_mean']:.4g} m, farthest demo {v['max_demo_rms_to_mean']:.4g} m; "
        f"failed checks: {[k for k, c in ok.items() if not c]}"
    )
    assert not all(ok.values())


@pytest.mark.xfail(
    strict=True,
    reason="known defect: GPR (ML hyper-parameters) smooths the sEMG stiffness "
    "profile away (RMS vs demos' mean ~8x their spread)",
)
def test_stiffness_reproduction_close_to_demos_mean(res):
    for part in ("stiffness_translational", "stiffness_rotational"):
        v = res["metrics"]["shape"][part]
        assert v["rms_vs_mean"] <= v["max_demo_rms_to_mean"], part


def test_converges_to_goal_after_tau(res):
    g = res["metrics"]["generalisation"]
    assert g["position_error_at_end_m"] <= exp.GOAL_POS_TOL_M
    assert g["orientation_error_at_end_rad"] <= exp.GOAL_ANG_TOL_RAD
    assert np.all(np.array(g["stiffness_min"]) >= pd.K_MIN - exp.K_REL_TOL * (pd.K_MAX - pd.K_MIN))
