"""Issue 5 item 3, robustness: the seed 002 circle of admittance_ftc_circle.py (perturbed MuJoCo WAM:
links +20 % mass/inertia, unknown 1.5 kg payload; AdmittanceFtc with its default adaptation, run (c))
with zero-mean Gaussian noise added to the MEASURED signals fed to the FMU every 1 ms step:
  q      sigma = 1e-4 rad          (each joint; the issue's value)
  qd     sigma = 1e-3 rad/s        (each joint; the issue's value)
  f_ext  sigma = 0.5 N             (each force component; the issue's value; the true wrench is zero)
  m_ext  sigma = 0.01 N m          (each torque component; our choice, the issue names only 0.5 N:
                                    the force noise acting at a 2 cm lever, a small-sensor moment/force
                                    noise ratio. 0.05 N m (5 cm... 10 cm levers) is run as a sensitivity
                                    case, reported, not asserted -- see MOMENT_SENSITIVITY)
white, independent per channel and step, fixed seeds (SEEDS). The plant is driven by the FMU's torque;
the noise never enters MuJoCo. Compared with the noise-free run at the same k_inf (0.05 and 0.01).
The FMU filters the measured wrench (parameter wrench_filter_tau, default two 10 ms first-order stages,
controllers/src/admittance/wrench_filter.rs); a run with the filter off (wrench_filter_tau = 0) shows why.

Tracking is measured on the TRUE state: joint error q_true - q_cmd, Cartesian error
|flange(q_true) - p_circle(t)| (so the admittance's reaction to the wrench noise counts as error).
Asserted (BOUND, per k_inf, stated before the runs): for every seed, the noisy Cartesian RMSE of the whole
run and of the second half, and the noisy joint RMSE of the second half, are at most REL x the noise-free
value + ABS; all outputs finite, |tau| <= torque limit, no funnel violation (FMU counter, on the measured q,
and |q_true - q_cmd| < rho), no MuJoCo instability; torque saturation accounted for: the FMU's
saturation_episodes counter = the rising edges of its saturated[i] outputs = the number of "saturated"
warnings in its log (logStatusWarning on, captured from fmpy's logger).
Why the second-half bound is looser at the seed's k_inf = 0.05: there the noise-free run's error drops
from ~10 mm to ~1 mm at t ~ 10.5 s when the adaptation has learnt the payload; with the funnel that wide
(barrier stiffness ~ 1/rho^2) the compliance to the measured wrench noise delays that drop, so the
second-half RMSE is the most noise-sensitive number of the whole table.

Quick form: seed 1 only (QUICK_SEEDS) and without the reported-only cases (moment sensitivity, filter
off); the bound is checked per seed, so it stays the same.

    .venv/bin/python -m skillfmu_validation.experiments.admittance_robustness [--full]
"""

from __future__ import annotations

import contextlib
import io
import sys
import time
from pathlib import Path

import numpy as np

from .. import experiment, figures, paths, perturbed_plant
from .. import robot as robot_mod
from . import admittance_ftc_circle as circ

NAME = "admittance_robustness"
ROBOT = "wam"
SIGMA_Q, SIGMA_QD, SIGMA_F, SIGMA_M = 1e-4, 1e-3, 0.5, 0.01
SEEDS = (1, 2, 3)
QUICK_SEEDS = (1,)
K_INFS = (0.05, 0.01)
# The bound (stated before the runs; checked per seed): k_inf -> (REL, ABS) for the Cartesian RMSE of the
# whole run [mm], of the second half [mm], and the joint RMSE of the second half [rad].
BOUND = {
    0.01: {
        "cartesian_rmse_mm_full": (1.2, 1.0),
        "cartesian_rmse_mm_second_half": (1.2, 1.0),
        "joint_rmse_norm_rad_second_half": (1.2, 2e-3),
    },
    0.05: {
        "cartesian_rmse_mm_full": (1.2, 1.0),
        "cartesian_rmse_mm_second_half": (2.0, 1.0),
        "joint_rmse_norm_rad_second_half": (2.0, 2e-3),
    },
}
# Reported, not asserted: the moment noise at 0.05 N m, and the wrench filter switched off.
MOMENT_SENSITIVITY = 0.05


