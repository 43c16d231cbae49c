"""Issue 6 scene: the bimanual peg-in-hole plant on rig_lwr2 (validation/skillfmu_validation/peg_in_hole.py).

What is checked and why the bounds:
  * the model compiles with the parts' contacts enabled and nothing touches at the start (a contact
    there would bias every F/T reading and the stiffness estimate from the first step);
  * the start IK converges to < 1e-6 m / 1e-6 rad (measured ~1e-13) inside the joint limits;
  * F/T sign and moment arm: a known wrench applied with xfrc_applied at each tool's centre of mass is
    read back by ft_wrenches as [F; tau + (c - p_flange) x F] to 1e-6 relative (measured ~1e-13), in a
    static hold (ctrl = qfrc_bias minus the applied wrench's joint torques, qacc = 0) and while the arm
    accelerates (ctrl = qfrc_bias only: the tool's inertial wrench must be compensated too);
  * the free space is the 12-gon bore with its chamfer frustum: the peg placed parallel to the axis at
    offsets in the bore, in the chamfer and above the mouth is at the analytic profile distance (measured
    to 1.4e-9 m; bound 1e-8 m), where the geometry says it overlaps it penetrates that face by that depth
    (50 um: measured 49.87-49.88, bound 1 um) with the force out of the face, and at the wall/chamfer
    seam one geom per side is touched (no opposed contact normals that could pinch the peg);
  * kinematic insertion: arm 1 follows a straight coaxial joint path (stiff joint PD + qfrc_bias) while
    arm 2 holds; with misalignment > clearance the peg must hit the chamfer, slide in and reach the
    target depth. Bounds from the measured runs (MuJoCo 4.0.1, 1 ms): depth reached 39.87-40.00 mm
    (bound: >= depth - 0.5 mm, < depth + bottom_gap), peak 10 ms-filtered lateral force 0.40 / 3.26 /
    3.92 N at 0.5 / 1 / 3 mm misalignment (bound 10 N), raw peaks 4-17 N (the §E.5 flicker, reported),
    penetration <= 60 um (bound 0.1 mm = 20 % of the clearance), no MuJoCo warning;
  * the chamfer is what lets the peg in: the same guarded move (stop when the filtered axial force
    exceeds 30 N, as a real insertion would) without the chamfer stops on the tube's end face.
"""

from __future__ import annotations

import dataclasses
import math
import time

import mujoco
import numpy as np
import pytest
from skillfmu_validation import geometry as geo
from skillfmu_validation import peg_in_hole as ph
from skillfmu_validation import rig as rig_mod
from skillfmu_validation.plant import badqacc
from skillfmu_validation.trajectories import min_jerk

STANDOFF = 0.020
TAU_F = 0.010  # F/T report filter (docs/methods.md §E.5)
GUARD_AXIAL_N = 30.0  # guarded-move stop on the filtered axial force


@pytest.fixture(scope="module")
def rig():
    return rig_mod.load(ph.RIG)


@pytest.fixture(scope="module")
def scene():
    return ph.Scene(misalignment=0.001)


@pytest.fixture(scope="module")
def init(scene):
    return ph.initial_configuration(scene, STANDOFF)


def test_model_compiles_with_parts_and_sensors(scene, init):
    m, d = ph.load_model(scene, init.q1, init.q2)
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert m.opt.timestep == 0.001
    assert not m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    for name in ("arm1.ft_force", "arm1.ft_torque", "arm2.ft_force", "arm2.ft_torque"):
        assert m.sensor(name).dim[0] == 3
    # The tools are welded children of link 7 (no joint), so the arms keep 7 DOF each.
    assert m.nv == 14 and m.nu == 14
    for tool, link in (("arm1.peg", "arm1.link7"), ("arm2.tube", "arm2.link7")):
        b = m.body(tool)
        assert m.body(b.parentid[0]).name == link and b.jntnum[0] == 0
    # Only part and fixture geoms collide; the arms' capsules stay visual.
    colliding = {m.geom(g).name for g in range(m.ngeom) if m.geom_contype[g] or m.geom_conaffinity[g]}
    assert all(n.startswith(("peg", "tube_", "fixture_")) for n in colliding) and "peg" in colliding
    # The bottom plate and one convex mesh per polygon side (wall, chamfer and end face in one body).
    assert sorted(n for n in colliding if n.startswith("tube_")) == sorted(
        ["tube_bottom"] + [f"tube_side{k}" for k in range(scene.n_sides)]
    )
    np.testing.assert_allclose(m.body("arm1.peg").mass[0], scene.peg_mass)
    np.testing.assert_allclose(m.body("arm2.tube").mass[0], scene.tube_mass)


