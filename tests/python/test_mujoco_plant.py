"""The MujocoPlant FMU against MuJoCo's own Python bindings on the scene it ships (resources/scene.xml).

The reference is `mujoco.mj_step` (the pinned wheel, the same libmujoco the FMU carries) on the scene
compiled from the FMU's file: the plant must step exactly like it, take a communication step as
h / timestep sub-steps, restore its state bit-exactly, apply its parameters as the same edits of the
compiled model, measure the wrench on the tool, and refuse bad scenes and steps with MuJoCo's message.
"""

from __future__ import annotations

import subprocess
import zipfile
from pathlib import Path

import mujoco
import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from skillfmu_validation import perturbed_plant
from skillfmu_validation.fmu_io import OpenFmu, indexed

N = 7
Q0 = np.array([0.2, 0.6, -0.1, 1.6, -0.3, 0.6, 0.2])  # MujocoPlant.xml's q0 start values


@pytest.fixture(scope="module")
def plant_fmu(fmu_file) -> Path:
    return fmu_file("MujocoPlant")


def scene_text(fmu: Path) -> str:
    with zipfile.ZipFile(fmu) as z:
        return z.read("resources/scene.xml").decode()


def reference(fmu: Path) -> tuple[mujoco.MjModel, mujoco.MjData]:
    m = mujoco.MjModel.from_xml_string(scene_text(fmu))
    d = mujoco.MjData(m)
    d.qpos[:N] = Q0
    mujoco.mj_forward(m, d)
    return m, d


def with_scene(fmu: Path, text: str, out: Path) -> Path:
    """A copy of the FMU whose resources/scene.xml is `text`."""
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(out, "w") as dst:
        for item in src.infolist():
            data = text.encode() if item.filename == "resources/scene.xml" else src.read(item.filename)
            dst.writestr(item, data)
    return out


def torques(steps: int, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).normal(0.0, 5.0, (steps, N))


def lockstep(f, m, d, u, taus: list[str], outs: list[str], want) -> float:
    """Steps the open FMU `f` and MuJoCo's (m, d) side by side, 1 ms, torques u[k] on the first actuators;
    returns max |outs - want(d)| over the run."""
    tau, out = f.port(taus), f.port(outs)
    worst = 0.0
    for k in range(len(u)):
        tau.values[:] = u[k]
        tau.set(f.fmu)
        d.ctrl[: len(taus)] = u[k]
        f.fmu.doStep(k * 1e-3, 1e-3)
        mujoco.mj_step(m, d)
        worst = max(worst, np.max(np.abs(out.get(f.fmu) - want(d))))
    return worst


def test_steps_exactly_like_mj_step_for_ten_seconds(plant_fmu):
    m, d = reference(plant_fmu)
    with OpenFmu(plant_fmu, "exact") as f:
        f.initialize(0.0, None, {})
        assert np.array_equal(f.port(indexed("q", N)).get(f.fmu), Q0)
        outs = indexed("q", N) + indexed("qd", N)
        worst = lockstep(f, m, d, torques(10_000), indexed("tau", N), outs, lambda d: np.r_[d.qpos[:N], d.qvel[:N]])
    # Issue bound 1e-12 over 10 s; measured 0.0 (the same library, the same operations).
    assert worst <= 1e-12, worst


def test_the_six_joint_build_steps_its_ur5e_scene_like_mj_step(fmu_file):
    fmu = fmu_file("MujocoPlant6")
    q0 = np.array([0.0, -1.2, 1.5, -1.9, -1.57, 0.3])  # MujocoPlant6's q0 (a UR posture)
    m = mujoco.MjModel.from_xml_string(scene_text(fmu))
    d = mujoco.MjData(m)
    d.qpos[:6] = q0
    with OpenFmu(fmu, "six") as f:
        f.initialize(0.0, None, {})
        u = torques(2000, seed=5)[:, :6]
        worst = lockstep(f, m, d, u, indexed("tau", 6), indexed("q", 6), lambda d: d.qpos[:6])
    assert m.nu == 6 and worst <= 1e-12, worst  # measured 0.0


