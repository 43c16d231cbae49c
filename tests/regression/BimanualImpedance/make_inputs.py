"""Deterministic inputs of the BimanualImpedance regression cases (rig rig_lwr2, two LWR-4 arms, h = 1 ms: the
§E.4 estimator forgets per sample, so the step is constant). Joints move smoothly near the FMU's default
configurations; references start at the FMU's defaults (the rig's coordinates at those q).
Usage and recording: tests/regression/README.md.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import case_inputs as ci  # noqa: E402

# Start values of modelDescription/BimanualImpedance.xml.
Q1 = np.array([-1.627912, 1.579557, 0.087555, -1.169725, -0.225691, 0.401433, -1.03702])
Q2 = np.array([-1.382684, 1.604651, -0.290527, -1.169725, 0.696005, 0.462878, 0.743711])
ABS_P = np.array([0.5500001403505885, 3.453919695389773e-08, 0.999999960310816])
ABS_Q = np.array([0.586100267530942, 0.5861002213206918, 0.395583845092789, -0.3955836554631618])
REL_P = np.array([-7.622256097833641e-08, -1.2887526170278463e-07, 0.24000013470186657])
REL_Q = np.array([0.9999999999998295, 2.114661065144574e-07, -5.43030135358169e-07, 1.4044768320564671e-08])
H = 0.001


def bump_and_rate(t: np.ndarray, t0: float, t1: float) -> tuple[np.ndarray, np.ndarray]:
    """ci.smooth_bump and its time derivative."""
    s = np.clip((t - t0) / (t1 - t0), 0.0, 1.0)
    inside = (s > 0) & (s < 1)
    return ci.smooth_bump(t, t0, t1), np.where(inside, np.pi / (t1 - t0) * np.sin(2 * np.pi * s), 0.0)


def joints(t: np.ndarray, c: dict, push: np.ndarray, push_d: np.ndarray) -> None:
    """q = q₀ + 0.004 (1 − cos 2π f_j t) (f_j = 0.8 + 0.15 j Hz, arm 2 slightly faster) plus `push`
    times a fixed joint direction (the arms giving way to a wrench), qd the derivative."""
    f = 0.8 + 0.15 * np.arange(1, 8)
    give = np.array([0.0, 0.03, 0.0, -0.04, 0.0, 0.02, 0.0])
    for k, (q0, scale) in enumerate([(Q1, 1.0), (Q2, 1.1)]):
        w = 2 * np.pi * f * scale
        q = q0 + 0.004 * (1 - np.cos(np.outer(t, w))) + np.outer(push, give * (1 if k == 0 else -1))
        qd = 0.004 * w * np.sin(np.outer(t, w)) + np.outer(push_d, give * (1 if k == 0 else -1))
        ci.vector(c, f"arm{k + 1}.q", q)
        ci.vector(c, f"arm{k + 1}.qd", qd)


def references(t: np.ndarray, c: dict, dx: float, dz_rel: float, yaw: float) -> None:
    """abs.p_ref moves dx along x and rel.p_ref closes by dz_rel (1 − cos profiles over the run), the absolute
    orientation turns by yaw (1 − cos πt/T)/2 about the base z axis; velocities and accelerations consistent."""
    T = t[-1] + H
    w = np.pi / T
    s, sd, sdd = (1 - np.cos(w * t)) / 2, w * np.sin(w * t) / 2, w**2 * np.cos(w * t) / 2
    z = np.zeros_like(t)
    ci.vector(c, "abs.p_ref", ABS_P + np.outer(s, [dx, 0.0, 0.0]))
    ci.vector(c, "abs.v_ref", np.outer(sd, [dx, 0.0, 0.0]))
    ci.vector(c, "abs.a_ref", np.outer(sdd, [dx, 0.0, 0.0]))
    ci.vector(c, "abs.quat_ref", np.array([ci.quat_mul(ci.quat_axis_angle([0, 0, 1], yaw * x), ABS_Q) for x in s]))
    ci.vector(c, "abs.omega_ref", np.stack([z, z, yaw * sd], axis=1))
    ci.vector(c, "abs.omegadot_ref", np.stack([z, z, yaw * sdd], axis=1))
    ci.vector(c, "rel.p_ref", REL_P + np.outer(s, [0.0, 0.0, -dz_rel]))
    ci.vector(c, "rel.v_ref", np.outer(sd, [0.0, 0.0, -dz_rel]))
    ci.vector(c, "rel.a_ref", np.outer(sdd, [0.0, 0.0, -dz_rel]))
    ci.vector(c, "rel.quat_ref", ci.constant(t, REL_Q))


def squeeze(t: np.ndarray, c: dict, t0: float, t1: float, force: float) -> np.ndarray:
    """Both tools pressed towards each other along the relative axis (arm1 along −z of the rel frame ≈
    base −y, arm2 opposite) plus a common downward 6 N load, sin² profile; returns the profile."""
    b = ci.smooth_bump(t, t0, t1)
    ci.vector(c, "arm1.f_ext", np.outer(b, [0.0, -force, -6.0]))
    ci.vector(c, "arm2.f_ext", np.outer(b, [0.0, force, -6.0]))
    ci.vector(c, "arm1.m_ext", np.outer(b, [0.3, 0.0, 0.0]))
    ci.vector(c, "arm2.m_ext", np.outer(b, [-0.3, 0.0, 0.0]))
    return b


def hold_push_estimate():
    """0.5 s: references at the defaults, a 20 N squeeze at 0.1–0.4 s that the arms give way to;
    estimate_stiffness on (the §E.4 estimator latches a contact) and adapt_stiffness on without a
    sigma_profile (warned once, K stays κ); the phase input runs from 1 to 0.5."""
    t = ci.grid(H, 500)
    c: dict = {}
    squeeze(t, c, 0.1, 0.4, 20.0)
    b, bd = bump_and_rate(t, 0.1, 0.4)
    joints(t, c, b, bd)
    c["estimate_stiffness"] = np.ones_like(t)
    c["adapt_stiffness"] = np.ones_like(t)
    c["phase"] = 1.0 - t
    return t, c, {}


def tracking_wa_switch():
    """0.5 s: moving references (abs 2 cm along x, rel closing 1 cm, 0.1 rad yaw) with W_a = 1 until 0.2 s,
    0 (absolute coordinates free) until 0.35 s, then (1, 1, 1, 0, 0, 0); kappa, K_min, mass[1] and K_n change
    at 0.3 s (tunable columns); a 12 N squeeze at 0.25–0.45 s with the estimator on from 0.2 s and off from
    0.42 s; at 0.44–0.47 s a 0.4 rad relative-orientation and a 20 cm absolute-height reference jump
    (saturation episodes)."""
    t = ci.grid(H, 500)
    c: dict = {}
    references(t, c, 0.02, 0.01, 0.1)
    step = (t >= 0.44) & (t < 0.47)
    c_rel = ci.quat_mul(ci.quat_axis_angle([1, 0, 0], 0.4), REL_Q)
    q_rel = np.where(step[:, None], c_rel, REL_Q)
    ci.vector(c, "rel.quat_ref", q_rel)
    c["abs.p_ref[3]"] = c["abs.p_ref[3]"] + np.where(step, 0.2, 0.0)
    squeeze(t, c, 0.25, 0.45, 12.0)
    b, bd = bump_and_rate(t, 0.25, 0.45)
    joints(t, c, 0.5 * b, 0.5 * bd)
    wa = np.select([t < 0.2, t < 0.35], [1.0, 0.0], 1.0)
    ci.vector(c, "W_a", np.stack([wa, wa, wa] + [np.where(t < 0.35, wa, 0.0)] * 3, axis=1))
    c["estimate_stiffness"] = ((t >= 0.2) & (t < 0.42)).astype(float)
    late = (t < 0.3)[:, None]
    ci.vector(c, "kappa", np.where(late, [1000.0, 300.0], [700.0, 200.0]))
    ci.vector(c, "K_min", np.where(late, [100.0, 30.0], [150.0, 40.0]))
    c["mass[1]"] = ci.step_at(t, 0.3, 2.0, 1.0)
    c["K_n"] = ci.step_at(t, 0.3, 5.0, 2.0)
    c["phase"] = np.full_like(t, 0.8)
    return t, c, {}


PROFILE_SAMPLES = "sigma_samples.csv"  # written beside in.csv by sigma_profile_adapt


def profile_samples(out_dir: Path) -> None:
    """Synthetic refinement-pass samples (phase, abs.Sigma[1..6], rel.Sigma[1..6]) for the Σ profile of
    sigma_profile_adapt: a lateral environment on the relative x, y (1.5 kN/m) and rotations about them
    (400 N m/rad) for phase 0.35-0.75, 200 N/m on abs z (a support) for phase < 0.5, 0 elsewhere."""
    x = np.linspace(0.05, 1.0, 400)
    sig = np.zeros((len(x), 12))
    band = ((x > 0.35) & (x < 0.75)).astype(float)
    sig[:, 6] = sig[:, 7] = 1500.0 * band
    sig[:, 9] = sig[:, 10] = 400.0 * band
    sig[:, 2] = 200.0 * (x < 0.5)
    out_dir.mkdir(parents=True, exist_ok=True)
    names = [f"abs.Sigma[{i}]" for i in range(1, 7)] + [f"rel.Sigma[{i}]" for i in range(1, 7)]
    with open(out_dir / PROFILE_SAMPLES, "w") as f:
        f.write(",".join(["phase", *names]) + "\n")
        for xi, row in zip(x, sig):
            f.write(",".join(repr(float(v)) for v in [xi, *row]) + "\n")


def sigma_profile_adapt():
    """0.5 s: adapt_stiffness on with a Σ profile shipped in the case directory (parameters.csv
    sigma_profile = ./sigma_profile.json, learned by `skillfmu learn sigma-profile` from
    profile_samples); the phase runs 1 -> 0.2, so K(x) = clip(kappa - Σ(x), K_min, kappa) enters and leaves
    the band; moving references (abs 1 cm, rel closing 5 mm, 0.05 rad yaw) and an 8 N squeeze at
    0.2-0.4 s."""
    t = ci.grid(H, 500)
    c: dict = {}
    references(t, c, 0.01, 0.005, 0.05)
    squeeze(t, c, 0.2, 0.4, 8.0)
    b, bd = bump_and_rate(t, 0.2, 0.4)
    joints(t, c, 0.3 * b, 0.3 * bd)
    c["adapt_stiffness"] = np.ones_like(t)
    c["phase"] = 1.0 - 1.6 * t
    return t, c, {"sigma_profile": "./sigma_profile.json"}


if __name__ == "__main__":
    if sys.argv[1:2] == ["sigma_profile_adapt"] and len(sys.argv) == 3:
        profile_samples(Path(sys.argv[2]))
    ci.main(
        {
            "hold_push_estimate": hold_push_estimate,
            "tracking_wa_switch": tracking_wa_switch,
            "sigma_profile_adapt": sigma_profile_adapt,
        }
    )
