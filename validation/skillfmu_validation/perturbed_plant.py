"""A MuJoCo plant that differs from the controllers' nominal model (robots/*.json).

Perturbation (seed 002 §5.1, docs/methods.md §F.10 prototype):
  * every link mass and every link inertia tensor (about its COM) multiplied by `mass_scale` (1.2,
    i.e. +20 %); COM positions, kinematics, armature and torque limits unchanged;
  * an unknown payload of `payload_mass` (1.5 kg) rigidly attached at the flange: a body whose frame is
    the flange site frame, COM `payload_com` = the flange origin by default, inertia of a solid sphere of
    radius `payload_radius` (0.05 m) about its COM (I = 2/5 m r^2 = 1.5e-3 kg m^2 on each axis).
    With the COM 0.05 m further out along the flange z axis (payload_com = (0, 0, 0.05)) the WAM at the
    seed's gains leaves the funnel on joints 5 and 7 at t ~ 0.13 s (the law u = M0 v is scaled by the tiny
    nominal wrist inertia); experiments/admittance_ftc_circle.py reports that case separately.
The controllers (AdmittanceFtc, PdBaseline with robot = wam|lwr4) keep the nominal model packed in
their resources; nothing of this perturbation is passed to them.
"""

from __future__ import annotations

import dataclasses

import mujoco

from . import mjcf
from .robot import Robot

MASS_SCALE = 1.2
PAYLOAD_MASS = 1.5
PAYLOAD_COM = (0.0, 0.0, 0.0)
PAYLOAD_RADIUS = 0.05


def scaled_robot(rob: Robot, mass_scale: float = MASS_SCALE) -> Robot:
    joints = tuple(
        dataclasses.replace(
            j, link=dataclasses.replace(j.link, mass=j.link.mass * mass_scale, inertia=j.link.inertia * mass_scale)
        )
        for j in rob.joints
    )
    return dataclasses.replace(rob, joints=joints)


def generate(
    rob: Robot,
    mass_scale: float = MASS_SCALE,
    payload_mass: float = PAYLOAD_MASS,
    payload_com=PAYLOAD_COM,
    payload_radius: float = PAYLOAD_RADIUS,
    timestep: float = 0.001,
) -> str:
    xml = mjcf.generate(scaled_robot(rob, mass_scale), timestep=timestep)
    if payload_mass <= 0.0:
        return xml
    lines = xml.split("\n")
    k = next(i for i, ln in enumerate(lines) if '<site name="flange"' in ln)
    site = lines[k]
    indent = site[: len(site) - len(site.lstrip())]
    pos = site.split('pos="')[1].split('"')[0]
    quat = site.split('quat="')[1].split('"')[0]
    inertia = 0.4 * payload_mass * payload_radius**2
    payload = [
        f'{indent}<body name="payload" pos="{pos}" quat="{quat}">',
        f'{indent}  <inertial pos="{mjcf._f(payload_com)}" mass="{payload_mass!r}" '
        f'diaginertia="{mjcf._f([inertia] * 3)}"/>',
        f'{indent}  <geom type="sphere" pos="{mjcf._f(payload_com)}" size="{payload_radius!r}" rgba="0.8 0.3 0.2 1"/>',
        f"{indent}</body>",
    ]
    lines[k + 1 : k + 1] = payload
    return "\n".join(lines)


def load_model(rob: Robot, **kw) -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_string(generate(rob, **kw))


def description(mass_scale: float = MASS_SCALE, payload_mass: float = PAYLOAD_MASS, payload_com=PAYLOAD_COM) -> dict:
    return {
        "link_mass_scale": mass_scale,
        "link_inertia_scale": mass_scale,
        "payload_mass_kg": payload_mass,
        "payload_com_in_flange_frame_m": list(payload_com),
        "payload_inertia_kgm2": [0.4 * payload_mass * PAYLOAD_RADIUS**2] * 3,
        "note": "links: mass and inertia about the COM x1.2, COM positions unchanged; payload a rigid body "
        "at the flange site frame (solid sphere r = 0.05 m); controllers keep the nominal model",
    }