def test_a_communication_step_is_whole_physics_sub_steps_and_the_outputs_are_the_state_at_its_end(plant_fmu):
    m, d = reference(plant_fmu)
    u = torques(40, seed=1)
    names = indexed("q", N) + indexed("qd", N) + indexed("p", 3) + indexed("quat", 4)
    names += indexed("v", 3) + indexed("omega", 3)
    flange = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "flange")
    with OpenFmu(plant_fmu, "substeps") as f:
        f.initialize(0.0, None, {})
        tau, out = f.port(indexed("tau", N)), f.port(names)
        for k in range(len(u)):
            tau.values[:] = u[k]
            tau.set(f.fmu)
            d.ctrl[:N] = u[k]
            f.fmu.doStep(k * 5e-3, 5e-3)  # 5 sub-steps of the default 1 ms
            for _ in range(5):
                mujoco.mj_step(m, d)
        mujoco.mj_forward(m, d)
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, d.site_xmat[flange])
        vel = np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, flange, vel, 0)
        want = np.concatenate([d.qpos[:N], d.qvel[:N], d.site_xpos[flange], quat, vel[3:], vel[:3]])
        got = out.get(f.fmu).copy()
        assert np.max(np.abs(got - want)) == 0.0, got - want  # measured: 0.0
        with pytest.raises(FMICallException):
            f.fmu.doStep(0.2, 1.5e-3)  # not a whole multiple of 1 ms
        f.abort()  # the instance is in its Error state


def test_mass_scale_and_payload_are_the_perturbed_plant_of_the_model_error_studies(plant_fmu, wam):
    """The FMU's parameters edit the compiled model (link masses and inertias x mass_scale, the payload
    body's mass, COM, inertia); the reference is the perturbed MJCF text of validation's perturbed_plant.py,
    an independent construction of the same plant (the +20 % / 1.5 kg study of §F.10)."""
    # mass_scale 1.2, payload 1.5 kg 5 cm out along the flange z axis (a COM offset: mj_setConst must see it)
    ref = perturbed_plant.load_model(wam, payload_com=(0.0, 0.0, 0.05))
    d = mujoco.MjData(ref)
    d.qpos[:N] = Q0
    i = 0.4 * perturbed_plant.PAYLOAD_MASS * perturbed_plant.PAYLOAD_RADIUS**2
    params = {"mass_scale": 1.2, "payload.mass": perturbed_plant.PAYLOAD_MASS, "payload.com[3]": 0.05}
    params |= {f"payload.inertia[{k}]": i for k in (1, 2, 3)}
    with OpenFmu(plant_fmu, "perturbed") as f:
        f.initialize(0.0, None, params)
        worst = lockstep(f, ref, d, torques(2000, seed=2), indexed("tau", N), indexed("q", N), lambda d: d.qpos[:N])
    # The text route diagonalises 1.2 x fullinertia, the FMU scales the compiled principal moments:
    # round-off apart, grown by 2 s of random torques. Measured 9.7e-12 rad (8.1e-11 with the COM at the
    # flange); bound 1e-9.
    assert worst < 1e-9, worst


def test_state_get_set_and_serialization_continue_bit_exactly(plant_fmu):
    u = torques(300, seed=3)
    with OpenFmu(plant_fmu, "a") as a, OpenFmu(plant_fmu, "b") as b:
        a.initialize(0.0, None, {"mass_scale": 1.1})
        b.initialize(0.0, None, {"mass_scale": 1.1})
        ta, qa = a.port(indexed("tau", N)), a.port(indexed("q", N) + indexed("f_ext", 3))
        tb, qb = b.port(indexed("tau", N)), b.port(indexed("q", N) + indexed("f_ext", 3))

        def run(f, tau, q, k0):
            out = []
            for k in range(k0, k0 + 100):
                tau.values[:] = u[k]
                tau.set(f.fmu)
                f.fmu.doStep(k * 1e-3, 1e-3)
                out.append(q.get(f.fmu).copy())
            return np.array(out)

        run(a, ta, qa, 0)
        state = a.fmu.getFMUstate()
        blob = a.fmu.serializeFMUstate(state)
        first = run(a, ta, qa, 100)
        a.fmu.setFMUstate(state)
        again = run(a, ta, qa, 100)
        assert np.array_equal(first, again)
        b.fmu.setFMUstate(b.fmu.deSerializeFMUstate(blob))  # another instance
        assert np.array_equal(first, run(b, tb, qb, 100))
        a.fmu.freeFMUstate(state)


