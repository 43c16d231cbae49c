"""Writes robots/lwr4.json (run from the repo root: .venv/bin/python robots/derivations/lwr4_inertials.py).

Everything except the link inertials is transcribed from the sources named in the file; this script
exists because the inertials are derived, and the derivation should be reproducible.

Masses and centres of mass: Gaz, Flacco, De Luca 2016 ("Extracting feasible robot parameters from
dynamic coefficients using nonlinear optimization methods"), as stored in kjyv/FloBaRoID
model/kuka_lwr4_gaz.urdf. The URDF places those COMs in its own link frames, but they are the
paper's standard-DH values copied verbatim: read in the URDF frames, the COMs of links 1, 3 and 5
lie outside their links (below joint 1; 11 cm sideways of link 3's axis; below joint 5), while read
in DH frames every COM lies inside its link. Gaz's DH table has d7 = 0 (frame 7 at the wrist
centre); ours has d7 = 0.078 m (frame 7 at the flange), so link 7's COM moves by −0.078 m along z7.

The URDF's inertia tensors are not physically valid (negative eigenvalues, triangle inequality
broken), so, as robots/README.md records, each link gets the inertia of a uniform solid cylinder
of its mass along the arm axis (ESTIMATE): length = distance to the next joint, radius stated below.
"""

import json
import math

import numpy as np

# Gaz 2016 via FloBaRoID: mass [kg], COM [m] in the URDF link frame.
GAZ = [
    (4.1948152162, (-0.0216387515, 0.01, -0.0376881829)),
    (4.2996847737, (0.0003284751, -0.0041132249, 0.0823647642)),
    (3.658530333, (0.0002593328, 0.1137431845, -0.000100257)),
    (2.3846673548, (-0.0014648843, -0.0000461, 0.148580959)),
    (1.7035567183, (-0.0003791484, -0.0553526131, -0.0101255137)),
    (0.4000713156, (0.0020739022, 0.0586184696, -0.044799983)),
    (0.6501439811, (-0.0004601303, 0.0014789221, 0.0715608282)),
]
# Offset of our DH frame i from Gaz's DH frame i, along z_i [m] (only d7 differs).
FRAME_SHIFT_Z = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.078]
# Cylinder estimates: length along the arm axis and radius [m] (ESTIMATE, from the LWR's ~0.12 m
# segment diameter and ~0.1 m wrist).
CYLINDER = [(0.20, 0.06), (0.20, 0.06), (0.20, 0.06), (0.20, 0.06), (0.19, 0.06), (0.078, 0.05), (0.04, 0.04)]

ALPHA = [math.pi / 2, -math.pi / 2, -math.pi / 2, math.pi / 2, math.pi / 2, -math.pi / 2, 0.0]
D = [0.3105, 0.0, 0.40, 0.0, 0.39, 0.0, 0.078]


def dh(theta, d, a, alpha):
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]])


DEG = math.pi / 180.0
LIMITS_DEG = [170, 120, 170, 120, 170, 120, 170]
TORQUE = [176.0, 176.0, 100.0, 100.0, 100.0, 38.0, 38.0]
SPEED_DEG = [110, 110, 128, 128, 204, 184, 184]
COULOMB = [11.9, 11.5, 8.98, 8.35, 8.31, 4.72, 6.04]
VISCOUS = [14.4, 15.3, 6.55, 11.0, 4.29, 2.26, 1.6]


def link_inertials():
    t = np.eye(4)
    out = []
    for i in range(7):
        t = t @ dh(0.0, D[i], 0.0, ALPHA[i])
        mass, com_gaz = GAZ[i]
        r = t[:3, :3]
        com_dh = np.array(com_gaz) - np.array([0.0, 0.0, FRAME_SHIFT_Z[i]])
        length, radius = CYLINDER[i]
        axial = 0.5 * mass * radius**2
        transverse = mass * (3 * radius**2 + length**2) / 12.0
        axis_dh = r.T @ np.array([0.0, 0.0, 1.0])  # the arm axis (world z at q = 0) in frame i
        inertia = transverse * np.eye(3) + (axial - transverse) * np.outer(axis_dh, axis_dh)
        inertia[np.abs(inertia) < 1e-15] = 0.0
        out.append(
            {
                "mass": mass,
                "com": [float(x) + 0.0 for x in com_dh],
                "inertia": [
                    float(inertia[0, 0]),
                    float(inertia[1, 1]),
                    float(inertia[2, 2]),
                    float(inertia[0, 1]),
                    float(inertia[0, 2]),
                    float(inertia[1, 2]),
                ],
                "source": "gaz2016",
                "inertia_source": "cylinder_estimate",
                "estimate": True,
            }
        )
    return out


