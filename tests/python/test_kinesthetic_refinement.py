"""Issue 6 item 3: simulated kinesthetic refinement (validation/skillfmu_validation/experiments/
kinesthetic_refinement/; docs/methods.md §D.2, §D.3, §E.3, §E.4).

A nominal relative path with an 8 mm lateral detour before the tube is refined by an operator model in
MuJoCo (two-LWR-4 peg-in-hole rig, BimanualDmp driven by nu from the measured wrenches, BimanualImpedance
tracking it): three cycles of forward / backward / forward passes, §D.3 (zeta = 0.8) and re-encoding
with the CLI at every direction change, then a final pass with the §E.4 estimator and the Σ(x) encoding.

Bounds (the measured values of the run that set them, MuJoCo 4.0.1, 1 ms, in results.json):
  * pushed segment: max |p_r,lat| of the nominal < 0.5 mm (the bore's radial clearance) after 3 cycles
    (measured 8 -> ~1.9 -> ~0.45 -> ~0.11 mm; the operator spring K_H = kappa gives a per-pass factor
    1 - zeta K_H / (K_H + kappa) = 0.6, three passes over the segment per cycle);
  * it decreases every cycle;
  * outside the pushed segment the nominal changes by < 0.3 mm laterally (measured ~0.1 mm) and < 0.5 mm
    in total;
  * the nominal jumps by < 0.3 mm at each model swap (direction change; measured <= 0.245 mm, below the
    0.5 mm bore clearance);
  * the final pass inserts (depth > 20 mm of 25), Σ is recorded and encoded (RMS encoding error < 25 %
    of the largest recorded value), finite torques below the limits, no MuJoCo warning; Σ in the bore
    is larger across the insertion axis than along it (the measured values are in the last test).
Runtime ~35 s.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from skillfmu_validation.experiments import kinesthetic_refinement as kr


@pytest.fixture(scope="module")
def result(tmp_path_factory, fmu_file):
    fmu_file("BimanualDmp"), fmu_file("BimanualImpedance")
    out = tmp_path_factory.mktemp("kinesthetic_refinement")
    res = kr.evaluate(out_dir=out, progress=False)
    res["_dir"] = out
    return res


def test_pushed_segment_reaches_the_hole_axis(result):
    seg = [result["initial_segment_max_lateral_mm"]] + [c["segment_max_lateral_mm"] for c in result["cycles"]]
    assert len(result["cycles"]) == 3
    assert seg[0] == pytest.approx(kr.OFFSET * 1e3, rel=1e-3)
    assert all(b < a for a, b in zip(seg, seg[1:])), seg
    assert seg[-1] < kr.TOL_SEGMENT * 1e3, seg


def test_only_the_pushed_segment_changes(result):
    for c in result["cycles"]:
        assert c["outside_max_lateral_change_mm"] < kr.TOL_OUTSIDE_LAT * 1e3, c
        assert c["outside_max_total_change_mm"] < 0.5, c


def test_direction_changes_and_reversal_continuity(result):
    for c in result["cycles"]:
        assert c["passes"] == 3
        assert c["nu_min"] < -0.5 and c["nu_max"] > 0.8
        assert len(c["reversals"]) == 2
        for r in c["reversals"]:
            # measured max 0.245 mm (cycle 3, 2nd swap; cycle 2: 0.175). Was 0.173 / 0.181 (nu_filter 2 ms) with
            # the old §E.6 posture term -k_jl grad c, which leaked into the task; the corrected
            # -k_jl N H^-1 grad c stays out of it: k_jl = 0 gives the same 0.242 mm (the estimator pre-filter
            # leaves these runs bit-identical, held nu gives 0.216), so 0.245 is the jump of the §D.3 swap itself.
            assert r["nominal_rel_jump_mm"] < 0.3, r
            assert abs(r["nu"]) < 0.1, r


def test_no_instability_and_finite_torques(result):
    assert result["badqacc_warnings"] == 0
    for c in result["cycles"]:
        assert c["mujoco_warnings"] == 0
        assert np.isfinite(c["max_tau_over_limit"]) and c["max_tau_over_limit"] < 1.0
    fp = result["final_pass"]
    assert fp["mujoco_warnings"] == 0 and fp["badqacc"] == 0
    assert np.isfinite(fp["max_tau_over_limit"]) and fp["max_tau_over_limit"] < 1.0


def test_final_pass_sigma_recorded_and_encoded(result):
    fp = result["final_pass"]
    assert fp["max_depth_mm"] > 20.0
    d = result["_dir"]
    profile = json.loads((d / "sigma_profile.json").read_text())
    w = profile["sigma"]["weights"]  # the 12 task axes, one weight per basis function
    assert len(w) == 12 and all(len(row) == len(profile["sigma"]["basis"]["centres"]) for row in w)
    samples = np.loadtxt(d / "sigma_samples.csv", delimiter=",", skiprows=1)
    assert samples.shape[1] == 13 and np.all(np.isfinite(samples))
    assert np.all(np.diff(samples[:, 0]) < 0)
    sig_in = fp["recorded_rel_Sigma_in_bore_median_N_per_m"]
    assert sig_in is not None and np.all(np.isfinite(sig_in)) and min(sig_in) >= 0.0
    # the encoding reproduces what was recorded (30 RBFs over the phase)
    assert fp["encoding_rms_error_N_per_m"] < 0.25 * max(1.0, float(np.abs(samples[:, 1:]).max()))
    # Direction and magnitude of Σ in the bore (seed 004 Fig. 7: stiffer across the insertion axis than
    # along it). Measured means rel x / y / z = 19 661 / 37 845 / 225 N/m recorded (19 518 / 37 717 / 231
    # encoded): lateral / axial = 87 and 168; medians 19 441 / 40 278 / 0 N/m, non-zero in 87 / 89 / 31 % of
    # the in-bore samples. Re-measured after BimanualImpedance's 10 ms estimator pre-filter
    # (estimator_filter, docs/methods.md §E.4): the master feeds the FMU the raw F/T wrenches (its TAU_F
    # filter only feeds nu), so the pre-filter is the one that removes MuJoCo's contact flicker; with
    # estimator_filter = 0 the same run gives 13 708 / 5 750 / 1 736 N/m, non-zero in 32-42 %, medians 0
    # (before it: 12 515 / 5 822 / 2 874). Asserted: each lateral mean > 1.5 x the axial one, recorded
    # means within a factor 1.5 of the measured ones (the raw-wrench values fail both y and z).
    for key in ("recorded_rel_Sigma_in_bore_mean_N_per_m", "encoded_rel_Sigma_in_bore_mean_N_per_m"):
        sx, sy, sz = fp[key]
        assert sx > 1.5 * sz and sy > 1.5 * sz, (key, fp[key])
    measured = (19661.0, 37845.0, 225.0)
    for got, want in zip(fp["recorded_rel_Sigma_in_bore_mean_N_per_m"], measured):
        assert want / 1.5 < got < want * 1.5, (fp["recorded_rel_Sigma_in_bore_mean_N_per_m"], measured)
    assert result["failures"] == []