# "all": the noise on q, qd and the wrench; "joint_sensors": q and qd only (same draws, wrench
# noise zeroed) -- run to separate the effect of the wrench noise, which the admittance model turns
# into a commanded motion. Reported only: "moment_0.05" (m_ext sigma = MOMENT_SENSITIVITY) and
# "all_unfiltered" (wrench_filter_tau = 0).
CHANNELS = ("all", "joint_sensors")
REPORTED_ONLY = ("moment_0.05", "all_unfiltered")


def make_noise(seed: int, steps: int, n: int, channels: str = "all") -> np.ndarray:
    """(steps, 2n + 6): q, qd, f_ext, m_ext noise."""
    rng = np.random.default_rng(seed)
    sig_m = MOMENT_SENSITIVITY if channels == "moment_0.05" else SIGMA_M
    sig = np.concatenate([np.full(n, SIGMA_Q), np.full(n, SIGMA_QD), np.full(3, SIGMA_F), np.full(3, sig_m)])
    out = rng.standard_normal((steps, 2 * n + 6)) * sig
    if channels == "joint_sensors":
        out[:, 2 * n :] = 0.0
    return out


def _run(m, q0, p_ref, v_ref, quat0, k_inf, noise, fmu_path, extra_params=None):
    buf = io.StringIO()
    err = None
    with contextlib.redirect_stdout(buf):  # fmpy's default logger prints "[WARNING] ..." lines
        try:
            r = circ.run_ftc(
                m,
                ROBOT,
                q0,
                p_ref,
                v_ref,
                quat0,
                k_inf,
                adapt=True,
                fmu_path=fmu_path,
                noise=noise,
                log_warnings=True,
                extra_params=extra_params,
            )
        except Exception as e:  # e.g. the plant diverged and the FMU refused the measured qd
            r, err = None, f"{type(e).__name__}: {e}"
    lines = buf.getvalue().splitlines()
    if err is not None:
        errors = [ln for ln in lines if ln.startswith("[ERROR]")]
        warn = [ln for ln in lines if ln.startswith("[WARNING]")]
        return None, {
            "aborted": err,
            "fmu_error_log": errors[-3:],
            "warnings_logged": len(warn),
            "last_warnings": warn[-3:],
        }
    return r, [ln for ln in lines if ln.startswith("[WARNING]")]


def _metrics(t, r: circ.FtcResult, cart, p_ref, tau_lim, log_lines) -> dict:
    met = circ._errors(t, r.q, r.q_cmd, cart, p_ref)
    e_true = r.q - r.q_cmd
    ratio_true = np.abs(e_true) / r.rho
    ratio_fmu = np.abs(r.e1) / r.rho
    sat = r.saturated[:-1]
    edges = int(sat[0].sum() + (sat[1:] & ~sat[:-1]).sum())
    finite = all(np.isfinite(x).all() for x in (r.tau, r.q_cmd, r.qd_cmd, r.e1, r.rho, r.w_norm, r.p_cmd, r.q, r.qd))
    met.update(
        {
            "all_outputs_finite": bool(finite),
            "max_tau_over_limit": (np.abs(r.tau).max(axis=0) / tau_lim).tolist(),
            "max_abs_e1_true_over_rho": float(ratio_true.max()),
            "max_abs_e1_measured_over_rho": float(ratio_fmu.max()),
            "funnel_violations_fmu": r.funnel_violations,
            "saturation_episodes_fmu": r.saturation_episodes,
            "saturated_rising_edges": edges,
            "saturated_steps_per_joint": sat.sum(axis=0).tolist(),
            "saturation_warnings_logged": sum("saturated" in ln for ln in log_lines),
            "funnel_warnings_logged": sum("funnel" in ln for ln in log_lines),
            "dostep_warning_returns": r.dostep_warnings,
            "first_log_lines": log_lines[:5],
            "p_cmd_minus_circle_rms_mm": 1e3 * float(np.sqrt(((r.p_cmd[:-1] - p_ref[:-1]) ** 2).sum(axis=1).mean())),
            "tau_rms_per_joint": np.sqrt((r.tau[:-1] ** 2).mean(axis=0)).tolist(),
            "final_W_norm": r.w_norm[-1].tolist(),
            "badqacc_warnings": r.badqacc,
            "wall_s": r.wall_s,
        }
    )
    return met


