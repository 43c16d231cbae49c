"""`skillfmu robot mjcf` (cli/src/mjcf/, docs/methods.md §I.6): the Rust scene generator reproduces the
plants the experiments use, and its flange sensors read the wrench the environment applies to body `tool`.

* DH arms (wam, lwr4) against validation/skillfmu_validation/mjcf.py, the rig rig_lwr2 against rig.py:
  mass matrix (mj_fullM), bias forces (qfrc_bias), flange site pose at random states, and qpos after
  1000 mj_step with the same ctrl.
* The URDF-form panda.json against MuJoCo's own import of the original URDF (urdf_plant.py).
* The payload and mass_scale of the plant FMU set at run time in the model equal perturbed_plant.py's
  compiled-in ones.
* flange_force / flange_torque (rotated to world by the ft site's xmat) = −(push on `tool`) with the arm
  held (qacc = 0) or moving, with and without gravity, with and without a 1.5 kg payload.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import mujoco
import numpy as np
import pytest
from skillfmu_validation import example_robots, mjcf, paths, perturbed_plant, robot, rust_model, urdf_plant
from skillfmu_validation import rig as rig_mod

STATES = 50
STEPS = 1000


def scene_text(tmp_path: Path, *args: str, cwd: Path | None = None) -> str:
    out = tmp_path / "scene.xml"
    proc = subprocess.run(
        [str(rust_model.cli_path()), "robot", "mjcf", *args, "--out", str(out)],
        capture_output=True,
        text=True,
        check=False,
        cwd=cwd,
    )
    assert proc.returncode == 0, proc.stderr
    return out.read_text()


def scene(tmp_path: Path, *args: str) -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_string(scene_text(tmp_path, *args))


def flange_sites(m: mujoco.MjModel) -> list[int]:
    found = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, n) for n in ("flange", "arm1.flange", "arm2.flange")]
    return [s for s in found if s >= 0]


def dynamics(m: mujoco.MjModel, q, qd) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    d = mujoco.MjData(m)
    d.qpos[:], d.qvel[:] = q, qd
    mujoco.mj_forward(m, d)
    mass = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, mass)
    pose = np.concatenate([np.r_[d.site_xpos[s], d.site_xmat[s]] for s in flange_sites(m)])
    return mass, d.qfrc_bias.copy(), pose


def rollout(m: mujoco.MjModel, q, ctrl) -> np.ndarray:
    d = mujoco.MjData(m)
    d.qpos[:] = q
    for _ in range(STEPS):
        d.ctrl[:] = ctrl
        mujoco.mj_step(m, d)
    return d.qpos.copy()


def inside_limits(m: mujoco.MjModel, rng, lo=0.2, hi=0.8) -> np.ndarray:
    """A posture strictly inside every joint's range (no limit constraint active)."""
    a, b = m.jnt_range[: m.nq].T
    return a + (b - a) * rng.uniform(lo, hi, m.nq)


def differences(a: mujoco.MjModel, b: mujoco.MjModel, seed: int, ctrl_scale: float) -> dict[str, float]:
    """Largest absolute differences of M, qfrc_bias, flange pose (xpos, xmat) and qpos after STEPS steps."""
    assert (a.nq, a.nv, a.nu) == (b.nq, b.nv, b.nu)
    rng = np.random.default_rng(seed)
    out = dict.fromkeys(("mass", "bias", "pose", "qpos"), 0.0)
    for _ in range(STATES):
        q, qd = inside_limits(a, rng, 0.0, 1.0), rng.uniform(-2.0, 2.0, a.nv)
        for key, x, y in zip(("mass", "bias", "pose"), dynamics(a, q, qd), dynamics(b, q, qd), strict=True):
            out[key] = max(out[key], float(np.abs(x - y).max()))
    for _ in range(3):
        q, ctrl = inside_limits(a, rng), rng.uniform(-ctrl_scale, ctrl_scale, a.nu)
        out["qpos"] = max(out["qpos"], float(np.abs(rollout(a, q, ctrl) - rollout(b, q, ctrl)).max()))
    print(out)
    return out


