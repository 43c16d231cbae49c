"""The expected outputs of golden traces in tests/regression/, recomputed independently of the FMUs (each test
names its case and its reference; the replay itself is test_regression.py and tests/regression.rs):
- JointQuintic (both cases): the minimum-jerk quintic of docs/methods.md §I.8 written out in numpy;
- MujocoPlant (both cases): Python MuJoCo (the pinned wheel) on the FMU's own scene with the case's
  parameters applied as README "MujocoPlant" states them (timestep, mass_scale on the arm's link bodies,
  the payload body, the push on body `tool` plus the raised-cosine schedule of §I.7 evaluated at each
  physics sub-step's start, the first-order F/T filter of §I.7 sampled at the physics step).
- SymmetricProMp, CartesianDmp/nominal, BimanualDmp/nominal, AdmittanceFtc/circle_closed_loop: see each test.
The other cases: test_regression_expectations_admittance.py, _bimanual_impedance.py, _dmp.py (helpers shared
through regression_expectations.py).
Row k of expected.csv holds the outputs at t_k + h_k (tests/regression/README.md)."""

from __future__ import annotations

import json
import math
import subprocess
import zipfile
from pathlib import Path

import mujoco
import numpy as np
import pytest
from regression_expectations import REGRESSION, parameters, stack, start_values, table, vec
from skillfmu_validation import geometry as geo
from skillfmu_validation import paths


def quintic(qs, qg, t0, T, t):
    """§I.8: u = clip((t - t0)/T, 0, 1), s = 10u^3 - 15u^4 + 6u^5 and its derivatives."""
    u = np.clip((np.asarray(t) - t0) / T, 0.0, 1.0)[:, None]
    dq = (np.asarray(qg) - np.asarray(qs))[None, :]
    return (
        qs + (10 * u**3 - 15 * u**4 + 6 * u**5) * dq,
        30 * u**2 * (1 - u) ** 2 / T * dq,
        60 * u * (1 - u) * (1 - 2 * u) / T**2 * dq,
    )


@pytest.mark.parametrize("case", ["wam_move", "late_start_variable_steps"])
def test_joint_quintic_expectations_are_the_quintic(case):
    d = REGRESSION / "JointQuintic" / case
    p, exp = parameters(d), table(d / "expected.csv")
    q, qd, qdd = quintic(vec(p, "q_start", 7), vec(p, "q_goal", 7), p["t_start"], p["duration"], exp["time"])
    # measured 6.2e-15 rad, 3.6e-15 rad/s, 0.0 rad/s2 (late_start; wam_move 2.3e-15, 2.2e-16, 0.0): the same
    # polynomial, another evaluation order
    assert np.abs(stack(exp, "q_ref", 7) - q).max() <= 1e-13
    assert np.abs(stack(exp, "qd_ref", 7) - qd).max() <= 1e-12
    assert np.abs(stack(exp, "qdd_ref", 7) - qdd).max() <= 1e-11


N = 7


def q0_default() -> list[float]:
    """The q0 start values of the packaged MujocoPlant (modelDescription/MujocoPlant.xml)."""
    start = start_values("MujocoPlant")
    return [float(start[f"q0[{i}]"]) for i in range(1, N + 1)]


def raised_cosine(t: float, t0: float, duration: float, ramp: float) -> float:
    """§I.7: 0 outside [t0, t0 + duration], raised-cosine ramps of `ramp` s at both ends."""
    if duration <= 0 or t < t0 or t > t0 + duration:
        return 0.0
    if ramp <= 0:
        return 1.0
    x = min(max(min((t - t0) / ramp, (t0 + duration - t) / ramp), 0.0), 1.0)
    return 0.5 * (1 - math.cos(math.pi * x))


