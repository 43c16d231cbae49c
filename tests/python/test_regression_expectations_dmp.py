"""CartesianDmp/overrides, /speed_reversal and BimanualDmp/goal_override, /reversal: the expected outputs
recomputed by a numpy DMP written from docs/methods.md alone, run on the FMU's model file with the case's
inputs and parameters (defaults: the modelDescription's start values). `skillfmu rollout` cannot be the
reference here: it has no start override, no goal or τ change during a run and no ν profile.
The reference: §A.1 phase, exact for ν held to first order over each internal step; §D.1 speed input:
CartesianDmp holds `nu` over a communication step (ν̇ = 0), BimanualDmp passes it through the filter
T ν̇_ext = u − ν_ext (T = `nu_filter`, solved exactly, ν_ext starting at the first row's nu, each internal step
holding the secant of ν_ext, the outputs at the end the exact ν_ext and ν̇_ext; the accelerations contain
ν̇ z/τ); §A.2 transformation systems and the §C.1 quaternion DMP, one RK4 (RKMK4 for the orientation, local
coordinates with the dexp⁻¹ of the Conventions) step per internal step of a communication step cut into ⌈Δt/dt_internal⌉ equal parts (§A.5), forcing at the
exact phases; §A.3 forcing; amplitude scaling s = g − y₀ where the model names it; §A.6 start override at
the first step, goal override at any step (the reversed DMPs' starts kept mirrored), τ = tau_scale·T with
the state carried over; §G stiffness K = K_min + e^y, goal.K encoded as y = ln(K − K_min); §D.1 reversal:
at the internal step where the sign of ν changes the phase mirrors to min(x_T/x, 1) and the other DMP starts
at the current pose with its velocity state negated, the streamed rates ν_run·z/τ; `phase` = min(x_f, 1).
BimanualDmp: the absolute and relative pose DMPs of one phase, arm poses, velocities and accelerations by the
§E.1 inverse and the §E.2 rate maps (the relative quaternion DMP's rate ω_qr converted as §E.2 states).
Every pose, velocity and acceleration output and `phase` are checked; `done` of CartesianDmp against the
§A.6 rule; BimanualDmp's `done` against its modelDescription's "once the forward phase is below x(τ) and the
motion has settled", latched, with "settled" taken to be §A.6's max(‖v‖, ‖ω‖) < 1e-3 over the absolute and
relative coordinates (docs/methods.md states no rule for it; this one also gives nominal's 72 done rows)."""

from __future__ import annotations

import json
import math
import zipfile

import numpy as np
import pytest
from regression_expectations import Case, dexp_inv, qexp, qmul, quarter_tangent, rotvec_between, stack
from skillfmu_validation import geometry as geo
from skillfmu_validation import paths


class Forcing:
    """§A.3: f(x) = x Σψ_i w_i / Σψ_i, ψ_i = exp(−h_i (x − c_i)²) (scaled by the largest ψ)."""

    def __init__(self, forcing: dict):
        self.c, self.h = np.array(forcing["basis"]["centres"]), np.array(forcing["basis"]["widths"])
        self.w = np.array(forcing["weights"], float)

    def __call__(self, x: float) -> np.ndarray:
        e = self.h * (x - self.c) ** 2
        psi = np.exp(-(e - e.min()))
        return x * (self.w @ psi) / psi.sum()


