"""Where the proximity sensors' rays are, in each sensor's own frame (engine-free).

A sensor frame sits on a link's inner face (:func:`sake_sim.model.geometry.sensor_face`)
with x along the face's outward normal and z along the link. Each sensor is a row
of rays along the face (PROXIMITY_RAY_FRACTIONS), each starting PROXIMITY_RAY_INSET
inside the face under it, so a touching object is still seen, and reaching
PROXIMITY_RANGE out of it.
"""
import math

import numpy as np

from sake_sim.gripper import params as P
from sake_sim.model import geometry, names
from sake_sim.model.geometry import DEFAULT_MODEL

#: Length of every ray, m; a hit at fraction f is f * RAY_LENGTH - INSET from the face.
RAY_LENGTH = P.PROXIMITY_RANGE + P.PROXIMITY_RAY_INSET


def ray_segments(model=DEFAULT_MODEL):
    """Per sensor (names.SENSORS order): a list of ((x, y, z) start, (x, y, z) end)."""
    shape = geometry.shape_of(model)
    out = []
    for _finger in names.FINGERS:
        for segment in names.SEGMENTS:
            face = geometry.sensor_face(segment, shape)
            out.append([((off - P.PROXIMITY_RAY_INSET, 0.0, along),
                         (off + P.PROXIMITY_RANGE, 0.0, along)) for off, along in face.rays])
    return out


def frames(model=DEFAULT_MODEL):
    """Per sensor (names.SENSORS order): (its link's name, origin xyz in that link's frame,
    pitch rad): the sensor frame is the link frame moved to origin and turned by pitch
    about y (the URDF's fixed joint of the ROS description)."""
    shape = geometry.shape_of(model)
    out = []
    for finger in names.FINGERS:
        for segment in names.SEGMENTS:
            face = geometry.sensor_face(segment, shape)
            out.append((names.link_of(finger, segment), face.origin, face.pitch))
    return out


def _in_link(point, origin, pitch):
    """A point of a sensor frame in its link's frame (rotation about y by pitch)."""
    x, y, z = point
    c, s = math.cos(pitch), math.sin(pitch)
    return (origin[0] + c * x + s * z, origin[1] + y, origin[2] - s * x + c * z)


def link_rays(model=DEFAULT_MODEL):
    """Per sensor (names.SENSORS order): (its link's name, rays as ray_segments gives them,
    in the link's own frame). The engines cast from the links: the simulator's URDFs
    carry no sensor links (a fixed link cost Bullet ~1 us a step each, urdf/README.md)."""
    out = []
    for (link, origin, pitch), rays in zip(frames(model), ray_segments(model)):
        out.append((link, [(_in_link(a, origin, pitch), _in_link(b, origin, pitch))
                           for a, b in rays]))
    return out


def pose_in_link(model, sensor):
    """A sensor frame's pose in its link's frame: (link, xyz, quaternion xyzw)."""
    link, origin, pitch = frames(model)[names.SENSORS.index(sensor)]
    return link, origin, (0.0, math.sin(0.5 * pitch), 0.0, math.cos(0.5 * pitch))


def distance_from_fraction(fraction):
    """Distance from the face for a ray hit at ``fraction`` of RAY_LENGTH, m (>= 0)."""
    return max(fraction * RAY_LENGTH - P.PROXIMITY_RAY_INSET, 0.0)


def first_hits(starts, ends, triangles):
    """Per ray from ``starts[i]`` to ``ends[i]`` (k x 3), the fraction of its length at
    which it first meets one of ``triangles`` (n x 3 x 3), inf where it meets none
    (Moller-Trumbore, both faces). For meshes an engine's own ray cast misses."""
    starts, ends = np.asarray(starts, float), np.asarray(ends, float)
    out = np.full(len(starts), math.inf)
    if not len(triangles):
        return out
    v0 = triangles[:, 0]
    e1, e2 = triangles[:, 1] - v0, triangles[:, 2] - v0
    d = (ends - starts)[:, None, :]  # k x 1 x 3
    p = np.cross(d, e2)  # k x n x 3
    det = np.einsum("ij,kij->ki", e1, p)
    ok = np.abs(det) > 1e-15
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = starts[:, None, :] - v0  # k x n x 3
    u = np.einsum("kij,kij->ki", s, p) * inv
    q = np.cross(s, e1)
    v = np.einsum("kj,kij->ki", d[:, 0], q) * inv
    t = np.einsum("ij,kij->ki", e2, q) * inv
    hit = ok & (u >= 0.0) & (v >= 0.0) & (u + v <= 1.0) & (t >= 0.0) & (t <= 1.0)
    t = np.where(hit, t, math.inf)
    return t.min(axis=1)