@pytest.mark.parametrize("name", ["wam", "lwr4"])
def test_a_dh_arm_equals_the_python_generators(tmp_path, name):
    a = scene(tmp_path, "--robot", str(paths.robot_file(name)))
    b = mjcf.load_model(robot.load(paths.robot_file(name)))
    diff = differences(a, b, seed=1, ctrl_scale=5.0)
    # measured: M, qfrc_bias and qpos after 1000 steps bit-equal (0.0) for both arms; the flange pose
    # 6.7e-16 (wam: its site quaternion is converted from the matrix by another routine), 0.0 (lwr4)
    assert diff["mass"] == 0.0 and diff["bias"] == 0.0 and diff["qpos"] == 0.0
    assert diff["pose"] <= 1e-15


def test_a_rig_equals_rig_py(tmp_path):
    a = scene(tmp_path, "--rig", str(paths.robot_file("rig_lwr2")))
    py = rig_mod.load("rig_lwr2")
    b = rig_mod.load_model(py)
    for arm in py.arms:
        assert np.array_equal(rig_mod.dof_index(a, arm), rig_mod.dof_index(b, arm))
        assert np.array_equal(rig_mod.actuator_index(a, arm), rig_mod.actuator_index(b, arm))
    diff = differences(a, b, seed=2, ctrl_scale=5.0)
    # measured: M 4.9e-15, qfrc_bias 3.9e-14, pose 1.1e-15, qpos 1.9e-12 (the mounts' quaternions come
    # from the rpy matrices through different routines: one rounding, grown over 1000 steps)
    assert diff["mass"] <= 1e-14 and diff["bias"] <= 1e-13 and diff["pose"] <= 3e-15 and diff["qpos"] <= 5e-12


def test_the_urdf_form_panda_equals_mujocos_import_of_its_urdf(tmp_path):
    """robots/panda.json (imported, fixed links merged) against the original URDF read by MuJoCo itself
    (every link a body, fingers welded): the same arm to round-off. With the description's joint
    dynamics (damping 0.003 as the URDF's <dynamics>) the motion agrees too; ctrl within the torque limits
    (urdf_plant's motors are unlimited)."""
    desc = paths.robot_file("panda")
    chain = [j["name"] for j in json.loads(desc.read_text())["joints"]]
    urdf = example_robots.urdf_file(example_robots.SOURCES["panda"].urdf)
    b = urdf_plant.load(urdf, chain, [example_robots.SOURCES["panda"].chains[0][1]])
    assert list(urdf_plant.dof_of(b, chain)) == list(range(7))
    a = scene(tmp_path, "--robot", str(desc), "--description-dynamics")
    assert np.array_equal(a.dof_damping, b.dof_damping)
    diff = differences(a, b, seed=3, ctrl_scale=2.0)
    # measured: M 1.3e-15, qfrc_bias 2.1e-14, pose 2.2e-16, qpos after 1000 steps 1.1e-12
    assert diff["mass"] <= 5e-15 and diff["bias"] <= 5e-14 and diff["pose"] <= 1e-15 and diff["qpos"] <= 5e-12


def set_payload(m: mujoco.MjModel, prefix: str, mass: float, com, inertia) -> None:
    b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, prefix + "payload")
    m.body_mass[b], m.body_ipos[b], m.body_inertia[b] = mass, com, inertia


def test_a_payload_com_set_at_run_time_needs_mj_setconst(tmp_path):
    """The compiler marks `payload` (inertial at its origin) body_sameframe, and mj_kinematics then puts
    its COM at the body origin whatever body_ipos says; mj_setConst recomputes the flag. So the plant
    must call mj_setConst after setting the payload (and mass_scale, see below)."""
    m = scene(tmp_path, "--robot", str(paths.robot_file("wam")))
    b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "payload")
    set_payload(m, "", 1.5, [0.0, 0.0, 0.05], [1.5e-3] * 3)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    assert np.array_equal(d.xipos[b], d.xpos[b]), "the COM offset is ignored before mj_setConst"
    mujoco.mj_setConst(m, d)
    mujoco.mj_forward(m, d)
    # measured 1.1e-17 m (rounding of xpos + R com)
    assert np.abs(d.xipos[b] - d.xpos[b] - d.xmat[b].reshape(3, 3) @ [0.0, 0.0, 0.05]).max() <= 1e-16


