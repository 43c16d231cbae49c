"""Load a skillfmu-robot/1 JSON description and reject physically impossible data.

Every failure names the joint/link and the rule, so a bad data file is fixed at its source rather
than discovered as a MuJoCo compile error or a diverging simulation.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

SCHEMA = "skillfmu-robot/1"


class RobotError(ValueError):
    """A robot description violates a rule; the message names the link and the rule."""


@dataclass(frozen=True)
class Link:
    mass: float
    com: np.ndarray  # (3,) in DH frame i
    inertia: np.ndarray  # (3, 3) about the COM, frame-i axes


@dataclass(frozen=True)
class Joint:
    name: str
    a: float
    alpha: float
    d: float
    theta_offset: float
    lower: float
    upper: float
    torque_limit: float
    armature: float
    gear_ratio: float | None  # None: not published
    link: Link


@dataclass(frozen=True)
class Robot:
    name: str
    joints: tuple[Joint, ...]
    flange_xyz: np.ndarray
    flange_rpy: np.ndarray
    kp: np.ndarray
    kd: np.ndarray
    raw: dict

    @property
    def n(self) -> int:
        return len(self.joints)

    def array(self, field: str) -> np.ndarray:
        return np.array([getattr(j, field) for j in self.joints], dtype=float)


def inertia_matrix(v) -> np.ndarray:
    """[Ixx, Iyy, Izz, Ixy, Ixz, Iyz] (tensor entries) -> symmetric 3x3."""
    ixx, iyy, izz, ixy, ixz, iyz = (float(x) for x in v)
    return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])


def check_inertia(where: str, mass: float, inertia: np.ndarray) -> None:
    if not mass > 0.0:
        raise RobotError(f"{where}: rule 'mass > 0' violated (mass = {mass})")
    if not np.allclose(inertia, inertia.T, rtol=0, atol=0):
        raise RobotError(f"{where}: rule 'inertia symmetric' violated")
    eig = np.linalg.eigvalsh(inertia)
    if not eig.min() > 0.0:
        raise RobotError(f"{where}: rule 'inertia positive definite' violated (eigenvalues {eig})")
    # Principal moments of any real body satisfy I1 + I2 >= I3 for every permutation.
    # Exact ties (flat bodies) are allowed; anything beyond rounding is not.
    tol = 1e-12 * eig.sum()
    for k in range(3):
        others = eig.sum() - eig[k]
        if others + tol < eig[k]:
            raise RobotError(
                f"{where}: rule 'triangle inequality of principal inertias' violated "
                f"({others:.6g} < {eig[k]:.6g}, eigenvalues {eig})"
            )


def parse(doc: dict) -> Robot:
    if doc.get("schema") != SCHEMA:
        raise RobotError(f"robot: rule 'schema == {SCHEMA}' violated (got {doc.get('schema')!r})")
    if doc.get("dh_convention") != "standard":
        raise RobotError("robot: rule 'dh_convention == standard' violated")
    sources = doc.get("sources", {})
    joints = []
    for i, j in enumerate(doc["joints"], start=1):
        where = f"joint {i} ({j.get('name')}) / link {i}"
        for key in ("dh_source", "limits_source", "torque_limit_source", "drive_source"):
            if j.get(key) not in sources:
                raise RobotError(f"{where}: rule 'every number has a known source' violated ({key})")
        if j["link"].get("source") not in sources:
            raise RobotError(f"{where}: rule 'every number has a known source' violated (link.source)")
        if not j["lower"] < j["upper"]:
            raise RobotError(f"{where}: rule 'lower < upper' violated ({j['lower']} >= {j['upper']})")
        if not j["torque_limit"] > 0.0:
            raise RobotError(f"{where}: rule 'torque_limit > 0' violated")
        if not j["armature"] >= 0.0:
            raise RobotError(f"{where}: rule 'armature >= 0' violated")
        inertia = inertia_matrix(j["link"]["inertia"])
        check_inertia(where, float(j["link"]["mass"]), inertia)
        link = Link(float(j["link"]["mass"]), np.array(j["link"]["com"], float), inertia)
        joints.append(
            Joint(
                j["name"],
                float(j["a"]),
                float(j["alpha"]),
                float(j["d"]),
                float(j["theta_offset"]),
                float(j["lower"]),
                float(j["upper"]),
                float(j["torque_limit"]),
                float(j["armature"]),
                None if j["gear_ratio"] is None else float(j["gear_ratio"]),
                link,
            )
        )
    n = len(joints)
    gains = doc["gains"]
    if gains is None:
        raise RobotError("gains: rule 'default joint PD gains are given' violated (gains is null)")
    kp, kd = np.array(gains["kp"], float), np.array(gains["kd"], float)
    if kp.shape != (n,) or kd.shape != (n,):
        raise RobotError(f"gains: rule 'one kp and kd per joint' violated ({kp.shape}, {kd.shape}, n={n})")
    flange = doc["flange"]
    if flange["frame"] != n:
        raise RobotError(f"flange: rule 'flange attached to the last DH frame' violated (frame {flange['frame']})")
    return Robot(
        doc["name"], tuple(joints), np.array(flange["xyz"], float), np.array(flange["rpy"], float), kp, kd, doc
    )


def load(path: str | Path) -> Robot:
    with open(path) as f:
        return parse(json.load(f))
