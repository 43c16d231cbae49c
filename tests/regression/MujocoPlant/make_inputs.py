"""Deterministic inputs of the MujocoPlant regression cases (the FMU's default scene, resources/scene.xml: the
WAM of `skillfmu robot mjcf --robot wam`; q0 = the modelDescription's start values). The torques are the
scene's gravity torques at q0 (MuJoCo's qfrc_bias there, so the arm stays near q0) plus smooth
sinusoids; pushes on the tool. Needs target/fmu/MujocoPlant.fmu (the scene) and the venv's mujoco.
Usage and recording: tests/regression/README.md.
"""

from __future__ import annotations

import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import case_inputs as ci  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[3]
N = 7


def gravity_torques(payload_mass: float = 0.0) -> np.ndarray:
    with zipfile.ZipFile(REPO / "target" / "fmu" / "MujocoPlant.fmu") as z:
        m = mujoco.MjModel.from_xml_string(z.read("resources/scene.xml").decode())
        md = ET.fromstring(z.read("modelDescription.xml"))
    start = {
        v.get("name"): float(v.find("Real").get("start"))
        for v in md.iter("ScalarVariable")
        if v.get("name", "").startswith("q0[")
    }
    if payload_mass:
        m.body_mass[m.body("payload").id] = payload_mass
        d = mujoco.MjData(m)
        mujoco.mj_setConst(m, d)
    d = mujoco.MjData(m)
    d.qpos[:N] = [start[f"q0[{i}]"] for i in range(1, N + 1)]  # the FMU's q0 start values
    mujoco.mj_forward(m, d)
    return d.qfrc_bias[:N].copy()


def torques(t: np.ndarray, g: np.ndarray, amplitude: float) -> np.ndarray:
    j = np.arange(1, N + 1)
    return g[None, :] + amplitude * np.sin(2 * np.pi * (0.5 + 0.3 * j[None, :]) * t[:, None] + j[None, :])


def torque_push():
    """0.5 s at 2 ms (2 physics sub-steps of 1 ms each): gravity torques + 2 N m sinusoids, a 15 N push
    along y with 0.5 N m about z on the tool (sin² 0.15-0.35 s)."""
    t = ci.grid(0.002, 250)
    c: dict = {}
    ci.vector(c, "tau", torques(t, gravity_torques(), 2.0))
    bump = ci.smooth_bump(t, 0.15, 0.35)
    ci.vector(c, "push.f", np.outer(bump, [0.0, 15.0, 0.0]))
    ci.vector(c, "push.m", np.outer(bump, [0.0, 0.0, 0.5]))
    return t, c, {}


def model_error_schedule():
    """The model-error study's plant: timestep 0.5 ms (4 sub-steps per 2 ms step), links +20 % (mass_scale
    1.2), a 1.5 kg payload 2 cm off the flange axis, the F/T filter at 10 ms, and the scheduled push
    (8 N along x from 0.1 s for 0.25 s, 50 ms ramps); 0.5 s at 2 ms. Torques: the nominal gravity torques
    with the payload + 1 N m sinusoids."""
    t = ci.grid(0.002, 250)
    c: dict = {}
    ci.vector(c, "tau", torques(t, gravity_torques(1.5), 1.0))
    params = {"timestep": 0.0005, "mass_scale": 1.2, "payload.mass": 1.5, "f_ext_filter": 0.01}
    params.update({"payload.com[1]": 0.02, "payload.com[2]": 0.0, "payload.com[3]": 0.03})
    params.update({f"payload.inertia[{i}]": 1.5e-3 for i in (1, 2, 3)})
    params.update({"push_schedule.t0": 0.1, "push_schedule.duration": 0.25, "push_schedule.ramp": 0.05})
    params.update({"push_schedule.f[1]": 8.0, "push_schedule.f[2]": 0.0, "push_schedule.f[3]": 0.0})
    return t, c, params


if __name__ == "__main__":
    ci.main({"torque_push": torque_push, "model_error_schedule": model_error_schedule})
