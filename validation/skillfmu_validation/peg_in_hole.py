"""Bimanual peg-in-hole scene on the two-LWR-4 rig (issue 6, seed 004 §V, docs/methods.md §E).

Arm 1 holds a solid peg, arm 2 a chamfered tube; the relative task inserts one into the other, the
absolute task then lowers the assembly into a chamfered slot of a fixed fixture in front of the torso.
This module builds the MuJoCo model, the start configuration (numerical IK) and the measurements a
co-simulation master needs (tool poses, wrenches, insertion depth, lateral offset). All lengths in m,
masses in kg, angles in rad; world frame = the rig's common base (z up, x forward, arm 1 on +y).

Geometry (defaults of `Scene`, every number is a field there):
  * peg: solid cylinder, radius 15 mm, 100 mm long, fixed to arm 1's flange along the flange z axis
    (its base face on the flange, its flat tip 100 mm out). 0.3 kg.
  * tube: a bore that is a regular 12-gon of inradius r_peg + clearance = 15.5 mm, wall 6 mm, with a
    3 mm x 45 deg entry chamfer, on a bottom plate on the flange. Coaxial with arm 2's flange z axis up
    to the lateral `misalignment` (along flange x rotated by `misalignment_dir`). A 12-gon and not a
    circle: MuJoCo collides convex shapes only; the radial clearance is exact across the flats and
    1/cos(15 deg) = 3.5 % larger towards the corners. Each of the 12 sides is ONE convex mesh (bore
    face, chamfer face, end face and outer face of that side; tube_side_vertices), cut by the planes
    through the axis at +-15 deg from its flat's normal, so that neighbouring sides meet on those planes
    and the free space is exactly the 12-gon with its chamfer frustum. One body per side because MuJoCo
    computes one contact normal per geom pair: a geom whose edge lies on the bore surface (a chamfer
    piece ending on the wall) gives a second contact at that edge whose normal can come out on the
    wrong side, and the two opposed contacts pinch a peg sliding past. 0.4 kg (explicit inertial; the
    meshes carry no mass).
  * fixture: a block fixed in the world with a U-slot along the assembly axis (open at the top and at
    both ends, 1 mm clearance per side around the tube's flats, 4 mm x 45 deg chamfers at the top
    edges), 60 mm below the insertion axis, under where the tube is when the peg is inserted with the
    absolute position kept.

Frames. The flanges face each other: arm 1's flange z = -y_world (towards arm 2), arm 2's = +y_world,
both flange x = +z_world. Facing flanges put the relative rotation at exactly pi, where docs/methods.md
§E.1 warns that q_a jumps; so the relative/absolute coordinates use arm 2's *hole frame* = its flange
frame turned by pi about flange x (`HOLE_OFFSET`), which coincides with arm 1's flange frame when the
parts are aligned (q_r = identity) and makes the insertion a decrease of p_r,z.

Wrench sensing (choice): a MuJoCo force and torque sensor at a site `armN.ft` on the flange, which is
the origin of a separate tool body (`arm1.peg`, `arm2.tube`) welded to link 7 as its child. MuJoCo
reports the wrench the parent (link 7) applies to the tool, about the site, in site axes. The wrench
the ENVIRONMENT applies TO the tool follows from Newton-Euler for the rigid tool body:
      f_env = m (a_c - g) - f_link7,   m_env = I_c alpha + w x I_c w + (c - p) x m (a_c - g) - m_link7
(c the tool's centre of mass, p the flange origin), i.e. the sensor with the tool's weight *and* its
inertial wrench compensated; a real F/T sensor compensates at least the weight the same way. Returned
in world axes about the flange origin: the `f_ext`/`m_ext` convention of ARCHITECTURE.md ("wrench
applied to the robot's tool, base frame"), the F of docs/methods.md §E.4.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import mujoco
import numpy as np

from . import geometry as geo
from . import rig as rig_mod
from .fmu_io import indexed

RIG = "rig_lwr2"
# BimanualImpedance's measurement inputs (both arms' joints and flange wrenches, in the master's order) and
# the outputs the experiments log; the names are modelDescription/BimanualImpedance.xml's.
IMPEDANCE_MEASURED = (
    indexed("arm1.q", 7)
    + indexed("arm1.qd", 7)
    + indexed("arm2.q", 7)
    + indexed("arm2.qd", 7)
    + indexed("arm1.f_ext", 3)
    + indexed("arm1.m_ext", 3)
    + indexed("arm2.f_ext", 3)
    + indexed("arm2.m_ext", 3)
)
IMPEDANCE_OUTPUTS = (
    indexed("arm1.tau", 7)
    + indexed("arm2.tau", 7)
    + indexed("abs.K", 6)
    + indexed("rel.K", 6)
    + indexed("abs.Sigma", 6)
    + indexed("rel.Sigma", 6)
    + indexed("abs.e", 6)
    + indexed("rel.e", 6)
)
N_ARM = 7

# Contact model for the parts (all other geoms of the rig keep contype = conaffinity = 0).
#   condim 3: normal + 2D sliding friction; the task needs no torsional/rolling friction.
#   solref (5 ms, 1): time constant 5 timesteps of 1 ms (MuJoCo asks >= 2 dt for stability), critically
#     damped; stiffer than the 20 ms default so that penetration stays far below the 0.5 mm clearance.
#   solimp (0.95, 0.99, 0.2 mm): impedance ramps to 0.99 within 0.2 mm of penetration (hard contact).
#   margin = gap = 0: a constraint exists only at penetration. Measured in MuJoCo 4.0.1: a pair's
#     includemargin is the SUM of the two geoms' margins and `gap` does not reduce it (two geoms with
#     margin = gap = 0.5 mm: contact active at 0.2 mm distance), so any margin would push at a
#     distance and eat the 0.5 mm clearance. Early detection is not needed: the peg moves <= 0.1 mm
#     per 1 ms step.
CONTACT = {"condim": "3", "solref": "0.005 1", "solimp": "0.95 0.99 0.0002", "margin": "0", "gap": "0"}

# Arm 2's hole frame in its flange frame: pi about flange x (see the module docstring), w, x, y, z.
HOLE_OFFSET = np.array([0.0, 1.0, 0.0, 0.0])

# Comfortable seeds for the IK (the rig_hold_track start pose family: shoulder lifted, elbow bent about
# 1.5 rad); arm 2 mirrors arm 1 in the rig's xz plane with every joint sign flipped (rig_hold_track).
POSTURE_ARM1 = np.array([-0.9, 1.0, 0.4, -1.5, 0.3, 0.8, 0.2])
MIRROR = -np.ones(N_ARM)


@dataclass(frozen=True)
class Scene:
    """Scene parameters (m, kg, rad). Validation in __post_init__ names the field and value."""

    peg_radius: float = 0.015  # 15 mm solid cylinder
    peg_length: float = 0.100  # flange face to flat tip
    clearance: float = 0.0005  # radial, bore inradius minus peg radius
    chamfer: float = 0.003  # radial width of the tube's entry chamfer
    chamfer_angle: float = math.pi / 4  # chamfer face angle from the bore axis (45 deg: 3 mm x 45 deg)
    insertion_depth: float = 0.040  # target depth of the peg tip below the tube mouth
    bottom_gap: float = 0.005  # free bore below the target depth before the bottom plate
    wall: float = 0.006  # radial tube wall thickness
    bottom: float = 0.005  # bottom plate thickness (on arm 2's flange)
    n_sides: int = 12  # polygon of the bore (multiple of 4: flats face the slot)
    misalignment: float = 0.001  # tube axis offset from arm 2's flange z axis (0 ... 3 mm)
    misalignment_dir: float = 0.0  # direction of the offset: angle about flange z from flange x
    peg_mass: float = 0.3
    tube_mass: float = 0.4
    friction: float = 0.3  # Coulomb, all part pairs (dry steel on aluminium is 0.3-0.6)
    centre: tuple[float, float, float] = (0.45, 0.0, 0.90)  # world point on the axis, midway between
    #                                     the flanges at the start configuration
    fixture_drop: float = 0.060  # slot seat axis below the insertion axis
    fixture_clearance: float = 0.001  # per side between the tube's flats and the slot walls
    fixture_chamfer: float = 0.004  # 45 deg chamfer at both top edges of the slot
    fixture_slot_depth: float = 0.020  # slot wall height above its floor
    fixture_length: float = 0.040  # along the axis (the slot is open at both ends)
    fixture_side: float = 0.030  # material beside the slot, each side
    fixture_base: float = 0.020  # material below the slot floor
    timestep: float = 0.001

    def __post_init__(self):
        positive = (
            "peg_radius",
            "peg_length",
            "clearance",
            "insertion_depth",
            "bottom_gap",
            "wall",
            "bottom",
            "peg_mass",
            "tube_mass",
            "fixture_drop",
            "fixture_clearance",
            "fixture_slot_depth",
            "fixture_length",
            "fixture_side",
            "fixture_base",
            "timestep",
        )
        for name in positive:
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise ValueError(f"Scene.{name} = {v!r}: must be finite and > 0")
        for name in ("chamfer", "misalignment", "friction", "fixture_chamfer"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v >= 0):
                raise ValueError(f"Scene.{name} = {v!r}: must be finite and >= 0")
        if not (0 < self.chamfer_angle < math.radians(80)):
            raise ValueError(
                f"Scene.chamfer_angle = {self.chamfer_angle!r} rad: must be in (0, 80 deg); "
                "a flatter chamfer is no guide"
            )
        if self.chamfer >= self.wall:
            raise ValueError(
                f"Scene.chamfer = {self.chamfer!r} m: must be smaller than Scene.wall = "
                f"{self.wall!r} m (the chamfer would cut through the tube wall)"
            )
        if self.chamfer_depth >= self.insertion_depth:
            raise ValueError(
                f"Scene.chamfer = {self.chamfer!r} m at {self.chamfer_angle!r} rad: axial "
                f"length {self.chamfer_depth!r} m must be < insertion_depth = {self.insertion_depth!r} m"
            )
        if self.n_sides < 8 or self.n_sides % 4:
            raise ValueError(
                f"Scene.n_sides = {self.n_sides!r}: must be a multiple of 4 and >= 8 (flats "
                "must face the fixture's floor and walls; fewer sides is no round bore)"
            )
        if self.misalignment >= self.wall:
            raise ValueError(
                f"Scene.misalignment = {self.misalignment!r} m: must be < Scene.wall = "
                f"{self.wall!r} m (the tube would leave its own flange)"
            )
        if self.fixture_chamfer >= self.fixture_side:
            raise ValueError(
                f"Scene.fixture_chamfer = {self.fixture_chamfer!r} m: must be < fixture_side = {self.fixture_side!r} m"
            )
        if self.fixture_chamfer >= self.fixture_slot_depth:
            raise ValueError(
                f"Scene.fixture_chamfer = {self.fixture_chamfer!r} m: must be < "
                f"fixture_slot_depth = {self.fixture_slot_depth!r} m"
            )
        if len(self.centre) != 3 or not np.all(np.isfinite(self.centre)):
            raise ValueError(f"Scene.centre = {self.centre!r}: must be 3 finite coordinates")

    # Derived dimensions (the docstrings of generate() refer to these).
    @property
    def bore_radius(self) -> float:
        """Inradius of the bore polygon."""
        return self.peg_radius + self.clearance

    @property
    def chamfer_depth(self) -> float:
        """Axial length of the entry chamfer."""
        return self.chamfer / math.tan(self.chamfer_angle)

    @property
    def tube_length(self) -> float:
        """Flange face to tube mouth: bottom plate + target depth + free bore below it."""
        return self.bottom + self.insertion_depth + self.bottom_gap

    @property
    def tube_outer(self) -> float:
        """Inradius of the tube's outer polygon (its flats touch the fixture)."""
        return self.bore_radius + self.wall

    @property
    def capture_margin(self) -> float:
        """How much more lateral error the chamfer could catch: chamfer + clearance - misalignment.
        Negative means the peg's edge lands on the tube's end face (no insertion by design)."""
        return self.chamfer + self.clearance - self.misalignment

    @property
    def tube_offset(self) -> np.ndarray:
        """Tube axis in arm 2's flange frame (x, y, 0)."""
        return self.misalignment * np.array([math.cos(self.misalignment_dir), math.sin(self.misalignment_dir), 0.0])


