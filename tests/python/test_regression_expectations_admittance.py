"""AdmittanceFtc/circle_push, /gain_change, /funnel_saturation, /funnel_widening: the parts of the expected outputs that are
recomputable independently of the FMU, from the case's inputs and parameters (defaults: the modelDescription's
start values; torque limits: robots/wam.json), in numpy:
- p_cmd, v_cmd, quat_cmd, omega_cmd: the wrench filter (docs/methods.md §F, two first-order stages started at
  the first sample) and the §F.1 admittance (exact exponential step per axis, B = max(ζ√K, B_min), the
  orientation step with its coupling term);
- e1 = q − q_cmd and q_cmd_{k+1} = q_cmd_k + Δt qd_cmd_k, q_cmd_0 = q_0 (§F.2, §F.4);
- qd_cmd: the §F.2 task rows, J(q_cmd) qd_cmd = [v_cmd; ω_cmd] + K_c e with e the CLIK error of the command
  pose against MuJoCo's flange pose at q_cmd (the scene of the `robot` description; no joint bound is
  active in these cases, so only the posture term and the ε regulariser stand between the two);
- qdd_cmd: the §F.2 filtered backward difference of the output qd_cmd;
- rho: the §F.4 funnel b_i(e1) k_a(t), analytic in t = kΔt;
- rho_widened: the funnel in force ρ_w = ρ + χ₁ of §F.11, the auxiliary system (exact ZOH update, χ(0) = 0)
  driven by κ|Δa|, Δa = M₀⁻¹(tau_unsaturated − tau) with M₀ = MuJoCo's mass matrix (armature included) at the
  measured q of the scene of the `robot` description, only in rows where a joint saturates; where χ is 0
  (no saturation so far, or aw_gain = 0) ρ_w = ρ bit for bit;
- s = c e1 + qd − α with the §F.5 virtual control α from the outputs qd_cmd, e1 and the recomputed ρ_w, ρ̇_w
  (barrier term at the clamped error of §F.4);
- tau = clamp(tau_unsaturated, ±tau_max) and saturated[i] = |tau_unsaturated| > tau_max (§F.10), their
  episode count; funnel_near / funnel_violated against (1 − ε)ρ_w ≤ |e1| < ρ_w and |e1| ≥ ρ_w (the output
  rho_widened), their episode count.
Not checked: qd_cmd's null-space part (the §F.2 QP's posture term), tau_unsaturated (M_0, C_0, G_0, J_0 and the §F.8 RBF
network at the reference, rbf_at_reference) and W_norm (the network's weights)."""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest
from regression_expectations import Case, episodes, stack
from skillfmu_validation import geometry as geo
from skillfmu_validation import mjcf, paths
from skillfmu_validation import robot as robot_mod

DT = 0.001  # the case's dt (parameters.csv of every AdmittanceFtc case: the FMU's only step)
B_MIN = np.array([1.0] * 3 + [0.1] * 3)  # §F.1: 1 N s/m, 0.1 N m s/rad


def admittance(c: Case) -> dict[str, np.ndarray]:
    """§F filter + §F.1 admittance over the case's rows; row k holds the command after step k."""
    F = np.hstack([stack(c.inp, "f_ext", 3), stack(c.inp, "m_ext", 3)])
    K_ref, zeta, tau_w = c.cols("K_ref", 6), c.col("zeta"), c.col("wrench_filter_tau")
    p_ref, v_ref, quat_ref = stack(c.inp, "p_ref", 3), stack(c.inp, "v_ref", 3), stack(c.inp, "quat_ref", 4)
    omega_ref = stack(c.inp, "omega_ref", 3)
    y1, y2 = F[0].copy(), F[0].copy()
    delta, q_e = np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0])
    out = {k: [] for k in ("p_cmd", "v_cmd", "quat_cmd", "omega_cmd")}
    for k in range(c.n):
        a = 1.0 - np.exp(-DT / tau_w[k]) if tau_w[k] > 0 else 1.0
        y1 = y1 + a * (F[k] - y1)
        y2 = y2 + a * (y1 - y2)
        K = K_ref[k]
        B = np.maximum(zeta[k] * np.sqrt(K), B_MIN)
        lam = K / B
        decay = np.exp(-lam * DT)
        drift = np.where(K > 0, (1 - decay) / np.where(K > 0, lam, 1.0), DT)  # δ + FΔt/B at K = 0
        r = 2 * geo.quat_log(q_e)
        stepped = np.concatenate([delta, r]) * decay + y2 / B * drift  # per axis: position, then r = 2 log q_e
        delta = stepped[:3]
        w_e = (stepped[3:] - r) / DT + (omega_ref[k] - geo.quat_to_mat(q_e) @ omega_ref[k])
        q_e = geo.quat_mul(geo.quat_exp(0.5 * w_e * DT), q_e)
        q_e /= np.linalg.norm(q_e)
        out["p_cmd"].append(p_ref[k] + delta)
        out["v_cmd"].append(v_ref[k] + (y2[:3] - K[:3] * delta) / B[:3])
        out["quat_cmd"].append(geo.quat_mul(q_e, quat_ref[k]))
        out["omega_cmd"].append(omega_ref[k] + (y2[3:] - K[3:] * 2 * geo.quat_log(q_e)) / B[3:])
    return {k: np.array(v) for k, v in out.items()}


