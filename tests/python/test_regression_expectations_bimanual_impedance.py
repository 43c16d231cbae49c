"""BimanualImpedance/hold_push_estimate, /tracking_wa_switch and /sigma_profile_adapt: the expected outputs
recomputed independently of the FMU, from the case's inputs (defaults: the modelDescription's start values), with MuJoCo's forward
kinematics of the rig (the `rig` parameter's scene, skillfmu_validation.rig) and numpy:
- abs.e, rel.e: the §E.6 task errors of the §E.1 absolute/relative coordinates of the two tool poses (arm 2's
  orientation times `tool_offset`) against the references, the absolute one re-anchored at each step whose
  W_a differs from the previous row's and blended back by minimum jerk over `wa_blend_time` (§E.6 W_a switch);
- abs.Sigma, rel.Sigma: the §E.4 estimator (contact events with hysteresis on ‖F̃_a‖, ‖F̃_r‖; latched pose
  and wrench; discounted sums; the regularised 2×2 normal equations; Σ ≥ 0; held while
  `estimate_stiffness` is off), fed with the §E.3 wrenches of the measured tool wrenches through the §E.4
  first-order pre-filter F̃ ← F̃ + h/(τ + h)(F − F̃) (τ = `estimator_filter`, run every row);
- abs.K, rel.K: §E.5, K(x) = clip(κ − Σ(x), K_min, κ) with Σ(x) the case's `sigma_profile` (normalised RBFs
  recomputed in numpy, peg_in_hole_assembly's profile_eval) at the row's phase input while `adapt_stiffness`
  is on, else κ (also without a profile: hold_push_estimate);
- arm*.tau: the §E.6 law with those e, the blended absolute reference rates, K, MuJoCo's H, h (qfrc_bias),
  tool Jacobians and J̇q̇ (mj_jacDot) of the rig, the §E.2 task Jacobians and bias accelerations, the raw §E.3
  wrenches, θ̇₀ = −k_jl N H⁻¹∇c (N the self-motion projector of the unweighted [J_a; J_r], ridge 1e-9 × the
  mean eigenvalue of J H⁻¹ Jᵀ), clamped to the arms' torque limits (robots/<arm>.json);
  saturation_episodes = the episodes of |tau| at its limit.
Every output is checked."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from regression_expectations import Case, dexp_inv, episodes, qexp, qmul, quarter_tangent, rotvec_between, stack
from skillfmu_validation import geometry as geo
from skillfmu_validation import rig as rig_mod

EPS_SIGMA = np.array([1e-8] * 3 + [1e-6] * 3)  # §E.4 ridge ε_Σ, m² and rad²
EPS_C = 1.0  # §E.4 ε_c, samples
NULL_SPACE_RIDGE = 1e-9  # §E.6 λ_N relative to the mean eigenvalue of J H⁻¹ Jᵀ (impedance_law.rs)


class RigPoses:
    """Tool poses of the rig's arms from MuJoCo (flange sites), arm 2 turned by the tool offset (§E.1)."""

    def __init__(self, c: Case):
        self.rig = rig_mod.load(str(c.value("rig")))
        self.m = rig_mod.load_model(self.rig)
        self.d = mujoco.MjData(self.m)
        self.qpos = [rig_mod.qpos_index(self.m, a) for a in self.rig.arms]
        self.site = [rig_mod.site_id(self.m, a) for a in self.rig.arms]
        self.dof = [rig_mod.dof_index(self.m, a) for a in self.rig.arms]
        self.offset = np.array([c.value(f"tool_offset[{i}]") for i in range(1, 5)])

    def __call__(self, q1, q2):
        self.d.qpos[self.qpos[0]], self.d.qpos[self.qpos[1]] = q1, q2
        mujoco.mj_kinematics(self.m, self.d)
        p1, p2 = (self.d.site_xpos[s].copy() for s in self.site)
        R1, R2 = (self.d.site_xmat[s].reshape(3, 3) for s in self.site)
        return p1, geo.mat_to_quat(R1), p2, geo.quat_mul(geo.mat_to_quat(R2), self.offset)

    def dynamics(self, q: np.ndarray, qd: np.ndarray):
        """At the rig's 14 joints: H, h (MuJoCo's qfrc_bias: Coriolis, centrifugal, gravity), and per arm the
        tool Jacobian rows (J_p, J_ω) and the bias accelerations (J̇_p q̇, J̇_ω q̇) (mj_jacDot)."""
        m, d, idx = self.m, self.d, np.concatenate(self.dof)
        for i in range(2):
            d.qpos[self.qpos[i]], d.qvel[self.dof[i]] = q[7 * i : 7 * i + 7], qd[7 * i : 7 * i + 7]
        mujoco.mj_forward(m, d)
        M = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, M)
        jac, bias = [], []
        for i, s in enumerate(self.site):
            rows = [np.zeros((3, m.nv)) for _ in range(4)]
            mujoco.mj_jacSite(m, d, rows[0], rows[1], s)
            mujoco.mj_jacDot(m, d, rows[2], rows[3], d.site_xpos[s].reshape(3, 1), int(m.site_bodyid[s]))
            jac.append((rows[0][:, self.dof[i]], rows[1][:, self.dof[i]]))
            bias.append(
                (rows[2][:, self.dof[i]] @ qd[7 * i : 7 * i + 7], rows[3][:, self.dof[i]] @ qd[7 * i : 7 * i + 7])
            )
        return M[np.ix_(idx, idx)], d.qfrc_bias[idx].copy(), jac, bias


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


