"""Seed 002 §5.2-style pouring skill (issue 4 item 4): four synthetic demonstrations (pouring_demos.py:
reach-and-lift, a ≈ 115° tilt brought back to ≈ 45°, raw 8-channel sEMG) learned by
`skillfmu learn dmp --forcing gpr` with the seed's stiffness ranges (§G: [200, 500] N/m,
[10, 20] N·m/rad, η = 15), reproduced and generalised to a new goal position and orientation.

Measured, per rollout (reproduction: the model's own goal; generalisation: `--goal`):
- the state at t = τ (end of the demonstrated duration): position and orientation error to the goal,
  speed; after τ: the overshoot past the goal, the largest deviation and the error at t = 3 τ, reported
  separately (known DMP behaviour: the forcing term fades with the phase, not at once);
- ‖q‖ − 1 over the whole rollout; the stiffness range for t ≤ τ and over the whole rollout vs §G;
- the reproduction against the demonstrations' mean shape after time normalisation (s = t/T), for
  position, orientation (rotation vector from the common start q₀) and stiffness, with the spread of
  the demonstrations about their mean as the reference scale.

Quick and full form are the same (seconds).

    .venv/bin/python -m skillfmu_validation.experiments.pouring_skill
"""

from __future__ import annotations

import shutil
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .. import experiment, skills  # noqa: E402
from .. import geometry as geo
from .. import pouring_demos as pd  # noqa: E402

NAME = "pouring_skill"
SETTLE = 3.0
N_NORM = 400
# New goal: 15 cm further along y, 5 cm lower, 10 cm back in x; orientation: the demonstrated goal
# turned by 30° of yaw about the base z-axis (the cup is elsewhere and the bottle pours sideways).
GOAL_SHIFT = np.array([-0.10, 0.15, -0.05])
GOAL_YAW_DEG = 30.0

# Bounds (justification in tests/python/test_pouring_skill.py, from the measured values below).
GOAL_POS_TOL_M = 2e-3  # at t = τ
GOAL_ANG_TOL_RAD = np.radians(2.0)
UNIT_NORM_TOL = 1e-12
# Reproduction vs the demos' mean ≤ the farthest demonstration's RMS distance from it (position and
# orientation; the stiffness is reported, not bounded: the GPR smooths it away, see the tests).
SHAPE_PARTS = ("position", "orientation")
K_REL_TOL = 0.02  # stiffness for t ≤ τ within [k_min, k_max] up to 2 % of the range


def rollouts(work: Path, demos=None) -> dict:
    demos = demos or pd.generate()
    csvs = pd.write(demos, work / "demos")
    model_path = work / "model.json"
    model = skills.learn(csvs, model_path, forcing="gpr", emg=pd.EMG_OPTIONS)
    tau = model["params"]["tau"]
    goal_p = np.array(model["position"]["spec"]["goal"])
    g = model["orientation"]["spec"]["goal"]
    goal_q = np.array([g["w"], g["x"], g["y"], g["z"]])
    new_p = goal_p + GOAL_SHIFT
    yaw = geo.axis_angle_quat(np.array([0.0, 0.0, 1.0]), np.radians(GOAL_YAW_DEG))
    new_q = geo.quat_mul(yaw, goal_q)
    rep = skills.rollout(model_path, work / "reproduction.csv", duration=SETTLE * tau)
    gen = skills.rollout(model_path, work / "generalisation.csv", duration=SETTLE * tau, goal=[*new_p, *new_q])
    return {
        "demos": demos,
        "model": model,
        "tau": tau,
        "goal": (goal_p, goal_q),
        "new_goal": (new_p, new_q),
        "reproduction": rep,
        "generalisation": gen,
    }


def _pq(r):
    return (
        np.column_stack([r["x"], r["y"], r["z"]]),
        np.column_stack([r["qw"], r["qx"], r["qy"], r["qz"]]),
        np.column_stack([r[f"k_{a}"] for a in ("x", "y", "z", "rx", "ry", "rz")]),
    )