def task_residual(c: Case) -> float:
    """max |J(q_cmd) qd_cmd − ([v_cmd; ω_cmd] + K_c e)| over the rows (§F.2), MuJoCo's flange Jacobian."""
    m = mujoco.MjModel.from_xml_string(mjcf.generate(robot_mod.load(paths.robot_file(str(c.value("robot"))))))
    d, site = mujoco.MjData(m), m.site("flange").id
    q_cmd, qd_cmd = stack(c.exp, "q_cmd", 7), stack(c.exp, "qd_cmd", 7)
    p_cmd, quat_cmd = stack(c.exp, "p_cmd", 3), stack(c.exp, "quat_cmd", 4)
    twist = np.hstack([stack(c.exp, "v_cmd", 3), stack(c.exp, "omega_cmd", 3)])
    gain = np.repeat(c.cols("clik_gain", 2), 3, axis=1)
    worst = 0.0
    for k in range(c.n):
        d.qpos[:7] = q_cmd[k]
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        mujoco.mj_jacSite(m, d, jp, jr, site)
        R = d.site_xmat[site].reshape(3, 3)
        e = np.concatenate([p_cmd[k] - d.site_xpos[site], geo.rotvec_between(quat_cmd[k], geo.mat_to_quat(R))])
        worst = max(worst, float(np.abs(np.vstack([jp, jr])[:, :7] @ qd_cmd[k] - twist[k] - gain[k] * e).max()))
    return worst


def widening(c: Case) -> tuple[np.ndarray, np.ndarray]:
    """§F.11: (χ₁, χ₂) in force at every row, i.e. before that row's update (the widening acts from the next
    step); Δa = M₀⁻¹(u − τ) from the row's recorded torques, M₀ = MuJoCo's mass matrix at the measured q."""
    m = mujoco.MjModel.from_xml_string(mjcf.generate(robot_mod.load(paths.robot_file(str(c.value("robot"))))))
    d, mass = mujoco.MjData(m), np.zeros((m.nv, m.nv))
    q, excess = stack(c.inp, "q", 7), stack(c.exp, "tau_unsaturated", 7) - stack(c.exp, "tau", 7)
    kappa, T = c.col("aw_gain"), c.col("aw_tau")
    chi1, chi2 = np.zeros((c.n, 7)), np.zeros((c.n, 7))
    x1, x2 = np.zeros(7), np.zeros(7)
    for k in range(c.n):
        chi1[k], chi2[k] = x1, x2
        da = np.zeros(7)
        if kappa[k] > 0 and excess[k].any():
            d.qpos[:7] = q[k]
            mujoco.mj_forward(m, d)
            mujoco.mj_fullM(m, d, mass)
            da = np.linalg.solve(mass[:7, :7], excess[k])
        e, u = np.exp(-DT / T[k]), kappa[k] * np.abs(da)
        x1, x2 = e * (x1 + DT * x2) + T[k] ** 2 * (1 - e * (1 + DT / T[k])) * u, e * x2 + T[k] * (1 - e) * u
    return chi1, chi2


def torque_limits(c: Case) -> np.ndarray:
    """tau_max, 0 meaning the description's continuous limit (robots/<robot>.json `torque_limit`)."""
    doc = json.loads(paths.robot_file(str(c.value("robot"))).read_text())
    return np.where(c.cols("tau_max", 7) > 0, c.cols("tau_max", 7), [j["torque_limit"] for j in doc["joints"]])