def min_jerk(u: float) -> tuple[float, float, float]:
    """s(u) = 10u³ − 15u⁴ + 6u⁵ and its u-derivatives, u clipped to [0, 1]."""
    u = min(max(u, 0.0), 1.0)
    return 10 * u**3 - 15 * u**4 + 6 * u**5, 30 * u**2 - 60 * u**3 + 30 * u**4, 60 * u - 180 * u**2 + 120 * u**3


class TaskSwitch:
    """§E.6 W_a switch: at a row whose W_a differs from the previous row's the absolute reference is re-anchored
    to the actual pose (δp = p_a − p_n, φ = 2 log(q_a q̄_n)); the offset decays by minimum jerk over T."""

    def __init__(self):
        self.previous, self.anchor = None, None

    def __call__(self, w_a, nominal, actual, T, h):
        """nominal: p, q, v, ω, a, ω̇ of the absolute reference; actual: (p_a, q_a); returns the blended."""
        switched = self.previous is not None and not np.array_equal(self.previous, w_a)
        self.previous = w_a.copy()
        if not T > 0:
            self.anchor = None
            return nominal
        if switched:
            p_a, q_a = actual
            self.anchor = [p_a - nominal[0], rotvec_between(q_a, nominal[1]), 0.0]
        elif self.anchor is not None:
            self.anchor[2] += h
        if self.anchor is None:
            return nominal
        dp, phi, tau = self.anchor
        if tau >= T:
            self.anchor = None
            return nominal
        s, sd, sdd = min_jerk(tau / T)
        c, cd, cdd = 1 - s, -sd / T, -sdd / (T * T)
        p_n, q_n, v_n, w_n, a_n, wd_n = nominal
        delta = qexp(0.5 * c * phi)
        R = geo.quat_to_mat(delta)
        q = qmul(delta, q_n)
        w, wd = R @ w_n, R @ wd_n
        return (
            p_n + c * dp,
            q / np.linalg.norm(q),
            v_n + cd * dp,
            cd * phi + w,
            a_n + cdd * dp,
            cdd * phi + np.cross(cd * phi, w) + wd,
        )