class Linear:
    """§A.2 per dimension: state y, z = τẏ/ν."""

    def __init__(self, spec: dict, forcing: dict):
        self.az, self.bz = spec["params"]["alpha_z"], spec["params"]["beta_z"]
        self.y0, self.g = np.array(spec["start"], float), np.array(spec["goal"], float)
        self.amplitude = spec.get("scaling") == "Amplitude"
        self.f = Forcing(forcing)
        self.y, self.z = self.y0.copy(), np.zeros_like(self.y0)

    def rhs(self, y, z, fx):
        return self.az * (self.bz * (self.g - y) - z) + (self.g - self.y0 if self.amplitude else 1.0) * fx

    def step(self, h, tau, nu, fx):
        """One RK4 step; nu, fx: ν and the forcing at the step's start, midpoint and end."""
        ks, y, z = [], self.y, self.z
        for i, c in ((0, 0.0), (1, 0.5), (1, 0.5), (2, 1.0)):
            yi, zi = (y, z) if not ks else (y + c * h * ks[-1][0], z + c * h * ks[-1][1])
            ks.append((nu[i] * zi / tau, nu[i] * self.rhs(yi, zi, fx[i]) / tau))
        self.y = y + h / 6 * (ks[0][0] + 2 * ks[1][0] + 2 * ks[2][0] + ks[3][0])
        self.z = z + h / 6 * (ks[0][1] + 2 * ks[1][1] + 2 * ks[2][1] + ks[3][1])

    def out(self, tau, nu, nu_dot, fx):
        """(y, ẏ, ÿ) with the running ν, ν̇ (§A.2: ÿ = ν²/τ² [...] + ν̇ z/τ; §C.1 the same for ω, ω̇)."""
        return self.y, nu * self.z / tau, nu**2 / tau**2 * self.rhs(self.y, self.z, fx) + nu_dot * self.z / tau


def quat(d: dict) -> np.ndarray:
    return np.array([d["w"], d["x"], d["y"], d["z"]], float)


class Quaternion(Linear):
    """§C.1: state q (in `y`), η = τω/ν (in `z`), goal g; RKMK4 in q = Exp(φ) ⊗ q_n."""

    def __init__(self, spec: dict, forcing: dict):
        self.az, self.bz = spec["params"]["alpha_z"], spec["params"]["beta_z"]
        self.y0, self.g = quat(spec["start"]), quat(spec["goal"])
        self.f = Forcing(forcing)
        self.y, self.z = self.y0.copy(), np.zeros(3)

    def rhs(self, q, eta, fx):
        return self.az * (self.bz * rotvec_between(self.g, q) - eta) + fx

    def step(self, h, tau, nu, fx):
        ks, qn, eta = [], self.y, self.z
        for i, c in ((0, 0.0), (1, 0.5), (1, 0.5), (2, 1.0)):
            phi, e = (np.zeros(3), eta) if not ks else (c * h * ks[-1][0], eta + c * h * ks[-1][1])
            q = qmul(qexp(0.5 * phi), qn)
            ks.append((dexp_inv(phi, nu[i] * e / tau), nu[i] * self.rhs(q, e, fx[i]) / tau))
        phi = h / 6 * (ks[0][0] + 2 * ks[1][0] + 2 * ks[2][0] + ks[3][0])
        self.z = eta + h / 6 * (ks[0][1] + 2 * ks[1][1] + 2 * ks[2][1] + ks[3][1])
        q = qmul(qexp(0.5 * phi), qn)
        self.y = q / np.linalg.norm(q)


class Reversible:
    """A set of DMPs on one phase, forward and reversed (§D.1), stepped as §A.5."""

    def __init__(self, fwd: list, rev: list, alpha_x: float, T: float, h_max: float, nu0: float = 1.0):
        self.fwd, self.rev, self.ax, self.T, self.h_max = fwd, rev, alpha_x, T, h_max
        self.tau, self.x, self.reversed = T, 1.0, False
        self.nu_ext = nu0  # §D.1: the filter starts at the input at initialization

    def running(self) -> list:
        return self.rev if self.reversed else self.fwd

    def set_goal(self, i: int, g: np.ndarray) -> None:
        """§A.6 goal of part i; the reversed DMP's start follows (§D.1)."""
        self.fwd[i].g, self.rev[i].y0 = g.copy(), g.copy()

    def step(self, dt: float, u: float, t_c: float = 0.0) -> list:
        """One communication step with the held input u through §D.1's filter T ν̇_ext = u − ν_ext (T = t_c;
        0: ν = u held, ν̇ = 0), ν_ext(s) = u + (ν_ext(0) − u) e^(−s/T) exact; each internal step [s, s + h]
        holds the secant ν(s) + ν̇ s' with ν̇ = (ν_ext(s + h) − ν_ext(s))/h, the phase exact for that hold,
        x(s') = x exp(−α_x(ν s' + ½ν̇ s'²)/τ); the outputs at the end get the exact ν_ext and
        ν̇_ext = (u − ν_ext)/T (as speed_scaled.rs SpeedInput / step_input)."""

        def ext(s: float) -> float:
            return u if not t_c > 0 else u + (self.nu_ext - u) * math.exp(-s / t_c)

        n = max(1, math.ceil(dt / self.h_max - 1e-9))
        h = dt / n
        for i in range(n):
            nu = ext(i * h)
            nu_dot = (ext(i * h + h) - nu) / h
            if nu != 0 and (nu < 0) != self.reversed:
                self.x = min(math.exp(-self.ax) / self.x, 1.0)
                old, self.reversed = self.running(), not self.reversed
                for a, b in zip(old, self.running()):
                    b.y, b.z = a.y.copy(), -a.z
            sg = -1.0 if self.reversed else 1.0
            n0, nd = sg * nu, sg * nu_dot
            xs = [self.x * math.exp(-self.ax * (n0 * s + 0.5 * nd * s * s) / self.tau) for s in (0.0, h / 2, h)]
            nus = [n0, n0 + 0.5 * nd * h, n0 + nd * h]
            for d in self.running():
                d.step(h, self.tau, nus, [d.f(x) for x in xs])
            self.x = xs[2]
        self.nu_ext = ext(dt)
        nu_dot = (u - self.nu_ext) / t_c if t_c > 0 else 0.0
        sg = -1.0 if self.reversed else 1.0
        return [d.out(self.tau, sg * self.nu_ext, sg * nu_dot, d.f(self.x)) for d in self.running()]

    def phase(self) -> float:
        return min(math.exp(-self.ax) / self.x if self.reversed else self.x, 1.0)