def absolute_relative(p1, q1, p2, q2) -> dict:
    """docs/methods.md §E.1: p_a = (p1+p2)/2, q_r = conj(q1) q2, q_a = q1 exp(log(q_r)/2), p_r = R(q_a)^T (p2-p1).
    Use the scene's tool frames (arm 2's hole frame, `scene_absolute_relative`) so that the relative angle
    stays near 0 and not at pi, where q_a is discontinuous."""
    p1, p2 = np.asarray(p1, float), np.asarray(p2, float)
    q_r = geo.quat_mul(geo.quat_conj(q1), q2)
    if q_r[0] < 0:
        q_r = -q_r
    q_a = geo.quat_mul(q1, geo.quat_exp(0.5 * geo.quat_log(q_r)))
    p_r = geo.quat_to_mat(q_a).T @ (p2 - p1)
    return {"p_a": 0.5 * (p1 + p2), "q_a": q_a, "p_r": p_r, "q_r": q_r}


def hole_frame(q_flange2) -> np.ndarray:
    """Arm 2's hole frame orientation (flange quaternion times HOLE_OFFSET)."""
    return geo.quat_mul(q_flange2, HOLE_OFFSET)


def scene_absolute_relative(poses) -> dict:
    """§E.1 coordinates of this scene from the flange poses ((p1, q1), (p2, q2)): arm 1's flange frame and
    arm 2's hole frame (same origin as its flange). Aligned parts give q_r = 1 and p_r = (0, 0, span) +
    the lateral error; inserting decreases p_r[2]."""
    (p1, q1), (p2, q2) = poses
    return absolute_relative(p1, q1, p2, hole_frame(q2))


