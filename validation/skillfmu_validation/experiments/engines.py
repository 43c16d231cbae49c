"""Issue 13: the scenarios as SSP 1.0 packages (`cargo xtask ssp`, target/ssp/<scenario>.ssp) run by three
engines (validation/skillfmu_validation/engines/): libcosim (fixed-step), fmpy (a fixed-step master with
libcosim's algorithm over fmpy's SSP reader) and the lock-step master (zero delay, validation/cosim.py's
ordering) with the package's MujocoPlant FMU; and, as the existing Python experiments run it, the
lock-step master with validation's Python MuJoCo plant in the FMU's place ("python").

Per scenario: max |q_A - q_B| and max |tau_A - tau_B| between engines (row k: the plant's state at t_k and
the torque it applies over [t_k, t_k+1]); the scenario's metrics and the claim the existing experiment
asserts for it, per engine:
  wam_hold (gravity_hold): flange drift <= 1 mm over the hold, |tau| below the limits;
  wam_quintic (wam_pd): JointQuintic -> PdBaseline -> plant; |tau| within the limits, tracking error <= 1e-3 rad;
  circle (admittance_ftc_circle, run c_kinf0.05): AdmittanceFtc's e1 inside its funnel (max |e1|/rho < 1;
    funnel margin = 1 - max |e1|/rho), Cartesian RMSE of the flange against the analytic circle, joint
    RMSE of e1, peak |f_ext|;
  pouring_contact (admittance_contact): run with the push (the plant's push_schedule: admittance_contact's
    raised cosine on the tool) and without (the package's variant pouring_contact_free); the flange
    deflection push minus no-push yields by F/K within 10 % on the push axis in the plateau, the cross axes stay
    below 2 mm, it returns below 1 mm in the return window, e1 stays inside the funnel in both runs;
    tracking RMSE = |flange - DMP p| of the no-push run.
  peg_in_hole (peg_in_hole_assembly; engines_peg.py): the adapted (Σ profile) and fixed-stiffness packages;
    the insertion completes in both and the adapted steady lateral force is >= FORCE_FACTOR_MIN times lower,
    beside the experiment's own Python master (its min-jerk plan, W_a = 1).
A fixed-step engine delays every connection by one communication step (the controller's torque over
[t_k, t_k+1] comes from the state at t_{k-1}): the cost of that delay is the fixed-step minus lock-step
difference. "lockstep" vs "python" is the MujocoPlant FMU against the Python plant under the same master
and reference; on the pouring push they differ by construction: the FMU measures f_ext with its
force/torque sensors at the flange and takes the push on body `tool`, the Python plant (as
admittance_contact) applies it to the bottle body through the flange origin and feeds the exact push.
With the Python plant the lock-step master over pouring_contact.ssp is admittance_contact's own loop:
existing_experiment_vs_engine compares every engine's push run with that loop (its DMP FMU, its plant).
The circle's reference is the CartesianDmp skill learned from the sampled circle (its own reproduction
error against the analytic circle is reported: skill_vs_circle_rmse_mm), so its RMSE against the analytic
circle is not the Python experiment's (python_master_circle: that experiment's loop on the analytic
circle itself); tracking its own reference (cartesian_rmse_vs_skill_mm) is the comparable number.
Speed: closed-loop steps/s of every engine on the circle in one process (circle_speed), as a ratio to the
Python master (admittance_ftc_circle's own loop, run c_kinf0.05 on the analytic circle).

Quick and full form are the same (every scenario once per engine, about a minute).

    .venv/bin/python -m skillfmu_validation.experiments.engines
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

from .. import experiment, figures, paths, perturbed_plant
from .. import robot as robot_mod
from ..engines import fixed_step, libcosim, lockstep
from ..engines.plant_python import PythonPlant
from . import admittance_contact as contact_exp
from . import admittance_ftc_circle as circle_exp
from . import engines_peg, gravity_hold, wam_pd

NAME = "engines"
N = 7
SSP_DIR = paths.REPO / "target" / "ssp"
# scenario -> (controller component, nominal robot of the Python plant)
SCENARIOS = {
    "wam_hold": ("pd", "wam"),
    "wam_quintic": ("pd", "wam"),
    "circle": ("ftc", "wam"),
    "pouring_contact": ("ftc", "wam"),
}
FREE_RUN = {"pouring_contact": "pouring_contact_free"}  # the variant without the push
ENGINES = ("libcosim", "fmpy", "lockstep", "python")


def idx(comp: str, base: str, n: int) -> list[str]:
    return [f"{comp}.{base}[{i}]" for i in range(1, n + 1)]


def record_of(ctrl: str) -> list[str]:
    rec = idx("plant", "q", N) + idx("plant", "qd", N) + idx("plant", "p", 3) + idx(ctrl, "tau", N)
    if ctrl == "pd":
        rec += idx("pd", "q_ref", N)  # the hold's parameter or JointQuintic's output
    if ctrl == "ftc":
        rec += idx("plant", "f_ext", 3) + idx("ftc", "e1", N) + idx("ftc", "rho", N)
        rec += idx("dmp", "p", 3) + idx("dmp", "K", 3)
    return rec


def run_engine(engine: str, ssp: Path, ctrl: str, robot: str):
    rec = record_of(ctrl)
    if engine == "libcosim":
        return libcosim.run(ssp, rec)
    if engine == "fmpy":
        return fixed_step.run(ssp, rec)
    if engine == "lockstep":
        return lockstep.run(ssp, rec)
    return lockstep.run(ssp, rec, python_plant=("plant", lambda unit: PythonPlant(unit, robot)))


def _rmse(x: np.ndarray) -> float:
    return float(np.sqrt((x**2).sum(axis=1).mean()))


def metrics(scenario: str, tr, ctrl: str) -> dict:
    q, tau, p = tr.array("plant", "q", N), tr.array(ctrl, "tau", N), tr.array("plant", "p", 3)
    out = {"steps_per_s": tr.steps_per_s, "wall_s": tr.wall_s}
    if scenario == "wam_hold":
        limits = robot_mod.load(paths.robot_file("wam")).array("torque_limit")
        drift = np.linalg.norm(p - p[0], axis=1)
        out.update(
            {
                "max_flange_drift_mm": 1e3 * float(drift.max()),
                "joint_rmse_rad": _rmse(q - gravity_hold.POSES["wam"]),
                "max_tau_over_limit": float((np.abs(tau) / limits).max()),
            }
        )
        out["claim_holds"] = bool(
            out["max_flange_drift_mm"] <= gravity_hold.DRIFT_BOUND_M * 1e3 and out["max_tau_over_limit"] < 1.0
        )
    elif scenario == "wam_quintic":
        limits = robot_mod.load(paths.robot_file("wam")).array("torque_limit")
        err = tr.array("pd", "q_ref", N) - q
        track = (tr.t >= wam_pd.T_HOLD) & (tr.t <= wam_pd.T_HOLD + wam_pd.T_MOVE)
        out.update(
            {
                "max_abs_error_tracking_rad": float(np.abs(err[track]).max()),
                "joint_rmse_rad": _rmse(err[track]),
                "final_error_rad": float(np.abs(err[-1]).max()),
                "max_tau_over_limit": float((np.abs(tau) / limits).max()),
            }
        )
        # wam_pd's claims (tests/python/test_closed_loop.py): torques within the drive limits, tracking
        # error <= 1e-3 rad; the final error bound there (1e-5) assumes MuJoCo's exact G(q) as feed-forward,
        # here the nominal model's compensates gravity: reported, not asserted.
        out["claim_holds"] = bool(out["max_tau_over_limit"] <= 1.0 and out["max_abs_error_tracking_rad"] <= 1e-3)
    else:
        e1, rho = tr.array("ftc", "e1", N), tr.array("ftc", "rho", N)
        c = p[0]  # the circle starts at the flange position at q0 (admittance_ftc_circle)
        p_ref, _ = circle_exp.circle(c, tr.t)
        ratio = float((np.abs(e1) / rho).max())
        f = tr.array("plant", "f_ext", 3) if "plant.f_ext[1]" in tr.values else np.zeros((len(tr.t), 3))
        p_dmp = tr.array("dmp", "p", 3)
        out.update(
            {
                "cartesian_rmse_mm": 1e3 * _rmse(p - p_ref),
                "cartesian_rmse_vs_skill_mm": 1e3 * _rmse(p - p_dmp),
                "skill_vs_circle_rmse_mm": 1e3 * _rmse(p_dmp - p_ref),
                "cartesian_max_mm": 1e3 * float(np.linalg.norm(p - p_ref, axis=1).max()),
                "joint_rmse_e1_rad": _rmse(e1),
                "max_abs_e1_over_rho": ratio,
                "funnel_margin": 1.0 - ratio,
                "peak_f_ext_N": float(np.linalg.norm(f, axis=1).max()),
            }
        )
        out["claim_holds"] = bool(ratio < 1.0)
    return out


def contact_metrics(free, pushed) -> dict:
    """admittance_contact's claims from the plant's flange position in the two runs."""
    t = np.arange(len(free.t)) * free.t[1]  # admittance_contact's grid k h (its window masks)
    out = metrics("circle", pushed, "ftc")
    for k in ("cartesian_rmse_mm", "cartesian_max_mm", "cartesian_rmse_vs_skill_mm", "skill_vs_circle_rmse_mm"):
        out.pop(k)
    p_free, p_push = free.array("plant", "p", 3), pushed.array("plant", "p", 3)
    defl = p_push - p_free
    f = np.outer(contact_exp.push_profile(t), contact_exp.F_PUSH)
    f_over_k = f / pushed.array("dmp", "K", 3)
    t0, length, ramp = contact_exp.PUSH_T0, contact_exp.PUSH_LEN, contact_exp.RAMP_S
    plateau = (t >= t0 + ramp + 0.15) & (t <= t0 + length - ramp)
    after = t >= t0 + length + contact_exp.RETURN_WAIT_S  # to the end, as admittance_contact checks it
    ax = int(np.argmax(np.abs(contact_exp.F_PUSH)))
    cross = [i for i in range(3) if i != ax]
    ratio_free = float((np.abs(free.array("ftc", "e1", N)) / free.array("ftc", "rho", N)).max())
    out.update(
        {
            "tracking_rmse_mm": 1e3 * _rmse(p_free - free.array("dmp", "p", 3)),
            "plateau_deflection_over_F_over_K": float(defl[plateau, ax].mean() / f_over_k[plateau, ax].mean()),
            "plateau_max_cross_axis_deflection_mm": 1e3 * float(np.abs(defl[plateau][:, cross]).max()),
            "return_error_max_mm": 1e3 * float(np.linalg.norm(defl[after], axis=1).max()),
            "max_abs_e1_over_rho": max(out["max_abs_e1_over_rho"], ratio_free),
            "funnel_margin": 1.0 - max(out["max_abs_e1_over_rho"], ratio_free),
            "steps_per_s": 0.5 * (free.steps_per_s + pushed.steps_per_s),
        }
    )
    out["claim_holds"] = bool(
        abs(out["plateau_deflection_over_F_over_K"] - 1.0) <= contact_exp.DEFLECTION_REL_TOL
        and out["plateau_max_cross_axis_deflection_mm"] <= 1e3 * contact_exp.CROSS_TOL_M
        and out["return_error_max_mm"] <= 1e3 * contact_exp.RETURN_TOL_M
        and out["max_abs_e1_over_rho"] < 1.0
    )
    return out


def differences(traces: dict, ctrl: str) -> dict:
    out = {}
    pairs = [("libcosim", "fmpy"), ("fmpy", "lockstep"), ("libcosim", "lockstep"), ("lockstep", "python")]
    for a, b in pairs:
        ta, tb = traces[a], traces[b]
        out[f"{a}_vs_{b}"] = {
            "max_abs_q_rad": float(np.abs(ta.array("plant", "q", N) - tb.array("plant", "q", N)).max()),
            "max_abs_tau_Nm": float(np.abs(ta.array(ctrl, "tau", N) - tb.array(ctrl, "tau", N)).max()),
        }
    return out


def figure(scenario: str, traces: dict, path: Path) -> Path:
    plt = figures.plt
    fig, axes = plt.subplots(N, 2, figsize=(12, 1.5 * N), sharex=True)
    for e, style in zip(ENGINES, ("C0-", "C1--", "C2-", "k:")):
        tr = traces[e]
        q, tau = tr.array("plant", "q", N), tr.array(SCENARIOS[scenario][0], "tau", N)
        for i in range(N):
            axes[i, 0].plot(tr.t, q[:, i], style, lw=0.8, label=e)
            axes[i, 1].plot(tr.t, tau[:, i], style, lw=0.8, label=e)
    for i in range(N):
        axes[i, 0].set_ylabel(f"q[{i + 1}] [rad]", fontsize=8)
        axes[i, 1].set_ylabel(f"tau[{i + 1}] [N m]", fontsize=8)
    axes[0, 0].legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("t [s]")
    axes[-1, 1].set_xlabel("t [s]")
    fig.suptitle(f"{scenario}: the three engines (and the Python plant) overlaid")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def difference_figure(scenario: str, traces: dict, path: Path) -> Path:
    """|q_A - q_B| (max over the joints) against t, per engine pair, log scale (floored at 1e-18)."""
    curves = {
        f"{a} - {b}": np.maximum(
            np.abs(traces[a].array("plant", "q", N) - traces[b].array("plant", "q", N)).max(axis=1), 1e-18
        )
        for a, b in (("libcosim", "fmpy"), ("fmpy", "lockstep"), ("lockstep", "python"))
    }
    title = f"{scenario}: engine differences (0 shown as 1e-18)"
    return figures.series(traces["lockstep"].t, curves, "max_i |q_i difference| [rad]", path, title, log=True)


def python_master_circle() -> tuple[dict, float]:
    """The existing experiment's own loop (cosim.lockstep, Python MuJoCo, analytic circle), run c_kinf0.05:
    its metrics and its stepping wall time."""
    met, (t, _, traces) = circle_exp.simulate_arm("wam", k_infs=(0.05,), runs=("c",))
    r = met["runs"]["c_kinf0.05"]
    out = {
        "cartesian_rmse_mm": r["cartesian_rmse_mm_full"],
        "joint_rmse_e1_rad": r["joint_rmse_norm_rad_full"],
        "max_abs_e1_over_rho": r["max_abs_e1_over_rho"],
        "funnel_margin": 1.0 - r["max_abs_e1_over_rho"],
        "steps": len(t) - 1,
    }
    return out, r["wall_s"]


def circle_speed(ssp: Path, repeats: int = 3) -> dict:
    """Closed-loop steps/s on the circle, every engine recording the plant's q only, the best of `repeats`
    runs each (the machine is shared: the best run is the least disturbed), in one process."""
    rec = idx("plant", "q", N)
    runs = {
        "libcosim": lambda: libcosim.run(ssp, rec),
        "fmpy": lambda: fixed_step.run(ssp, rec),
        "lockstep": lambda: lockstep.run(ssp, rec),
        "python": lambda: lockstep.run(ssp, rec, python_plant=("plant", lambda unit: PythonPlant(unit, "wam"))),
    }
    best = {e: max(f().steps_per_s for _ in range(repeats)) for e, f in runs.items()}
    walls = [python_master_circle()[1] for _ in range(repeats)]
    steps = int(round(circle_exp.T_END / 0.001))
    best["python_master"] = steps / min(walls)
    return best


def existing_contact_run(traces: dict) -> dict:
    """admittance_contact's own loop (its DMP FMU, Python MuJoCo plant, the push) against every engine's
    push run: max |flange difference| [m] and max |tau difference| [N m]."""
    rob = robot_mod.load(paths.robot_file("wam"))
    m = perturbed_plant.load_model(rob, mass_scale=1.0, payload_mass=contact_exp.BOTTLE_MASS)
    p0, quat0 = contact_exp.flange_pose(m, contact_exp.Q0)
    with tempfile.TemporaryDirectory(prefix="engines_contact_") as work:
        ex = contact_exp.simulate(m, contact_exp.build_dmp_fmu(Path(work), p0, quat0), push=True)

    # The package stops at its 5 s, the experiment runs on to 8 s: its first rows. An engine's last row
    # is read after the last step without a further exchange of inputs, so the torques stop before it.
    def diff(tr) -> dict:
        p, tau = tr.array("plant", "p", 3), tr.array("ftc", "tau", N)
        n = len(p)
        return {
            "max_abs_flange_m": float(np.abs(p - ex["flange"][:n]).max()),
            "max_abs_tau_Nm": float(np.abs(tau[:-1] - ex["tau"][: n - 1]).max()),
        }

    return {e: diff(tr) for e, tr in traces.items()}


TABLE_HEADER = (
    "scenario | engine | claim holds | tracking RMSE (mm vs the skill; hold, quintic: rad)"
    " | funnel margin / drift [mm] / quintic max |e| [rad]"
    " | peak |f_ext| [N] | max |dq| vs lockstep [rad] | max |dtau| vs lockstep [N m] | steps/s"
)


def table(result: dict) -> list[list]:
    """One row per scenario and engine; the differences are against the lock-step master (FMU plant)."""
    rows = [TABLE_HEADER.split(" | ")]
    pair = {"libcosim": "libcosim_vs_lockstep", "fmpy": "fmpy_vs_lockstep", "python": "lockstep_vs_python"}
    for sc, res in result["scenarios"].items():
        for e in ENGINES:
            m = res["engines"][e]
            d = res["differences"].get(pair.get(e, ""), {"max_abs_q_rad": 0.0, "max_abs_tau_Nm": 0.0})
            rmse = m.get("cartesian_rmse_vs_skill_mm", m.get("tracking_rmse_mm", m.get("joint_rmse_rad")))
            margin = m.get("funnel_margin", m.get("max_flange_drift_mm", m.get("max_abs_error_tracking_rad")))
            rows.append(
                [sc, e, m["claim_holds"], rmse, margin, m.get("peak_f_ext_N", "-")]
                + [d["max_abs_q_rad"], d["max_abs_tau_Nm"], m["steps_per_s"]]
            )
    return rows


def run(out_dir: Path, quick: bool) -> experiment.Result:
    out_dir.mkdir(parents=True, exist_ok=True)
    result: dict = {
        "ssp_dir": str(SSP_DIR),
        "engines": {
            "libcosim": "libcosimpy 0.0.6, SSP loader, fixed-step algorithm (one step of delay per connection)",
            "fmpy": "fixed-step master on fmpy 0.3.32's FMI API over fmpy.ssp.ssd.read_ssd, libcosim's algorithm",
            "lockstep": "Gauss-Seidel zero-delay master over the SSD, the MujocoPlant FMU",
            "python": "the same lock-step master with validation's Python MuJoCo plant (the existing experiments)",
        },
        "scenarios": {},
        "figures": [],
    }
    checks = {}
    for sc, (ctrl, robot) in SCENARIOS.items():
        ssp = SSP_DIR / f"{sc}.ssp"
        if not ssp.is_file():
            raise FileNotFoundError(f"{ssp} is not built; run `cargo xtask ssp`")
        traces, free = {}, {}
        for e in ENGINES:
            print(f"[{NAME}] {sc}: {e} ...", flush=True)
            traces[e] = run_engine(e, ssp, ctrl, robot)
            if sc in FREE_RUN:
                free[e] = run_engine(e, SSP_DIR / f"{FREE_RUN[sc]}.ssp", ctrl, robot)
        if sc in FREE_RUN:
            per_engine = {e: contact_metrics(free[e], traces[e]) for e in ENGINES}
        else:
            per_engine = {e: metrics(sc, traces[e], ctrl) for e in ENGINES}
        res = {"engines": per_engine, "differences": differences(traces, ctrl)}
        if sc == "pouring_contact":
            print(f"[{NAME}] {sc}: admittance_contact's own loop ...", flush=True)
            res["existing_experiment_vs_engine"] = existing_contact_run(traces)
        result["scenarios"][sc] = res
        for fn, draw in ((f"{sc}_engines.png", figure), (f"{sc}_differences.png", difference_figure)):
            draw(sc, traces, out_dir / fn)
            result["figures"].append(fn)
        d = res["differences"]
        print(f"[{NAME}] {sc}: " + ", ".join(f"{k} |dq| {v['max_abs_q_rad']:.3g}" for k, v in d.items()), flush=True)
        # Same algorithm, same FMUs: libcosim and fmpy differ only in round-off (measured 0.0 on every scenario).
        checks[f"{sc}_libcosim_equals_fmpy"] = d["libcosim_vs_fmpy"]["max_abs_q_rad"] <= 1e-12
        if sc == "pouring_contact":  # the existing experiment's loop: measured 1.9e-14 m, 1.7e-10 N m
            ex = res["existing_experiment_vs_engine"]["python"]
            checks[f"{sc}_python_plant_reproduces_admittance_contact"] = (
                ex["max_abs_flange_m"] <= 1e-12 and ex["max_abs_tau_Nm"] <= 1e-8
            )
        else:  # with the push the two plants measure the wrench differently (docstring)
            # measured 0.0 (wam_hold) and 2.3e-14 rad (circle, 20 s)
            checks[f"{sc}_plant_fmu_equals_python_plant"] = d["lockstep_vs_python"]["max_abs_q_rad"] <= 1e-12
        checks[f"{sc}_lockstep_claim_holds"] = res["engines"]["lockstep"]["claim_holds"]
        checks[f"{sc}_python_plant_claim_holds"] = res["engines"]["python"]["claim_holds"]
    peg, fn = engines_peg.run(SSP_DIR, out_dir, lambda msg: print(f"[{NAME}] {msg}", flush=True))
    result["peg_in_hole"] = peg
    result["peg_in_hole_table"] = peg.pop("table")
    result["figures"].append(fn)
    for mode, d in peg["differences"].items():  # measured 0.0 (same algorithm, same FMUs)
        checks[f"peg_in_hole_{mode}_libcosim_equals_fmpy"] = d["libcosim_vs_fmpy"]["max_abs_q_rad"] <= 1e-12
    checks["peg_in_hole_lockstep_claim_holds"] = peg["engines"]["lockstep"]["claim_holds"]
    checks["peg_in_hole_python_master_claim_holds"] = peg["python_master"]["claim_holds"]
    # the skill's relative position against the min-jerk plan it was learned from: measured 1.1e-3 mm
    # (along the bore; across 1.3e-10 mm: the plan has no lateral motion)
    checks["peg_in_hole_skill_reproduces_the_plan"] = peg["skill_vs_plan"]["rel_p_max_mm"] <= 0.01
    print(f"[{NAME}] circle: the Python master (admittance_ftc_circle's loop) and the speed runs ...", flush=True)
    result["python_master_circle"] = python_master_circle()[0]
    speed = circle_speed(SSP_DIR / "circle.ssp")
    result["circle_steps_per_s"] = speed
    result["circle_steps_per_s_ratio_to_python_master"] = {e: v / speed["python_master"] for e, v in speed.items()}
    result["table"] = table(result)
    for sc, e, claim, rmse, margin, _, dq, *_ in result["table"][1:]:
        print(f"  {sc:16s} {e:9s} claim {claim!s:5s} RMSE {rmse:.4g}  margin/drift {margin:.4g}  |dq| {dq:.2g}")
    return experiment.finish(NAME, out_dir, result, checks, quick)


if __name__ == "__main__":
    sys.exit(experiment.main(sys.modules[__name__]))