def mujoco_plant(case: Path) -> dict[str, np.ndarray]:
    p = parameters(case)
    inp = table(case / "inputs.csv")
    with zipfile.ZipFile(paths.REPO / "target" / "fmu" / "MujocoPlant.fmu") as z:
        m = mujoco.MjModel.from_xml_string(z.read("resources/scene.xml").decode())
    m.opt.timestep = p.get("timestep", 0.001)
    scale = p.get("mass_scale", 1.0)
    for b in {m.jnt_bodyid[m.actuator_trnid[i, 0]] for i in range(N)}:  # the links the motors drive
        m.body_mass[b] *= scale
        m.body_inertia[b] *= scale
    pay = m.body("payload").id
    if p.get("payload.mass", 0.0) > 0:
        m.body_mass[pay] = p["payload.mass"]
        m.body_ipos[pay] = vec(p, "payload.com", 3, [0, 0, 0])
        m.body_inertia[pay] = vec(p, "payload.inertia", 3, [0, 0, 0])
    d = mujoco.MjData(m)
    mujoco.mj_setConst(m, d)
    d.qpos[:N] = vec(p, "q0", N, q0_default())
    mujoco.mj_forward(m, d)
    tool, flange, ft = m.body("tool").id, m.site("flange").id, m.site("ft").id
    sched = [p.get(f"push_schedule.{k}", 0.0) for k in ("t0", "duration", "ramp")]
    sched_w = np.concatenate([vec(p, "push_schedule.f", 3, [0, 0, 0]), vec(p, "push_schedule.m", 3, [0, 0, 0])])

    def wrench():
        R = d.site_xmat[ft].reshape(3, 3)
        return -np.concatenate([R @ d.sensor("flange_force").data, R @ d.sensor("flange_torque").data])

    T = p.get("f_ext_filter", 0.0)
    a = 1.0 - math.exp(-m.opt.timestep / T) if T > 0 else 1.0
    y = wrench()
    t = inp["time"]
    out = {k: [] for k in ("q", "qd", "p", "quat", "v", "omega", "w")}
    push_in = np.concatenate([stack(inp, "push.f", 3), stack(inp, "push.m", 3)], axis=1) if "push.f[1]" in inp else None
    for k in range(len(t)):
        h = t[k + 1] - t[k] if k + 1 < len(t) else t[k] - t[k - 1]
        d.ctrl[:N] = stack(inp, "tau", N)[k]
        n = int(round(h / m.opt.timestep))
        for j in range(n):
            w = raised_cosine(t[k] + j * m.opt.timestep, *sched) * sched_w
            push = w + (push_in[k] if push_in is not None else 0.0)
            d.xfrc_applied[tool] = push
            mujoco.mj_step(m, d)
            y = y + a * (wrench() - y)
        mujoco.mj_step1(m, d)  # the state at t_k + h: kinematics for the outputs
        vel = np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, flange, vel, 0)
        out["q"].append(d.qpos[:N].copy())
        out["qd"].append(d.qvel[:N].copy())
        out["p"].append(d.site_xpos[flange].copy())
        out["quat"].append(geo.mat_to_quat(d.site_xmat[flange].reshape(3, 3)))
        out["v"].append(vel[3:].copy())
        out["omega"].append(vel[:3].copy())
        out["w"].append(y.copy())
    return {k: np.array(v) for k, v in out.items()}


@pytest.mark.parametrize("case", ["torque_push", "model_error_schedule"])
def test_mujoco_plant_expectations_are_mujocos(case):
    d = REGRESSION / "MujocoPlant" / case
    exp, ref = table(d / "expected.csv"), mujoco_plant(d)
    errors = {
        "q": np.abs(stack(exp, "q", N) - ref["q"]).max(),
        "qd": np.abs(stack(exp, "qd", N) - ref["qd"]).max(),
        "p": np.abs(stack(exp, "p", 3) - ref["p"]).max(),
        "quat": np.abs(stack(exp, "quat", 4) - ref["quat"]).max(),
        "v": np.abs(stack(exp, "v", 3) - ref["v"]).max(),
        "omega": np.abs(stack(exp, "omega", 3) - ref["omega"]).max(),
        "f_ext": np.abs(stack(exp, "f_ext", 3) - ref["w"][:, :3]).max(),
        "m_ext": np.abs(stack(exp, "m_ext", 3) - ref["w"][:, 3:]).max(),
    }
    print(case, {k: f"{v:.2g}" for k, v in errors.items()})
    # measured 0.0 for q, qd, p, v, omega; quat 8.9e-16, f_ext 3.6e-15 N, m_ext 5.6e-17 N m (torque_push)
    assert max(errors.values()) <= 1e-12, errors