def document():
    joints = []
    for i, link in enumerate(link_inertials()):
        joints.append(
            {
                "name": f"j{i + 1}",
                "label": f"A{i + 1}",
                "a": 0.0,
                "alpha": ALPHA[i],
                "alpha_over_pi": ALPHA[i] / math.pi,
                "d": D[i],
                "theta_offset": 0.0,
                "dh_source": "kuka_lwr4_spec",
                "lower": -LIMITS_DEG[i] * DEG,
                "upper": LIMITS_DEG[i] * DEG,
                "limits_source": "kuka_lwr4_spec",
                "velocity_limit": SPEED_DEG[i] * DEG,
                "torque_limit": TORQUE[i],
                "torque_limit_source": "kuka_lwr4_spec",
                "armature": 0.0,
                "gear_ratio": None,
                "drive_source": "no_drive_data",
                "link": link,
            }
        )
    return {
        "schema": "skillfmu-robot/1",
        "name": "lwr4",
        "description": "KUKA LWR 4 / 4+ 7-DOF arm, no tool, no payload",
        "dh_convention": "standard",
        "units": {
            "length": "m",
            "angle": "rad",
            "mass": "kg",
            "inertia": "kg.m^2",
            "torque": "N.m",
            "velocity": "rad/s",
        },
        "sources": {
            "kuka_lwr4_spec": "KUKA LWR 4+ specification as reproduced in CentroEPiaggio/kuka-lwr lwr_description/model/kuka_lwr.urdf.xacro: standard DH (all a = 0, alpha, d), ranges +-170/120 deg, max torques, max speeds; summarised in docs/README.md (Robots)",
            "gaz2016": "Gaz, Flacco, De Luca 2016, 'Extracting feasible robot parameters from dynamic coefficients using nonlinear optimization methods': link masses and centres of mass (standard-DH frames, d7 = 0), as stored in kjyv/FloBaRoID model/kuka_lwr4_gaz.urdf; link 7's COM shifted by -0.078 m along z7 for our d7 (robots/derivations/lwr4_inertials.py)",
            "cylinder_estimate": "ESTIMATE: inertia of a uniform solid cylinder of the link's mass along the arm axis (lengths 0.20, 0.20, 0.20, 0.20, 0.19, 0.078, 0.04 m; radii 0.06 x5, 0.05, 0.04 m), because no physically valid published inertia tensor exists (robots.md); robots/derivations/lwr4_inertials.py",
            "jubien2014": "Jubien, Gautier, Janot 2014 identified friction (ISIR-SYROCO/kukaKDL include/kukakdl/kukakdl_const.hpp), motor side: Coulomb and viscous per joint",
            "no_drive_data": "No published rotor inertia or gear ratio for the LWR-4 drives: armature 0 (unknown, not zero in reality), gear_ratio null",
            "matched_bandwidth": "robots/derivations/lwr4_gains.py: per-joint natural frequency and damping ratio of libbarrett's WAM gains on robots/wam.json at its reference pose, applied to this arm's joint-space inertia at its reference pose",
        },
        "notes": [
            "Frame convention: T_i = Rz(q_i + theta_offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i); link i's inertial data is expressed in frame i. Joint i rotates about z of frame i-1. Zero pose = arm straight up.",
            "d1 = 0.3105 m is measured from the mounting flange (DH frame 0 = mounting flange).",
            "Link inertia tensors are ESTIMATES (estimate: true): see sources.cylinder_estimate. Masses and COMs are Gaz 2016's.",
            "Traps: robotics-toolbox-python's LWR4.py carries the Panda's joint limits; the Gaz inertia tensors in FloBaRoID are not physically valid.",
        ],
        "base": {
            "xyz": [0.0, 0.0, 0.0],
            "rpy": [0.0, 0.0, 0.0],
            "note": "frame 0 = world for a single arm; rigs override this pose",
        },
        "joints": joints,
        "flange": {
            "frame": 7,
            "xyz": [0.0, 0.0, 0.0],
            "rpy": [0.0, 0.0, 0.0],
            "note": "tool flange = DH frame 7 (d7 = 0.078 m)",
            "source": "kuka_lwr4_spec",
        },
        "friction": {
            "coulomb": COULOMB,
            "viscous": VISCOUS,
            "side": "motor",
            "source": "jubien2014",
            "note": "identified on the motor side; the simulation plant is frictionless unless a caller passes frictionloss/damping explicitly",
        },
        "max_payload": {"mass": None, "source": "kuka_lwr4_spec", "note": "not given by the sources used"},
        "gains": None,
    }


if __name__ == "__main__":
    import sys

    doc = document()
    gains_file = sys.argv[1] if len(sys.argv) > 1 else None
    if gains_file:
        doc["gains"] = json.load(open(gains_file))
    print(json.dumps(doc, indent=2))