def test_the_push_on_the_tool_is_measured_as_the_wrench_on_the_robot(plant_fmu):
    """f_ext / m_ext are the wrench the environment applies to the tool (the AdmittanceFtc input convention):
    a push through push.f / push.m on body 'tool' reads back as itself, raw and through the filter (which
    starts at the reading of the initial state: here zero, the tool is massless)."""
    push = np.array([3.0, -2.0, 5.0, 0.1, 0.2, -0.3])
    for filt in (0.0, 0.01):
        with OpenFmu(plant_fmu, "push") as f:
            f.initialize(0.0, None, {"f_ext_filter": filt})
            w = f.port(indexed("f_ext", 3) + indexed("m_ext", 3))
            assert np.max(np.abs(w.get(f.fmu))) < 1e-12  # measured 0.0 at rest, gravity on
            u = f.port(indexed("push.f", 3) + indexed("push.m", 3))
            u.values[:] = push
            u.set(f.fmu)
            got = []
            for k in range(20):
                f.fmu.doStep(k * 1e-3, 1e-3)
                got.append(w.get(f.fmu).copy())
        got = np.array(got)
        if filt == 0.0:
            # measured 1.1e-14 (the arm falls under gravity; the massless tool transmits the push)
            assert np.max(np.abs(got - push)) < 1e-12, got[-1] - push
        else:
            # first-order step response sampled at 1 ms: y_k = push (1 - (1 - a)^(k+1)), a = 1 - exp(-0.1)
            a = 1.0 - np.exp(-1e-3 / filt)
            want = push * (1.0 - (1.0 - a) ** (np.arange(20)[:, None] + 1))
            assert np.max(np.abs(got - want)) < 1e-12, got[:3] - want[:3]  # measured 1.8e-15


def broken(plant_fmu, tmp_path, old: str, new: str) -> Path:
    text = scene_text(plant_fmu)
    assert old in text
    return with_scene(plant_fmu, text.replace(old, new), tmp_path / "broken.fmu")


@pytest.mark.parametrize(
    "old, new, message",
    [
        ('<force name="flange_force"', '<force name="other"', "no sensor 'flange_force'"),
        ('name="flange"', 'name="wrist"', "no site 'flange'"),
        ("<actuator>", "<actuator><motor name='extra' joint='nowhere'/>", "nowhere"),
        ('<motor name="m_j1" joint="j1" gear="1"', '<motor name="m_j1" joint="j1" gear="2"', "gear 1"),
        ('<motor name="m_j2" joint="j2"', '<position name="m_j2" joint="j2" kp="100"', "must be a <motor>"),
        ('integrator="implicitfast"', 'integrator="RK4"', "RK4"),
    ],
)
def test_a_scene_that_breaks_the_conventions_or_does_not_compile_is_refused_by_name(
    plant_fmu, tmp_path, capfd, old, new, message
):
    fmu = broken(plant_fmu, tmp_path, old, new)
    with OpenFmu(fmu, "broken", logging=True) as f, pytest.raises(FMICallException):
        f.initialize(0.0, None, {})
    assert message in capfd.readouterr().out


def test_a_payload_without_a_payload_body_and_a_missing_push_body_are_refused(plant_fmu, tmp_path, capfd):
    import re

    no_payload = re.sub(r'<body name="payload".*?</body>', "", scene_text(plant_fmu), flags=re.S)
    cases = [
        (plant_fmu, {"push_body": "nowhere"}, 'push_body = "nowhere"'),
        (plant_fmu, {"payload.inertia[1]": 1.0}, "triangle inequality"),
        (with_scene(plant_fmu, no_payload, tmp_path / "np.fmu"), {"payload.mass": 1.0}, "no body 'payload'"),
    ]
    for fmu, params, message in cases:
        with OpenFmu(fmu, "bad", logging=True) as f, pytest.raises(FMICallException):
            f.initialize(0.0, None, params)
        assert message in capfd.readouterr().out