def test_admittance_closed_loop_case_replays_the_closed_loop():
    """AdmittanceFtc/circle_closed_loop: its inputs are what the lock-step master over circle_nominal.ssp fed
    the controller; the closed loop's own torques and errors (the FMU in the loop, the MuJoCo plant FMU
    answering) are the case's expected outputs — a replay of recorded inputs reproduces the loop."""
    from skillfmu_validation.engines import lockstep

    ssp = paths.REPO / "target" / "ssp" / "circle_nominal.ssp"
    if not ssp.is_file():
        pytest.fail(f"{ssp} is not built; run `cargo xtask ssp`")
    exp = table(REGRESSION / "AdmittanceFtc" / "circle_closed_loop" / "expected.csv")
    rec = [f"ftc.{b}[{i}]" for b in ("tau", "e1", "q_cmd", "rho_widened") for i in range(1, N + 1)]
    tr = lockstep.run(ssp, rec, stop_time=1.0)
    n = len(exp["time"])
    worst = max(float(np.abs(tr.values[r][:n] - exp[r.split(".", 1)[1]]).max()) for r in rec)
    assert worst == 0.0  # measured 0.0: deterministic, the same inputs bit for bit


def _promp_model() -> dict:
    with zipfile.ZipFile(paths.REPO / "target" / "fmu" / "SymmetricProMp.fmu") as z:
        return json.loads(z.read("resources/model.json"))


def _basis(s: float, m: int, h: float):
    """§H.1's normalised Gaussians b_i = g_i / Σ g_j (centres i/(M-1), width h) and their s-derivatives."""
    c = np.arange(m) / (m - 1)
    g = np.exp(-((s - c) ** 2) / (2 * h * h))
    gd, gdd = -(s - c) / h**2 * g, ((s - c) ** 2 / h**4 - 1 / h**2) * g
    G, Gd, Gdd = g.sum(), gd.sum(), gdd.sum()
    b = g / G
    bd = (gd - b * Gd) / G
    return b, bd, (gdd - 2 * bd * Gd - b * Gdd) / G


def _plane(n, d, p, v, a):
    """§H.2 plane: x_s = (I - 2nn^T) x - 2nd, n and d normalised together."""
    k = np.linalg.norm(n)
    n, d = np.asarray(n) / k, d / k
    return p - 2 * (n @ p + d) * n, v - 2 * (n @ v) * n, a - 2 * (n @ a) * n


def _radial(centre, R, p, v, a, axes):
    """§H.2 sphere (axes = 1, 1, 1) or vertical cylinder (1, 1, 0): x_s = C + (2R - r) u = C + f(r)(x - C),
    f = 2R/r - 1, differentiated twice in time (r over the masked axes)."""
    x, xd, xdd = (p - centre) * axes, v * axes, a * axes
    r = np.linalg.norm(x)
    rd = x @ xd / r
    rdd = (xd @ xd + x @ xdd - rd**2) / r
    f, fd, fdd = 2 * R / r - 1, -2 * R * rd / r**2, -2 * R * (rdd * r - 2 * rd**2) / r**3
    keep = axes == 0
    return (
        np.where(keep, p, centre * axes + f * x),
        np.where(keep, v, f * xd + fd * x),
        np.where(keep, a, f * xdd + 2 * fd * xd + fdd * x),
    )


