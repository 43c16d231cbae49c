"""Reduced symmetric-RL campaign (issue 7 items 5-6, issue 17; docs/methods.md §H.5-H.6, §K.5): 3 seeds x 6
iterations of Test 1, K = 15, on a LocalCluster with 2 Dask workers (43 s measured while the full campaign ran).

Margins (measured in this reduced run: after 6 iterations the seed-mean policy cost is 0.53 (DL),
0.36 (SL), 0.45 (RSL), 0.42 (SSL, SARD search) of its initial value, and RSL has turned the 10° wrong plane
to 4.7°): every variant's cost must fall below 0.8 of its initial value, and the wrong plane's angle error
below 8.5°. Needs the CLI (target/release/skillfmu or SKILLFMU_CLI).
"""

from __future__ import annotations

import json
import math
import subprocess
from pathlib import Path

import pytest
from skillfmu_validation.experiments import symmetric_rl as rl

SEEDS, ITERATIONS, K, CHUNK = 3, 6, 15, 4
COST_RATIO = 0.8
WRONG_ANGLE_AFTER_DEG = 8.5
SYMMETRY_TOL_M = 1e-9


@pytest.fixture(scope="module")
def client():
    if not rl.CLI.is_file():
        pytest.fail(f"{rl.CLI} is not built: cargo build --release -p skillfmu-cli (or set SKILLFMU_CLI)")
    cluster = rl.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0")
    with rl.Client(cluster) as c:
        yield c
    cluster.close()


@pytest.fixture(scope="module")
def campaign(client, tmp_path_factory):
    configs = [("test1", v, "estimated") for v in rl.VARIANTS] + [("test1", "rsl", "wrong")]
    return rl.run_campaign(client, str(rl.CLI), configs, SEEDS, ITERATIONS, K, CHUNK, tmp_path_factory.mktemp("rl"))


def test_every_variant_improves_and_no_return_is_nan(campaign):
    for cfg in ("test1/dl/estimated", "test1/sl/estimated", "test1/rsl/estimated", "test1/ssl/estimated"):
        runs = campaign[cfg]
        for r in runs:
            assert all(math.isfinite(x) for x in r["policy_return"] + r["sample_mean_return"]), cfg
        first, last = rl.curves(runs, "policy_return")[0][[0, -1]]
        print(f"{cfg}: policy cost {-first:.3e} -> {-last:.3e} (ratio {last / first:.2f})")
        assert last > first, f"{cfg}: mean policy return {first:.3e} -> {last:.3e}"
        assert -last < COST_RATIO * -first, f"{cfg}: cost {-first:.3e} -> {-last:.3e}, ratio {last / first:.2f}"


def test_rsl_turns_a_wrong_plane_toward_the_true_one(campaign):
    runs = campaign["test1/rsl/wrong"]
    for r in runs:
        assert abs(r["surface_error_deg"][0] - 10.0) < 1e-9
    after = rl.curves(runs, "surface_error_deg")[0][-1]
    print(f"RSL, wrong plane: angle error 10° -> {after:.2f}° (mean of {len(runs)} seeds)")
    assert after < WRONG_ANGLE_AFTER_DEG, f"RSL plane error {after:.2f}° after {ITERATIONS} iterations"
    assert all(r["surface_error_deg"][-1] < r["surface_error_deg"][0] for r in runs)


def _samples(tmp_path: Path, variant: str, surface: str = "estimated") -> str:
    state, samples = tmp_path / f"{variant}.state.json", tmp_path / f"{variant}.samples.json"
    rl.cli(
        "init",
        "--task",
        "test1",
        "--variant",
        variant,
        "--seed",
        "3",
        "--surface",
        surface,
        "--k",
        str(K),
        "--out",
        str(state),
    )
    rl.cli("sample", "--state", str(state), "--out", str(samples))
    return str(samples)


def test_sl_arm_two_executes_the_reflection_of_arm_one_before_ik(tmp_path):
    for surface in ("estimated", "wrong"):
        path = _samples(tmp_path, "sl", surface)
        out = tmp_path / "traj.json"
        subprocess.run(
            [
                str(rl.CLI),
                "rl",
                "evaluate",
                "--task",
                "test1",
                "--samples",
                path,
                "--trajectories",
                "true",
                "--out",
                str(out),
            ],
            check=True,
            capture_output=True,
        )
        plane = json.loads(Path(path).read_text())["surface"]["Plane"]
        n, d = plane["n"], plane["d"]
        worst = 0.0
        for det in json.loads(out.read_text())["details"]:
            for p1, p2 in zip(*det["trajectories"]["commanded"]):
                dist = sum(a * b for a, b in zip(n, p1)) + d
                mirrored = [p - 2.0 * dist * c for p, c in zip(p1, n)]
                worst = max(worst, max(abs(a - b) for a, b in zip(mirrored, p2)))
        assert worst < SYMMETRY_TOL_M, f"{surface}: arm 2 differs from the reflection of arm 1 by {worst:.2e} m"


def test_dask_returns_equal_a_serial_evaluation_exactly(client, tmp_path):
    for variant in rl.VARIANTS:
        path = Path(_samples(tmp_path, variant))
        text = path.read_text()
        n = len(json.loads(text)["rollouts"])
        serial = json.loads(rl.evaluate_chunk(str(rl.CLI), "test1", text, 0, n))
        dask = rl.evaluate_distributed(client, str(rl.CLI), "test1", text, 0, n, CHUNK)
        assert dask["returns"] == serial["returns"], variant
        assert [d["task_error"] for d in dask["details"]] == [d["task_error"] for d in serial["details"]]


def test_the_sard_search_moves_mu_between_neighbouring_levels(campaign):
    levels = [1.0, 2.0 / 3.0, 1.0 / 3.0, 0.0]
    for r in campaign["test1/ssl/estimated"]:
        idx = [min(range(4), key=lambda i: abs(levels[i] - m)) for m in r["mu"]]
        assert all(abs(levels[i] - m) < 1e-15 for i, m in zip(idx, r["mu"])), r["mu"]
        assert r["mu"][0] == 1.0
        assert all(abs(a - b) <= 1 for a, b in zip(idx, idx[1:])), r["mu"]


def test_ssl_at_mu_zero_executes_mirror_images(tmp_path):
    state, samples, out = tmp_path / "s.json", tmp_path / "a.json", tmp_path / "t.json"
    rl.cli(
        "init", "--task", "test1asym", "--variant", "ssl", "--mu", "0", "--seed", "2", "--k", "3", "--out", str(state)
    )
    rl.cli("sample", "--state", str(state), "--out", str(samples))
    rl.cli("evaluate", "--task", "test1asym", "--samples", str(samples), "--trajectories", "true", "--out", str(out))
    plane = json.loads(samples.read_text())["surface"]["Plane"]
    n, d = plane["n"], plane["d"]
    worst = 0.0
    for det in json.loads(out.read_text())["details"]:
        for p1, p2 in zip(*det["trajectories"]["commanded"]):
            dist = sum(a * b for a, b in zip(n, p1)) + d
            worst = max(worst, max(abs(p - 2.0 * dist * c - q) for p, c, q in zip(p1, n, p2)))
    assert worst < SYMMETRY_TOL_M, f"arm 2 differs from the mirror of arm 1 by {worst:.2e} m"