def fmu_model(model: str) -> dict:
    with zipfile.ZipFile(paths.fmu_file(model)) as z:
        return json.loads(z.read("resources/model.json"))


def unit(q: np.ndarray) -> np.ndarray:
    return q / np.linalg.norm(q)


def cartesian(c: Case) -> dict[str, np.ndarray]:
    m = fmu_model("CartesianDmp")
    k_min = m["stiffness"]["encoding"]["k_min"]

    def parts(d, stiffness):
        return [
            Linear(d["position"]["spec"], d["position"]["forcing"]),
            Quaternion(d["orientation"]["spec"], d["orientation"]["forcing"]),
            Linear(stiffness["spec"], stiffness["forcing"]),
        ]

    params = m["params"]
    dmp = Reversible(
        parts(m, m["stiffness"]["dmp"]),
        parts(m["reverse"], m["reverse"]["stiffness"]),
        params["alpha_x"],
        params["tau"],
        float(c.value("dt_internal")),
    )
    if "start_override" in c.inp and c.inp["start_override"][0]:
        for i, start in enumerate((c.cols("start.p", 3)[0], unit(c.cols("start.quat", 4)[0]))):
            dmp.fwd[i].y0, dmp.fwd[i].y, dmp.rev[i].g = start.copy(), start.copy(), start.copy()
    rows = []
    for k, (dt, nu) in enumerate(zip(c.steps(), c.col("nu"))):
        if "goal_override" in c.inp and c.inp["goal_override"][k]:
            dmp.set_goal(0, c.cols("goal.p", 3)[k])
            dmp.set_goal(1, unit(c.cols("goal.quat", 4)[k]))
            dmp.set_goal(2, np.log(c.cols("goal.K", 6)[k] - k_min))
        dmp.tau = c.col("tau_scale")[k] * dmp.T
        (p, v, a), (q, w, wd), (y, _, _) = dmp.step(dt, nu)  # CartesianDmp holds its input (§D.1)
        done = not dmp.reversed and dmp.phase() <= 0.01 and max(np.linalg.norm(v), np.linalg.norm(w)) < 1e-3
        rows.append([p, v, a, q, w, wd, k_min + np.exp(np.minimum(y, 700.0)), [dmp.phase()], [done]])
    names = ["p", "v", "a", "quat", "omega", "omegadot", "K", "phase", "done"]
    return {name: np.array([r[i] for r in rows]) for i, name in enumerate(names)}