def test_payload_and_mass_scale_set_at_run_time_equal_the_perturbed_plant(tmp_path):
    """What the plant FMU does with its parameters: body `payload` given mass, COM and inertia, and the
    links' mass and inertia ×mass_scale, in the compiled model (then mj_setConst), versus
    perturbed_plant.py, which writes both into the MJCF."""
    wam = robot.load(paths.robot_file("wam"))
    com, r, scale, mass = (0.0, 0.0, 0.05), perturbed_plant.PAYLOAD_RADIUS, 1.2, perturbed_plant.PAYLOAD_MASS
    a = scene(tmp_path, "--robot", str(paths.robot_file("wam")))
    set_payload(a, "", mass, com, [0.4 * mass * r**2] * 3)
    links = [mujoco.mj_name2id(a, mujoco.mjtObj.mjOBJ_BODY, f"link{i + 1}") for i in range(7)]
    a.body_mass[links] *= scale
    a.body_inertia[links] *= scale
    d = mujoco.MjData(a)
    mujoco.mj_setConst(a, d)
    b = perturbed_plant.load_model(wam, mass_scale=scale, payload_mass=mass, payload_com=com)
    diff = differences(a, b, seed=4, ctrl_scale=5.0)
    # measured: M 8.9e-16, qfrc_bias 3.6e-15, pose 5.0e-16 (mass times 1.2 after or before the compiler's
    # inertia diagonalisation: one rounding); qpos 5.2e-11: the arm falls onto its joint limits, whose
    # constraint solve grows the rounding. Without mj_setConst (stale dof_invweight0, which sets the limits'
    # softness) the same runs differ by 0.26-2.2 rad.
    assert diff["mass"] <= 2e-15 and diff["bias"] <= 1e-14 and diff["pose"] <= 1e-15 and diff["qpos"] <= 2e-10


def read_ft(m: mujoco.MjModel, d: mujoco.MjData, prefix: str) -> tuple[np.ndarray, np.ndarray]:
    site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, prefix + "ft")
    R = d.site_xmat[site].reshape(3, 3)
    adr = [
        m.sensor_adr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, prefix + s)]
        for s in ("flange_force", "flange_torque")
    ]
    return R @ d.sensordata[adr[0] : adr[0] + 3], R @ d.sensordata[adr[1] : adr[1] + 3]


@pytest.mark.parametrize("gravity", [True, False])
@pytest.mark.parametrize("payload", [0.0, 1.5])
@pytest.mark.parametrize("moving", [False, True])
@pytest.mark.parametrize("args", [("--robot", "wam"), ("--robot", "panda"), ("--rig", "rig_lwr2")])
def test_the_flange_sensors_read_the_push_on_the_tool(tmp_path, args, gravity, payload, moving):
    """A wrench W (world axes) on body `tool` (MuJoCo applies xfrc_applied at the body's COM, which the
    generated tool puts at its origin = site ft): the sensors read −W, force and torque about ft. Held:
    qfrc_applied cancels the bias and the push (qacc = 0); moving: qvel random, no hold. The payload is a
    sibling of the tool, so its weight does not enter the reading."""
    m = scene(tmp_path, args[0], str(paths.robot_file(args[1])))
    prefixes = ["arm1.", "arm2."] if args[0] == "--rig" else [""]
    if not gravity:
        m.opt.gravity[:] = 0.0
    rng = np.random.default_rng(5)
    for p in prefixes:
        if payload:
            set_payload(m, p, payload, [0.01, -0.02, 0.05], [1.5e-3] * 3)
    d = mujoco.MjData(m)
    mujoco.mj_setConst(m, d)
    d.qpos[:] = inside_limits(m, rng)
    if moving:
        d.qvel[:] = rng.uniform(-1.0, 1.0, m.nv)
    pushes = {}
    for p in prefixes:
        tool = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, p + "tool")
        pushes[p] = (tool, rng.uniform(-10.0, 10.0, 6))
        d.xfrc_applied[tool] = pushes[p][1]
    mujoco.mj_forward(m, d)
    if not moving:
        push = np.zeros(m.nv)
        for tool, w in pushes.values():
            mujoco.mj_applyFT(m, d, w[:3], w[3:], d.xipos[tool], tool, push)
        d.qfrc_applied[:] = d.qfrc_bias - push
        mujoco.mj_forward(m, d)
        assert np.abs(d.qacc).max() <= 1e-12  # measured 2.2e-13 (rig_lwr2)
    for p, (tool, w) in pushes.items():
        ft = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, p + "ft")
        assert np.array_equal(d.xipos[tool], d.site_xpos[ft])  # the push acts at ft
        f, t = read_ft(m, d, p)
        # measured over all cases: force 1.4e-14, torque 1.8e-14 N (m) for |W| <= 10
        assert np.abs(f + w[:3]).max() <= 5e-14
        assert np.abs(t + w[3:]).max() <= 5e-14