def test_bore_is_a_real_hole_with_the_stated_clearance(scene, init, rig):
    """The peg placed on the tube axis inside the bore is `clearance` from every wall box, and moving it
    sideways by more than the clearance makes it penetrate: the bore is open and exactly that wide."""
    s0 = dataclasses.replace(scene, misalignment=0.0)
    ic0 = ph.initial_configuration(s0, STANDOFF)
    m, d = ph.load_model(s0, ic0.q1, ic0.q2)
    arm = rig.arms[0]
    (p1, R1), _ = ph.flange_targets(s0, STANDOFF)
    peg = m.geom("peg").id
    walls = [g for g in range(m.ngeom) if m.geom(g).name.startswith("tube_side")]

    def place(depth, lateral):
        res = ph.solve_ik(
            m, arm, rig_mod.site_id(m, arm), p1 + (STANDOFF + depth) * R1[:, 2] + lateral, R1, ic0.q1, q_init=ic0.q1
        )
        d.qpos[rig_mod.qpos_index(m, arm)] = res.q
        mujoco.mj_forward(m, d)
        return min(mujoco.mj_geomDistance(m, d, peg, g, 0.01, None) for g in walls)

    gap = place(0.02, np.zeros(3))
    assert ph.insertion_depth(m, d) == pytest.approx(0.02, abs=1e-9)
    assert gap == pytest.approx(s0.clearance, abs=1e-7)
    assert d.ncon == 0
    assert place(0.02, np.array([0, 0, 2 * s0.clearance])) < -0.5 * s0.clearance


def _segment_distance(p, a, b) -> float:
    ab, ap = b - a, p - a
    return float(np.linalg.norm(ap - np.clip(ap @ ab / (ab @ ab), 0.0, 1.0) * ab))


def _profile_gap(s: ph.Scene, rho: float, z_tip: float) -> float:
    """Distance, in one side's (radial r, axial z) profile, between the quadrant r <= rho, z >= z_tip that a
    peg parallel to the axis covers (rho = peg radius + its centre's offset along the side's normal) and
    the side's material: the convex polygon bore face (R, bottom) -> (R, z_m - h), chamfer face -> (R +
    chamfer, z_m), end face -> (R + wall, z_m), outer face -> (R + wall, bottom); 0 where they overlap.
    Written from the Scene's numbers, not from the mesh. For a parallel cylinder the 3D distance to a
    side is this when the nearest points lie inside the side's flat (small offsets): every profile
    feature runs straight along the tangential direction."""
    R, h, zm, zb = s.bore_radius, s.chamfer_depth, s.tube_length, s.bottom
    poly = [np.array(v) for v in ((R, zb), (R, zm - h), (R + s.chamfer, zm), (R + s.wall, zm), (R + s.wall, zb))]
    if rho >= R and z_tip <= zm - h + min(rho - R, s.chamfer) / math.tan(s.chamfer_angle):
        return 0.0  # the polygon's top boundary over [R, rho] reaches above z_tip
    corner = np.array([rho, z_tip])
    to_edges = [_segment_distance(corner, poly[i], poly[(i + 1) % len(poly)]) for i in range(len(poly))]
    to_vertices = [math.hypot(max(v[0] - rho, 0.0), max(z_tip - v[1], 0.0)) for v in poly]
    return min(to_edges + to_vertices)