def goal_metrics(r, tau: float, goal_p: np.ndarray, goal_q: np.ndarray, approach: np.ndarray) -> dict:
    t = r["t"]
    p, q, k = _pq(r)
    i_tau = int(np.argmin(np.abs(t - tau)))
    after = t >= t[i_tau]
    ang = np.linalg.norm(geo.rotvec_between(q, goal_q), axis=1)
    dist = np.linalg.norm(p - goal_p, axis=1)
    v = np.column_stack([r["vx"], r["vy"], r["vz"]])
    w = np.column_stack([r["wx"], r["wy"], r["wz"]])
    return {
        "position_error_at_tau_m": float(dist[i_tau]),
        "orientation_error_at_tau_rad": float(ang[i_tau]),
        "speed_at_tau_m_s": float(np.linalg.norm(v[i_tau])),
        "angular_speed_at_tau_rad_s": float(np.linalg.norm(w[i_tau])),
        "position_overshoot_after_tau_m": float(max(0.0, ((p[after] - goal_p) @ approach).max())),
        "max_position_error_after_tau_m": float(dist[after].max()),
        "max_orientation_error_after_tau_rad": float(ang[after].max()),
        "position_error_at_end_m": float(dist[-1]),
        "orientation_error_at_end_rad": float(ang[-1]),
        "rollout_end_s": float(t[-1]),
        "max_unit_norm_error": float(np.abs(np.linalg.norm(q, axis=1) - 1).max()),
        "stiffness_min_to_tau": k[: i_tau + 1].min(axis=0).tolist(),
        "stiffness_max_to_tau": k[: i_tau + 1].max(axis=0).tolist(),
        "stiffness_min": k.min(axis=0).tolist(),
        "stiffness_max": k.max(axis=0).tolist(),
        "max_tilt_from_start_deg": float(
            np.degrees(np.linalg.norm(geo.rotvec_between(q, q[0]), axis=1)[: i_tau + 1].max())
        ),
    }


def shape_metrics(res: dict) -> dict:
    """Reproduction vs the mean of the time-normalised demonstrations (and their spread about it);
    res["reference"] (default: the demonstrations learned from) are the demonstrations compared with."""
    s = np.linspace(0, 1, N_NORM)
    demos, tau, r = res.get("reference") or res["demos"], res["tau"], res["reproduction"]
    p, q, k = _pq(r)
    rvec = lambda qq: geo.rotvec_between(qq, pd.Q0)  # noqa: E731  (every demonstration starts at Q0)

    def norm_demo(d):
        ts = s * d.t[-1]
        qi = skills.interp_rows(ts, d.t, d.q)
        qi /= np.linalg.norm(qi, axis=1, keepdims=True)
        return (skills.interp_rows(ts, d.t, d.p), rvec(qi), skills.interp_rows(ts, d.t, pd.stiffness_g(d.emg)))

    D = [norm_demo(d) for d in demos]
    qr = skills.interp_rows(s * tau, r["t"], q)
    qr /= np.linalg.norm(qr, axis=1, keepdims=True)
    R = (skills.interp_rows(s * tau, r["t"], p), rvec(qr), skills.interp_rows(s * tau, r["t"], k))
    out = {}
    for j, (label, unit) in enumerate(
        [
            ("position", "m"),
            ("orientation", "rad"),
            ("stiffness_translational", "N/m"),
            ("stiffness_rotational", "Nm/rad"),
        ]
    ):
        jj = min(j, 2)
        sl = slice(None) if j < 2 else (slice(0, 3) if j == 2 else slice(3, 6))
        stack = np.stack([d[jj][:, sl] for d in D])
        mean = stack.mean(axis=0)
        rep = R[jj][:, sl]
        spread_each = np.sqrt(np.mean(np.sum((stack - mean) ** 2, axis=-1), axis=1))
        out[label] = {
            "unit": unit,
            "rms_vs_mean": float(np.sqrt(np.mean(np.sum((rep - mean) ** 2, axis=-1)))),
            "inter_demo_spread": float(np.sqrt(np.mean(spread_each**2))),
            "max_demo_rms_to_mean": float(spread_each.max()),
        }
        out[label]["ratio"] = out[label]["rms_vs_mean"] / out[label]["inter_demo_spread"]
    return out