def check(clean: dict, noisy: dict, k_inf: float) -> list[str]:
    """The asserted conditions at k_inf; returns the failures (empty = pass)."""
    bad = []
    if not noisy["all_outputs_finite"]:
        bad.append("non-finite output")
    if max(noisy["max_tau_over_limit"]) > 1.0 + 1e-12:
        bad.append(f"|tau| above limit: {max(noisy['max_tau_over_limit'])}")
    if noisy["funnel_violations_fmu"] != 0 or noisy["max_abs_e1_true_over_rho"] >= 1.0:
        bad.append("funnel violated")
    if noisy["badqacc_warnings"] != 0:
        bad.append("MuJoCo badqacc")
    for key, (rel, ab) in BOUND[k_inf].items():
        lim = rel * clean[key] + ab
        if not noisy[key] <= lim:
            bad.append(f"{key} {noisy[key]:.4g} > {lim:.4g}")
    if not (noisy["saturation_episodes_fmu"] == noisy["saturated_rising_edges"] == noisy["saturation_warnings_logged"]):
        bad.append("saturation counter / saturated[i] edges / log disagree")
    return bad


def simulate(seeds=SEEDS, k_infs=K_INFS, channels=CHANNELS, fmu_dir: Path | None = None, progress: bool = False):
    rob = robot_mod.load(paths.robot_file(ROBOT))
    tau_lim = rob.array("torque_limit")
    m = perturbed_plant.load_model(rob)
    q0 = circ.Q0[ROBOT]
    c, quat0 = circ.flange_pose(m, q0)
    steps = int(round(circ.T_END / m.opt.timestep))
    t = np.arange(steps + 1) * m.opt.timestep
    p_ref, v_ref = circ.circle(c, t)
    fmu_path = fmu_dir / "AdmittanceFtc.fmu" if fmu_dir else None
    out = {
        "plant": perturbed_plant.description(),
        "robot": ROBOT,
        "run": "c (AdmittanceFtc, default adaptation)",
        "noise": {
            "q_rad": SIGMA_Q,
            "qd_rad_s": SIGMA_QD,
            "f_ext_N": SIGMA_F,
            "m_ext_Nm": SIGMA_M,
            "kind": "white Gaussian, independent per channel and 1 ms step, added to the FMU inputs only",
            "seeds": list(seeds),
            "generator": "numpy.random.default_rng(seed)",
        },
        "bound": {
            **{
                f"k_inf {k:g}": {key: f"<= {rel} x noise-free + {ab}" for key, (rel, ab) in b.items()}
                for k, b in BOUND.items()
            },
            "also": "finite outputs, |tau| <= limit, no funnel violation, saturation counter = "
            "saturated[i] rising edges = logged saturation warnings",
            "reported_only": {
                "moment_0.05": f"m_ext sigma {MOMENT_SENSITIVITY} N m",
                "all_unfiltered": "wrench_filter_tau = 0",
            },
        },
        "torque_limit_Nm": tau_lim.tolist(),
        "runs": {},
        "failures": {},
    }
    traces = {}
    for k_inf in k_infs:
        for seed, ch in [(None, None)] + [(s_, c_) for c_ in channels for s_ in seeds]:
            key = f"kinf{k_inf:g}_" + ("clean" if seed is None else f"{ch}_seed{seed}")
            if progress:
                print(f"[{NAME}] {key} ...", flush=True)
            noise = None if seed is None else make_noise(seed, steps, m.nu, "all" if ch == "all_unfiltered" else ch)
            extra = {"wrench_filter_tau": 0.0} if ch == "all_unfiltered" else None
            r, lines = _run(m, q0, p_ref, v_ref, quat0, k_inf, noise, fmu_path, extra)
            if r is None:
                out["runs"][key] = {"k_inf": k_inf, "seed": seed, "channels": ch, **lines}
                if ch not in REPORTED_ONLY:
                    out["failures"][key] = [lines["aborted"]]
                continue
            cart = circ.flange_path(m, r.q)
            met = _metrics(t, r, cart, p_ref, tau_lim, lines)
            met.update({"k_inf": k_inf, "seed": seed, "channels": ch})
            out["runs"][key] = met
            traces[key] = (r, cart)
            if seed is not None and ch not in REPORTED_ONLY:
                bad = check(out["runs"][f"kinf{k_inf:g}_clean"], met, k_inf)
                if bad:
                    out["failures"][key] = bad
    return out, (t, p_ref, traces)