def recompute(c: Case) -> dict[str, np.ndarray]:
    poses = RigPoses(c)
    Q1, Q2 = stack(c.inp, "arm1.q", 7), stack(c.inp, "arm2.q", 7)
    W1 = np.hstack([stack(c.inp, "arm1.f_ext", 3), stack(c.inp, "arm1.m_ext", 3)])
    W2 = np.hstack([stack(c.inp, "arm2.f_ext", 3), stack(c.inp, "arm2.m_ext", 3)])
    names = (("p_ref", 3), ("quat_ref", 4), ("v_ref", 3), ("omega_ref", 3), ("a_ref", 3), ("omegadot_ref", 3))
    abs_n = [c.cols(f"abs.{k}", m) for k, m in names]
    rel_p, rel_q = c.cols("rel.p_ref", 3), c.cols("rel.quat_ref", 4)
    estimate, alpha = c.col("estimate_stiffness"), c.col("alpha_s")
    contact, release = c.col("contact_threshold"), c.col("release_threshold")
    tau_f, blend, W_a, h = c.col("estimator_filter"), c.col("wa_blend_time"), c.cols("W_a", 6), c.steps()
    est, switch, filtered = [AxisEstimator(), AxisEstimator()], TaskSwitch(), None
    errors, sigma, abs_ref = [], np.zeros((c.n, 12)), []
    for k in range(c.n):
        p1, q1, p2, q2 = poses(Q1[k], Q2[k])
        p_a, q_a, p_r, q_r, q_h = abs_rel(p1, q1, p2, q2)
        ref = switch(W_a[k], [x[k] for x in abs_n], (p_a, q_a), blend[k], h[k])
        abs_ref.append(ref)
        Rh_T = geo.quat_to_mat(q_h).T
        errors.append(
            np.concatenate(
                [
                    ref[0] - p_a,
                    geo.rotvec_between(ref[1], q_a),
                    rel_p[k] - p_r,
                    Rh_T @ geo.rotvec_between(rel_q[k], q_r),  # §E.6: e_r,o in the frame of ω_r
                ]
            )
        )
        F = np.concatenate(task_wrenches(p1, q1, p2, q2, q_a, W1[k], W2[k]))
        if filtered is None or not tau_f[k] > 0:  # §E.4 pre-filter: started at the first sample, τ = 0 raw
            filtered = F
        else:
            filtered = filtered + h[k] / (tau_f[k] + h[k]) * (F - filtered)
        if estimate[k]:
            sigma[k, :6] = est[0].update(filtered[:6], (p_a, q_a, np.eye(3)), alpha[k], contact[k], release[k])
            sigma[k, 6:] = est[1].update(filtered[6:], (p_r, q_r, Rh_T), alpha[k], contact[k], release[k])
        else:  # the estimate is held
            sigma[k] = sigma[k - 1] if k else 0.0
    return {"e": np.array(errors), "Sigma": sigma, "poses": poses, "abs_ref": abs_ref}


def skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def task_jacobians(p1, q1, p2, q2, q_a, jac, bias, qd):
    """§E.2: J_a, J_r (6 × 14) and the bias accelerations J̇_a θ̇, J̇_r θ̇ (the acceleration map with the arm
    accelerations J̇_i q̇_i)."""
    (J1p, J1w), (J2p, J2w) = jac
    (a1, wd1), (a2, wd2) = bias
    Ra, d = geo.quat_to_mat(q_a), p2 - p1
    phi = geo.rotvec_between(q2, q1)
    w1, w2 = J1w @ qd[:7], J2w @ qd[7:]
    u, u_d = quarter_tangent(phi, dexp_inv(phi, w2 - geo.quat_to_mat(geo.quat_mul(q2, geo.quat_conj(q1))) @ w1))
    A1, A2 = 0.5 * (np.eye(3) + skew(u)), 0.5 * (np.eye(3) - skew(u))
    J_a = np.block([[0.5 * J1p, 0.5 * J2p], [A1 @ J1w, A2 @ J2w]])
    J_r = np.block([[Ra.T @ (-J1p + skew(d) @ A1 @ J1w), Ra.T @ (J2p + skew(d) @ A2 @ J2w)], [-Ra.T @ J1w, Ra.T @ J2w]])
    dw, dwd, w_a = w2 - w1, wd2 - wd1, (J_a @ qd)[3:]
    d_d = J2p @ qd[7:] - J1p @ qd[:7]
    wd_a = 0.5 * (wd1 + wd2) - 0.5 * (np.cross(u_d, dw) + np.cross(u, dwd))
    pdd_r = Ra.T @ (a2 - a1 - np.cross(wd_a, d) - 2 * np.cross(w_a, d_d) + np.cross(w_a, np.cross(w_a, d)))
    return J_a, J_r, np.concatenate([0.5 * (a1 + a2), wd_a, pdd_r, Ra.T @ (dwd - np.cross(w_a, dw))])