def approach_dir(demos) -> np.ndarray:
    v = np.mean([d.p[-1] - d.p[-max(2, len(d.t) // 20)] for d in demos], axis=0)
    n = np.linalg.norm(v)
    return v / n if n > 0 else np.zeros(3)


def evaluate(work: Path, demos=None, reference=None) -> dict:
    """Learn from `demos` (default: pouring_demos.generate()), compare the shape with `reference`."""
    res = rollouts(work, demos)
    res["reference"] = reference
    a = approach_dir(res["demos"])
    res["metrics"] = {
        "tau_s": res["tau"],
        "reproduction": goal_metrics(res["reproduction"], res["tau"], *res["goal"], a),
        "generalisation": goal_metrics(res["generalisation"], res["tau"], *res["new_goal"], a),
        "shape": shape_metrics(res),
        "demo_max_tilt_deg": [float(np.degrees(d.tilt.max())) for d in res["demos"]],
        "demo_durations_s": [float(d.t[-1]) for d in res["demos"]],
        "goal": [*res["goal"][0].tolist(), *res["goal"][1].tolist()],
        "new_goal": [*res["new_goal"][0].tolist(), *res["new_goal"][1].tolist()],
        "gpr_hyper": {part: res["model"][part]["forcing"]["hyper"] for part in ("position", "orientation")}
        | {"stiffness": res["model"]["stiffness"]["dmp"]["forcing"]["hyper"]},
        "stiffness_encoding_floor": res["model"]["stiffness"]["encoding"]["k_min"],
    }
    return res


def checks(m: dict) -> dict[str, bool]:
    c = {}
    for case in ("reproduction", "generalisation"):
        g = m[case]
        c[f"{case}: position at tau within {GOAL_POS_TOL_M * 1e3:g} mm"] = (
            g["position_error_at_tau_m"] <= GOAL_POS_TOL_M
        )
        c[f"{case}: orientation at tau within 2 deg"] = g["orientation_error_at_tau_rad"] <= GOAL_ANG_TOL_RAD
        c[f"{case}: unit quaternion to 1e-12"] = g["max_unit_norm_error"] <= UNIT_NORM_TOL
        lo, hi = np.array(g["stiffness_min_to_tau"]), np.array(g["stiffness_max_to_tau"])
        slack = K_REL_TOL * (pd.K_MAX - pd.K_MIN)
        c[f"{case}: stiffness within [k_min, k_max] for t <= tau"] = bool(
            np.all(lo >= pd.K_MIN - slack) and np.all(hi <= pd.K_MAX + slack)
        )
        c[f"{case}: tilt > 100 deg reproduced"] = g["max_tilt_from_start_deg"] > 100.0
    for part in SHAPE_PARTS:
        v = m["shape"][part]
        c[f"reproduction: {part} vs demos' mean <= farthest demo's"] = v["rms_vs_mean"] <= v["max_demo_rms_to_mean"]
    return c


def plot(res: dict, out: Path) -> list[str]:
    demos, rep, gen, tau = res["demos"], res["reproduction"], res["generalisation"], res["tau"]
    figs = []
    # position
    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    for j, c in enumerate("xyz"):
        ax = axes[j]
        for i, d in enumerate(demos):
            ax.plot(d.t, d.p[:, j], color="0.6", lw=1, label="demonstrations" if i == 0 else None)
        ax.plot(rep["t"], rep[c], "C0", lw=1.5, label="reproduction")
        ax.plot(gen["t"], gen[c], "C3", lw=1.5, label="generalisation (new goal)")
        ax.axhline(res["goal"][0][j], color="C0", ls=":", lw=0.8)
        ax.axhline(res["new_goal"][0][j], color="C3", ls=":", lw=0.8)
        ax.axvline(tau, color="k", ls="--", lw=0.6)
        ax.set_ylabel(f"{c} [m]")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="best")
    axes[0].set_title("pouring: position (dotted: goals; dashed: t = τ)")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(out / "position.png", dpi=110)
    plt.close(fig)
    figs.append("position.png")
    # orientation: rotation angle from the start, and quaternion components
    fig, axes = plt.subplots(5, 1, figsize=(9, 10), sharex=True)
    for i, d in enumerate(demos):
        ang = np.degrees(np.linalg.norm(geo.rotvec_between(d.q, d.q[0]), axis=1))
        axes[0].plot(d.t, ang, color="0.6", lw=1, label="demonstrations" if i == 0 else None)
        for c in range(4):
            axes[c + 1].plot(d.t, d.q[:, c], color="0.6", lw=1)
    for r, col, label in ((rep, "C0", "reproduction"), (gen, "C3", "generalisation (new goal)")):
        q = np.column_stack([r["qw"], r["qx"], r["qy"], r["qz"]])
        axes[0].plot(r["t"], np.degrees(np.linalg.norm(geo.rotvec_between(q, q[0]), axis=1)), col, lw=1.5, label=label)
        for c in range(4):
            axes[c + 1].plot(r["t"], q[:, c], col, lw=1.5)
    for gq, col in ((res["goal"][1], "C0"), (res["new_goal"][1], "C3")):
        for k in range(4):
            axes[k + 1].axhline(gq[k], color=col, ls=":", lw=0.8)
    axes[0].set_ylabel("rotation from\nstart [deg]")
    for k, n in enumerate(("qw", "qx", "qy", "qz")):
        axes[k + 1].set_ylabel(n)
    for ax in axes:
        ax.axvline(tau, color="k", ls="--", lw=0.6)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[0].set_title("pouring: orientation (quaternion DMP, GPR forcing)")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(out / "orientation.png", dpi=110)
    plt.close(fig)
    figs.append("orientation.png")
    # stiffness
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for j, (ax, col, unit) in enumerate(((axes[0], "k_x", "N/m"), (axes[1], "k_rx", "N·m/rad"))):
        idx = 0 if j == 0 else 3
        for i, d in enumerate(demos):
            ax.plot(
                d.t,
                pd.stiffness_g(d.emg)[:, idx],
                color="0.6",
                lw=1,
                label="demonstrations (§G of the sEMG)" if i == 0 else None,
            )
        ax.plot(rep["t"], rep[col], "C0", lw=1.5, label="reproduction")
        ax.plot(gen["t"], gen[col], "C3", lw=1.5, ls="--", label="generalisation")
        ax.axhline(pd.K_MIN[idx], color="r", lw=0.8, ls=":", label="k_min, k_max (§G)")
        ax.axhline(pd.K_MAX[idx], color="r", lw=0.8, ls=":")
        ax.axvline(tau, color="k", ls="--", lw=0.6)
        ax.set_ylabel(f"{col} [{unit}]\n(x = y = z axes)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[0].set_title("pouring: stiffness from sEMG (translational, rotational)")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(out / "stiffness.png", dpi=110)
    plt.close(fig)
    figs.append("stiffness.png")
    # 3-D path
    fig = plt.figure(figsize=(6, 5))
    ax = fig.add_subplot(projection="3d")
    for i, d in enumerate(demos):
        ax.plot(*d.p.T, color="0.6", lw=1, label="demonstrations" if i == 0 else None)
    ax.plot(rep["x"], rep["y"], rep["z"], "C0", lw=1.5, label="reproduction")
    ax.plot(gen["x"], gen["y"], gen["z"], "C3", lw=1.5, label="generalisation")
    ax.scatter(*res["new_goal"][0], color="C3", marker="x")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "path3d.png", dpi=110)
    plt.close(fig)
    figs.append("path3d.png")
    return figs


def run(out: Path, quick: bool) -> experiment.Result:
    out.mkdir(parents=True, exist_ok=True)
    print(
        f"[{NAME}] generating {pd.N_DEMOS} demonstrations (seed {pd.SEED}), learning with GPR, rolling out", flush=True
    )
    with tempfile.TemporaryDirectory() as work:  # the 3 τ rollouts at 1 ms are ~19 MB; keep demos + model
        res = evaluate(Path(work))
        shutil.rmtree(out / "demos", ignore_errors=True)
        shutil.copytree(Path(work) / "demos", out / "demos")
        shutil.copy(Path(work) / "model.json", out / "model.json")
    m = res["metrics"]
    c = checks(m)
    figs = plot(res, out)
    for case in ("reproduction", "generalisation"):
        g = m[case]
        print(
            f"[{NAME}] {case}: at τ |Δp| {g['position_error_at_tau_m'] * 1e3:.3f} mm, "
            f"angle {np.degrees(g['orientation_error_at_tau_rad']):.3f}°; after τ overshoot "
            f"{g['position_overshoot_after_tau_m'] * 1e3:.3f} mm, at 3τ |Δp| {g['position_error_at_end_m'] * 1e3:.3f} mm, "
            f"angle {np.degrees(g['orientation_error_at_end_rad']):.3f}°; |‖q‖−1| ≤ {g['max_unit_norm_error']:.1e}; "
            f"K(t≤τ) ∈ [{min(g['stiffness_min_to_tau'][:3]):.1f}, {max(g['stiffness_max_to_tau'][:3]):.1f}] N/m, "
            f"[{min(g['stiffness_min_to_tau'][3:]):.2f}, {max(g['stiffness_max_to_tau'][3:]):.2f}] Nm/rad; "
            f"whole rollout [{min(g['stiffness_min'][:3]):.1f}, {max(g['stiffness_max'][:3]):.1f}] N/m, "
            f"[{min(g['stiffness_min'][3:]):.2f}, {max(g['stiffness_max'][3:]):.2f}] Nm/rad",
            flush=True,
        )
    for part, v in m["shape"].items():
        print(
            f"[{NAME}] shape {part}: rms vs demos' mean {v['rms_vs_mean']:.4g} {v['unit']}, "
            f"demos' spread {v['inter_demo_spread']:.4g} (ratio {v['ratio']:.2f})",
            flush=True,
        )
    for k, ok in c.items():
        print(f"[{NAME}] {'ok  ' if ok else 'FAIL'} {k}")
    result = {
        **m,
        "figures": figs,
        "reproduction_position_error_at_tau_mm": m["reproduction"]["position_error_at_tau_m"] * 1e3,
        "generalisation_position_error_at_tau_mm": m["generalisation"]["position_error_at_tau_m"] * 1e3,
        "generalisation_orientation_error_at_tau_deg": float(
            np.degrees(m["generalisation"]["orientation_error_at_tau_rad"])
        ),
        "generalisation_position_error_at_3tau_mm": m["generalisation"]["position_error_at_end_m"] * 1e3,
    }
    return experiment.finish(NAME, out, result, c, quick)


if __name__ == "__main__":
    sys.exit(experiment.main(sys.modules[__name__]))
