"""Default PD gains of robots/lwr4.json, matched in bandwidth to libbarrett's WAM gains.

For each joint i, libbarrett's (kp, kd) on the WAM define a natural frequency w_i = sqrt(kp_i / M_ii)
and a damping ratio z_i = kd_i / (2 sqrt(kp_i M_ii)), with M the joint-space inertia (armature
included) at the WAM's reference pose. The LWR-4 gets the same w_i and z_i on its own M_ii at its
reference pose: kp_i = M_ii w_i^2, kd_i = 2 z_i sqrt(kp_i M_ii). So neither arm's PD baseline is
tuned tighter or looser than the other's.

Run from the repo root:  .venv/bin/python robots/derivations/lwr4_gains.py
(prints the gains block; robots/derivations/lwr4_inertials.py takes it as its argument).
"""

import json
import sys
from pathlib import Path

import mujoco
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(Path(__file__).parent))

from skillfmu_validation import mjcf, plant, robot  # noqa: E402

WAM_REFERENCE = [0.0, -0.6, 0.0, 1.8, 0.0, 0.4, 0.0]  # the hold pose of validation/experiments/wam_pd.py
LWR_REFERENCE = [0.0, 0.6, 0.0, -1.5, 0.0, 0.9, 0.0]  # elbow bent, wrist level


def joint_inertia(rob, q):
    m = mujoco.MjModel.from_xml_string(mjcf.generate(rob))
    d = mujoco.MjData(m)
    d.qpos[:] = q
    mujoco.mj_forward(m, d)
    return np.diag(plant.full_mass_matrix(m, d))


def main():
    import lwr4_inertials

    wam = robot.load(ROOT / "robots/wam.json")
    m_wam = joint_inertia(wam, WAM_REFERENCE)
    w = np.sqrt(wam.kp / m_wam)
    z = wam.kd / (2 * np.sqrt(wam.kp * m_wam))
    doc = lwr4_inertials.document()
    doc["gains"] = {"kp": [1.0] * 7, "kd": [1.0] * 7}  # only to load the arm for its inertia
    m_lwr = joint_inertia(robot.parse(doc), LWR_REFERENCE)
    kp = m_lwr * w**2
    kd = 2 * z * np.sqrt(kp * m_lwr)
    print(
        json.dumps(
            {
                "kp": [float(f"{x:.4g}") for x in kp],
                "kd": [float(f"{x:.4g}") for x in kd],
                "source": "matched_bandwidth",
                "note": "N.m/rad and N.m.s/rad; natural frequency [rad/s] "
                + ", ".join(f"{x:.1f}" for x in w)
                + " and damping ratio "
                + ", ".join(f"{x:.2f}" for x in z)
                + f" of libbarrett's WAM gains at q = {WAM_REFERENCE}, applied at LWR q = {LWR_REFERENCE}",
            },
            indent=2,
        )
    )


if __name__ == "__main__":
    main()