def _polygon_gap(s: ph.Scene, c, depth: float) -> float:
    """Distance of a parallel peg (tip centre c = (x, y) off the tube axis, `depth` past the mouth) to
    the n sides (flat k's normal at 2 pi k / n from the tube frame's x axis)."""
    n = s.n_sides
    normals = [np.array([math.cos(2 * math.pi * k / n), math.sin(2 * math.pi * k / n)]) for k in range(n)]
    return min(_profile_gap(s, s.peg_radius + np.asarray(c) @ e, s.tube_length - depth) for e in normals)


def test_free_space_is_the_polygon_bore_with_its_chamfer_frustum(scene, init, rig):
    """Arm 1 puts the peg, parallel to the tube axis, at offsets from the axis (towards flat 6, towards the
    corner between flats 2 and 3) in the straight bore, in the chamfer and above the mouth: MuJoCo's
    peg-to-tube distance is the analytic profile distance (_polygon_gap) where they are apart, and where
    the geometry says they overlap the peg penetrates the face it should, by the depth it should, with
    the contact force on the peg pointing out of that face. At the seam (peg pressed onto flat 6, its side
    across the chamfer's lower edge) side 6 is touched by one geom only: its contacts cannot oppose each
    other (a geom edge on the bore surface would give a second contact there whose normal can come out
    on the wrong side and pinch the peg)."""
    m, d = ph.load_model(scene, init.q1, init.q2)
    arm = rig.arms[0]
    (_, R1), _ = ph.flange_targets(scene, STANDOFF)
    peg = m.geom("peg").id
    tube = [g for g in range(m.ngeom) if m.geom(g).name.startswith("tube_")]
    mouth = m.site("arm2.tube_mouth").id
    Rm = d.site_xmat[mouth].reshape(3, 3)  # tube frame axes (z out of the mouth); arm 2 does not move
    p_mouth = d.site_xpos[mouth].copy()
    R, rp, a = scene.bore_radius, scene.peg_radius, scene.chamfer_angle
    e6 = np.array([-1.0, 0.0])  # flat 6's normal (phi = pi)
    corner23 = np.array([math.cos(5 * math.pi / 12), math.sin(5 * math.pi / 12)])

    def place(c, depth):
        tip = p_mouth + Rm @ [c[0], c[1], -depth]
        res = ph.solve_ik(
            m, arm, rig_mod.site_id(m, arm), tip - scene.peg_length * R1[:, 2], R1, init.q1, q_init=init.q1
        )
        assert res.pos_residual < 1e-9 and res.rot_residual < 1e-9
        d.qpos[rig_mod.qpos_index(m, arm)] = res.q
        mujoco.mj_forward(m, d)
        assert ph.insertion_depth(m, d) == pytest.approx(depth, abs=1e-9)
        return min(mujoco.mj_geomDistance(m, d, peg, g, 0.05, None) for g in tube)

    def forces_on_peg():
        out = []
        for c in d.contact[: d.ncon]:
            f = c.frame[:3] if c.geom2 == peg else -c.frame[:3]  # the normal points from geom1 to geom2
            out.append((m.geom(c.geom1 if c.geom2 == peg else c.geom2).name, Rm.T @ f))
        return out

    # Apart: (offset, depth, what the nearest feature is). Measured |MuJoCo - analytic| <= 1.4e-9 m (GJK).
    apart = [
        (np.zeros(2), 0.020, "centred: the clearance"),
        (0.3e-3 * e6, 0.020, "towards flat 6"),
        (0.4e-3 * corner23, 0.020, "towards a corner: two flats at 0.4 cos(15 deg) mm"),
        (1.0e-3 * e6, 0.0015, "tip in the chamfer, rim over the chamfer face"),
        (2.0e-3 * e6, -0.001, "tip above the mouth, rim over the chamfer face"),
        (4.0e-3 * e6, -0.001, "tip above the end face"),
    ]
    for c, depth, what in apart:
        gap, expect = place(c, depth), _polygon_gap(scene, c, depth)
        print(f"{what}: MuJoCo {gap * 1e6:.3f} um, analytic {expect * 1e6:.3f} um, diff {abs(gap - expect):.1e} m")
        assert expect > 0 and d.ncon == 0
        assert gap == pytest.approx(expect, abs=1e-8)

    # Overlapping by 50 um on flat 6's bore face and on its chamfer face (the rim 50 um inside it); the
    # neighbouring flats 5 and 7 stay clear (0.55 mm cos(30 deg) < clearance).
    pen = 5e-5
    for c, depth, normal in (
        ((R - rp + pen) * e6, 0.020, np.array([*-e6, 0.0])),
        ((R - rp + 0.0015 * math.tan(a) + pen / math.cos(a)) * e6, 0.0015, np.array([*-e6 * math.cos(a), math.sin(a)])),
    ):
        assert _polygon_gap(scene, c, depth) == 0.0
        depth_mj = -place(c, depth)
        forces = forces_on_peg()
        print(f"overlap at depth {depth * 1e3:.1f} mm: penetration {depth_mj * 1e6:.2f} um, contacts {forces}")
        assert depth_mj == pytest.approx(pen, abs=1e-6)  # measured 49.87-49.88 um (EPA tolerance)
        assert forces and all(name == "tube_side6" and f @ normal > 0.999 for name, f in forces)

    # The seam: 20 um into flat 6, the tip 10 mm past the mouth (the peg's side spans the chamfer's edge).
    place((R - rp + 2e-5) * e6, 0.010)
    forces = forces_on_peg()
    print(f"at the seam: contacts {forces}")
    assert {name for name, _ in forces} == {"tube_side6"}
    assert all(f @ [*-e6, 0.0] > 0.999 for _, f in forces)