# ---------------------------------------------------------------- model generation


def _f(x) -> str:
    return " ".join(repr(float(v)) for v in np.atleast_1d(x))


def _geom(parent, name, type_, size, pos, quat=(1.0, 0.0, 0.0, 0.0), cls="part", rgba=None):
    a = {"name": name, "type": type_, "size": _f(size), "pos": _f(pos), "quat": _f(quat), "class": cls}
    if rgba:
        a["rgba"] = rgba
    return ET.SubElement(parent, "geom", a)


def _zrot_quat(phi: float) -> np.ndarray:
    return np.array([math.cos(phi / 2), 0.0, 0.0, math.sin(phi / 2)])


def _cylinder_inertia(m: float, r_in: float, r_out: float, length: float) -> list[float]:
    """Diagonal inertia about the COM of a uniform (hollow) cylinder along z."""
    ixx = m / 12.0 * (3 * (r_in**2 + r_out**2) + length**2)
    return [ixx, ixx, 0.5 * m * (r_in**2 + r_out**2)]


def _tool_body(link7: ET.Element, flange: ET.Element, prefix: str, name: str) -> ET.Element:
    """A body at the flange pose inside link 7 (a weld: no joint) with the F/T site at its origin.
    A separate body is what lets MuJoCo's force/torque sensor measure link 7 -> tool."""
    body = ET.SubElement(link7, "body", {"name": prefix + name, "pos": flange.get("pos"), "quat": flange.get("quat")})
    ET.SubElement(body, "site", {"name": prefix + "ft", "pos": "0 0 0", "size": "0.005"})
    return body


