"""What the models' shapes give: inertias and proximity-sensor faces (engine-free).

Two gripper shapes: SAKE's Gen2 meshes (``mesh``, and ``raw-mesh``, the same
with the non-convex meshes as collision) and one box per link (``boxes``,
sized from the meshes' extents in params.py). Everything here is computed from
those shapes: the URDF generator writes it into the URDF, and
:mod:`sake_sim.model.sensors` casts its rays from the faces found here.
"""
import functools
import math
import os

import numpy as np

from sake_sim.gripper import params as P
from sake_sim.model import decompose

#: Gripper models by name; each resolves to its URDF in build_urdf.sim_urdf.
MODELS = ("boxes", "mesh", "raw-mesh")
#: CHOSEN by measurement (the mesh model would be the default if it grasped at least
#: as well as boxes on both engines): at the default grasp height
#: (palm 5 mm above the top; 5 objects x 10 seeds) the mesh model held 23/50 on
#: Bullet against the boxes' 38/50 (39/50 against 36/50 on DART): its tips, whose
#: inner faces slope away, curl past the rim of the wide coffee can without
#: touching it. See urdf/README.md. Since Algorithm 1 presses when a tip reaches its
#: stop beyond a sensor-stopped base (its addition 2) the mesh model holds the coffee
#: can too (20/20 at 5 mm on both engines), and DART holds every
#: object with it (box-shaped ones collide as meshes there: they ran at 0.1x real time
#: with 11 mm of penetration), but it costs 1.4-2.2x the time per step: boxes stay the
#: default.
DEFAULT_MODEL = "boxes"

EXTENTS = {"palm": P.PALM_EXTENT, "base": P.BASE_LINK_EXTENT, "tip": P.TIP_LINK_EXTENT}
_MASSES = {"palm": P.PALM_MASS, "base": P.FINGER_LINK_MASS, "tip": P.FINGER_LINK_MASS}
MESH_FILES = {"palm": decompose.PALM_MESH, "base": decompose.BASE_MESH,
              "tip": decompose.TIP_MESH}


def check_model(model):
    if model not in MODELS:
        raise ValueError("unknown gripper model %r; choose one of: %s"
                         % (model, ", ".join(MODELS)))
    return model


def shape_of(model):
    """'mesh' or 'boxes': the shape the model's masses and faces come from."""
    return "boxes" if check_model(model) == "boxes" else "mesh"


@functools.lru_cache(maxsize=None)
def _mesh(part):
    import trimesh
    return trimesh.load(os.path.join(decompose.VISUAL_DIR, MESH_FILES[part]))


def box_of(extent):
    """Size and centre of an axis-aligned box given (min, max) per axis."""
    size = tuple(hi - lo for lo, hi in extent)
    centre = tuple(0.5 * (lo + hi) for lo, hi in extent)
    return size, centre


@functools.lru_cache(maxsize=None)
def inertial(part, shape):
    """(centre of mass, 3x3 inertia about it) of a link ('palm', 'base', 'tip'), SI.

    SAKE's masses (params.py) spread uniformly over the solid: the mesh's volume
    (its STL is watertight) or the box's.
    """
    mass = _MASSES[part]
    if shape == "boxes":
        (x, y, z), centre = box_of(EXTENTS[part])
        return centre, np.diag([mass * (y * y + z * z) / 12.0, mass * (x * x + z * z) / 12.0,
                                mass * (x * x + y * y) / 12.0])
    m = _mesh(part)
    scale = mass / m.mass  # trimesh's mass is at its default density
    return tuple(float(c) for c in m.center_mass), np.array(m.moment_inertia) * scale


def column_hits(triangles, x, y):
    """Sorted z of every crossing of the vertical line through (x, y) with a triangle
    soup (n x 3 x 3), m: a closed solid is inside between crossings 2k and 2k+1."""
    a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]

    def side(u, v):
        return (v[:, 0] - u[:, 0]) * (y - u[:, 1]) - (v[:, 1] - u[:, 1]) * (x - u[:, 0])
    d1, d2, d3 = side(a, b), side(b, c), side(c, a)
    inside = ((d1 >= 0) & (d2 >= 0) & (d3 >= 0)) | ((d1 <= 0) & (d2 <= 0) & (d3 <= 0))
    area = d1 + d2 + d3
    ok = inside & (np.abs(area) > 1e-18)
    z = (d2[ok] * a[ok, 2] + d3[ok] * b[ok, 2] + d1[ok] * c[ok, 2]) / area[ok]
    return np.unique(z.round(9))  # a line through a shared edge crosses once