def test_a_diverging_simulation_is_an_error_with_mujocos_message_every_time(plant_fmu, capfd):
    """A 1e5 N push on the wrist with a 20 ms physics step: the velocities explode. MuJoCo's warning text
    reaches the error message; after restoring the state from before, the same divergence is refused again
    (MuJoCo leaves its warning counter at 1 after its reset: the plant clears it before each step)."""
    with OpenFmu(plant_fmu, "diverge", logging=True) as f:
        f.initialize(0.0, None, {"timestep": 0.02, "push.f[3]": 1e5, "push.m[1]": 1e5})
        state = f.fmu.getFMUstate()
        for attempt in range(2):
            with pytest.raises(FMICallException):
                for k in range(2000):
                    f.fmu.doStep(k * 0.02, 0.02)
            out = capfd.readouterr().out
            assert "diverged" in out and "huge value" in out, (attempt, out[-800:])
            assert k < 1999, "never diverged"
            f.fmu.setFMUstate(state)
        q = f.port(indexed("q", N)).get(f.fmu)
        assert np.array_equal(q, Q0)  # the restored start state, not MuJoCo's reset posture
        f.abort()


def test_no_other_fmu_depends_on_mujoco(fmu_file):
    """Only MujocoPlant* carry libmujoco; the shared library itself links no MuJoCo (it opens it)."""
    for fmu in sorted(fmu_file("PdBaseline").parent.glob("*.fmu")):
        with zipfile.ZipFile(fmu) as z:
            has = any("libmujoco" in n for n in z.namelist())
        assert has == fmu.stem.startswith("MujocoPlant"), fmu.name
    with zipfile.ZipFile(fmu_file("PdBaseline")) as z, open("/tmp/skillfmu-pd.so", "wb") as out:
        out.write(z.read("binaries/linux64/PdBaseline.so"))
    needed = subprocess.run(["readelf", "-d", "/tmp/skillfmu-pd.so"], capture_output=True, text=True, check=True)
    assert "libmujoco" not in needed.stdout


def test_the_bimanual_build_steps_its_rig_scene_like_mj_step_arm_by_arm(fmu_file):
    """MujocoPlantBimanual on rig_lwr2's scene: arm1.* are actuators 1..7, arm2.* 8..14 (prefixed names),
    each arm's flange pose is its own site's, and a push on arm2's tool is measured by arm2's sensor only."""
    fmu = fmu_file("MujocoPlantBimanual")
    m = mujoco.MjModel.from_xml_string(scene_text(fmu))
    d = mujoco.MjData(m)
    q1 = [-1.627912, 1.579557, 0.087555, -1.169725, -0.225691, 0.401433, -1.03702]  # the XML's q0 starts
    q2 = [-1.382684, 1.604651, -0.290527, -1.169725, 0.696005, 0.462878, 0.743711]
    adr = [m.jnt_qposadr[m.actuator_trnid[a, 0]] for a in range(14)]
    d.qpos[adr] = q1 + q2
    push = np.array([1.0, -2.0, 3.0])
    d.xfrc_applied[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "arm2.tool"), :3] = push
    u = torques(1000, seed=6)
    u = np.hstack([u, u[::-1]])
    with OpenFmu(fmu, "rig") as f:
        f.initialize(0.0, None, {"push_body": "arm2.tool"} | {f"push.f[{k}]": push[k - 1] for k in (1, 2, 3)})
        taus = indexed("arm1.tau", 7) + indexed("arm2.tau", 7)
        worst = lockstep(f, m, d, u, taus, indexed("arm1.q", 7) + indexed("arm2.q", 7), lambda d: d.qpos[adr])
        mujoco.mj_forward(m, d)
        p = f.port(indexed("arm1.p", 3) + indexed("arm2.p", 3)).get(f.fmu)
        sites = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"arm{a}.flange") for a in (1, 2)]
        assert np.array_equal(p, np.concatenate([d.site_xpos[s] for s in sites]))
        w = f.port(indexed("arm1.f_ext", 3) + indexed("arm2.f_ext", 3)).get(f.fmu)
        assert np.max(np.abs(w[:3])) < 1e-12 and np.max(np.abs(w[3:] - push)) < 1e-12, w  # measured 0.0 / 8.9e-16
    assert worst <= 1e-12, worst  # measured 0.0


