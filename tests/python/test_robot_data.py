"""robots/*.json are loaded by the validator, and broken data is rejected naming the link and rule."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest
from skillfmu_validation import paths, robot


def _doc():
    return json.loads(paths.robot_file("wam").read_text())


def test_wam_loads_and_has_seven_sourced_joints(wam):
    assert wam.n == 7
    doc = _doc()
    for group in (doc["flange"], doc["gains"], doc["friction"], doc["max_payload"]):
        assert group["source"] in doc["sources"]


def test_wam_matches_robots_md_spot_values(wam):
    # Values transcribed from robots.md / libbarrett wam7w.conf; a slip in wam.json shows up here.
    assert wam.joints[2].d == 0.55 and wam.joints[2].a == 0.045 and wam.joints[3].a == -0.045
    assert wam.joints[6].d == 0.0609
    assert (wam.joints[4].lower, wam.joints[4].upper) == (-4.76, 1.24)
    assert wam.joints[0].link.inertia[0, 1] == -0.00213041
    # Sum of the seven robots.md link masses (moving links only; the manual's 27.4 kg includes the base).
    assert sum(j.link.mass for j in wam.joints) == pytest.approx(19.4587606, abs=1e-9)


def _broken(mutate):
    doc = copy.deepcopy(_doc())
    mutate(doc)
    return doc


def test_triangle_inequality_violation_names_link_and_rule():
    # Izz > Ixx + Iyy is impossible for a real body, yet positive definite.
    def mutate(doc):
        doc["joints"][2]["link"]["inertia"] = [0.001, 0.001, 0.01, 0.0, 0.0, 0.0]

    with pytest.raises(robot.RobotError, match=r"link 3.*triangle inequality"):
        robot.parse(_broken(mutate))


def test_reversed_limits_names_joint_and_rule():
    def mutate(doc):
        doc["joints"][3]["lower"], doc["joints"][3]["upper"] = 3.1, -0.9

    with pytest.raises(robot.RobotError, match=r"joint 4 \(j4\).*lower < upper"):
        robot.parse(_broken(mutate))


def test_non_positive_definite_and_massless_rejected():
    def indefinite(doc):
        doc["joints"][0]["link"]["inertia"] = [0.1, 0.1, 0.1, 0.2, 0.0, 0.0]

    def massless(doc):
        doc["joints"][5]["link"]["mass"] = 0.0

    with pytest.raises(robot.RobotError, match=r"link 1.*positive definite"):
        robot.parse(_broken(indefinite))
    with pytest.raises(robot.RobotError, match=r"link 6.*mass > 0"):
        robot.parse(_broken(massless))


def test_unknown_source_rejected():
    def mutate(doc):
        doc["joints"][1]["limits_source"] = "nowhere"

    with pytest.raises(robot.RobotError, match=r"joint 2.*source"):
        robot.parse(_broken(mutate))


def test_every_wam_link_satisfies_the_rules_with_margin(wam):
    for j in wam.joints:
        eig = np.linalg.eigvalsh(j.link.inertia)
        assert eig.min() > 0 and eig.sum() - 2 * eig.max() > 0