def impedance_torques(c: Case, poses: RigPoses, e: np.ndarray, K: np.ndarray, abs_ref: list) -> np.ndarray:
    """§E.6 law before the clamp, with the recomputed task errors e, the blended absolute reference rates and
    stiffness K (12 axes per row)."""
    q = np.hstack([stack(c.inp, "arm1.q", 7), stack(c.inp, "arm2.q", 7)])
    qd = np.hstack([stack(c.inp, "arm1.qd", 7), stack(c.inp, "arm2.qd", 7)])
    W1 = np.hstack([stack(c.inp, "arm1.f_ext", 3), stack(c.inp, "arm1.m_ext", 3)])
    W2 = np.hstack([stack(c.inp, "arm2.f_ext", 3), stack(c.inp, "arm2.m_ext", 3)])

    def task(names):
        return np.hstack([c.cols(f"{s}.{n}", 3) for s in ("abs", "rel") for n in names])

    v_n, a_n, F_d = task(("v_ref", "omega_ref")), task(("a_ref", "omegadot_ref")), task(("f_ref", "m_ref"))
    v_n[:, :6] = [np.concatenate(r[2:4]) for r in abs_ref]  # the W_a switch's blended absolute rates
    a_n[:, :6] = [np.concatenate(r[4:6]) for r in abs_ref]
    m1, m2 = c.col("mass[1]")[:, None], c.col("mass[2]")[:, None]
    mass = np.hstack([np.repeat(m1, 3, 1), np.repeat(m2, 3, 1)] * 2)
    joints = [j for arm in poses.rig.arms for j in arm.robot.joints]
    lo, hi = np.array([j.lower for j in joints]), np.array([j.upper for j in joints])
    assert np.isfinite(lo).all() and np.isfinite(hi).all()  # no continuous joint (it would have no ∇c term)
    W_a = c.cols("W_a", 6)
    out = []
    for k in range(c.n):
        H, h, jac, bias = poses.dynamics(q[k], qd[k])
        p1, q1, p2, q2 = poses(q[k, :7], q[k, 7:])
        _, q_a, *_ = abs_rel(p1, q1, p2, q2)
        J_a, J_r, Jd_qd = task_jacobians(p1, q1, p2, q2, q_a, jac, bias, qd[k])
        F_a, F_r = task_wrenches(p1, q1, p2, q2, q_a, W1[k], W2[k])
        D = 2 * c.col("xi")[k] * np.sqrt(K[k] * mass[k])
        e_dot = v_n[k] - np.concatenate([J_a @ qd[k], J_r @ qd[k]])
        v_star = (
            a_n[k]
            + (D * e_dot + K[k] * e[k]) / mass[k]
            + c.col("K_f")[k] / mass[k] * (np.concatenate([F_a, F_r]) - F_d[k])
        )
        J_e = np.vstack([W_a[k][:, None] * J_a, J_r])
        A = J_e @ np.linalg.solve(H, J_e.T) + c.col("lambda")[k] * np.eye(12)
        # θ̇₀ = −k₀ N H⁻¹∇c, N = I − H⁻¹Jᵀ(J H⁻¹ Jᵀ + λ_N I)⁻¹J of the unweighted J = [J_a; J_r]
        J = np.vstack([J_a, J_r])
        g = np.linalg.solve(H, (q[k] - 0.5 * (lo + hi)) / (0.5 * (hi - lo)) ** 2)
        XJ = np.linalg.solve(H, J.T)
        AJ = J @ XJ
        AJ += np.eye(12) * max(NULL_SPACE_RIDGE * np.trace(AJ) / 12, np.finfo(float).tiny)
        theta0 = -c.col("k_jl")[k] * (g - XJ @ np.linalg.solve(AJ, J @ g))
        u_n = c.col("K_n")[k] * (theta0 - qd[k])
        W = np.concatenate([W_a[k], np.ones(6)])
        rho = J_e.T @ np.linalg.solve(A, W * (v_star - Jd_qd) - J_e @ u_n) + H @ u_n + h
        (J1p, J1w), (J2p, J2w) = jac
        wrench = [J1p.T @ W1[k, :3] + J1w.T @ W1[k, 3:], J2p.T @ W2[k, :3] + J2w.T @ W2[k, 3:]]
        out.append(rho - np.concatenate(wrench))
    return np.array(out)