def bimanual(c: Case) -> dict[str, np.ndarray]:
    m = fmu_model("BimanualDmp")["model"]
    assert np.all(np.array(m["speed"]["v"]) == 1.0), "the reference covers the nominal speed profile ν(x) = 1 only"

    def parts(d):
        return [Linear(d["position"], d["position_forcing"]), Quaternion(d["orientation"], d["orientation_forcing"])]

    params = m["absolute"]["forward"]["position"]["params"]
    dmp = Reversible(
        parts(m["absolute"]["forward"]) + parts(m["relative"]["forward"]),
        parts(m["absolute"]["reverse"]) + parts(m["relative"]["reverse"]),
        params["alpha_x"],
        params["tau"],
        float(c.value("dt_internal")),
        float(c.col("nu")[0]),
    )
    offset = quat(m["offset"])
    nu_filter = c.col("nu_filter")  # §D.1's T (parameters.csv, else the modelDescription's start value)
    out: dict[str, list] = {}
    for k, (dt, nu) in enumerate(zip(c.steps(), c.col("nu"))):
        if "goal_override" in c.inp and c.inp["goal_override"][k]:
            goals = [
                c.cols("goal.abs.p", 3),
                c.cols("goal.abs.quat", 4),
                c.cols("goal.rel.p", 3),
                c.cols("goal.rel.quat", 4),
            ]
            for i, g in enumerate(goals):
                dmp.set_goal(i, unit(g[k]) if i % 2 else g[k])
        dmp.tau = c.col("tau_scale")[k] * dmp.T
        (pa, va, aa), (qa, wa, wda), (pr, vr, ar), (qr, wqr, wdqr) = dmp.step(dt, nu, float(nu_filter[k]))
        row = {"phase": [dmp.phase()], "abs.p": pa, "abs.v": va, "abs.a": aa, "abs.quat": qa, "abs.omega": wa}
        row |= {"abs.omegadot": wda, "rel.p": pr, "rel.v": vr, "rel.a": ar, "rel.quat": qr}
        row |= arms_and_relative_rates(pa, va, aa, qa, wa, wda, pr, vr, ar, qr, wqr, wdqr, offset)
        for key, v in row.items():
            out.setdefault(key, []).append(v)
    return {k: np.array(v) for k, v in out.items()}


def half_angle_log(q: np.ndarray) -> np.ndarray:
    """Conventions' log without the shortest-rotation flip (the §E.1 inverse does not canonicalise q_r)."""
    n = np.linalg.norm(q[1:])
    return np.zeros(3) if n == 0 else math.atan2(n, q[0]) * q[1:] / n


def arms_and_relative_rates(pa, va, aa, qa, wa, wda, pr, vr, ar, qr, wqr, wdqr, offset) -> dict:
    """§E.1 inverse (arm 2's orientation with the model's tool offset removed) and the §E.2 rate maps solved
    for the arms: Δω = ω₂ − ω₁ = R₁ω_qr, ½(ω₁ + ω₂) = ω_a + ½u×Δω, ḋ = R_a ṗ_r + ω_a×d and their derivatives."""
    Ra = geo.quat_to_mat(qa)
    q1 = geo.quat_mul(qa, geo.quat_conj(geo.quat_exp(0.5 * half_angle_log(qr))))
    q2 = geo.quat_mul(q1, qr)
    R1 = geo.quat_to_mat(q1)
    d, dw = Ra @ pr, R1 @ wqr
    phi = R1 @ (2 * half_angle_log(qr))  # θn̂ = 2 log(q₂ q̄₁), base frame
    u, _ = quarter_tangent(phi, np.zeros(3))
    w_mean = wa + 0.5 * np.cross(u, dw)
    w1, w2 = w_mean - 0.5 * dw, w_mean + 0.5 * dw
    dd = Ra @ vr + np.cross(wa, d)
    dwd = R1 @ wdqr + np.cross(w1, dw)
    _, u_d = quarter_tangent(phi, dexp_inv(phi, w2 - geo.quat_to_mat(geo.quat_mul(q2, geo.quat_conj(q1))) @ w1))
    wd_mean = wda + 0.5 * (np.cross(u_d, dw) + np.cross(u, dwd))
    ddd = Ra @ ar + np.cross(wda, d) + 2 * np.cross(wa, dd) - np.cross(wa, np.cross(wa, d))
    Rh = R1.T @ Ra
    return {
        "rel.omega": Rh.T @ wqr,
        "rel.omegadot": Ra.T @ (dwd - np.cross(wa, dw)),
        "arm1.p": pa - 0.5 * d,
        "arm2.p": pa + 0.5 * d,
        "arm1.quat": q1,
        "arm2.quat": geo.quat_mul(q2, geo.quat_conj(offset)),
        "arm1.v": va - 0.5 * dd,
        "arm2.v": va + 0.5 * dd,
        "arm1.omega": w1,
        "arm2.omega": w2,
        "arm1.a": aa - 0.5 * ddd,
        "arm2.a": aa + 0.5 * ddd,
        "arm1.omegadot": wd_mean - 0.5 * dwd,
        "arm2.omegadot": wd_mean + 0.5 * dwd,
    }


