"""Writes circle.csv: the §F.10 circle as a demonstration, the skill of the `circle` SSP scenario
(scenarios/circle.json learns it with `skillfmu learn dmp` and packs it into CartesianDmp).

The path is the reference that validation's experiments/admittance_ftc_circle.py tracks on the WAM
(docs/methods.md §F.10): p(t) = c + 0.05 [sin wt, cos wt - 1, sin wt] m, w = 2 pi / 10 s, 20 s (two laps),
c = the flange position at that experiment's WAM start posture Q0["wam"], the orientation held at the
flange orientation there, stiffness K_REF (500 N/m x3, 20 N m/rad x3). Sampled every 10 ms. Deterministic;
needs the validation package (MuJoCo forward kinematics):
`.venv/bin/python examples/demos/make_circle.py`.
"""

from pathlib import Path

import numpy as np
from skillfmu_validation import mjcf, paths
from skillfmu_validation import robot as robot_mod
from skillfmu_validation.experiments import admittance_ftc_circle as circle

DT = 0.01


def main() -> None:
    m = mjcf.load_model(robot_mod.load(paths.robot_file("wam")))
    c, quat = circle.flange_pose(m, circle.Q0["wam"])
    t = np.arange(int(round(circle.T_END / DT)) + 1) * DT
    p, _ = circle.circle(c, t)
    rows = ["t,x,y,z,qw,qx,qy,qz,k_x,k_y,k_z,k_rx,k_ry,k_rz"]
    for tk, pk in zip(t, p):
        rows.append(",".join(repr(float(v)) for v in (tk, *pk, *quat, *circle.K_REF)))
    Path(__file__).with_name("circle.csv").write_text("\n".join(rows) + "\n")


if __name__ == "__main__":
    main()