def test_fixture_slot_seats_the_tube_with_its_clearance(scene, init, rig):
    """Arm 2 alone puts the tube's axis 0.1 mm above the fixture seat: its bottom flat is 0.1 mm over
    the slot floor and its side flats fixture_clearance from the slot walls (the slot is the stated
    width), and nothing touches yet."""
    m, d = ph.load_model(scene, init.q1, init.q2)
    arm = rig.arms[1]
    _, (_, R2) = ph.flange_targets(scene, STANDOFF)
    lift = 1e-4
    p2 = ph.fixture_seat(scene) + [0, 0, lift] - R2 @ (scene.tube_offset + [0, 0, scene.tube_length / 2])
    res = ph.solve_ik(m, arm, rig_mod.site_id(m, arm), p2, R2, init.q2, q_init=init.q2)
    assert res.pos_residual < 1e-9
    d.qpos[rig_mod.qpos_index(m, arm)] = res.q
    mujoco.mj_forward(m, d)
    tube = [g for g in range(m.ngeom) if m.geom(g).name.startswith("tube_")]

    def gap(fixture_geom):
        return min(mujoco.mj_geomDistance(m, d, g, m.geom(fixture_geom).id, 0.05, None) for g in tube)

    assert d.ncon == 0
    assert gap("fixture_base") == pytest.approx(lift, abs=1e-7)
    for side in ("pos", "neg"):
        assert gap(f"fixture_wall_{side}") == pytest.approx(scene.fixture_clearance, abs=1e-7)
        assert gap(f"fixture_chamfer_{side}") >= scene.fixture_clearance - 1e-7  # its lower edge is flush


