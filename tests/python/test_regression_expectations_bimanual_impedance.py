"""BimanualImpedance/hold_push_estimate and /tracking_wa_switch: the expected outputs recomputable independently
of the FMU, from the case's inputs (defaults: the modelDescription's start values), with MuJoCo's forward
kinematics of the rig (the `rig` parameter's scene, skillfmu_validation.rig) and numpy:
- abs.e, rel.e: the §E.6 task errors of the §E.1 absolute/relative coordinates of the two tool poses (arm 2's
  orientation times `tool_offset`) against the references;
- abs.Sigma, rel.Sigma: the §E.4 estimator (contact events with hysteresis on ‖F_a‖, ‖F_r‖; latched pose
  and wrench; discounted sums; the regularised 2×2 normal equations; Σ ≥ 0; held while
  `estimate_stiffness` is off), fed with the §E.3 wrenches of the measured tool wrenches;
- abs.K, rel.K = κ (`adapt_stiffness` without a `sigma_profile`: §E.5 keeps K = κ, κ tunable);
- arm*.tau within the rig's torque limits (robots/<arm>.json) and saturation_episodes = the episodes of
  |tau| at its limit.
Not checked: the torques inside the limits (the §E.6 law: H, h, Jacobians and their rates of the rig)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from regression_expectations import Case, episodes, stack
from skillfmu_validation import geometry as geo
from skillfmu_validation import rig as rig_mod

EPS_SIGMA = np.array([1e-8] * 3 + [1e-6] * 3)  # §E.4 ridge ε_Σ, m² and rad²
EPS_C = 1.0  # §E.4 ε_c, samples


class RigPoses:
    """Tool poses of the rig's arms from MuJoCo (flange sites), arm 2 turned by the tool offset (§E.1)."""

    def __init__(self, c: Case):
        self.rig = rig_mod.load(str(c.value("rig")))
        self.m = rig_mod.load_model(self.rig)
        self.d = mujoco.MjData(self.m)
        self.qpos = [rig_mod.qpos_index(self.m, a) for a in self.rig.arms]
        self.site = [rig_mod.site_id(self.m, a) for a in self.rig.arms]
        self.offset = np.array([c.value(f"tool_offset[{i}]") for i in range(1, 5)])

    def __call__(self, q1, q2):
        self.d.qpos[self.qpos[0]], self.d.qpos[self.qpos[1]] = q1, q2
        mujoco.mj_kinematics(self.m, self.d)
        p1, p2 = (self.d.site_xpos[s].copy() for s in self.site)
        R1, R2 = (self.d.site_xmat[s].reshape(3, 3) for s in self.site)
        return p1, geo.mat_to_quat(R1), p2, geo.quat_mul(geo.mat_to_quat(R2), self.offset)


def abs_rel(p1, q1, p2, q2):
    """§E.1: p_a, q_a, p_r, q_r (canonicalised to w ≥ 0) and q_h = exp(½ log q_r)."""
    q_r = geo.quat_mul(geo.quat_conj(q1), q2)
    q_r = q_r if q_r[0] >= 0 else -q_r
    q_h = geo.quat_exp(0.5 * geo.quat_log(q_r))
    q_a = geo.quat_mul(q1, q_h)
    return 0.5 * (p1 + p2), q_a, geo.quat_to_mat(q_a).T @ (p2 - p1), q_r, q_h


def task_wrenches(p1, q1, p2, q2, q_a, w1, w2):
    """§E.3: [F_a; M_a] and [F_r; M_r] of the tool wrenches w1, w2 (base frame)."""
    Ra = geo.quat_to_mat(q_a)
    phi = geo.rotvec_between(q2, q1)
    theta = np.linalg.norm(phi)
    u = np.tan(theta / 4) * phi / theta if theta > 0 else np.zeros(3)
    (f1, m1), (f2, m2) = (w1[:3], w1[3:]), (w2[:3], w2[3:])
    F_a = np.concatenate([f1 + f2, m1 + m2 + 0.5 * np.cross(p2 - p1, f2 - f1)])
    F_r = 0.5 * np.concatenate([Ra.T @ (f2 - f1), Ra.T @ ((m2 - m1) - np.cross(u, m1 + m2))])
    return F_a, F_r


