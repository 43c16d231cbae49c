"""Issue 5 item 3 "Contact": CartesianDmp (a pour-like 30° tilt learned with `skillfmu learn dmp`,
K = 500 N/m) streamed by name into AdmittanceFtc on the MuJoCo WAM holding an unknown 0.75 kg bottle,
a 10 N push along x for 1 s (0.2 s raised-cosine ramps) applied in MuJoCo and fed back as f_ext.

Tolerances:
- plateau deflection along x within 10 % of F/K = 20 mm: the admittance command itself reaches F/K to
  < 0.1 % (first order, time constant 1/sqrt(K) = 45 ms, plateau window starts 0.15 s after the ramp);
  the rest is the change of the joint-tracking error that the push causes (measured <= 1.5 mm, i.e.
  7 %), so 10 % (2 mm) is that error plus margin;
- cross-axis (y, z) deflection in the plateau < 2 mm: the same tracking-error allowance;
- return: |deflection| < 1 mm from 0.5 s (11 admittance time constants) after the push ends to the end
  (8 s; measured 0.80 mm);
- hold (issue 15 item 1): flange peak-to-peak per axis <= 0.5 mm for t >= 5 s in both runs (measured
  0.062 mm without, 0.28 mm with the push). The ablation must show the cause: with the RBF network
  evaluated at the measured state the hold is a limit cycle of 6.5 mm (measured; asserted > 10x the
  bound), and none of the other suspects (adaptation frozen in the hold, node placement frozen, boundary
  layer 10x wider or off, alpha-dot filter off or 4x slower) brings it under the bound (measured >= 2.5 mm).
"""

from __future__ import annotations

import pytest
from skillfmu_validation.experiments import admittance_contact as exp


@pytest.fixture(scope="module")
def contact(fmu_file):
    fmu_file("AdmittanceFtc"), fmu_file("CartesianDmp")
    res, _ = exp.evaluate()
    return res


def test_connected_by_name(contact):
    groups = {c.split("[")[0] for c in contact["connections"]}
    assert groups == {"p", "v", "a", "quat", "omega", "omegadot", "K"}
    assert len(contact["connections"]) == 3 * 5 + 4 + 6
    assert all(c.split(" -> ")[1] == c.split(" -> ")[0].replace("[", "_ref[", 1) for c in contact["connections"])


def test_yields_by_f_over_k(contact):
    assert contact["plateau_mean_F_over_K_mm"][0] == pytest.approx(20.0, rel=1e-6)
    assert abs(contact["plateau_deflection_over_F_over_K_push_axis"] - 1.0) <= exp.DEFLECTION_REL_TOL
    assert contact["plateau_max_abs_cross_axis_deflection_mm"] <= 1e3 * exp.CROSS_TOL_M


def test_returns_after_the_push(contact):
    assert contact["return_error_max_mm_after"] <= 1e3 * exp.RETURN_TOL_M


def test_no_funnel_violation_no_divergence(contact):
    for run in ("no_push", "push"):
        r = contact[run]
        assert r["funnel_violations_fmu"] == 0
        assert r["max_abs_e1_over_rho"] < 1.0
        assert r["badqacc_warnings"] == 0
        assert r["max_tau_over_limit"] <= 1.0 + 1e-12
    assert contact["passed"]


def test_holds_the_bottle_without_a_limit_cycle(contact):
    for run, ptp in contact["hold_peak_to_peak_mm"].items():
        assert max(ptp) <= 1e3 * exp.HOLD_PTP_TOL_M, (run, ptp)


def test_the_ablation_finds_the_network_input(contact):
    rows = {r["case"]: r for r in contact["hold_ablation"]}
    labels = [label for label, _, _ in exp.ABLATION]
    default, measured, suspects = rows[labels[0]], rows[labels[1]], [rows[x] for x in labels[2:-1]]
    bound = 1e3 * exp.HOLD_PTP_TOL_M
    assert max(default["peak_to_peak_mm"]) <= bound
    assert max(measured["peak_to_peak_mm"]) > 10 * bound
    for r in suspects:
        assert max(r["peak_to_peak_mm"]) > bound, r["case"]
    assert all(r["funnel_violations_fmu"] == 0 for r in rows.values())