def test_no_contact_at_the_initial_configuration(scene, init):
    m, d = ph.load_model(scene, init.q1, init.q2)
    assert d.ncon == 0
    peg = m.geom("peg").id
    others = [g for g in range(m.ngeom) if m.geom(g).name.startswith(("tube_", "fixture_"))]
    dmin = min(mujoco.mj_geomDistance(m, d, peg, g, 1.0, None) for g in others)
    # Nearest is the tube's mouth face, the standoff minus nothing (the chamfer is inside it).
    assert dmin > 0.9 * STANDOFF
    assert ph.insertion_depth(m, d) == pytest.approx(-STANDOFF, abs=1e-9)
    assert ph.lateral_offset(m, d) == pytest.approx(scene.misalignment, abs=1e-9)
    w1, w2 = ph.ft_wrenches(m, d)
    assert np.abs(w1).max() < 1e-9 and np.abs(w2).max() < 1e-9  # at rest, no contact: zero wrench


def test_ik_residuals_limits_and_coordinates(scene, init, rig):
    for res, arm in zip(init.ik, rig.arms):
        print(
            f"{arm.prefix} q = {np.round(res.q, 3)}  residual {res.pos_residual:.1e} m / "
            f"{res.rot_residual:.1e} rad  ({res.iterations} it), limit margin {res.limit_margin:.3f} rad"
        )
        assert res.pos_residual < 1e-6 and res.rot_residual < 1e-6
        lo = np.array([j.lower for j in arm.robot.joints])
        hi = np.array([j.upper for j in arm.robot.joints])
        assert np.all(res.q > lo + 0.05) and np.all(res.q < hi - 0.05)
        assert abs(res.q[3]) > 0.5  # elbow bent (j4), not a stretched singular arm
    (p1, q1), (p2, q2) = init.poses
    assert p1[0] > 0.3 and p2[0] > 0.3  # in front of the torso
    # Coaxial facing flanges: z1 = -z2 along the world y axis, p2 - p1 on that axis.
    z1, z2 = geo.quat_to_mat(q1)[:, 2], geo.quat_to_mat(q2)[:, 2]
    np.testing.assert_allclose(z1, -z2, atol=1e-9)
    np.testing.assert_allclose(np.cross(p2 - p1, z1), 0, atol=1e-9)
    span = scene.peg_length + STANDOFF + scene.tube_length
    c = init.coords
    np.testing.assert_allclose(c["p_r"], [0, 0, span], atol=1e-9)  # hole frame: q_r = 1, insertion = -dz
    np.testing.assert_allclose(abs(c["q_r"][0]), 1, atol=1e-9)
    np.testing.assert_allclose(c["p_a"], scene.centre, atol=1e-9)


def test_absolute_relative_matches_equations_e1():
    """§E.1 on random poses: q_a is the half-way slerp, the inverse map round-trips, and with arm 2's
    flange (not its hole frame) facing flanges sit at the relative angle pi (the hazard the offset avoids)."""
    rng = np.random.default_rng(6)
    for _ in range(20):
        p1, p2 = rng.normal(size=3), rng.normal(size=3)
        q1, q2 = (x / np.linalg.norm(x) for x in rng.normal(size=(2, 4)))
        c = ph.absolute_relative(p1, q1, p2, q2)
        # q_a rotated by the other half of q_r lands on q2 (modulo sign).
        half = geo.quat_exp(0.5 * geo.quat_log(c["q_r"]))
        q2b = geo.quat_mul(c["q_a"], half)
        assert min(np.abs(q2b - q2).max(), np.abs(q2b + q2).max()) < 1e-12
        R_a = geo.quat_to_mat(c["q_a"])
        np.testing.assert_allclose(c["p_a"] - 0.5 * R_a @ c["p_r"], p1, atol=1e-12)
        np.testing.assert_allclose(c["p_a"] + 0.5 * R_a @ c["p_r"], p2, atol=1e-12)
    R1 = np.column_stack([[0, 0, 1], [-1, 0, 0], [0, -1, 0]])
    R2 = np.column_stack([[0, 0, 1], [1, 0, 0], [0, 1, 0]])
    qr = ph.absolute_relative(np.zeros(3), geo.mat_to_quat(R1), np.zeros(3), geo.mat_to_quat(R2))["q_r"]
    assert abs(qr[0]) < 1e-12  # theta = pi