@pytest.mark.parametrize("name", ["circle_push", "gain_change", "funnel_saturation", "funnel_widening"])
def test_admittance_expectations_are_the_admittance_funnel_and_clamp(name):
    c = Case("AdmittanceFtc", name)
    exp, ref = c.exp, admittance(c)
    errors = {k: float(np.abs(stack(exp, k, v.shape[1]) - v).max()) for k, v in ref.items()}
    q, qd = stack(c.inp, "q", 7), stack(c.inp, "qd", 7)
    q_cmd, qd_cmd, e1, rho = (stack(exp, k, 7) for k in ("q_cmd", "qd_cmd", "e1", "rho"))
    errors["e1"] = float(np.abs(e1 - (q - q_cmd)).max())
    errors["qd_cmd"] = task_residual(c)
    errors["q_cmd"] = float(max(np.abs(q_cmd[0] - q[0]).max(), np.abs(q_cmd[1:] - q_cmd[:-1] - DT * qd_cmd[:-1]).max()))
    a = np.exp(-DT / c.col("qdd_filter_tau"))[:, None]
    qdd = np.zeros_like(qd_cmd)
    for k in range(1, c.n):
        qdd[k] = a[k] * qdd[k - 1] + (1 - a[k]) * (qd_cmd[k] - qd_cmd[k - 1]) / DT
    errors["qdd_cmd"] = float(np.abs(stack(exp, "qdd_cmd", 7) - qdd).max())
    t = np.arange(c.n) * DT  # the funnel starts at the first step
    k0, k_inf, rate = c.col("k0"), c.col("k_inf"), c.col("a")
    k_a, k_a_dot = (k0 - k_inf) * np.exp(-rate * t) + k_inf, -rate * (k0 - k_inf) * np.exp(-rate * t)
    want_rho = np.where(e1 >= 0, 1 / c.cols("mu1", 7), 1 / c.cols("mu2", 7)) * k_a[:, None]
    errors["rho"] = float(np.abs(rho - want_rho).max())
    chi1, chi2 = widening(c)
    rho_w, want_rho_w = stack(exp, "rho_widened", 7), want_rho + chi1
    errors["rho_widened"] = float(np.abs(rho_w - want_rho_w).max())
    assert np.array_equal(rho_w[chi1 == 0], rho[chi1 == 0])  # no widening: the nominal funnel bit for bit
    rho_w_dot = want_rho / k_a[:, None] * k_a_dot[:, None] + chi2 - chi1 / c.col("aw_tau")[:, None]
    gamma, eps = c.col("gamma")[:, None], c.col("barrier_eps")[:, None]
    e_c = np.sign(e1) * np.minimum(np.abs(e1), (1 - eps) * want_rho_w)
    k_v1 = np.sign(e_c) * np.abs(e_c) ** (2 * gamma - 1) / (want_rho_w**2 - e_c**2) ** (gamma - 1)
    alpha = qd_cmd - c.cols("k1", 7) * e1 - c.cols("h1", 7) * k_v1 + rho_w_dot / want_rho_w * e1
    errors["s"] = float(np.abs(stack(exp, "s", 7) - (c.col("c")[:, None] * e1 + qd - alpha)).max())
    print(name, {k: f"{v:.2g}" for k, v in errors.items()}, f"widening up to {(rho_w - rho).max():.3g} rad")
    # measured (worst of the four cases): p_cmd 1.1e-16 m, v_cmd 9.6e-16 m/s, quat_cmd 3.3e-16,
    # omega_cmd 2.3e-16 rad/s; e1 0.0, q_cmd 1.1e-16 rad; qdd_cmd 0.0; rho 8.3e-17 rad; s 4.4e-15 rad/s
    # (funnel_widening): the same closed forms, another evaluation order; rho_widened 5.3e-15 rad
    # (funnel_widening, widening up to 1.99 rad; 1.7e-16, 3.3e-16 in circle_push, gain_change, widening up to
    # 0.118, 0.199 rad): MuJoCo's M₀ against the FMU's, another solve; qd_cmd's task rows 7.8e-9 (m/s, rad/s;
    # circle_push, |v_cmd| up to 0.23 m/s): the posture term and ε‖q̇‖² of the QP
    bounds = {"p_cmd": 1e-13, "v_cmd": 1e-12, "quat_cmd": 1e-13, "omega_cmd": 1e-12, "e1": 1e-14, "q_cmd": 1e-14}
    bounds |= {"qdd_cmd": 1e-10, "rho": 1e-14, "rho_widened": 1e-12, "s": 1e-11, "qd_cmd": 1e-7}
    assert all(errors[k] <= b for k, b in bounds.items()), errors

    tau_max, tau_u, tau = torque_limits(c), stack(exp, "tau_unsaturated", 7), stack(exp, "tau", 7)
    saturated = np.abs(tau_u) > tau_max
    assert np.array_equal(tau, np.clip(tau_u, -tau_max, tau_max))  # measured: bit-identical
    assert np.array_equal(stack(exp, "saturated", 7) == 1, saturated)
    assert exp["saturation_episodes"][-1] == episodes(saturated)
    near = (np.abs(e1) >= (1 - eps) * rho_w) & (np.abs(e1) < rho_w)
    violated = np.abs(e1) >= rho_w
    assert np.array_equal(stack(exp, "funnel_near", 7) == 1, near)
    assert np.array_equal(stack(exp, "funnel_violated", 7) == 1, violated)
    assert exp["funnel_violations"][-1] == episodes(violated)
    if name == "funnel_saturation":  # what the case is for (tests/regression/README.md)
        assert episodes(violated) == 2 and near.any() and episodes(saturated) == 9
        assert np.array_equal(rho_w, rho)  # aw_gain = 0: no widening
    if name == "funnel_widening":  # the same pushes inside the widened funnel (measured |e1|/ρ_w ≤ 0.60)
        assert episodes(violated) == 0 and not near.any() and episodes(saturated) == 7
        assert (np.abs(e1) >= rho).any()  # outside the nominal funnel (measured |e1|/ρ up to 1.32)