def _add_peg(body: ET.Element, s: Scene):
    """Solid cylinder from the flange face (z = 0) to the tip (z = peg_length); site arm1.peg_tip."""
    L = s.peg_length
    ET.SubElement(
        body,
        "inertial",
        {
            "pos": _f([0, 0, L / 2]),
            "mass": repr(s.peg_mass),
            "diaginertia": _f(_cylinder_inertia(s.peg_mass, 0.0, s.peg_radius, L)),
        },
    )
    _geom(body, "peg", "cylinder", [s.peg_radius, L / 2], [0, 0, L / 2], rgba="0.85 0.55 0.2 1")
    ET.SubElement(body, "site", {"name": "arm1.peg_tip", "pos": _f([0, 0, L]), "size": "0.003"})


TUBE_SIDE_MESH = "tube_side"


def tube_side_vertices(s: Scene) -> np.ndarray:
    """Vertices (side frame: x radial along the flat's normal, y tangential, z along the tube axis) of
    one side of the tube: the profile (R, bottom) -> (R + wall, bottom) -> (R + wall, z_m) ->
    (R + chamfer, z_m) -> (R, z_m - h) in the (x, z) plane, a convex polygon, swept over the wedge
    |y| <= x tan(pi/n). Prism and wedge are convex, so is their intersection; its vertices are the
    profile's at y = +-x tan(pi/n) (10, or 8 without a chamfer), and MuJoCo collides with their convex
    hull, which is that body. The wedge planes go through the axis at +-pi/n: neighbouring sides meet
    on them exactly, and the free space is the n-gon bore with its chamfer frustum."""
    R, t, w, h, zm = s.bore_radius, s.wall, s.chamfer, s.chamfer_depth, s.tube_length
    profile = [(R, s.bottom), (R + t, s.bottom), (R + t, zm)]
    profile += [(R + w, zm), (R, zm - h)] if w > 0 else [(R, zm)]
    half = math.tan(math.pi / s.n_sides)
    return np.array([(r, sign * r * half, z) for r, z in profile for sign in (1.0, -1.0)])


def _add_tube(body: ET.Element, s: Scene):
    """Bottom plate and one convex mesh geom `tube_side{k}` per polygon side k (the mesh TUBE_SIDE_MESH,
    tube_side_vertices, turned by phi_k = 2 pi k / n about the tube axis: its bore face is the flat whose
    normal is at phi_k from the tube frame's x axis), tube frame = flange frame shifted by the
    misalignment. One convex body per side carries the bore face, the chamfer face and the end face, so
    no geom has an edge on the bore surface inside the bore (such an edge gives a second contact whose
    normal can come out on the wrong side; module docstring). Uses the mesh asset generate() adds."""
    n, R, t, zm, o = s.n_sides, s.bore_radius, s.wall, s.tube_length, s.tube_offset
    ET.SubElement(
        body,
        "inertial",
        {
            "pos": _f(o + [0, 0, zm / 2]),
            "mass": repr(s.tube_mass),
            "diaginertia": _f(_cylinder_inertia(s.tube_mass, R, R + t, zm)),
        },
    )  # thick-walled tube approximation
    # Bottom plate as a 12-gon prism would need n more meshes; a cylinder inscribed in the outer polygon
    # does (only the peg's flat tip can touch it, after over-inserting by bottom_gap).
    _geom(body, "tube_bottom", "cylinder", [R + t, s.bottom / 2], o + [0, 0, s.bottom / 2])
    for k in range(n):
        ET.SubElement(
            body,
            "geom",
            {
                "name": f"tube_side{k}",
                "type": "mesh",
                "mesh": TUBE_SIDE_MESH,
                "pos": _f(o),
                "quat": _f(_zrot_quat(2 * math.pi * k / n)),
                "class": "part",
            },
        )
    ET.SubElement(body, "site", {"name": "arm2.tube_mouth", "pos": _f(o + [0, 0, zm]), "size": "0.003"})