def _lowest_surface(triangles, x):
    """Lowest z of a link's solid at link x, over its width (a vertical line per y
    sample), m: where an object below the inner (-z) face first meets it."""
    best = math.inf
    for y in np.linspace(-0.0145, 0.0145, 11):  # across the 30 mm wide link (HW extents)
        z = column_hits(triangles, x, y)
        if len(z):
            best = min(best, float(z[0]))
    return best


class SensorFace:
    """Where a proximity sensor sits on a finger link's inner face (link frame).

    ``origin``: the frame's origin on the face, (x, 0, z); ``pitch``: the frame's
    rotation about link y (its x is the face's outward normal, its z runs along
    the face toward the tip); ``rays``: per ray, (start offset along the normal,
    position along the face), m, in the sensor frame, so each ray starts on the
    real face under it.
    """

    __slots__ = ("origin", "pitch", "rays")

    def __init__(self, origin, pitch, rays):
        self.origin, self.pitch, self.rays = origin, pitch, rays


@functools.lru_cache(maxsize=None)
def sensor_face(segment, shape):
    """The SensorFace of a finger segment ('base' or 'tip') for a shape.

    Rays stand at PROXIMITY_RAY_FRACTIONS of the link's length (its x extent).
    Boxes: the flat -z face. Mesh: each ray's foot is the lowest point of the
    solid across its width at that place; a line fitted through the feet gives
    the face's direction (the tip link's face slopes ~20 deg up toward its end).
    """
    (x0, x1), _, (z0, _) = EXTENTS[segment]
    xs = [x0 + f * (x1 - x0) for f in P.PROXIMITY_RAY_FRACTIONS]
    if shape == "boxes":
        xc = 0.5 * (x0 + x1)
        return SensorFace((xc, 0.0, z0), math.pi / 2, tuple((0.0, x - xc) for x in xs))
    tri = _mesh(segment).triangles
    feet = np.array([(x, _lowest_surface(tri, x)) for x in xs])
    slope, _ = np.polyfit(feet[:, 0], feet[:, 1], 1)
    t = np.array([1.0, slope]) / math.hypot(1.0, slope)  # along the face (x, z)
    n = np.array([t[1], -t[0]])  # outward normal: -z for a flat face
    mid = len(xs) // 2
    o = feet[mid]
    rays = tuple((float(np.dot(f - o, n)), float(np.dot(f - o, t))) for f in feet)
    # rpy (0, pitch, 0) turns frame x to (cos p, 0, -sin p) = n
    pitch = math.atan2(-n[1], n[0])
    return SensorFace((float(o[0]), 0.0, float(o[1])), pitch, rays)


@functools.lru_cache(maxsize=None)
def finger_damping(shape):
    """The fingers' mass-proportional damping (params.JOINT_DAMPING): (rate k in 1/s,
    (palm-L1 joint's, L1-L2 joint's) damping in N m s/rad with the finger straight).

    A force -k m v on each link's centre of mass damps joint j by k sum(m r^2) over
    the links it carries, r the centre of mass's distance from the joint's axis (link
    y). k is set so that the palm-L1 joint, carrying L1 and L2 straight, gets
    JOINT_DAMPING."""
    def r2(centre):  # squared distance from the joint's y axis
        return centre[0] ** 2 + centre[2] ** 2
    base_com, _ = inertial("base", shape)
    tip_com, _ = inertial("tip", shape)
    tip_in_base = tuple(j + c for j, c in zip(P.TIP_JOINT_XYZ, tip_com))
    m = P.FINGER_LINK_MASS
    base_inertia = m * (r2(base_com) + r2(tip_in_base))
    rate = P.JOINT_DAMPING / base_inertia
    return rate, (P.JOINT_DAMPING, rate * m * r2(tip_com))
