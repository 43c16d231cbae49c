"""Issue 4 item 4: LASA handwriting reproduction through the skill CLI (validation/skillfmu_validation/lasa.py;
the full 30-shape sweep is experiments/lasa_reproduction.py, ~35 s).

Subset (8 shapes, ~8 s): Angle (a corner), CShape, Sine, Sharpc (largest LWR overshoot after τ),
JShape_2 (largest LWR RMS), LShape and GShape (largest GPR/spread ratios), Multi_Models_1 (demos of
different modes: their mean is not a human shape).

Measured on all 30 shapes (positions in m, RMS over the demonstration's duration t ≤ T):
- LWR, 50 basis functions, demo 0: RMS median 0.23 mm, max 0.91 mm (JShape_2) = 2.05 % of the shape's
  extent (bounding-box diagonal, 29–62 mm); median 0.5 %. Bound 2.5 % of the extent: 50 Gaussians evenly
  spaced in time (~60 ms apart over 3 s) cannot follow the sharp turns of handwriting exactly, and the
  worst shapes are those with turns (JShape_2, Zshape, Snake, CShape). 5 basis functions give 10–12 %.
  End-point error at τ: max 1.08 mm (Leaf_1) → bound 1.5 mm. At 3 τ: max 13 µm → bound 50 µm.
  Overshoot after τ (reported, not bounded): max 26 mm (Sharpc), 0 on 18 shapes.
- GPR, 7 demos (DTW to the medoid in the CLI): RMS against the mean of the time-normalised demos, median
  1.9 mm, max 8.4 mm (Multi_Models_4); as a fraction of the demos' RMS spread about that mean median
  0.52, max 1.14 (LShape); as a fraction of the farthest demo's RMS distance to the mean median 0.37,
  max 0.82 (GShape). Bound: ≤ the farthest demo (the model is no farther from the common shape than a
  human demonstration). 10 GPR support points instead of 500 give 2.5–3.6 × the spread (fails).
  End-point error at τ: max 3.7 mm (Multi_Models_2) → bound 4 mm.
- GPR after τ: converges to the goal (error at 3 τ ≤ CONVERGED_M). Before the GPR forcing term was
  gated beyond the demonstration (controllers::dmp::skill::GatedGpr) it did not: 2.3 … 181 mm at 3 τ.
"""

from __future__ import annotations

import pytest
from skillfmu_validation import lasa
from skillfmu_validation.experiments import lasa_reproduction as exp

SUBSET = ["Angle", "CShape", "Sine", "Sharpc", "JShape_2", "LShape", "GShape", "Multi_Models_1"]


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    return lasa.evaluate(SUBSET, tmp_path_factory.mktemp("lasa"), progress=None)


def test_dataset_is_the_pinned_one():
    assert len(lasa.NAMES) == 30
    ds = lasa.demos("Angle")
    assert len(ds) == lasa.N_DEMOS and ds[0].p.shape == (1000, 2)
    assert 0.02 < lasa.extent_m(ds) < 0.1  # metres (mm / 1000)


@pytest.mark.parametrize("name", SUBSET)
def test_lwr_single_demo(results, name):
    r = results[name]["lwr"]
    print(
        f"{name}: LWR rms {r['rms_m'] * 1e3:.3f} mm = {r['rms_over_extent'] * 100:.2f} % of "
        f"{r['extent_m'] * 1e3:.1f} mm; end {r['endpoint_error_m'] * 1e3:.3f} mm; overshoot "
        f"{r['overshoot_m'] * 1e3:.3f} mm; at 3τ {r['final_error_m'] * 1e6:.2f} µm"
    )
    assert r["rms_over_extent"] <= exp.LWR_RMS_OVER_EXTENT
    assert r["endpoint_error_m"] <= exp.LWR_ENDPOINT_M
    assert r["final_error_m"] <= exp.LWR_FINAL_M


@pytest.mark.parametrize("name", SUBSET)
def test_gpr_all_demos(results, name):
    r = results[name]["gpr"]
    print(
        f"{name}: GPR rms vs mean {r['rms_vs_mean_m'] * 1e3:.3f} mm, vs medoid {r['rms_vs_medoid_m'] * 1e3:.3f} mm; "
        f"demo spread {r['inter_demo_spread_m'] * 1e3:.3f} mm, farthest demo {r['max_demo_rms_to_mean_m'] * 1e3:.3f} mm; "
        f"end {r['endpoint_error_m'] * 1e3:.3f} mm"
    )
    assert r["rms_vs_mean_over_max_demo"] <= exp.GPR_RMS_OVER_MAX_DEMO
    assert r["endpoint_error_m"] <= exp.GPR_ENDPOINT_M


@pytest.mark.parametrize("name", ["Angle", "LShape"])
def test_gpr_converges_to_goal_after_tau(results, name):
    r = results[name]["gpr"]
    print(f"{name}: GPR error at 3τ {r['final_error_m'] * 1e3:.3f} mm")
    assert r["final_error_m"] <= exp.CONVERGED_M


@pytest.mark.parametrize("name", SUBSET)
def test_default_amplitude_scaling_learns_every_shape_with_the_same_numbers(results, tmp_path, name):
    """Issue 15 item 7: `--scaling amplitude` (the CLI default) used to refuse shapes with a coordinate
    that starts near its goal (Angle, CShape, …); it now uses s = 1 in such a dimension (docs/methods.md
    §A.2) and s = g − y₀ elsewhere, which the linear fit undoes exactly: measured relative differences
    RMS ≤ 1.3e-14, end point ≤ 1.5e-13, at 3 τ ≤ 3.8e-16 (rounding)."""
    a, n = lasa.lwr_single(name, tmp_path, scaling="amplitude"), results[name]["lwr"]
    rel = {k: abs(a[k] - n[k]) / max(n[k], 1e-12) for k in ("rms_m", "endpoint_error_m", "final_error_m")}
    print(f"{name}: amplitude vs none, relative differences {rel}")
    assert all(v <= 1e-9 for v in rel.values()), rel


def test_bound_fails_with_too_few_basis_functions(tmp_path):
    r = lasa.lwr_single("Angle", tmp_path, basis=5)
    print(f"Angle, 5 basis functions: rms {r['rms_m'] * 1e3:.3f} mm = {r['rms_over_extent'] * 100:.1f} % of extent")
    assert r["rms_over_extent"] > 2 * exp.LWR_RMS_OVER_EXTENT


def test_bound_fails_with_a_starved_gpr(tmp_path):
    r = lasa.gpr_all("Sine", tmp_path, gpr_support=10)
    print(
        f"Sine, 10 GPR support points: rms vs mean {r['rms_vs_mean_m'] * 1e3:.3f} mm = "
        f"{r['rms_vs_mean_over_max_demo']:.2f} × the farthest demo"
    )
    assert r["rms_vs_mean_over_max_demo"] > exp.GPR_RMS_OVER_MAX_DEMO


def test_bound_fails_against_another_shape(results):
    """The comparison is not vacuous: Angle's GPR reproduction against Sine's demonstrations' mean."""
    import numpy as np

    a, s = results["Angle"]["gpr"], results["Sine"]["gpr"]
    rms = float(np.sqrt(np.mean(np.sum((a["_mean"] - s["_mean"]) ** 2, axis=1))))
    assert rms > 3 * s["max_demo_rms_to_mean_m"]