@pytest.mark.parametrize("case", ["mean", "surface_override"])
def test_symmetric_promp_expectations_are_the_mirrored_promp_mean(case):
    """SymmetricProMp/mean and /surface_override: arm 1 = the ProMP mean p = Φ(s)ᵀμ, ṗ = Φ'ᵀμ/T, p̈ = Φ''ᵀμ/T²
    (§H.1, s = t/T held at 1, rates 0 there), arm 2 = its mirror through the model's plane or the case's
    override surface (§H.2: plane, sphere, vertical cylinder; velocity and acceleration by the chain
    rule), recomputed in numpy from the FMU's model file."""
    model = _promp_model()
    m, h = model["promp"]["basis"]["n_basis"], model["promp"]["basis"]["width"]
    mu, T = np.array(model["promp"]["mean"]).reshape(3, m), model["duration"]
    d = REGRESSION / "SymmetricProMp" / case
    inp, exp = table(d / "inputs.csv"), table(d / "expected.csv")
    rows = []
    for k, t in enumerate(exp["time"]):
        b, bd, bdd = _basis(min(t / T, 1.0), m, h)
        held = t / T >= 1.0
        p, v, a = mu @ b, (0.0 if held else 1.0) * mu @ bd / T, (0.0 if held else 1.0) * mu @ bdd / T**2
        kind = int(inp["surface_kind"][k]) if "surface_kind" in inp and inp["surface_override"][k] else 0
        if kind == 0:
            mirrored = _plane(model["surface"]["Plane"]["n"], model["surface"]["Plane"]["d"], p, v, a)
        elif kind == 1:
            mirrored = _plane(stack(inp, "surface.n", 3)[k], inp["surface.d"][k], p, v, a)
        else:
            axes = np.array([1.0, 1.0, 1.0 if kind == 2 else 0.0])
            mirrored = _radial(stack(inp, "surface.c", 3)[k], inp["surface.r"][k], p, v, a, axes)
        rows.append(np.concatenate([p, v, a, *mirrored]))
    got = np.hstack([stack(exp, f"arm{i}.{q}", 3) for i in (1, 2) for q in ("p", "v", "a")])
    # measured 3.3e-16 m, 6.9e-16 m/s, 2.9e-15 m/s2 (surface_override's cylinder rows; mean 2.1e-15 m/s2)
    assert np.abs(got - np.array(rows)).max() <= 1e-12


def test_symmetric_promp_seeded_sample_is_one_weight_vector_of_the_promp():
    """SymmetricProMp/seeded_sample (`sample`, `seed` in parameters.csv; `duration` an inputs column). The draw
    itself (SplitMix64 + Box–Muller, w = μ + UΛ^½z, §H.1) is not reproducible here: U of the model's covariance
    has a many-fold eigenvalue (δ on the null space: K demonstrations span K − 1 of the 45 directions; 38-fold for
    the shipped model's 8), whose eigenvectors any two eigensolvers choose differently. Checked instead, in
    numpy from the FMU's model file: the phase (s advancing by h/T per step with the row's T, held at 1); arm 1 = Φ(s)ᵀw for ONE w (fitted to the
    positions by least squares) with ṗ = Φ'ᵀw/T, p̈ = Φ''ᵀw/T² of that w at the row's T (the speed change at
    1 s); arm 2 = its §H.2 mirror through the model's plane; and w a plausible draw of N(μ, Σ): its
    whitened squared distance within the 99.8 % interval of χ²(45)."""
    from scipy import stats

    model = _promp_model()
    m, h = model["promp"]["basis"]["n_basis"], model["promp"]["basis"]["width"]
    d = REGRESSION / "SymmetricProMp" / "seeded_sample"
    inp, exp = table(d / "inputs.csv"), table(d / "expected.csv")
    t, T = inp["time"], inp["duration"]
    s = np.minimum(np.cumsum(np.diff(np.append(t, 2 * t[-1] - t[-2])) / T), 1.0)
    assert np.abs(exp["phase"] - s).max() <= 1e-15  # measured 0.0
    basis = np.array([_basis(x, m, h) for x in s])  # rows × (b, b', b'') × M
    p = stack(exp, "arm1.p", 3)
    w = np.linalg.lstsq(basis[:, 0], p, rcond=None)[0]  # M × 3 (condition number 1.0e2)
    moving = (s < 1.0)[:, None]
    v, a = moving * basis[:, 1] @ w / T[:, None], moving * basis[:, 2] @ w / T[:, None] ** 2
    # measured 2.6e-15 m, 1.1e-14 m/s, 1.1e-13 m/s2 (|a| up to 0.4): the least-squares w carries the
    # positions' round-off into the derivatives
    assert np.abs(basis[:, 0] @ w - p).max() <= 1e-13
    assert np.abs(v - stack(exp, "arm1.v", 3)).max() <= 1e-12
    assert np.abs(a - stack(exp, "arm1.a", 3)).max() <= 1e-11
    plane = model["surface"]["Plane"]
    mirrored = [np.concatenate(_plane(plane["n"], plane["d"], *x)) for x in zip(p, v, a)]
    got = np.hstack([stack(exp, f"arm2.{q}", 3) for q in ("p", "v", "a")])
    assert np.abs(got - np.array(mirrored)).max() <= 1e-12  # measured 1.7e-16
    mu, cov = np.array(model["promp"]["mean"]), np.array(model["promp"]["cov"])
    lam, U = np.linalg.eigh(cov)
    z = U.T @ (w.T.reshape(-1) - mu) / np.sqrt(lam)
    lo, hi = stats.chi2.ppf([0.001, 0.999], len(mu))
    assert lo < z @ z < hi, z @ z  # measured 39.3 (interval 21.3–80.1); the mean itself would give 0
    assert np.abs(w.T.reshape(-1) - mu).max() > 1e-3  # a sample, not the mean: measured 32 mm