def error_figure(t, p_ref, traces, k_inf, seed, path: Path) -> Path:
    plt = figures.plt
    rc, cc = traces[f"kinf{k_inf:g}_clean"]
    noisy = [k for k in traces if k.startswith(f"kinf{k_inf:g}_all_seed")]
    rn, cn = traces[noisy[0]]
    seed = noisy[0].split("_", 1)[1]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for label, cart, col in (("noise-free", cc, "k"), (f"noisy ({seed})", cn, "C3")):
        ax1.semilogy(t, 1e3 * np.maximum(np.linalg.norm(cart - p_ref, axis=1), 1e-6), col, lw=0.7, label=label)
    ax1.set_ylabel("|flange(q) - p_circle| [mm]")
    ax1.grid(alpha=0.3, which="both")
    ax1.legend(fontsize=8)
    for label, r, col in (("noise-free", rc, "k"), (f"noisy ({seed})", rn, "C3")):
        ax2.semilogy(t, np.maximum(np.linalg.norm(r.q - r.q_cmd, axis=1), 1e-9), col, lw=0.7, label=label)
    ax2.semilogy(t, rc.rho.min(axis=1), "C0--", lw=0.8, label="min_i rho_i (funnel)")
    ax2.set_ylabel("||q_true - q_cmd|| [rad]")
    ax2.set_xlabel("t [s]")
    ax2.grid(alpha=0.3, which="both")
    ax2.legend(fontsize=8)
    fig.suptitle(
        f"WAM perturbed, AdmittanceFtc (c), k_inf = {k_inf:g}: noise q {SIGMA_Q:g} rad, qd {SIGMA_QD:g} rad/s, "
        f"f {SIGMA_F:g} N, m {SIGMA_M:g} N m (wrench filter on)",
        fontsize=9,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def run(out_dir: Path, quick: bool) -> experiment.Result:
    out_dir.mkdir(parents=True, exist_ok=True)
    wall0 = time.perf_counter()
    if quick:
        result, (t, p_ref, traces) = simulate(seeds=QUICK_SEEDS, channels=CHANNELS, progress=True)
    else:
        result, (t, p_ref, traces) = simulate(channels=CHANNELS + REPORTED_ONLY, progress=True)
    result["wall_total_s"] = time.perf_counter() - wall0
    result["figures"] = []
    for k_inf in K_INFS:
        fn = f"wam_error_noisy_vs_clean_kinf{k_inf:g}.png"
        error_figure(t, p_ref, traces, k_inf, SEEDS[0], out_dir / fn)
        result["figures"].append(fn)
    rows = [
        [
            "run",
            "Cart RMSE all [mm]",
            "Cart RMSE 2nd [mm]",
            "joint RMSE 2nd [rad]",
            "max|tau|/lim",
            "max|e1|/rho (true)",
            "violations",
            "sat. episodes",
            "sat. warnings logged",
        ]
    ]
    for key, r in result["runs"].items():
        if "aborted" in r:
            rows.append([key, "ABORTED: " + r["aborted"]] + ["-"] * 7)
            continue
        rows.append(
            [
                key,
                r["cartesian_rmse_mm_full"],
                r["cartesian_rmse_mm_second_half"],
                r["joint_rmse_norm_rad_second_half"],
                max(r["max_tau_over_limit"]),
                r["max_abs_e1_true_over_rho"],
                r["funnel_violations_fmu"],
                r["saturation_episodes_fmu"],
                r["saturation_warnings_logged"],
            ]
        )
    result["table"] = rows
    for row in rows:
        print("  " + " | ".join(f"{v:.4g}" if isinstance(v, float) else str(v) for v in row))
    if result["failures"]:
        print(f"[{NAME}] FAILED: {result['failures']}", file=sys.stderr)
    print(f"[{NAME}] done in {result['wall_total_s']:.1f} s", flush=True)
    return experiment.finish(NAME, out_dir, result, {"bounds_hold": not result["failures"]}, quick)


if __name__ == "__main__":
    sys.exit(experiment.main(sys.modules[__name__]))
