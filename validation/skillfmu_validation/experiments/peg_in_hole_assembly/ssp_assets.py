"""The data of the peg_in_hole SSP scenario (scenarios/peg_in_hole.json's `prepare` steps; issue 13): the
experiment's scene, plan and refinement pass in the forms the standard FMUs take.

  assets DIR      DIR/scene.xml   the scene in the MujocoPlant conventions (plant_scene)
                  DIR/arm1.csv, DIR/arm2.csv   the plan as both flanges' poses (`skillfmu learn bimanual`)
                  DIR/plant.json  the start configuration (arm1.q0, arm2.q0: the experiment's IK)
                  DIR/impedance.json   BimanualImpedance's tool payloads and the experiment's settings
  refinement DIR  DIR/sigma_profile.json   the refinement pass (the experiment's, Python master) encoded
                  over the phase of the plan skill DIR/plan_skill.json (learned between the two steps)

The plan is the experiment's nominal (scene.Nominal) with W_a = 1 throughout, as in the refinement pass:
a standard engine has no signal source for the seed's W_a 0 -> 1 switch (the FMU's re-anchoring, wa_blend_time,
would make it smooth), so the scenario executes with the absolute task controlled.

    .venv/bin/python -m skillfmu_validation.experiments.peg_in_hole_assembly.ssp_assets assets DIR
"""

from __future__ import annotations

import csv
import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from ... import geometry as geo
from ... import peg_in_hole as ph
from ... import skills
from . import scene as S

SCENE = ph.Scene()  # 1 mm misalignment, the experiment's first case
PLAN = S.Plan(w_a_insertion=1.0, blend_s=0.0)
DT = 0.001  # s, demonstration sampling = the scenario's step
TOOLS = (("arm1.", "peg"), ("arm2.", "tube"))


def plant_scene(scene: ph.Scene) -> str:
    """ph.generate(scene) in the MujocoPlant conventions (README "MujocoPlant"): each part's geoms and
    sites on a massless body `armN.tool` (the F/T sensor at its site `armN.ft` then reads exactly the
    environment's wrench), the part's inertial on a sibling body `armN.payload` at the same flange pose
    (the same rigid load on link 7: the dynamics are the experiment's scene's), sensors
    `armN.flange_force` / `armN.flange_torque`."""
    root = ET.fromstring(ph.generate(scene))
    bodies = {b.get("name"): b for b in root.iter("body")}
    for prefix, part in TOOLS:
        tool = bodies[prefix + part]
        link7 = bodies[prefix + "link7"]
        inertial = tool.find("inertial")
        tool.remove(inertial)
        tool.set("name", prefix + "tool")
        tool.insert(0, ET.Element("inertial", {"pos": "0 0 0", "mass": "0", "diaginertia": "0 0 0"}))
        payload = ET.Element("body", {"name": prefix + "payload", "pos": tool.get("pos"), "quat": tool.get("quat")})
        payload.append(inertial)
        link7.insert(list(link7).index(tool), payload)
    for sensor in root.find("sensor"):
        sensor.set("name", sensor.get("name").replace("ft_", "flange_"))
    return ET.tostring(root, encoding="unicode") + "\n"


def flange_poses(p_a, q_a, p_r, q_r):
    """The inverse of ph.scene_absolute_relative (docs/methods.md §E.1 with arm 2's hole frame):
    q1 = q_a exp(log q_r / 2)^-1, q2 = q1 q_r HOLE_OFFSET^-1, p1,2 = p_a -+ R(q_a) p_r / 2."""
    q1 = geo.quat_mul(q_a, geo.quat_conj(geo.quat_exp(0.5 * geo.quat_log(q_r))))
    q2 = geo.quat_mul(geo.quat_mul(q1, q_r), geo.quat_conj(ph.HOLE_OFFSET))
    half = 0.5 * geo.quat_to_mat(q_a) @ np.asarray(p_r, float)
    return (p_a - half, q1), (p_a + half, q2)


def plan_rows(scene: ph.Scene, init) -> tuple[list, list]:
    """Both flanges' poses along the plan, sampled every DT over [0, T_TASK] (t, x, y, z, qw, qx, qy, qz)."""
    nom = S.Nominal(scene, init, PLAN)
    rows1, rows2 = [], []
    for k in range(int(round(S.T_TASK / DT)) + 1):
        t = k * DT
        p_a, _, _, p_r, _, _ = nom.at(t)
        (p1, q1), (p2, q2) = flange_poses(p_a, nom.q_a, p_r, nom.q_r)
        rows1.append([t, *p1, *q1])
        rows2.append([t, *p2, *q2])
    return rows1, rows2


def _write_csv(path: Path, rows) -> None:
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["t", "x", "y", "z", "qw", "qx", "qy", "qz"])
        w.writerows([[repr(float(v)) for v in r] for r in rows])


def assets(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    init = ph.initial_configuration(SCENE, S.STANDOFF)
    (out / "scene.xml").write_text(plant_scene(SCENE))
    rows1, rows2 = plan_rows(SCENE, init)
    _write_csv(out / "arm1.csv", rows1)
    _write_csv(out / "arm2.csv", rows2)
    plant = {"arm1.q0": init.q1.tolist(), "arm2.q0": init.q2.tolist()}
    (out / "plant.json").write_text(json.dumps(plant, indent=1) + "\n")
    m, _ = ph.load_model(SCENE)
    imp = {}
    for name, value in S.payload_params(m).items():  # "arm1.payload_com[1]" ... -> arrays
        base, _, index = name.partition("[")
        if index:
            imp.setdefault(base, []).append(value)
        else:
            imp[base] = value
    imp.update(S.PARAMS_INSERTION)
    (out / "impedance.json").write_text(json.dumps(imp, indent=1) + "\n")
    print(f"ssp_assets: wrote the peg_in_hole scene, plan and start into {out}", flush=True)


def skill_phase(model: Path, t) -> np.ndarray:
    """The plan skill's phase at nominal speed, x = exp(-alpha_x t / tau) (docs/methods.md §A.1, §D.1 with
    nu = 1), from the learned model file."""
    params = json.loads(Path(model).read_text())["model"]["absolute"]["forward"]["position"]["params"]
    return np.exp(-params["alpha_x"] * np.asarray(t, float) / params["tau"])


def refinement(out: Path) -> None:
    """The experiment's refinement pass (S.refinement: operator probe, W_a = 1, Python master) with the
    samples put on the plan skill's phase, encoded like the experiment's (S.PROFILE_BASIS basis)."""
    init = ph.initial_configuration(SCENE, S.STANDOFF)
    work = out / "refinement"
    work.mkdir(parents=True, exist_ok=True)
    run, _ = S.refinement(SCENE, init, work)
    run.x = skill_phase(out / "plan_skill.json", run.t)
    samples = S.write_samples(run, out / "sigma_samples.csv", S.sample_mask(run))
    profile = out / "sigma_profile.json"
    skills.run(["learn", "sigma-profile", "--samples", samples, "--basis", str(S.PROFILE_BASIS), "--out", profile])
    print(f"ssp_assets: refinement pass encoded over the skill's phase: {profile}", flush=True)


def main(argv: list[str]) -> int:
    if len(argv) != 2 or argv[0] not in ("assets", "refinement"):
        print(__doc__, file=sys.stderr)
        return 2
    (assets if argv[0] == "assets" else refinement)(Path(argv[1]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