def _hold(m, d, dofs, acts, extra=None):
    """ctrl = MuJoCo's own bias torques (gravity + Coriolis incl. payloads) at the current state."""
    mujoco.mj_forward(m, d)
    for dof, act in zip(dofs, acts):
        d.ctrl[act] = d.qfrc_bias[dof] - (0 if extra is None else extra[dof])
    mujoco.mj_forward(m, d)


@pytest.mark.parametrize("cancel", [True, False], ids=["static", "accelerating"])
def test_ft_sign_and_moment_arm_with_xfrc_applied(scene, init, rig, cancel):
    m, d = ph.load_model(scene, init.q1, init.q2)
    dofs = [rig_mod.dof_index(m, a) for a in rig.arms]
    acts = [rig_mod.actuator_index(m, a) for a in rig.arms]
    F = {"arm1.peg": np.array([3.0, -7.0, 11.0]), "arm2.tube": np.array([-5.0, 2.0, -13.0])}
    T = {"arm1.peg": np.array([0.4, -0.2, 0.3]), "arm2.tube": np.array([-0.1, 0.5, 0.2])}
    qfrc = np.zeros(m.nv)
    for tool in F:
        b = m.body(tool).id
        d.xfrc_applied[b] = np.concatenate([F[tool], T[tool]])  # world axes, at the body's COM
        mujoco.mj_applyFT(m, d, F[tool], T[tool], d.xipos[b], b, qfrc)
    _hold(m, d, dofs, acts, qfrc if cancel else None)  # static: ctrl also balances the applied wrench
    qacc = np.abs(d.qacc).max()
    assert (qacc < 1e-8) if cancel else (qacc > 1.0)
    w1, w2 = ph.ft_wrenches(m, d)
    for (tool, w), prefix in zip(zip(F, (w1, w2)), ("arm1.", "arm2.")):
        b = m.body(tool).id
        p = d.site_xpos[m.site(prefix + "flange").id]
        expect = np.concatenate([F[tool], T[tool] + np.cross(d.xipos[b] - p, F[tool])])
        err = np.abs(w - expect).max() / np.abs(expect).max()
        print(f"{tool}: read {np.round(w, 6)}, expected {np.round(expect, 6)}, rel. error {err:.1e}")
        assert err < 1e-6
        # The raw sensor is what link 7 applies to the tool: in the static hold -(F + weight).
        if cancel:
            f_raw = d.site_xmat[m.site(prefix + "ft").id].reshape(3, 3) @ d.sensor(prefix + "ft_force").data
            np.testing.assert_allclose(f_raw, -(F[tool] + m.body(tool).mass[0] * m.opt.gravity), atol=1e-9)