def stiffness(c: Case) -> np.ndarray:
    """§E.5 per row, 12 axes."""
    from skillfmu_validation.experiments.peg_in_hole_assembly.scene import profile_eval

    kappa, k_min = (np.repeat(c.cols(n, 2), 3, axis=1) for n in ("kappa", "K_min"))
    kappa, k_min = np.hstack([kappa, kappa]), np.hstack([k_min, k_min])
    profile = str(c.value("sigma_profile"))
    if not profile:
        return kappa
    sigma = profile_eval(c.dir / profile, c.col("phase"))
    return np.where(c.col("adapt_stiffness")[:, None] == 1, np.clip(kappa - sigma, k_min, kappa), kappa)


@pytest.mark.parametrize("name", ["hold_push_estimate", "tracking_wa_switch", "sigma_profile_adapt"])
def test_bimanual_impedance_expectations_are_the_task_errors_and_the_estimator(name):
    c = Case("BimanualImpedance", name)
    exp, ref = c.exp, recompute(c)
    got = {k: np.hstack([stack(exp, f"abs.{k}", 6), stack(exp, f"rel.{k}", 6)]) for k in ("e", "Sigma", "K")}
    err_e = np.abs(got["e"] - ref["e"]).max()
    err_sigma = np.abs(got["Sigma"] - ref["Sigma"]) / np.maximum(np.abs(ref["Sigma"]), 1.0)
    print(name, f"e {err_e:.2g}, Sigma (relative) {err_sigma.max():.2g}, max Sigma {got['Sigma'].max():.4g}")
    # measured 1.8e-15 (tracking_wa_switch, with the W_a re-anchoring at rows 200 and 350; hold_push_estimate
    # 1.4e-15, sigma_profile_adapt 1.6e-15; m, rad; |e| up to 0.41 rad): MuJoCo's and the library's kinematics
    # of one description
    assert err_e <= 1e-12
    # measured 1.2e-11 (tracking_wa_switch; hold_push_estimate 3.6e-12), relative to max(|Σ|, 1 N/m), with the
    # 10 ms pre-filter: the 2x2 solve on discounted sums of ~200 samples amplifies the kinematics' round-off
    assert err_sigma.max() <= 1e-9
    if name == "sigma_profile_adapt":  # estimate_stiffness off: Σ stays 0; K enters and leaves the band
        assert not got["Sigma"].any() and got["K"][:, 6].min() < 200.0 and got["K"][:, 6].max() == 1000.0
    else:
        assert got["Sigma"].max() > 1000.0  # the squeeze is estimated (max 5.0 kN/m, tracking_wa_switch 15.5 kN/m)
    K = stiffness(c)
    assert np.abs(got["K"] - K).max() <= 1e-9  # measured 4.5e-13 N/m (sigma_profile_adapt), else bit-identical

    joints = [j for arm in ref["poses"].rig.arms for j in arm.robot.joints]
    limit = np.array([j.torque_limit for j in joints])
    tau = np.hstack([stack(exp, "arm1.tau", 7), stack(exp, "arm2.tau", 7)])
    want = np.clip(impedance_torques(c, ref["poses"], ref["e"], K, ref["abs_ref"]), -limit, limit)
    err_tau = np.abs(tau - want).max()
    print(name, f"tau {err_tau:.2g} N m (|tau| up to {np.abs(tau).max():.3g})")
    # measured 6.9e-12 N m (hold_push_estimate; tracking_wa_switch 4.9e-12, |tau| up to 176; sigma_profile_adapt
    # 4.7e-12), with θ̇₀ = −k_jl N H⁻¹∇c and the blended absolute rates: MuJoCo's H, h, Jacobians and mj_jacDot
    # against the library's RNEA model of one description, through three solves
    assert err_tau <= 1e-9
    assert exp["saturation_episodes"][-1] == episodes(np.abs(tau) == limit)
