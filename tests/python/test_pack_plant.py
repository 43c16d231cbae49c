"""`skillfmu pack MujocoPlant --robot ARM | --rig RIG | --scene scene.xml [--assets DIR]`: the packed FMU
simulates exactly the scene it carries (MuJoCo's Python bindings on that file are the reference), for an
imported arm (Panda, 7 joints), a 6-joint arm (UR5: the MujocoPlant6 build), a rig (Baxter) and a user's
scene with a mesh asset; a scene MuJoCo refuses is refused at pack time with MuJoCo's message."""

from __future__ import annotations

import subprocess
import zipfile
from pathlib import Path

import mujoco
import numpy as np
import pytest
from skillfmu_validation import rust_model
from skillfmu_validation.fmu_io import OpenFmu, indexed


def pack(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(rust_model.cli_path()), "pack", *args], capture_output=True, text=True, check=False)


def scene_of(fmu: Path) -> str:
    with zipfile.ZipFile(fmu) as z:
        return z.read("resources/scene.xml").decode()


def model_identifier(fmu: Path) -> str:
    with zipfile.ZipFile(fmu) as z:
        md = z.read("modelDescription.xml").decode()
    return md.split('modelIdentifier="')[1].split('"')[0]


def steps_like_mj_step(fmu: Path, taus: list[str], qs: list[str], steps: int = 500) -> float:
    """Max |q_fmu - q_mujoco| with random torques, both from the FMU's start posture (its q0 defaults); the
    reference loads the FMU's resources/scene.xml from the unzipped FMU (assets resolve beside it)."""
    unzipped = fmu.with_suffix(".unzipped")
    with zipfile.ZipFile(fmu) as z:
        z.extractall(unzipped)
    m = mujoco.MjModel.from_xml_path(str(unzipped / "resources" / "scene.xml"))
    d = mujoco.MjData(m)
    adr = [m.jnt_qposadr[m.actuator_trnid[a, 0]] for a in range(len(taus))]
    u = np.random.default_rng(7).normal(0.0, 2.0, (steps, len(taus)))
    worst = 0.0
    with OpenFmu(fmu, "packed") as f:
        f.initialize(0.0, None, {})
        tau, q = f.port(taus), f.port(qs)
        d.qpos[adr] = q.get(f.fmu)
        for k in range(steps):
            tau.values[:] = u[k]
            tau.set(f.fmu)
            d.ctrl[: len(taus)] = u[k]
            f.fmu.doStep(k * 1e-3, 1e-3)
            mujoco.mj_step(m, d)
            worst = max(worst, np.max(np.abs(q.get(f.fmu) - d.qpos[adr])))
    return worst


@pytest.mark.parametrize(
    "flag, source, build, arms, n",
    [
        ("--robot", "panda", "MujocoPlant", [""], 7),
        ("--robot", "ur5", "MujocoPlant6", [""], 6),
        ("--rig", "rig_baxter", "MujocoPlantBimanual", ["arm1.", "arm2."], 7),
    ],
)
def test_a_packed_arm_or_rig_is_simulated_exactly_as_its_generated_scene(tmp_path, flag, source, build, arms, n):
    out = tmp_path / f"{source}.fmu"
    plant = "MujocoPlantBimanual" if flag == "--rig" else "MujocoPlant"
    proc = pack(plant, flag, source, "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    assert model_identifier(out) == build
    taus = [name for a in arms for name in indexed(f"{a}tau", n)]
    qs = [name for a in arms for name in indexed(f"{a}q", n)]
    assert steps_like_mj_step(out, taus, qs) <= 1e-12  # measured 0.0


TETRA = "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"


def test_a_users_scene_with_a_mesh_asset_is_packed_beside_it(tmp_path, fmu_file):
    """The WAM scene plus a mesh-shaped tool tip from an .obj in --assets (the path relative to the scene,
    as on disk): the FMU loads it and steps like MuJoCo on the same files."""
    text = scene_of(fmu_file("MujocoPlant"))
    assets = tmp_path / "assets"
    (assets / "meshes").mkdir(parents=True)
    (assets / "meshes" / "tip.obj").write_text(TETRA)
    text = text.replace("<worldbody>", '<asset><mesh name="tip" file="meshes/tip.obj"/></asset>\n  <worldbody>', 1)
    marker = '<site name="ft"'
    assert marker in text
    text = text.replace(marker, '<geom type="mesh" mesh="tip" mass="0.3"/>\n' + marker, 1)
    scene = tmp_path / "scene_src.xml"
    scene.write_text(text)
    out = tmp_path / "user.fmu"
    proc = pack("MujocoPlant", "--scene", str(scene), "--assets", str(assets), "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    with zipfile.ZipFile(out) as z:
        assert "resources/meshes/tip.obj" in z.namelist()
    assert steps_like_mj_step(out, indexed("tau", 7), indexed("q", 7)) <= 1e-12  # measured 0.0


def test_a_scene_mujoco_refuses_is_refused_at_pack_time_with_its_message(tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text('<mujoco><worldbody><body><joint type="hinge"/></body></worldbody></mujoco>')
    out = tmp_path / "bad.fmu"
    proc = pack("MujocoPlant", "--scene", str(bad), "--out", str(out))
    assert proc.returncode != 0 and not out.exists()
    assert "MuJoCo refuses the scene" in proc.stderr and "mass and inertia" in proc.stderr, proc.stderr
    proc = pack("MujocoPlant", "--rig", "rig_lwr2", "--out", str(out))
    assert proc.returncode != 0 and "MujocoPlantBimanual" in proc.stderr, proc.stderr