def fixture_seat(s: Scene) -> np.ndarray:
    """World position of the slot's axis at its centre when the tube rests on the floor: under where the
    tube is after the insertion with p_a unchanged (flanges at centre +- (peg + tube - depth)/2)."""
    span = s.peg_length + s.tube_length - s.insertion_depth
    y_tube_mid = s.centre[1] - span / 2 + s.tube_length / 2
    return np.array([s.centre[0], y_tube_mid, s.centre[2] - s.fixture_drop])


def _add_fixture(world: ET.Element, s: Scene):
    """U-slot along world y (the assembly axis) in a block: floor at seat_z - tube_outer, walls at
    +-(tube_outer + fixture_clearance) in x, 45 deg chamfers of fixture_chamfer at the top edges,
    a visual column down to the floor."""
    c = fixture_seat(s)
    floor_z = c[2] - s.tube_outer
    half_gap = s.tube_outer + s.fixture_clearance
    hl, side, hd, ch = s.fixture_length / 2, s.fixture_side, s.fixture_slot_depth, s.fixture_chamfer
    body = ET.SubElement(world, "body", {"name": "fixture", "pos": _f(c)})
    z0 = floor_z - c[2]  # floor height in the fixture body
    wb = half_gap + side  # outer half width
    _geom(body, "fixture_base", "box", [wb, hl, s.fixture_base / 2], [0, 0, z0 - s.fixture_base / 2], cls="fixture")
    for sign, nm in ((1, "pos"), (-1, "neg")):
        _geom(
            body,
            f"fixture_wall_{nm}",
            "box",
            [side / 2, hl, (hd - ch) / 2],
            [sign * (half_gap + side / 2), 0, z0 + (hd - ch) / 2],
            cls="fixture",
        )
        # Upper wall part beside the chamfer plus the inclined 45 deg chamfer box:
        _geom(
            body,
            f"fixture_upper_{nm}",
            "box",
            [(side - ch) / 2, hl, ch / 2],
            [sign * (half_gap + ch + (side - ch) / 2), 0, z0 + hd - ch / 2],
            cls="fixture",
        )
        if ch > 0:
            up = np.array([sign * math.sqrt(0.5), 0, math.sqrt(0.5)])
            out = np.array([sign * math.sqrt(0.5), 0, -math.sqrt(0.5)])
            ax = np.cross(up, out)
            tau = side - ch
            mid = np.array([sign * (half_gap + ch / 2), 0, z0 + hd - ch / 2])
            _geom(
                body,
                f"fixture_chamfer_{nm}",
                "box",
                [hl, ch * math.sqrt(0.5), tau / 2],
                mid + tau / 2 * out,
                geo.mat_to_quat(np.column_stack([ax, up, out])),
                cls="fixture",
            )
    base_bottom = c[2] + z0 - s.fixture_base
    ET.SubElement(
        body,
        "geom",
        {
            "name": "fixture_column",
            "type": "cylinder",
            "size": _f([0.03, base_bottom / 2]),
            "pos": _f([0, 0, -c[2] + base_bottom / 2]),
            "rgba": "0.4 0.4 0.45 1",
        },
    )
    ET.SubElement(body, "site", {"name": "fixture_seat", "pos": "0 0 0", "size": "0.003"})


