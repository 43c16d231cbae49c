"""Deterministic inputs of the AdmittanceFtc regression cases (robot wam, dt = 1 ms: the only step size the FMU
accepts). The reference starts at the FMU's default p_ref / quat_ref (the WAM's tool pose at the default
q); the measured joints move smoothly near the default q, so the tracking errors stay inside the funnel
except where a case pushes them out on purpose.
Usage and recording: tests/regression/README.md.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import case_inputs as ci  # noqa: E402

# Start values of modelDescription/AdmittanceFtc.xml.
Q0 = np.array([0.2, 0.6, -0.1, 1.6, -0.3, 0.6, 0.2])
P0 = np.array([0.632745156899217, 0.07766298578683, 0.233906447239725])
QUAT0 = np.array([0.0800524943447827, -0.18133296769385443, 0.7625533940155496, 0.6158102583197882])
DT = 0.001


def reference(t: np.ndarray, c: dict, radius: float = 0.015, freq: float = 2.0, tilt: float = 0.05) -> None:
    """A horizontal circle of `radius` through P0 whose angular rate rises smoothly from 0
    (θ = ω (t − τ (1 − e^(−t/τ)))), and a yaw oscillation α = tilt (1 − cos 2πt) about the base z axis."""
    w, tau = 2 * np.pi * freq, 0.1
    th = w * (t - tau * (1 - np.exp(-t / tau)))
    thd = w * (1 - np.exp(-t / tau))
    thdd = w / tau * np.exp(-t / tau)
    cs, sn, z = np.cos(th), np.sin(th), np.zeros_like(t)
    ci.vector(c, "p_ref", P0 + radius * np.stack([cs - 1, sn, z], axis=1))
    ci.vector(c, "v_ref", radius * thd[:, None] * np.stack([-sn, cs, z], axis=1))
    a = radius * thdd[:, None] * np.stack([-sn, cs, z], axis=1) - radius * (thd**2)[:, None] * np.stack([cs, sn, z], 1)
    ci.vector(c, "a_ref", a)
    om = 2 * np.pi
    alpha, alphad, alphadd = tilt * (1 - np.cos(om * t)), tilt * om * np.sin(om * t), tilt * om**2 * np.cos(om * t)
    ci.vector(c, "quat_ref", np.array([ci.quat_mul(ci.quat_axis_angle([0, 0, 1], x), QUAT0) for x in alpha]))
    ci.vector(c, "omega_ref", np.stack([z, z, alphad], axis=1))
    ci.vector(c, "omegadot_ref", np.stack([z, z, alphadd], axis=1))


def joints(t: np.ndarray, c: dict, offset: np.ndarray | None = None, offset_d: np.ndarray | None = None) -> None:
    """q = Q0 + 0.01 (1 − cos 2π f_j t), f_j = 1 + 0.2 j Hz (+ an optional offset episode), qd its derivative."""
    f = 1.0 + 0.2 * np.arange(1, 8)
    q = Q0 + 0.01 * (1 - np.cos(2 * np.pi * np.outer(t, f)))
    qd = 0.01 * 2 * np.pi * f * np.sin(2 * np.pi * np.outer(t, f))
    if offset is not None:
        q, qd = q + offset, qd + offset_d
    ci.vector(c, "q", q)
    ci.vector(c, "qd", qd)


def wrench(t: np.ndarray, c: dict, t0: float, t1: float, force, moment) -> None:
    """A sin² push of peak `force` [N] and `moment` [N m] between t0 and t1."""
    b = ci.smooth_bump(t, t0, t1)[:, None]
    ci.vector(c, "f_ext", b * np.asarray(force, dtype=float))
    ci.vector(c, "m_ext", b * np.asarray(moment, dtype=float))


def circle_push():
    """0.5 s: the circle and yaw reference, a 12 N push down (and 0.5 N m about x) at 0.15–0.35 s."""
    t = ci.grid(DT, 500)
    c: dict = {}
    reference(t, c)
    joints(t, c)
    wrench(t, c, 0.15, 0.35, [0.0, 0.0, -12.0], [0.5, 0.0, 0.0])
    return t, c, {}


def gain_change():
    """0.5 s: the circle reference; at 0.25 s the tunable gains change (k1, k2, k_inf, zeta, Gamma_adapt,
    wrench_filter_tau: the controller is rebuilt with its state carried over); K_ref softens at 0.35 s;
    a sideways 8 N push at 0.05–0.2 s."""
    t = ci.grid(DT, 500)
    c: dict = {}
    reference(t, c, radius=0.01, freq=1.5)
    joints(t, c)
    wrench(t, c, 0.05, 0.2, [0.0, 8.0, 0.0], [0.0, 0.0, 0.0])
    ci.vector(c, "K_ref", np.where((t < 0.35)[:, None], [500.0] * 3 + [50.0] * 3, [300.0] * 3 + [30.0] * 3))
    late = (t < 0.25)[:, None]
    ci.vector(c, "k1", np.where(late, [20.0] * 7, [35.0] * 7))
    ci.vector(c, "k2", np.where(late, [10.0] * 7, [6.0] * 7))
    ci.vector(c, "Gamma_adapt", np.where(late, [100.0] * 7, [50.0] * 7))
    c["k_inf"] = ci.step_at(t, 0.25, 0.05, 0.03)
    c["zeta"] = ci.step_at(t, 0.25, 1.0, 0.7)
    c["wrench_filter_tau"] = ci.step_at(t, 0.25, 0.01, 0.02)
    return t, c, {}


def funnel_saturation():
    """0.4 s with torque limits far below the defaults and an asymmetric funnel on joints 2 and 4 (parameters):
    joints 2 and 4 are pushed 0.25 rad out of the funnel at 0.15–0.3 s (violations, the fallback law,
    saturation episodes)."""
    t = ci.grid(DT, 400)
    c: dict = {}
    reference(t, c, radius=0.01)
    b = ci.smooth_bump(t, 0.15, 0.3)
    s = np.clip((t - 0.15) / 0.15, 0.0, 1.0)
    bd = np.where((s > 0) & (s < 1), 2 * np.sin(np.pi * s) * np.cos(np.pi * s) * np.pi / 0.15, 0.0)
    sign = np.array([0, 1, 0, -1, 0, 0, 0], dtype=float)
    joints(t, c, 0.25 * np.outer(b, sign), 0.25 * np.outer(bd, sign))
    wrench(t, c, 0.05, 0.12, [5.0, 0.0, 0.0], [0.0, 0.2, 0.0])
    params = {f"tau_max[{j + 1}]": x for j, x in enumerate([15.0, 15.0, 8.0, 8.0, 1.5, 1.5, 0.6])}
    params.update({"mu1[2]": 0.8, "mu2[2]": 1.25, "mu1[4]": 1.25, "mu2[4]": 0.8})
    # Without the anti-windup widening (docs/methods.md §F.11): this case pins the violation fallback.
    params["aw_gain"] = 0.0
    return t, c, params


def funnel_widening():
    """funnel_saturation's inputs at the default aw_gain: the funnel in force widens under the saturation
    (docs/methods.md §F.11) and the pushes stay inside it."""
    t, c, params = funnel_saturation()
    del params["aw_gain"]
    return t, c, params


CLOSED_LOOP_S = 1.0


def circle_closed_loop():
    """The circle's first second in closed loop (1000 steps at 1 ms): the inputs AdmittanceFtc received in the
    lock-step master over target/ssp/circle_nominal.ssp (the CartesianDmp circle skill -> AdmittanceFtc with
    robot wam, k_inf 0.05, default adaptation -> the nominal MuJoCo WAM): the plant's recorded states and
    wrenches and the skill's reference, row k = the values at t_k. Needs `cargo xtask ssp circle`."""
    from skillfmu_validation import paths
    from skillfmu_validation.engines import lockstep
    from skillfmu_validation.engines.common import read_scenario

    ssp = paths.REPO / "target" / "ssp" / "circle_nominal.ssp"
    sc = read_scenario(ssp)
    feeds = [(f"{se}.{sc_}", ec) for se, sc_, ee, ec in sc.connections if ee == "ftc"]
    tr = lockstep.run(ssp, [src for src, _ in feeds], stop_time=CLOSED_LOOP_S)
    k = int(round(CLOSED_LOOP_S / 0.001))
    t = ci.grid(0.001, k)
    c = {name: tr.values[src][:k] for src, name in feeds}
    params = {n: float(v) if kind == "Real" else v for n, kind, v in sc.parameters["ftc"]}
    return t, c, params


if __name__ == "__main__":
    ci.main(
        {
            "circle_push": circle_push,
            "gain_change": gain_change,
            "funnel_saturation": funnel_saturation,
            "funnel_widening": funnel_widening,
            "circle_closed_loop": circle_closed_loop,
        }
    )
