"""PdBaseline standalone (fmpy.simulate_fmu): with robot = "none", tau equals the analytic law
tau = clip(kp (q_ref - q) + kd (qd_ref - qd) + tau_ff, -tau_max, tau_max); with a robot, the
gravity term G0(q) added to it equals MuJoCo's gravity torque of the plant generated from the same
description; its defaults are the WAM data of robots/wam.json."""

from __future__ import annotations

import numpy as np
from fmpy import read_model_description, simulate_fmu

N = 7


def names(base):
    return [f"{base}[{i}]" for i in range(1, N + 1)]


def start_values(md, base):
    by_name = {v.name: v for v in md.modelVariables}
    return np.array([float(by_name[n].start) for n in names(base)])


def test_defaults_are_the_wam_data(pd_fmu, wam):
    md = read_model_description(str(pd_fmu))
    np.testing.assert_array_equal(start_values(md, "kp"), wam.kp)
    np.testing.assert_array_equal(start_values(md, "kd"), wam.kd)
    np.testing.assert_array_equal(start_values(md, "tau_max"), wam.array("torque_limit"))


def _run(pd_fmu, inputs: dict, params: dict, robot: str = "none"):
    res = simulate_fmu(
        str(pd_fmu),
        fmi_type="CoSimulation",
        stop_time=0.1,
        step_size=0.001,
        output_interval=0.001,
        start_values={**inputs, **params, "robot": robot},
        output=names("tau"),
    )
    return np.stack([res[n] for n in names("tau")], axis=1)


def _law(q, qd, qr, qdr, ff, kp, kd, tmax):
    return np.clip(kp * (qr - q) + kd * (qdr - qd) + ff, -tmax, tmax)


def test_tau_is_the_pd_law_with_saturation_at_defaults(pd_fmu):
    md = read_model_description(str(pd_fmu))
    kp, kd, tmax = (start_values(md, b) for b in ("kp", "kd", "tau_max"))
    # Chosen so joints 1-4 stay linear and 5 (+), 6 (linear), 7 (-) exercise both saturation sides.
    q = np.array([0.10, -0.20, 0.30, 1.00, 0.00, 0.20, 0.50])
    qd = np.array([0.05, -0.10, 0.00, 0.20, 0.00, -0.30, 0.10])
    qr = np.array([0.11, -0.19, 0.29, 1.01, 0.20, 0.21, 0.00])
    qdr = np.array([0.00, 0.00, 0.10, 0.00, 0.00, 0.00, 0.00])
    ff = np.array([1.5, -12.0, 0.7, 3.0, 0.1, -0.2, 0.05])
    expected = _law(q, qd, qr, qdr, ff, kp, kd, tmax)
    sat = np.abs(kp * (qr - q) + kd * (qdr - qd) + ff) > tmax
    assert sat.tolist() == [False, False, False, False, True, False, True]
    inputs = {
        **dict(zip(names("q"), q)),
        **dict(zip(names("qd"), qd)),
        **dict(zip(names("q_ref"), qr)),
        **dict(zip(names("qd_ref"), qdr)),
        **dict(zip(names("tau_ff"), ff)),
    }
    tau = _run(pd_fmu, inputs, {})
    print("tau", tau[0], "expected", expected)
    np.testing.assert_allclose(tau, np.broadcast_to(expected, tau.shape), rtol=1e-12, atol=1e-12)


def test_parameters_take_effect(pd_fmu):
    kp = np.arange(1.0, 8.0) * 10.0
    kd = np.arange(1.0, 8.0) * 0.1
    tmax = np.full(N, 5.0)
    q, qr = np.zeros(N), np.linspace(-0.3, 0.3, N)
    qd, qdr = np.full(N, 0.2), np.zeros(N)
    ff = np.zeros(N)
    inputs = {**dict(zip(names("q_ref"), qr)), **dict(zip(names("qd"), qd))}
    params = {**dict(zip(names("kp"), kp)), **dict(zip(names("kd"), kd)), **dict(zip(names("tau_max"), tmax))}
    tau = _run(pd_fmu, inputs, params)
    expected = _law(q, qd, qr, qdr, ff, kp, kd, tmax)
    np.testing.assert_allclose(tau, np.broadcast_to(expected, tau.shape), rtol=1e-12, atol=1e-12)


def test_gravity_compensation_equals_the_plants_gravity(pd_fmu):
    import mujoco
    from skillfmu_validation import mjcf, paths, robot

    rng = np.random.default_rng(3)
    for name, rpy in [("wam", (0.0, 0.0, 0.0)), ("lwr4", (0.0, 0.0, 0.0)), ("lwr4", (0.4, -0.3, 1.0))]:
        rob = robot.load(paths.robot_file(name))
        doc = dict(rob.raw, base={"xyz": [0.0, 0.0, 0.0], "rpy": list(rpy)})
        m = mujoco.MjModel.from_xml_string(mjcf.generate(robot.parse(doc)))
        d = mujoco.MjData(m)
        lo, hi = rob.array("lower"), rob.array("upper")
        for _ in range(3):
            q = lo + (hi - lo) * rng.random(N)
            d.qpos[:], d.qvel[:] = q, 0.0
            mujoco.mj_forward(m, d)
            gravity = d.qfrc_bias.copy()
            params = {
                **dict(zip(names("kp"), np.zeros(N))),
                **dict(zip(names("kd"), np.zeros(N))),
                **dict(zip(names("tau_max"), np.full(N, 1e6))),
                **dict(zip([f"base_rpy[{i}]" for i in (1, 2, 3)], rpy)),
            }
            tau = _run(pd_fmu, dict(zip(names("q"), q)), params, robot=name)[0]
            print(name, rpy, "tau", tau, "mujoco G", gravity)
            np.testing.assert_allclose(tau, gravity, rtol=1e-9, atol=1e-9 * np.abs(gravity).max())