def generate(scene: Scene, q1=None, q2=None) -> str:
    """MJCF of the rig (rig.generate) with contact enabled for the parts only, the peg on arm 1, the tube
    on arm 2, the fixture, and F/T sensors `armN.ft_force` / `armN.ft_torque`. q1, q2 (7 each, optional)
    become the model's qpos0 (keyframe `start`), so MjData starts at the scene's configuration."""
    r = rig_mod.load(RIG)
    root = ET.fromstring(rig_mod.generate(r, timestep=scene.timestep))
    option = root.find("option")
    for flag in option.findall("flag"):
        option.remove(flag)  # the rig disables contact globally; the parts need it
    # Several contact points per convex pair with flat faces (MuJoCo 4.0.1's default, stated so that the
    # scene does not depend on it): a peg's flat end on the tube's end face or its side on a flat needs
    # a line/area of support. Measured with one point per pair (multiccd disabled): the no-chamfer
    # guarded move of tests/python/test_peg_in_hole_scene.py ends with the peg tip 3.45 mm past the
    # mouth of the unchamfered bore, though its rim overlaps the end face by 0.5 mm (with: 0.005 mm).
    ET.SubElement(option, "flag", {"multiccd": "enable"})
    default = root.find("default")
    ET.SubElement(default, "default", {"class": "part"}).append(
        ET.Element(
            "geom",
            {
                "contype": "1",
                "conaffinity": "1",
                "friction": f"{scene.friction!r} 0.005 0.0001",
                "group": "0",
                "rgba": "0.6 0.65 0.75 1",
                **CONTACT,
            },
        )
    )
    ET.SubElement(default, "default", {"class": "fixture"}).append(
        ET.Element(
            "geom",
            {
                "contype": "1",
                "conaffinity": "1",
                "friction": f"{scene.friction!r} 0.005 0.0001",
                "group": "0",
                "rgba": "0.35 0.5 0.35 1",
                **CONTACT,
            },
        )
    )
    world = root.find("worldbody")
    asset = root.find("asset")
    if asset is None:
        asset = ET.Element("asset")
        root.insert(list(root).index(world), asset)
    ET.SubElement(asset, "mesh", {"name": TUBE_SIDE_MESH, "vertex": _f(tube_side_vertices(scene).ravel())})
    bodies = {b.get("name"): b for b in world.iter("body")}
    for prefix, name, add in (("arm1.", "peg", _add_peg), ("arm2.", "tube", _add_tube)):
        link7 = bodies[prefix + "link7"]
        flange = next(st for st in link7.findall("site") if st.get("name") == prefix + "flange")
        add(_tool_body(link7, flange, prefix, name), scene)
    _add_fixture(world, scene)
    sensor = ET.SubElement(root, "sensor")
    for prefix in ("arm1.", "arm2."):
        ET.SubElement(sensor, "force", {"name": prefix + "ft_force", "site": prefix + "ft"})
        ET.SubElement(sensor, "torque", {"name": prefix + "ft_torque", "site": prefix + "ft"})
    if q1 is not None or q2 is not None:
        m0 = mujoco.MjModel.from_xml_string(ET.tostring(root, encoding="unicode"))
        qpos = np.zeros(m0.nq)
        for arm, q in zip(r.arms, (q1, q2)):
            if q is not None:
                qpos[rig_mod.qpos_index(m0, arm)] = _checked_q(q, arm.prefix)
        ET.SubElement(ET.SubElement(root, "keyframe"), "key", {"name": "start", "qpos": _f(qpos)})
    return ET.tostring(root, encoding="unicode") + "\n"


def _checked_q(q, who: str) -> np.ndarray:
    q = np.asarray(q, float)
    if q.shape != (N_ARM,) or not np.all(np.isfinite(q)):
        raise ValueError(f"{who} joint vector {q!r}: must be 7 finite values")
    return q


def load_model(scene: Scene, q1=None, q2=None) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """Model and data; with q1/q2 the data is reset to the `start` keyframe and forwarded."""
    m = mujoco.MjModel.from_xml_string(generate(scene, q1, q2))
    d = mujoco.MjData(m)
    if q1 is not None or q2 is not None:
        mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_forward(m, d)
    return m, d


# ---------------------------------------------------------------- measurements for the master


def _id(m, obj, name: str) -> int:
    i = mujoco.mj_name2id(m, obj, name)
    if i < 0:
        raise KeyError(f"{name!r} is not in the model (not generated by peg_in_hole.generate?)")
    return i


def tool_poses(m, d) -> tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """((p1, q1), (p2, q2)): world position and quaternion (w, x, y, z) of each arm's flange."""
    out = []
    for prefix in ("arm1.", "arm2."):
        s = _id(m, mujoco.mjtObj.mjOBJ_SITE, prefix + "flange")
        out.append((d.site_xpos[s].copy(), geo.mat_to_quat(d.site_xmat[s].reshape(3, 3))))
    return tuple(out)


def _env_wrench(m, d, prefix: str, tool: str) -> np.ndarray:
    """[f; m] the environment applies to the tool, world axes, about the flange (module docstring)."""
    site = _id(m, mujoco.mjtObj.mjOBJ_SITE, prefix + "ft")
    body = _id(m, mujoco.mjtObj.mjOBJ_BODY, prefix + tool)
    R = d.site_xmat[site].reshape(3, 3)
    f_par = R @ d.sensor(prefix + "ft_force").data
    m_par = R @ d.sensor(prefix + "ft_torque").data
    acc, vel = np.zeros(6), np.zeros(6)
    mujoco.mj_objectAcceleration(m, d, mujoco.mjtObj.mjOBJ_BODY, body, acc, 0)  # [alpha; a_c - g] at COM
    mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, body, vel, 0)
    Rc = d.ximat[body].reshape(3, 3)
    I_c = Rc @ np.diag(m.body_inertia[body]) @ Rc.T
    w = vel[:3]
    ma = m.body_mass[body] * acc[3:]
    r = d.xipos[body] - d.site_xpos[site]
    f_env = ma - f_par
    m_env = I_c @ acc[:3] + np.cross(w, I_c @ w) + np.cross(r, ma) - m_par
    return np.concatenate([f_env, m_env])


def ft_wrenches(m, d) -> tuple[np.ndarray, np.ndarray]:
    """(w1, w2): [f; m] (N, N m) that the environment applies to the peg resp. the tube, world axes,
    about each flange origin. Reads the last completed forward pass: call after mj_forward, mj_step or
    mj_step2 (sensor, acceleration and pose data then belong to the same instant); after mj_step1 the
    acceleration-stage data are one step old while the poses are new."""
    return _env_wrench(m, d, "arm1.", "peg"), _env_wrench(m, d, "arm2.", "tube")


