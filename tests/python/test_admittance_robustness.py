"""Issue 5 item 3, robustness (experiments/admittance_robustness.py): the seed 002 circle on the
perturbed MuJoCo WAM, AdmittanceFtc run (c), with Gaussian noise on the measured q (1e-4 rad),
qd (1e-3 rad/s) and the wrench (0.5 N, 0.01 N m), seeds fixed, k_inf = 0.05 and 0.01 (~10 s).

Asserted: the bound stated in the experiment (per k_inf) for every seed, with the joint-sensor noise
alone and with the full noise (the FMU's default wrench filter on); finite outputs, |tau| <= limit, no
funnel violation, saturation accounted for. And that the filter is what makes it hold: with
wrench_filter_tau = 0 the same noise leaves the funnel at k_inf = 0.05 (or the run aborts)."""

from __future__ import annotations

import pytest
from skillfmu_validation.experiments import admittance_robustness as exp


@pytest.fixture(scope="module")
def result(fmu_file):
    fmu_file("AdmittanceFtc")
    out, _ = exp.simulate(channels=exp.CHANNELS + ("all_unfiltered",))
    return out


def _keys(channels, k_inf):
    return [f"kinf{k_inf}_{channels}_seed{s}" for s in exp.SEEDS]


@pytest.mark.parametrize("channels", ["joint_sensors", "all"])
@pytest.mark.parametrize("k_inf", ["0.05", "0.01"])
def test_noise_meets_the_bound(result, k_inf, channels):
    clean = result["runs"][f"kinf{k_inf}_clean"]
    for key in _keys(channels, k_inf):
        assert "aborted" not in result["runs"][key], result["runs"][key]["aborted"]
        assert exp.check(clean, result["runs"][key], float(k_inf)) == [], key


@pytest.mark.parametrize("k_inf", ["0.05", "0.01"])
def test_saturation_is_logged_and_counted(result, k_inf):
    for key, r in result["runs"].items():
        if key.startswith(f"kinf{k_inf}_") and "aborted" not in r:
            assert r["saturation_episodes_fmu"] == r["saturated_rising_edges"] == r["saturation_warnings_logged"], key
            assert (r["saturation_episodes_fmu"] > 0) == (max(r["max_tau_over_limit"]) >= 1.0 - 1e-12), key
            assert r["all_outputs_finite"] and max(r["max_tau_over_limit"]) <= 1.0 + 1e-12, key


def test_without_the_wrench_filter_the_noise_breaks_the_funnel(result):
    for key in _keys("all_unfiltered", "0.05"):
        r = result["runs"][key]
        assert "aborted" in r or r["funnel_violations_fmu"] > 0 or r["max_abs_e1_true_over_rho"] >= 1.0, key