def _run_insertion(scene, guard=False, T_move=1.5, T_hold=0.5):
    """Arm 1: quintic-timed straight coaxial approach of standoff + insertion_depth along its flange z,
    stiff joint PD (the arm's kp, kd from robots/lwr4.json) + qfrc_bias; arm 2 holds its start with the
    same law. guard=True stops the reference (holds the commanded point) once the 10 ms-filtered axial
    force exceeds GUARD_AXIAL_N."""
    init = ph.initial_configuration(scene, STANDOFF)
    m, d = ph.load_model(scene, init.q1, init.q2)
    r = rig_mod.load(ph.RIG)
    a1, a2 = r.arms
    dof1, dof2 = rig_mod.dof_index(m, a1), rig_mod.dof_index(m, a2)
    act1, act2 = rig_mod.actuator_index(m, a1), rig_mod.actuator_index(m, a2)
    kp, kd = np.array(a1.robot.kp), np.array(a1.robot.kd)
    h = m.opt.timestep
    ts = np.arange(0.0, T_move + 1e-9, 0.005)
    u = ts / T_move
    qs = ph.approach_path(scene, init, min_jerk(u).s * (STANDOFF + scene.insertion_depth))
    n = int(round((T_move + T_hold) / h))
    t = np.arange(n + 1) * h
    q_ref = np.column_stack([np.interp(np.minimum(t, T_move), ts, qs[:, j]) for j in range(7)])
    qd_ref = np.gradient(q_ref, h, axis=0)
    axis = -d.site_xmat[m.site("arm2.tube_mouth").id].reshape(3, 3)[:, 2]  # into the bore
    log = {k: [] for k in ("depth", "lat", "w1", "w2", "wc", "pen")}
    f_filt, k_stop, k_ref = None, None, 0
    wall0 = time.perf_counter()
    for k in range(n):
        k_ref = k if k_stop is None else k_stop
        qr, qdr = q_ref[k_ref], (qd_ref[k_ref] if k_stop is None else np.zeros(7))
        d.ctrl[act1] = d.qfrc_bias[dof1] + kp * (qr - d.qpos[dof1]) + kd * (qdr - d.qvel[dof1])
        d.ctrl[act2] = d.qfrc_bias[dof2] + kp * (init.q2 - d.qpos[dof2]) - kd * d.qvel[dof2]
        mujoco.mj_step(m, d)  # ft_wrenches after mj_step: all data of the same forward pass
        w1, w2 = ph.ft_wrenches(m, d)
        f_filt = w1[:3] if f_filt is None else f_filt + h / (TAU_F + h) * (w1[:3] - f_filt)
        if guard and k_stop is None and -(f_filt @ axis) > GUARD_AXIAL_N:
            k_stop = k
        log["depth"].append(ph.insertion_depth(m, d))
        log["lat"].append(ph.lateral_offset(m, d))
        log["w1"].append(w1)
        log["w2"].append(w2)
        log["wc"].append(ph.contact_wrench(m, d, "arm1.peg"))
        active = [c.dist for c in d.contact[: d.ncon] if c.efc_address >= 0]
        log["pen"].append(-min(active + [0.0]))
    out = {k: np.array(v) for k, v in log.items()}
    f = out["w1"][:, :3]
    ff = ph.lowpass(f, TAU_F, h)
    out["lat_raw"] = np.linalg.norm(f - np.outer(f @ axis, axis), axis=1)
    out["lat_filt"] = np.linalg.norm(ff - np.outer(ff @ axis, axis), axis=1)
    out["axial_filt"] = -(ff @ axis)  # push on the peg back out of the bore, positive
    out["warnings"] = sum(w.number for w in d.warning)
    out["badqacc"] = badqacc(d)
    out["wall_s"] = time.perf_counter() - wall0
    out["stopped"] = k_stop
    return out


@pytest.mark.parametrize("mis_mm", [0.5, 1.0, 3.0])
def test_kinematic_insertion_enters_through_the_chamfer(scene, mis_mm):
    s = dataclasses.replace(scene, misalignment=mis_mm * 1e-3)
    o = _run_insertion(s)
    depth = o["depth"][-1]
    print(
        f"misalignment {mis_mm} mm: depth {depth * 1e3:.3f} mm (max {o['depth'].max() * 1e3:.3f}), final lateral "
        f"offset {o['lat'][-1] * 1e3:.3f} mm, filtered lateral force peak {o['lat_filt'].max():.2f} N / final "
        f"{o['lat_filt'][-1]:.2f} N, raw peak {o['lat_raw'].max():.2f} N, max penetration "
        f"{o['pen'].max() * 1e6:.1f} um, sim {o['wall_s']:.2f} s"
    )
    assert o["badqacc"] == 0 and o["warnings"] == 0
    assert np.all(np.isfinite(o["w1"])) and np.all(np.isfinite(o["w2"]))
    assert depth >= s.insertion_depth - 0.5e-3
    assert o["depth"].max() < s.insertion_depth + s.bottom_gap  # never on the bottom plate
    # Inside the straight bore the peg is centred to within the clearance (polygon corner + penetration).
    inside = o["depth"] > s.chamfer_depth + 1e-3
    assert o["lat"][inside].max() < s.clearance / math.cos(math.pi / s.n_sides) + 1e-4
    if s.misalignment > s.clearance:
        assert o["lat_filt"].max() > 0.1  # the chamfer did work
    assert o["lat_filt"].max() < 10.0
    assert o["pen"].max() < 1e-4
    # Newton's third law through the two arms (no other contact partner) and the sensor chain vs the
    # contact forces themselves: same sign convention, same moment arm.
    np.testing.assert_allclose(o["w1"][:, :3] + o["w2"][:, :3], 0, atol=1e-8)
    np.testing.assert_allclose(o["w1"], o["wc"], atol=1e-8 * max(1.0, np.abs(o["wc"]).max()))


