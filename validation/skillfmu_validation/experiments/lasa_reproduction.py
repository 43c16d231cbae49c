"""LASA handwriting reproduction (issue 4 item 4): all 30 shapes, LWR on demonstration 0 and GPR on
all 7 demonstrations, through `skillfmu learn dmp` / `skillfmu rollout` (method and comparison in
lasa.py). ~35 s with 4 CLI processes in parallel (GPR learning on 7 × 1000 samples is ~0.8 s a shape).

Bounds (measured values and reasons in tests/python/test_lasa.py):
- LWR: RMS over t ∈ [0, T] ≤ 2.5 % of the shape's extent; end-point error at τ ≤ 1.5 mm; error at
  3 τ ≤ 0.05 mm (the LWR forcing term x·f vanishes with the phase).
- GPR: RMS against the mean of the time-normalised demonstrations ≤ the largest RMS distance of a
  demonstration from that mean (no farther from the common shape than the farthest human demo);
  end-point error at τ ≤ 4 mm.
- The CLI's default `--scaling amplitude` (s = 1 in a dimension whose g ≈ y₀, docs/methods.md §A.2)
  reproduces every shape as `none` does: relative difference of the LWR RMS and end-point error ≤
  AMPLITUDE_SAME (rounding: measured ≤ 1.5e-13 on test_lasa.py's 8 shapes).
Reported, not bounded: the overshoot past the goal after τ, and the GPR error at 3 τ (which does not
go to 0: see results.json "gpr_does_not_converge_after_tau").

Quick form: every fifth shape (6 of 30, QUICK_SHAPES), the same per-shape bounds (each bound is per
shape, so fewer shapes need no wider bound; the medians and maxima are over the 6).

    .venv/bin/python -m skillfmu_validation.experiments.lasa_reproduction [--full]
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .. import experiment, lasa  # noqa: E402

NAME = "lasa_reproduction"
LWR_RMS_OVER_EXTENT = 0.025
LWR_ENDPOINT_M = 1.5e-3
LWR_FINAL_M = 5e-5
GPR_RMS_OVER_MAX_DEMO = 1.0
GPR_ENDPOINT_M = 4e-3
QUICK_SHAPES = lasa.NAMES[::5]
AMPLITUDE_SAME = 1e-9
CONVERGED_M = 1e-3  # what "converged to the goal by 3 τ" would mean (the GPR models miss it)


def check(res: dict) -> dict[str, bool]:
    l, g = res["lwr"], res["gpr"]
    return {
        "lwr_rms": l["rms_over_extent"] <= LWR_RMS_OVER_EXTENT,
        "lwr_endpoint": l["endpoint_error_m"] <= LWR_ENDPOINT_M,
        "lwr_final": l["final_error_m"] <= LWR_FINAL_M,
        "gpr_rms": g["rms_vs_mean_over_max_demo"] <= GPR_RMS_OVER_MAX_DEMO,
        "gpr_endpoint": g["endpoint_error_m"] <= GPR_ENDPOINT_M,
    }


def plot_grid(results: dict, path: Path) -> None:
    names = list(results)
    cols = 6
    rows = int(np.ceil(len(names) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(3.0 * cols, 3.0 * rows), squeeze=False)
    for ax in axes.ravel()[len(names) :]:
        ax.axis("off")
    for ax, name in zip(axes.ravel(), names):
        r = results[name]
        for i, d in enumerate(lasa.demos(name)):
            ax.plot(d.p[:, 0] * 1e3, d.p[:, 1] * 1e3, color="0.75", lw=0.8, label="7 demos" if i == 0 else None)
            if i == 0:
                ax.plot(d.p[:, 0] * 1e3, d.p[:, 1] * 1e3, color="C0", alpha=0.3, lw=2.5, label="demo 0")
        mean = r["gpr"]["_mean"]
        ax.plot(mean[:, 0] * 1e3, mean[:, 1] * 1e3, color="k", lw=0.8, ls=":", label="demos' mean")
        for key, col, label in (("lwr", "C0", "LWR (demo 0)"), ("gpr", "C3", "GPR (7 demos)")):
            t, p = r[key]["_trajectory"]
            upto = t <= r[key]["tau_s"] + 1e-12
            ax.plot(p[upto, 0] * 1e3, p[upto, 1] * 1e3, col, lw=1.2, label=label)
            ax.plot(
                p[~upto, 0] * 1e3, p[~upto, 1] * 1e3, col, lw=0.8, ls="--", label=f"{label.split()[0]} after τ (to 3τ)"
            )
        ax.plot(0, 0, "k+", ms=8)
        ax.set_title(
            f"{name}\nLWR {r['lwr']['rms_m'] * 1e3:.2f} mm, GPR {r['gpr']['rms_vs_mean_m'] * 1e3:.2f} mm", fontsize=8
        )
        ax.set_aspect("equal", adjustable="datalim")
        ax.tick_params(labelsize=6)
    axes[0, 0].legend(fontsize=5, loc="best")
    fig.suptitle("LASA: demonstrations (grey) vs reproductions, mm; dashed: t > τ; titles: RMS over t ≤ T")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_errors(results: dict, path: Path) -> None:
    names = list(results)
    x = np.arange(len(names))
    fig, ax = plt.subplots(figsize=(12, 4.5))
    ax.bar(x - 0.3, [results[n]["lwr"]["rms_m"] * 1e3 for n in names], 0.2, label="LWR (demo 0) RMS")
    ax.bar(x - 0.1, [results[n]["gpr"]["rms_vs_mean_m"] * 1e3 for n in names], 0.2, label="GPR RMS vs demos' mean")
    ax.bar(
        x + 0.1,
        [results[n]["gpr"]["inter_demo_spread_m"] * 1e3 for n in names],
        0.2,
        color="0.6",
        label="demos' RMS spread about their mean",
    )
    ax.bar(
        x + 0.3,
        [results[n]["gpr"]["max_demo_rms_to_mean_m"] * 1e3 for n in names],
        0.2,
        color="0.8",
        label="farthest demo's RMS to the mean (GPR bound)",
    )
    ax.plot(
        x,
        [results[n]["lwr"]["extent_m"] * LWR_RMS_OVER_EXTENT * 1e3 for n in names],
        "C0_",
        ms=12,
        label=f"LWR bound ({LWR_RMS_OVER_EXTENT * 100:g} % of extent)",
    )
    ax.set_xticks(x, names, rotation=70, fontsize=7)
    ax.set_ylabel("mm")
    ax.set_yscale("log")
    ax.grid(alpha=0.3, axis="y", which="both")
    ax.legend(fontsize=7)
    ax.set_title("LASA per-shape reproduction error (over the demonstration's duration)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def summary(results: dict) -> dict:
    def stat(key, part):
        v = np.array([r[part][key] for r in results.values()])
        return {"median": float(np.median(v)), "max": float(v.max()), "argmax": list(results)[int(v.argmax())]}

    return {
        "lwr_rms_m": stat("rms_m", "lwr"),
        "lwr_rms_over_extent": stat("rms_over_extent", "lwr"),
        "lwr_endpoint_error_m": stat("endpoint_error_m", "lwr"),
        "lwr_overshoot_m": stat("overshoot_m", "lwr"),
        "lwr_final_error_3tau_m": stat("final_error_m", "lwr"),
        "gpr_rms_vs_mean_m": stat("rms_vs_mean_m", "gpr"),
        "gpr_rms_vs_medoid_m": stat("rms_vs_medoid_m", "gpr"),
        "gpr_rms_vs_demos_mean_m": stat("rms_vs_demos_mean_m", "gpr"),
        "inter_demo_spread_m": stat("inter_demo_spread_m", "gpr"),
        "gpr_rms_over_spread": stat("rms_vs_mean_over_spread", "gpr"),
        "gpr_rms_over_max_demo": stat("rms_vs_mean_over_max_demo", "gpr"),
        "gpr_endpoint_error_m": stat("endpoint_error_m", "gpr"),
        "gpr_overshoot_m": stat("overshoot_m", "gpr"),
        "gpr_final_error_3tau_m": stat("final_error_m", "gpr"),
    }


def run(out: Path, quick: bool, names: list[str] | None = None) -> experiment.Result:
    names = names or (QUICK_SHAPES if quick else lasa.NAMES)
    out.mkdir(parents=True, exist_ok=True)
    print(f"[{NAME}] {len(names)} shapes × (LWR on demo 0, GPR on 7 demos), 4 CLI processes at a time", flush=True)
    with tempfile.TemporaryDirectory() as work:  # demo CSVs, models, rollouts (~140 MB for 30 shapes)
        results = lasa.evaluate(names, Path(work))
        amplitude = {n: lasa.lwr_single(n, Path(work) / n, scaling="amplitude") for n in names}
    same = {
        n: max(
            abs(a[k] - results[n]["lwr"][k]) / max(results[n]["lwr"][k], 1e-12) for k in ("rms_m", "endpoint_error_m")
        )
        for n, a in amplitude.items()
    }
    checks = {n: {**check(r), "lwr_amplitude_same": same[n] <= AMPLITUDE_SAME} for n, r in results.items()}
    plot_grid(results, out / "shapes.png")
    plot_errors(results, out / "errors.png")
    s = summary(results)
    strip = lambda d: {k: v for k, v in d.items() if not k.startswith("_")}  # noqa: E731
    failed = {n: [k for k, ok in c.items() if not ok] for n, c in checks.items() if not all(c.values())}
    not_converged = sorted(n for n, r in results.items() if r["gpr"]["final_error_m"] > CONVERGED_M)
    result = {
        "shapes": {n: {"lwr": strip(r["lwr"]), "gpr": strip(r["gpr"])} for n, r in results.items()},
        "summary": s,
        "lwr_amplitude_vs_none_max_relative_difference": max(same.values()),
        "checks_failed": failed,
        "bounds": {
            "lwr_rms_over_extent": LWR_RMS_OVER_EXTENT,
            "lwr_endpoint_m": LWR_ENDPOINT_M,
            "lwr_final_m": LWR_FINAL_M,
            "gpr_rms_over_max_demo": GPR_RMS_OVER_MAX_DEMO,
            "gpr_endpoint_m": GPR_ENDPOINT_M,
            "lwr_amplitude_same": AMPLITUDE_SAME,
        },
        "gpr_does_not_converge_after_tau": {
            "shapes_with_error_at_3tau_above_1mm": not_converged,
            "note": "the GPR forcing term is not multiplied by the phase and keeps its value near x = 0.01 "
            "for x -> 0 (length scale ~0.01-0.02 in phase), so the DMP settles at g + f(0)/(alpha_z beta_z)",
        },
        "lwr_rms_median_mm": s["lwr_rms_m"]["median"] * 1e3,
        "lwr_rms_max_mm": s["lwr_rms_m"]["max"] * 1e3,
        "gpr_rms_vs_mean_median_mm": s["gpr_rms_vs_mean_m"]["median"] * 1e3,
        "gpr_rms_vs_mean_max_mm": s["gpr_rms_vs_mean_m"]["max"] * 1e3,
        "gpr_final_error_3tau_max_mm": s["gpr_final_error_3tau_m"]["max"] * 1e3,
        "figures": ["shapes.png", "errors.png"],
    }
    for k, v in s.items():
        print(f"[{NAME}] {k}: median {v['median']:.4g}, max {v['max']:.4g} ({v['argmax']})")
    print(f"[{NAME}] LWR with --scaling amplitude vs none: max relative difference {max(same.values()):.1e}")
    print(f"[{NAME}] GPR error at 3τ > 1 mm on {len(not_converged)}/{len(names)} shapes (known defect, reported)")
    print(f"[{NAME}] {'all bounds hold' if not failed else f'bounds FAILED: {failed}'}", flush=True)
    checks = {f"{k}_every_shape": all(c[k] for c in checks.values()) for k in next(iter(checks.values()))}
    return experiment.finish(NAME, out, result, checks, quick)


if __name__ == "__main__":
    sys.exit(experiment.main(sys.modules[__name__]))