class AxisEstimator:
    """§E.4 for one set of six axes (absolute or relative)."""

    def __init__(self):
        self.contact, self.sigma = False, np.zeros(6)

    def update(self, F, pose, alpha, contact, release):
        """pose: (p, q, R_h^T or I): x = [p − p_latch; R 2 log(q q̄_latch)]."""
        norm = np.linalg.norm(F[:3])
        if not self.contact and norm > contact:
            self.contact, self.S, self.latch, self.c0 = True, np.zeros((5, 6)), pose, -F.copy()
        elif self.contact and norm < release:
            self.contact = False
        if not self.contact:
            self.sigma = np.zeros(6)
            return self.sigma
        (p, q, R), (p0, q0, _) = pose, self.latch
        x, y = np.concatenate([p - p0, R @ geo.rotvec_between(q, q0)]), -F
        self.S = alpha * self.S + np.stack([np.ones(6), x, y, x * x, x * y])
        S1, Sx, Sy, Sxx, Sxy = self.S
        a11, a22, b2 = Sxx + EPS_SIGMA, S1 + EPS_C, Sy + EPS_C * self.c0
        self.sigma = np.maximum((Sxy * a22 - Sx * b2) / (a11 * a22 - Sx * Sx), 0.0)
        return self.sigma


def recompute(c: Case) -> dict[str, np.ndarray]:
    poses = RigPoses(c)
    Q1, Q2 = stack(c.inp, "arm1.q", 7), stack(c.inp, "arm2.q", 7)
    W1 = np.hstack([stack(c.inp, "arm1.f_ext", 3), stack(c.inp, "arm1.m_ext", 3)])
    W2 = np.hstack([stack(c.inp, "arm2.f_ext", 3), stack(c.inp, "arm2.m_ext", 3)])
    refs = [c.cols(f"{s}.{k}", m) for s in ("abs", "rel") for k, m in (("p_ref", 3), ("quat_ref", 4))]
    estimate, alpha = c.col("estimate_stiffness"), c.col("alpha_s")
    contact, release = c.col("contact_threshold"), c.col("release_threshold")
    est = [AxisEstimator(), AxisEstimator()]
    errors, sigma = [], np.zeros((c.n, 12))
    for k in range(c.n):
        p1, q1, p2, q2 = poses(Q1[k], Q2[k])
        p_a, q_a, p_r, q_r, q_h = abs_rel(p1, q1, p2, q2)
        Rh_T = geo.quat_to_mat(q_h).T
        errors.append(
            np.concatenate(
                [
                    refs[0][k] - p_a,
                    geo.rotvec_between(refs[1][k], q_a),
                    refs[2][k] - p_r,
                    Rh_T @ geo.rotvec_between(refs[3][k], q_r),  # §E.6: e_r,o in the frame of ω_r
                ]
            )
        )
        if estimate[k]:
            F_a, F_r = task_wrenches(p1, q1, p2, q2, q_a, W1[k], W2[k])
            sigma[k, :6] = est[0].update(F_a, (p_a, q_a, np.eye(3)), alpha[k], contact[k], release[k])
            sigma[k, 6:] = est[1].update(F_r, (p_r, q_r, Rh_T), alpha[k], contact[k], release[k])
        else:  # the estimate is held
            sigma[k] = sigma[k - 1] if k else 0.0
    return {"e": np.array(errors), "Sigma": sigma}


@pytest.mark.parametrize("name", ["hold_push_estimate", "tracking_wa_switch"])
def test_bimanual_impedance_expectations_are_the_task_errors_and_the_estimator(name):
    c = Case("BimanualImpedance", name)
    exp, ref = c.exp, recompute(c)
    got = {k: np.hstack([stack(exp, f"abs.{k}", 6), stack(exp, f"rel.{k}", 6)]) for k in ("e", "Sigma", "K")}
    err_e = np.abs(got["e"] - ref["e"]).max()
    err_sigma = np.abs(got["Sigma"] - ref["Sigma"]) / np.maximum(np.abs(ref["Sigma"]), 1.0)
    print(name, f"e {err_e:.2g}, Sigma (relative) {err_sigma.max():.2g}, max Sigma {got['Sigma'].max():.4g}")
    # measured 1.8e-15 (m, rad; |e| up to 0.41 rad): MuJoCo's and the library's kinematics of one description
    assert err_e <= 1e-12
    # measured 1.8e-11 (tracking_wa_switch; hold_push_estimate 6.7e-12), relative to max(|Σ|, 1 N/m): the 2x2
    # solve on discounted sums of ~200 samples amplifies the kinematics' round-off
    assert err_sigma.max() <= 1e-9
    assert got["Sigma"].max() > 1000.0  # the squeeze is estimated (max 4.4 kN/m, tracking_wa_switch 12 kN/m)
    kappa = np.repeat(np.stack([c.col("kappa[1]"), c.col("kappa[2]")], axis=1), 3, axis=1)
    assert np.array_equal(got["K"], np.hstack([kappa, kappa]))  # measured: bit-identical

    rig = rig_mod.load(str(c.value("rig")))
    limit = np.array([j.torque_limit for arm in rig.arms for j in arm.robot.joints])
    tau = np.hstack([stack(exp, "arm1.tau", 7), stack(exp, "arm2.tau", 7)])
    assert (np.abs(tau) <= limit).all()
    assert exp["saturation_episodes"][-1] == episodes(np.abs(tau) == limit)
