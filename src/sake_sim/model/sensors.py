"""Where the proximity sensors' rays are, in each sensor's own frame (engine-free).

A sensor frame sits on a link's inner face (:func:`sake_sim.model.geometry.sensor_face`)
with x along the face's outward normal and z along the link. Each sensor is a row
of rays along the face (PROXIMITY_RAY_FRACTIONS), each starting PROXIMITY_RAY_INSET
inside the face under it, so a touching object is still seen, and reaching
PROXIMITY_RANGE out of it.
"""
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


def distance_from_fraction(fraction):
    """Distance from the face for a ray hit at ``fraction`` of RAY_LENGTH, m (>= 0)."""
    return max(fraction * RAY_LENGTH - P.PROXIMITY_RAY_INSET, 0.0)