def test_scene_conventions(tmp_path):
    """Names, tree and options of the plant FMU's scene convention (README.md, MujocoPlant)."""
    wam = json.loads(paths.robot_file("wam").read_text())
    m = scene(tmp_path, "--robot", str(paths.robot_file("wam")), "--timestep", "0.0005", "--frictionloss", "0.5")
    body = {n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, n) for n in ("link7", "payload", "tool")}
    assert m.body_parentid[body["payload"]] == body["link7"] == m.body_parentid[body["tool"]]
    assert m.body_mass[body["payload"]] == 0.0 and m.body_mass[body["tool"]] == 0.0
    assert m.opt.timestep == 0.0005 and m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert list(m.dof_frictionloss) == [0.5] * 7
    for i, j in enumerate(wam["joints"]):
        assert m.actuator(i).name == f"m_{j['name']}" and m.actuator_trnid[i, 0] == m.joint(j["name"]).id
        lim = j["torque_limit"]
        assert list(m.actuator_ctrlrange[i]) == [-lim, lim] == list(m.actuator_forcerange[i])
    assert [m.sensor(i).name for i in range(m.nsensor)] == ["flange_force", "flange_torque"]
    contact = scene(tmp_path, "--robot", str(paths.robot_file("wam")), "--contact")
    assert not contact.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    rig = scene(tmp_path, "--rig", str(paths.robot_file("rig_lwr2")))
    for p in ("arm1.", "arm2."):
        for kind, name in [
            (mujoco.mjtObj.mjOBJ_BODY, "tool"),
            (mujoco.mjtObj.mjOBJ_SITE, "ft"),
            (mujoco.mjtObj.mjOBJ_SENSOR, "flange_torque"),
        ]:
            assert mujoco.mj_name2id(rig, kind, p + name) >= 0, p + name
    assert [rig.actuator(i).name[:5] for i in range(14)] == ["arm1."] * 7 + ["arm2."] * 7


def test_names_resolve_beside_the_working_directory(tmp_path):
    """`--robot NAME` / `--rig NAME` read NAME.json from the working directory (else the packaged
    PdBaseline.fmu's resources/robots/), and a rig's arms from beside the rig, as `skillfmu pack --rig`."""
    for f in ("wam", "lwr4", "rig_lwr2"):
        (tmp_path / f"{f}.json").write_bytes(paths.robot_file(f).read_bytes())
    by_file = scene_text(tmp_path, "--rig", str(paths.robot_file("rig_lwr2")))
    assert scene_text(tmp_path, "--rig", "rig_lwr2", cwd=tmp_path) == by_file
    assert scene_text(tmp_path, "--robot", "wam", cwd=tmp_path) == scene_text(
        tmp_path, "--robot", str(paths.robot_file("wam"))
    )
