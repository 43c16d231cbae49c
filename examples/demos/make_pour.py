"""Writes pour.csv: the pouring motion of validation's experiments/admittance_contact.py as a
demonstration, the skill of the `pouring_contact` SSP scenario (scenarios/pouring_contact.json learns it
with `skillfmu learn dmp --scaling none` and packs it into CartesianDmp, as that experiment does).

From the WAM's flange pose at the experiment's start posture Q0 (MuJoCo forward kinematics of the WAM
carrying the 0.75 kg bottle), tilted by 30 deg about the base y axis through the flange and lifted by
3 cm, minimum-jerk over 4 s, stiffness 500 N/m (x3) / 20 N m/rad (x3): admittance_contact.demo, sampled
every 10 ms. Deterministic; needs the validation package: `.venv/bin/python examples/demos/make_pour.py`.
"""

from pathlib import Path

from skillfmu_validation import paths, perturbed_plant, skills
from skillfmu_validation import robot as robot_mod
from skillfmu_validation.experiments import admittance_contact as contact


def main() -> None:
    rob = robot_mod.load(paths.robot_file("wam"))
    m = perturbed_plant.load_model(rob, mass_scale=1.0, payload_mass=contact.BOTTLE_MASS)
    p0, quat0 = contact.flange_pose(m, contact.Q0)
    t, cols = contact.demo(p0, quat0)
    skills.write_demo(Path(__file__).with_name("pour.csv"), t, cols)


if __name__ == "__main__":
    main()