ROLLOUT_COLUMNS = {  # rollout CSV column -> the FMU output it samples (CartesianDmp; BimanualDmp prefixes both)
    "x": "p[1]", "y": "p[2]", "z": "p[3]", "vx": "v[1]", "vy": "v[2]", "vz": "v[3]",
    "ax": "a[1]", "ay": "a[2]", "az": "a[3]", "qw": "quat[1]", "qx": "quat[2]", "qy": "quat[3]", "qz": "quat[4]",
    "wx": "omega[1]", "wy": "omega[2]", "wz": "omega[3]", "dwx": "omegadot[1]", "dwy": "omegadot[2]", "dwz": "omegadot[3]",
}  # fmt: skip


@pytest.mark.parametrize(
    "model,h,prefixes", [("CartesianDmp", 0.005, [""]), ("BimanualDmp", 0.007, ["arm1.", "arm2.", "abs.", "rel."])]
)
def test_dmp_nominal_expectations_are_the_librarys_rollout(model, h, prefixes, tmp_path):
    """CartesianDmp/nominal and BimanualDmp/nominal (default inputs, ν = 1): the expected outputs are the
    skill library's own rollout of the FMU's model file (`skillfmu rollout --dt h`, controllers::dmp without
    the FMU: its sub-stepping, variables and state), sampled at the same times."""
    from skillfmu_validation import rust_model

    with zipfile.ZipFile(paths.REPO / "target" / "fmu" / f"{model}.fmu") as z:
        (tmp_path / "model.json").write_bytes(z.read("resources/model.json"))
    exp = table(REGRESSION / model / "nominal" / "expected.csv")
    out = tmp_path / "rollout.csv"
    cmd = [str(rust_model.cli_path()), "rollout", "--model", str(tmp_path / "model.json"), "--dt", str(h)]
    subprocess.run(
        cmd + ["--duration", str(float(exp["time"][-1]) + h), "--out", str(out)], check=True, capture_output=True
    )
    roll = table(out)
    at = {round(float(t), 9): k for k, t in enumerate(roll["t"])}
    rows = [at[round(float(t), 9)] for t in exp["time"]]
    worst = 0.0
    for pre in prefixes:
        for col, name in ROLLOUT_COLUMNS.items():
            worst = max(worst, float(np.abs(roll[pre + col][rows] - exp[pre + name]).max()))
    assert np.abs(roll["phase"][rows] - exp["phase"]).max() <= 1e-12
    # measured 1.5e-13 (CartesianDmp) and 3.6e-13 (BimanualDmp) over every pose, rate and acceleration
    # output (positions 7.8e-16 m): the same library, the FMU adds only its plumbing
    assert worst <= 1e-9, worst
