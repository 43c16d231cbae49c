"""Issue 4 item 4: seed 002 §5.2-style pouring skill (validation/skillfmu_validation/pouring_demos.py,
experiments/pouring_skill.py): 4 synthetic demonstrations (reach + lift, ~115° tilt back to ~45°,
8-channel raw sEMG at 200 Hz), `learn dmp --forcing gpr` with §G (k ∈ [200, 500] N/m, [10, 20] N·m/rad,
η = 15, W = 40), reproduced and generalised to a new goal (position + (−10, 15, −5) cm, orientation
turned by 30° yaw).

Measured (fixed seed), at t = τ (3.905 s, the medoid's duration):
- position error 0.20 mm (reproduction), 0.09 mm (generalisation) → bound 2 mm (the LASA LWR end-point
  errors reach 1.1 mm; the phase is still 0.01 at τ);
- orientation error 1.44° both → bound 2° (the demonstrations' final tilts differ by up to 8°);
- ‖q‖ − 1 ≤ 2.2e-16 → bound 1e-12 (issue 4);
- stiffness for t ≤ τ in [226, 497] N/m and [10.9, 19.9] N·m/rad, inside §G's [200, 500], [10, 20];
- largest tilt reproduced 113.5° (demos 114.7–117.4°), generalised 116.2°;
- shape (time-normalised, vs the demos' mean): position RMS 10.8 mm vs the farthest demo's 11.3 mm
  (spread 8.6 mm), orientation 0.077 rad vs 0.101 rad (spread 0.065 rad) → bound: ≤ the farthest demo.
- stiffness plateau (mean over s = t/τ ∈ [0.35, 0.55]) through GPR 495.11 N/m vs the LWR fit's 496.21
  (−0.22 %), 19.82 vs 19.86 N·m/rad (−0.20 %) → bound 1 %; RMS vs the demos' mean 19.4 N/m (LWR 26.8, the
  farthest demo 15.7) → bound: ≤ LWR's. Before the §G step-6 pre-filter (docs/methods.md §G): peak 469,
  plateau 439.9 N/m (σ_n/σ_f = 8.2 by maximum likelihood), RMS 111 N/m — the failing variant below
  learns that unfiltered profile and misses the LWR plateau by 11 %.
After τ the GPR DMP converges to the goal (it did not before the GPR forcing term was gated beyond the
demonstration). The pre-filter moved the DTW alignment slightly (the stiffness is one of its channels):
the orientation error at τ was 1.24° before it.
"""

from __future__ import annotations

import numpy as np
import pytest
from skillfmu_validation import geometry as geo
from skillfmu_validation import pouring_demos as pd
from skillfmu_validation import skills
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


@pytest.fixture(scope="module")
def lwr(tmp_path_factory):
    """The same demonstrations learned with the LWR forcing term: the reference of the GPR's plateau."""
    work = tmp_path_factory.mktemp("pour_lwr")
    model = skills.learn(
        pd.write(pd.generate(), work / "demos"), work / "model.json", forcing="lwr", emg=pd.EMG_OPTIONS
    )
    tau = model["params"]["tau"]
    return {
        "demos": pd.generate(),
        "tau": tau,
        "reproduction": skills.rollout(work / "model.json", work / "r.csv", duration=tau),
    }


AXES = {"translational": ("k_x", "k_y", "k_z"), "rotational": ("k_rx", "k_ry", "k_rz")}


def plateau(r: dict, tau: float, axes) -> float:
    """Mean stiffness over s = t/τ ∈ PLATEAU_S, inside every demonstration's full activation (rise over
    s ∈ [0.12, 0.30], fall over [0.62, 0.80], shifted by ≤ 0.024 by the time warp, delayed 0.1 s by the
    envelope)."""
    s = r["t"] / tau
    sel = (s >= PLATEAU_S[0]) & (s <= PLATEAU_S[1])
    return float(np.mean([r[a][sel] for a in axes]))


PLATEAU_S = (0.35, 0.55)


@pytest.mark.parametrize("part", AXES)
def test_stiffness_plateau_through_gpr_is_the_lwr_fits(res, lwr, part):
    """docs/methods.md §G step 6: with the pre-filter the GPR keeps the stiffness plateau (within 1 % of
    the LWR fit of the same demonstrations) and reproduces the profile no worse than LWR."""
    g, w = plateau(res["reproduction"], res["tau"], AXES[part]), plateau(lwr["reproduction"], lwr["tau"], AXES[part])
    shape_g = res["metrics"]["shape"][f"stiffness_{part}"]["rms_vs_mean"]
    shape_w = exp.shape_metrics(lwr)[f"stiffness_{part}"]["rms_vs_mean"]
    print(
        f"{part}: plateau GPR {g:.2f}, LWR {w:.2f} ({(g / w - 1) * 100:+.2f} %); rms vs demos' mean GPR {shape_g:.3f}, LWR {shape_w:.3f}"
    )
    assert abs(g - w) <= 0.01 * w
    assert shape_g <= shape_w


def test_stiffness_plateau_fails_without_the_prefilter(tmp_path, lwr):
    """Failing variant: the §G stiffness without the step-6 pre-filter (written as k_* columns, which the
    CLI learns as they are) is smoothed away by the GPR: the plateau misses the LWR fit's by far more than 1 %."""
    ds = pd.generate()
    csvs = []
    for i, d in enumerate(ds):
        k = pd.stiffness_g(d.emg)
        cols = {"x": d.p[:, 0], "y": d.p[:, 1], "z": d.p[:, 2]}
        cols.update({f"q{c}": d.q[:, j] for j, c in enumerate("wxyz")})
        cols.update({a: k[:, j] for j, a in enumerate(AXES["translational"] + AXES["rotational"])})
        csvs.append(skills.write_demo(tmp_path / f"raw{i}.csv", d.t, cols))
    tau = skills.learn(csvs, tmp_path / "raw.json", forcing="gpr")["params"]["tau"]
    r = skills.rollout(tmp_path / "raw.json", tmp_path / "raw.csv", duration=tau)
    g, w = plateau(r, tau, AXES["translational"]), plateau(lwr["reproduction"], lwr["tau"], AXES["translational"])
    print(f"without the pre-filter: plateau GPR {g:.2f} vs LWR {w:.2f} N/m")
    assert abs(g - w) > 0.05 * w


def test_converges_to_goal_after_tau(res):
    g = res["metrics"]["generalisation"]
    assert g["position_error_at_end_m"] <= exp.GOAL_POS_TOL_M
    assert g["orientation_error_at_end_rad"] <= exp.GOAL_ANG_TOL_RAD
    assert np.all(np.array(g["stiffness_min"]) >= pd.K_MIN - exp.K_REL_TOL * (pd.K_MAX - pd.K_MIN))