@pytest.mark.parametrize("t_start", [0.0, 1.0])
def test_the_scheduled_push_is_a_raised_cosine_in_time(plant_fmu, t_start):
    """push_schedule.*: the wrench weight at each physics step's start time (FMU time: the experiment's
    start time counts), read back through f_ext."""
    params = {"push_schedule.t0": t_start + 0.01, "push_schedule.duration": 0.05, "push_schedule.ramp": 0.02}
    params |= {"push_schedule.f[1]": 10.0}
    with OpenFmu(plant_fmu, "schedule") as f:
        f.initialize(t_start, None, params)
        fx = f.port(["f_ext[1]"])
        got = []
        for k in range(80):
            f.fmu.doStep(t_start + k * 1e-3, 1e-3)
            got.append(fx.get(f.fmu)[0])
    t = np.arange(80) * 1e-3  # f_ext after step k = the push during step k (its start time t_k)
    x = np.clip(np.minimum((t - 0.01) / 0.02, (0.06 - t) / 0.02), 0.0, 1.0)
    want = 10.0 * 0.5 * (1.0 - np.cos(np.pi * x))
    assert np.max(np.abs(np.array(got) - want)) < 1e-9, np.array(got)[:30] - want[:30]


def test_the_outputs_in_initialization_mode_are_the_start_state(plant_fmu):
    """An importer's initial exchange (libcosim) reads the plant before exitInitializationMode, also after
    setting q0 there."""
    with OpenFmu(plant_fmu, "init") as f:
        by_name = {v.name: v.valueReference for v in f.md.modelVariables}
        q0, qs = [by_name[f"q0[{i}]"] for i in range(1, N + 1)], [by_name[f"q[{i}]"] for i in range(1, N + 1)]
        f.fmu.setReal(q0, list(Q0 + 0.1))
        f.fmu.setupExperiment(startTime=0.0)
        f.fmu.enterInitializationMode()
        assert np.array_equal(f.fmu.getReal(qs), Q0 + 0.1)
        f.fmu.setReal(q0, list(Q0 - 0.1))
        assert np.array_equal(f.fmu.getReal(qs), Q0 - 0.1)
        f.fmu.exitInitializationMode()
        f.initialized = True
        assert np.array_equal(f.fmu.getReal(qs), Q0 - 0.1)


def test_a_state_restores_into_an_instance_only_instantiated_with_other_parameters(plant_fmu):
    """The state carries the parameters it was taken with (the engine restores the values first): the
    receiving instance rebuilds its scene for them (here mass_scale and payload.com differ)."""
    params = {"mass_scale": 1.3, "payload.mass": 2.0, "payload.com[3]": 0.05}
    params |= {f"payload.inertia[{k}]": 0.002 for k in (1, 2, 3)}
    with OpenFmu(plant_fmu, "src") as a, OpenFmu(plant_fmu, "dst") as b:
        a.initialize(0.0, None, params)
        for k in range(50):
            a.fmu.doStep(k * 1e-3, 1e-3)
        blob = a.fmu.serializeFMUstate(a.fmu.getFMUstate())
        q = a.port(indexed("q", N))
        first = []
        for k in range(50, 150):
            a.fmu.doStep(k * 1e-3, 1e-3)
            first.append(q.get(a.fmu).copy())
        b.fmu.setFMUstate(b.fmu.deSerializeFMUstate(blob))  # b: instantiated, default parameters
        qb = b.port(indexed("q", N))
        again = []
        for k in range(50, 150):
            b.fmu.doStep(k * 1e-3, 1e-3)
            again.append(qb.get(b.fmu).copy())
        b.initialized = True
        assert np.array_equal(np.array(first), np.array(again))


def test_a_rig_scene_whose_motors_are_not_arm_by_arm_is_refused(fmu_file, tmp_path, capfd):
    fmu = fmu_file("MujocoPlantBimanual")
    text = scene_text(fmu)
    lines = text.split("\n")
    motors = [i for i, ln in enumerate(lines) if "<motor " in ln]
    assert len(motors) == 14
    order = motors[7:] + motors[:7]  # arm 2's motors first
    swapped = list(lines)
    for dst, src in zip(motors, order):
        swapped[dst] = lines[src]
    broken_fmu = with_scene(fmu, "\n".join(swapped), tmp_path / "swapped.fmu")
    with OpenFmu(broken_fmu, "swapped", logging=True) as f, pytest.raises(FMICallException):
        f.initialize(0.0, None, {})
    assert "chain that carries site 'arm1.flange'" in capfd.readouterr().out