def test_without_chamfer_the_guarded_move_stops_on_the_end_face(scene):
    s = dataclasses.replace(scene, chamfer=0.0, misalignment=0.001)
    o = _run_insertion(s, guard=True)
    print(
        f"no chamfer: stopped at step {o['stopped']}, depth {o['depth'][-1] * 1e3:.3f} mm, "
        f"axial filtered {o['axial_filt'].max():.1f} N"
    )
    assert o["stopped"] is not None
    assert o["depth"].max() < 0.2e-3  # the peg's rim sits on the end face, at most penetrating it
    assert o["badqacc"] == 0
    # ... while the chamfered tube passes the same guard.
    o2 = _run_insertion(dataclasses.replace(scene, misalignment=0.001), guard=True)
    assert o2["stopped"] is None and o2["depth"][-1] >= scene.insertion_depth - 0.5e-3


def test_lowpass_first_order():
    dt, tau = 0.001, 0.01
    y = ph.lowpass(np.ones(200), tau, dt)
    assert y[0] == 1.0 and np.allclose(y, 1.0)  # unit DC gain, starts at x_0
    step = ph.lowpass(np.r_[0.0, np.ones(1000)], tau, dt)
    k = int(round(tau / dt))
    assert step[k] == pytest.approx(1 - math.exp(-1), abs=0.02)  # one time constant ~ 63 %
    flicker = np.tile([0.0, 0.0, 0.0, 4.0], 250)  # on/off every few steps, spikes 4x the mean
    yf = ph.lowpass(flicker, tau, dt)
    assert yf[-100:].mean() == pytest.approx(1.0, rel=0.02) and yf[-100:].max() < 1.5
    with pytest.raises(ValueError, match="tau"):
        ph.lowpass(np.ones(3), 0.0, dt)


@pytest.mark.parametrize(
    "field, value, match",
    [
        ("clearance", 0.0, "Scene.clearance = 0.0"),
        ("clearance", -1e-4, "Scene.clearance"),
        ("chamfer", 0.006, "Scene.chamfer = 0.006 m: must be smaller than Scene.wall"),
        ("chamfer", -0.001, "Scene.chamfer"),
        ("peg_radius", float("nan"), "Scene.peg_radius"),
        ("chamfer_angle", math.radians(85), "Scene.chamfer_angle"),
        ("n_sides", 10, "Scene.n_sides = 10"),
        ("misalignment", 0.007, "Scene.misalignment = 0.007"),
        ("peg_mass", 0.0, "Scene.peg_mass"),
        ("fixture_chamfer", 0.05, "Scene.fixture_chamfer"),
    ],
)
def test_bad_scene_parameters_are_refused(field, value, match):
    with pytest.raises(ValueError, match=match.replace(".", r"\.").replace("(", r"\(")):
        ph.Scene(**{field: value})


def test_bad_standoff_and_joint_vectors_are_refused(scene):
    with pytest.raises(ValueError, match="standoff = 0.0"):
        ph.initial_configuration(scene, 0.0)
    with pytest.raises(ValueError, match="arm1. joint vector"):
        ph.generate(scene, np.zeros(6), np.zeros(7))
