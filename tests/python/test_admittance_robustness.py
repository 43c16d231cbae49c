"""Issue 5 item 3, robustness (experiments/admittance_robustness.py): the seed 002 circle on the
perturbed MuJoCo WAM, AdmittanceFtc run (c), with Gaussian noise on the measured q (1e-4 rad),
qd (1e-3 rad/s) and the wrench (0.5 N, 0.05 N m), seeds fixed, k_inf = 0.05 and 0.01 (~8 s).

What holds: with the joint-sensor noise the bound of the experiment (noisy RMSE <= 1.2 x noise-free +
1 mm / 2e-3 rad), finite outputs, |tau| <= limit, no funnel violation, and saturation accounted for.
What does not (xfail, strict): with the wrench noise, the admittance model turns 0.5 N white noise
into commanded motion; at k_inf = 0.05 torques saturate for thousands of episodes and the funnel is
left (still finite, within limits, every saturation logged), at k_inf = 0.01 the arm diverges."""
from __future__ import annotations

import pytest

from skillfmu_validation import paths
from skillfmu_validation.experiments import admittance_robustness as exp


@pytest.fixture(scope="module")
def result():
    if not paths.fmu_file("AdmittanceFtc").is_file():
        pytest.fail(f"{paths.fmu_file('AdmittanceFtc')} is not built; run `cargo xtask fmus`")
    out, _ = exp.simulate()
    return out


def _keys(channels, k_inf):
    return [f"kinf{k_inf}_{channels}_seed{s}" for s in exp.SEEDS]


@pytest.mark.parametrize("k_inf", ["0.05", "0.01"])
def test_joint_sensor_noise_meets_the_bound(result, k_inf):
    clean = result["runs"][f"kinf{k_inf}_clean"]
    for key in _keys("joint_sensors", k_inf):
        assert exp.check(clean, result["runs"][key]) == [], key


@pytest.mark.parametrize("k_inf", ["0.05", "0.01"])
def test_saturation_is_logged_and_counted(result, k_inf):
    for key, r in result["runs"].items():
        if key.startswith(f"kinf{k_inf}_") and "aborted" not in r:
            assert r["saturation_episodes_fmu"] == r["saturated_rising_edges"] == r["saturation_warnings_logged"], key
            assert (r["saturation_episodes_fmu"] > 0) == (max(r["max_tau_over_limit"]) >= 1.0 - 1e-12), key


def test_full_noise_seed_gains_finite_and_within_limits(result):
    for key in _keys("all", "0.05"):
        r = result["runs"][key]
        assert r["all_outputs_finite"] and r["badqacc_warnings"] == 0, key
        assert max(r["max_tau_over_limit"]) <= 1.0 + 1e-12, key
        assert r["saturation_episodes_fmu"] > 0  # the wrench noise saturates the torques (logged)


@pytest.mark.xfail(strict=True, reason="wrench noise (0.5 N white, 1 kHz) through the admittance: "
                   "saturation, funnel left, RMSE bound missed (k_inf 0.05); divergence (k_inf 0.01)")
@pytest.mark.parametrize("k_inf", ["0.05", "0.01"])
def test_full_noise_meets_the_bound(result, k_inf):
    clean = result["runs"][f"kinf{k_inf}_clean"]
    for key in _keys("all", k_inf):
        assert "aborted" not in result["runs"][key], result["runs"][key]["aborted"]
        assert exp.check(clean, result["runs"][key]) == [], key