# per output kind (m, –, m/s, m/s², rad/s, rad/s², N/m), 100–1000x the worst measured value (at each test): the
# same formulas in another evaluation order; CartesianDmp K's e^y multiplies y's round-off by K − K_min ≈ 400
BOUNDS = {"p": 1e-13, "quat": 1e-13, "v": 1e-13, "a": 1e-12, "omega": 1e-12, "omegadot": 1e-11, "K": 1e-10}


def worst(exp: dict, ref: dict, names: list[str]) -> dict[str, float]:
    """The largest error per output kind (the part of the name after the prefix)."""
    out: dict[str, float] = {}
    for name in names:
        kind = name.rsplit(".", 1)[-1]
        err = float(np.abs(stack(exp, name, ref[name].shape[1]) - ref[name]).max())
        out[kind] = max(out.get(kind, 0.0), err)
    return out


@pytest.mark.parametrize("name", ["overrides", "speed_reversal"])
def test_cartesian_dmp_expectations_are_the_numpy_dmp(name):
    c = Case("CartesianDmp", name)
    ref = cartesian(c)
    errors = worst(c.exp, ref, ["p", "v", "a", "quat", "omega", "omegadot", "K"])
    print(name, {k: f"{v:.2g}" for k, v in errors.items()})
    # measured: overrides p 2.8e-17, v 8.3e-17, a 3.6e-15, quat 5.6e-16, omega 1.6e-15, omegadot 3.9e-14,
    # K 1.1e-13; speed_reversal p 6.9e-18, v 1.1e-16, a 6.9e-15, quat 2.2e-16, omega 6.7e-16,
    # omegadot 5.5e-14, K 5.7e-14
    assert all(errors[k] <= BOUNDS[k] for k in errors), errors
    assert np.array_equal(c.exp["phase"], ref["phase"][:, 0])  # measured 0.0: the same exponentials
    assert np.array_equal(c.exp["done"] == 1, ref["done"][:, 0])


@pytest.mark.parametrize("name", ["goal_override", "reversal"])
def test_bimanual_dmp_expectations_are_the_numpy_dmp(name):
    c = Case("BimanualDmp", name)
    ref = bimanual(c)
    names = [f"{s}.{k}" for s in ("abs", "rel", "arm1", "arm2") for k in ("p", "v", "a", "quat", "omega", "omegadot")]
    errors = worst(c.exp, ref, names)
    print(name, {k: f"{v:.2g}" for k, v in errors.items()})
    # measured: goal_override p 2.2e-16, v 2.9e-16, a 4.4e-15, quat 5.6e-16, omega 1.3e-15, omegadot 1.5e-14;
    # reversal (nu_filter 0.01 s, the default) p 1.1e-16, v 1.1e-16, a 7.3e-15, quat 2.2e-16, omega 2.2e-16,
    # omegadot 1.1e-14 (the same reference without the filter: p 3.1e-3, a 12)
    assert all(errors[k] <= BOUNDS[k] for k in errors), errors
    assert np.array_equal(c.exp["phase"], ref["phase"][:, 0])  # measured 0.0
    speed = np.max([np.linalg.norm(ref[k], axis=1) for k in ("abs.v", "abs.omega", "rel.v", "rel.omega")], axis=0)
    x_tau = math.exp(-fmu_model("BimanualDmp")["model"]["absolute"]["forward"]["position"]["params"]["alpha_x"])
    done = np.maximum.accumulate((ref["phase"][:, 0] <= x_tau) & (speed < 1e-3))
    assert np.array_equal(c.exp["done"] == 1, done)
