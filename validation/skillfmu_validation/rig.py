"""Two-arm rigs (`skillfmu-rig/1`, robots/rig_*.json): one MJCF plant holding every arm of the rig.

Each arm keeps its own description; the rig only replaces the description's `base` with the arm's
mount (robots/README.md). Bodies, joints, actuators and the flange site carry the arm's prefix
(`arm1.link1`, `arm1.j1`, `arm1.m_j1`, `arm1.flange`). The arms are separate chains under the world
body, so MuJoCo's mass matrix is block-diagonal by construction; the cross-check test verifies the
blocks against the Rust model evaluated at each mount.
"""

from __future__ import annotations

import copy
import json
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from . import mjcf, paths
from . import robot as robot_mod

SCHEMA = "skillfmu-rig/1"


@dataclass(frozen=True)
class Arm:
    prefix: str
    robot: robot_mod.Robot  # its raw["base"] is the rig mount

    @property
    def doc(self) -> dict:
        """The arm's description with the mount as `base` (what the Rust CLI / FMU are given)."""
        return self.robot.raw


@dataclass(frozen=True)
class Rig:
    name: str
    arms: tuple[Arm, ...]
    raw: dict


def mounted(doc: dict, base: dict) -> dict:
    """A copy of an arm description with its base replaced by a rig mount."""
    out = copy.deepcopy(doc)
    out["base"] = {
        "xyz": list(map(float, base["xyz"])),
        "rpy": list(map(float, base["rpy"])),
        "note": "rig mount (replaces the description's base)",
    }
    return out


def load(name_or_path: str | Path) -> Rig:
    path = Path(name_or_path)
    if not path.suffix:
        path = paths.robot_file(str(name_or_path))
    doc = json.loads(path.read_text())
    if doc.get("schema") != SCHEMA:
        raise ValueError(f"{path}: rule 'schema == {SCHEMA}' violated (got {doc.get('schema')!r})")
    arms = []
    for a in doc["arms"]:
        if a.get("source") not in doc.get("sources", {}):
            raise ValueError(f"{path}: arm {a.get('prefix')}: rule 'mount has a known source' violated")
        arm_doc = json.loads(paths.robot_file(a["robot"]).read_text())
        arms.append(Arm(a["prefix"], robot_mod.parse(mounted(arm_doc, a["base"]))))
    prefixes = [a.prefix for a in arms]
    if len(set(prefixes)) != len(prefixes):
        raise ValueError(f"{path}: rule 'arm prefixes are unique' violated ({prefixes})")
    return Rig(doc["name"], tuple(arms), doc)


def generate(rig: Rig, timestep: float = 0.001) -> str:
    lines = mjcf.header(rig.name, timestep) + ["  <worldbody>"]
    for arm in rig.arms:
        lines += mjcf.arm_lines(arm.robot, arm.prefix)
    lines += ["  </worldbody>", "  <actuator>"]
    for arm in rig.arms:
        lines += mjcf.actuator_lines(arm.robot, arm.prefix)
    lines += ["  </actuator>", "</mujoco>"]
    return "\n".join(lines) + "\n"


def load_model(rig: Rig, **kw) -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_string(generate(rig, **kw))


def dof_index(m: mujoco.MjModel, arm: Arm) -> np.ndarray:
    """qvel / qfrc / mass-matrix indices of the arm's joints, base to tip (looked up by name)."""
    ids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, arm.prefix + j.name) for j in arm.robot.joints]
    if min(ids) < 0:
        raise KeyError(f"{arm.prefix}: joint missing from the model")
    return np.array([m.jnt_dofadr[i] for i in ids])


def qpos_index(m: mujoco.MjModel, arm: Arm) -> np.ndarray:
    ids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, arm.prefix + j.name) for j in arm.robot.joints]
    return np.array([m.jnt_qposadr[i] for i in ids])


def actuator_index(m: mujoco.MjModel, arm: Arm) -> np.ndarray:
    ids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, f"{arm.prefix}m_{j.name}") for j in arm.robot.joints]
    if min(ids) < 0:
        raise KeyError(f"{arm.prefix}: actuator missing from the model")
    return np.array(ids)


def site_id(m: mujoco.MjModel, arm: Arm) -> int:
    return mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, arm.prefix + "flange")