def contact_wrench(m, d, tool: str) -> np.ndarray:
    """[f; m] of all contact forces on the tool body `arm1.peg` / `arm2.tube` (world axes, about its
    flange origin), summed from mj_contactForce. An independent check of ft_wrenches (which also sees
    xfrc_applied and everything else that acts on the tool); MuJoCo's contact force acts on geom2 of the
    pair (the contact normal points from geom1 to geom2), its opposite on geom1."""
    body = _id(m, mujoco.mjtObj.mjOBJ_BODY, tool)
    p = d.site_xpos[_id(m, mujoco.mjtObj.mjOBJ_SITE, tool.split(".")[0] + ".ft")]
    w, local = np.zeros(6), np.zeros(6)
    for i in range(d.ncon):
        c = d.contact[i]
        b1, b2 = m.geom_bodyid[c.geom1], m.geom_bodyid[c.geom2]
        if body not in (b1, b2) or c.efc_address < 0:
            continue
        mujoco.mj_contactForce(m, d, i, local)
        frame = c.frame.reshape(3, 3)  # rows: normal, tangent 1, tangent 2 (world)
        f, tq = frame.T @ local[:3], frame.T @ local[3:]
        sign = 1.0 if b2 == body else -1.0
        w[:3] += sign * f
        w[3:] += sign * (tq + np.cross(c.pos - p, f))
    return w


def _tip_in_tube(m, d) -> tuple[np.ndarray, np.ndarray]:
    """Peg tip relative to the tube mouth, world axes, and the unit vector into the bore."""
    tip = d.site_xpos[_id(m, mujoco.mjtObj.mjOBJ_SITE, "arm1.peg_tip")]
    mouth = _id(m, mujoco.mjtObj.mjOBJ_SITE, "arm2.tube_mouth")
    into = -d.site_xmat[mouth].reshape(3, 3)[:, 2]  # the tube's z points out of the mouth
    return tip - d.site_xpos[mouth], into


def insertion_depth(m, d) -> float:
    """How far (m) the peg tip is past the tube mouth plane along the bore axis (negative: still outside;
    the straight bore starts at chamfer_depth, the bottom plate at insertion_depth + bottom_gap)."""
    rel, into = _tip_in_tube(m, d)
    return float(rel @ into)


def lateral_offset(m, d) -> float:
    """Distance (m) of the peg tip centre from the tube axis (0 = centred; inside the straight bore it
    cannot exceed clearance / cos(pi/n) plus contact penetration)."""
    rel, into = _tip_in_tube(m, d)
    return float(np.linalg.norm(rel - (rel @ into) * into))


def lowpass(x, tau: float, dt: float) -> np.ndarray:
    """First-order low-pass along axis 0, y_k = y_{k-1} + dt/(tau + dt) (x_k - y_{k-1}), y_0 = x_0
    (backward Euler of tau y' + y = x: unconditionally stable, unit DC gain). For contact forces use
    tau ~ 10 ms like an F/T sensor's filter: raw MuJoCo friction contact forces flicker (§E.5)."""
    if not (tau > 0 and dt > 0):
        raise ValueError(f"lowpass: tau = {tau!r} s and dt = {dt!r} s must both be > 0")
    x = np.asarray(x, float)
    y = np.empty_like(x)
    if len(x) == 0:
        return y
    k = dt / (tau + dt)
    y[0] = x[0]
    for i in range(1, len(x)):
        y[i] = y[i - 1] + k * (x[i] - y[i - 1])
    return y


# ---------------------------------------------------------------- start configuration (IK)


def flange_targets(scene: Scene, standoff: float):
    """Flange poses ((p1, R1), (p2, R2)) of the start: coaxial along world y through scene.centre, the peg
    tip `standoff` before the tube mouth, the span centred on scene.centre, both flange x = +z_world."""
    span = scene.peg_length + standoff + scene.tube_length
    c = np.asarray(scene.centre, float)
    ex, ey, ez = np.eye(3)
    R1 = np.column_stack([ez, -ex, -ey])  # z towards arm 2 (-y), x up
    R2 = np.column_stack([ez, ex, ey])  # z towards arm 1 (+y), x up
    return (c + [0, span / 2, 0], R1), (c - [0, span / 2, 0], R2)


@dataclass
class IkResult:
    q: np.ndarray
    pos_residual: float  # m
    rot_residual: float  # rad
    iterations: int
    limit_margin: float  # rad, smallest distance of any joint to its limit


def solve_ik(
    m, arm, site: int, p_t, R_t, q_posture, iters: int = 500, limit_margin: float = 0.05, q_init=None
) -> IkResult:
    """Damped least squares on the site's 6D pose error (world axes, mj_jacSite), with the posture
    q_posture pulled in through the null space (7 joints, 6 tasks) and joints clamped `limit_margin`
    inside their limits every iteration. The damping shrinks with the error, so the last iterations are
    Gauss-Newton and converge quadratically to machine precision."""
    d = mujoco.MjData(m)
    dof, qadr = rig_mod.dof_index(m, arm), rig_mod.qpos_index(m, arm)
    lo = np.array([j.lower for j in arm.robot.joints]) + limit_margin
    hi = np.array([j.upper for j in arm.robot.joints]) - limit_margin
    q = np.clip(np.asarray(q_posture if q_init is None else q_init, float).copy(), lo, hi)
    jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    err = np.inf
    for it in range(iters):  # noqa: B007 (it + 1 is the iteration count after the loop)
        d.qpos[qadr] = q
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        e = np.concatenate([p_t - d.site_xpos[site], geo.rot_error(R_t, d.site_xmat[site].reshape(3, 3))])
        err = np.linalg.norm(e)
        if np.linalg.norm(e[:3]) < 1e-12 and np.linalg.norm(e[3:]) < 1e-12:
            break
        mujoco.mj_jacSite(m, d, jp, jr, site)
        J = np.vstack([jp[:, dof], jr[:, dof]])
        lam2 = min(1e-2, err**2)
        Jpinv = J.T @ np.linalg.inv(J @ J.T + lam2 * np.eye(6))
        step = Jpinv @ e
        # Null-space posture pull: moves only the redundant DOF (exactly so once the damping is tiny).
        step += (np.eye(N_ARM) - Jpinv @ J) @ (0.2 * (q_posture - q))
        n = np.linalg.norm(step)
        if n > 0.2:  # trust region: large steps in a nonlinear map overshoot into the limits
            step *= 0.2 / n
        q = np.clip(q + step, lo, hi)
    d.qpos[qadr] = q
    mujoco.mj_kinematics(m, d)
    ep = np.linalg.norm(p_t - d.site_xpos[site])
    er = np.linalg.norm(geo.rot_error(R_t, d.site_xmat[site].reshape(3, 3)))
    lo0, hi0 = lo - limit_margin, hi + limit_margin
    return IkResult(q, float(ep), float(er), it + 1, float(min((q - lo0).min(), (hi0 - q).min())))


@dataclass
class InitialConfiguration:
    q1: np.ndarray
    q2: np.ndarray
    ik: tuple[IkResult, IkResult]
    poses: tuple  # ((p1, quat1), (p2, quat2)) flange poses, world, w x y z
    coords: dict  # scene_absolute_relative(poses): p_a, q_a, p_r, q_r
    standoff: float


def initial_configuration(scene: Scene, standoff: float = 0.020) -> InitialConfiguration:
    """Joint vectors of both arms for the start of the relative insertion: flanges coaxial along world y
    (the tube itself is off that axis by scene.misalignment), peg tip `standoff` (m) before the tube
    mouth, elbows bent. Each arm is solved separately (the arms are independent chains); arm 2's
    posture seed is arm 1's mirrored."""
    if not (np.isfinite(standoff) and standoff > 0):
        raise ValueError(f"standoff = {standoff!r} m: must be > 0 (0 or less starts in contact)")
    r = rig_mod.load(RIG)
    m = mujoco.MjModel.from_xml_string(generate(scene))
    results = []
    for arm, (p_t, R_t), seed in zip(r.arms, flange_targets(scene, standoff), (POSTURE_ARM1, MIRROR * POSTURE_ARM1)):
        res = solve_ik(m, arm, rig_mod.site_id(m, arm), p_t, R_t, seed)
        results.append(res)
    m, d = load_model(scene, results[0].q, results[1].q)
    poses = tool_poses(m, d)
    return InitialConfiguration(
        results[0].q, results[1].q, tuple(results), poses, scene_absolute_relative(poses), standoff
    )


def approach_path(scene: Scene, init: InitialConfiguration, distances) -> np.ndarray:
    """Arm 1's joint vectors (len(distances) x 7) that move its flange, orientation fixed, by each of
    `distances` (m) along its own z axis from the start: the peg's nominal coaxial approach (it follows
    the flange axis, so it meets the tube `scene.misalignment` off centre). Warm-started IK per sample;
    raises if a sample does not converge to 1e-9 m / 1e-9 rad."""
    r = rig_mod.load(RIG)
    m = mujoco.MjModel.from_xml_string(generate(scene))
    arm = r.arms[0]
    (p1, R1), _ = flange_targets(scene, init.standoff)
    q, out = init.q1, []
    for s in distances:
        res = solve_ik(m, arm, rig_mod.site_id(m, arm), p1 + s * R1[:, 2], R1, init.q1, q_init=q)
        if res.pos_residual > 1e-9 or res.rot_residual > 1e-9:
            raise RuntimeError(
                f"approach_path: IK at {s!r} m did not converge ({res.pos_residual:.1e} m, {res.rot_residual:.1e} rad)"
            )
        q = res.q
        out.append(q)
    return np.array(out)
