"""Where the proximity sensors' rays are, in each sensor's own frame (engine-free).

A sensor frame sits at the centre of a link's inner face with x along the face
normal and z along the link (URDF rpy 0 pi/2 0). Each sensor is a row of rays
along the face (PROXIMITY_RAY_FRACTIONS), starting PROXIMITY_RAY_INSET inside the
face so a touching object is still seen, reaching PROXIMITY_RANGE out of it.
"""
from sake_sim.gripper import params as P
from sake_sim.model import names

#: Length of every ray, m; a hit at fraction f is f * RAY_LENGTH - INSET from the face.
RAY_LENGTH = P.PROXIMITY_RANGE + P.PROXIMITY_RAY_INSET


def ray_segments():
    """Per sensor (names.SENSORS order): a list of ((x, y, z) start, (x, y, z) end)."""
    out = []
    for _finger in names.FINGERS:
        for segment in names.SEGMENTS:
            extent = P.BASE_LINK_EXTENT if segment == "base" else P.TIP_LINK_EXTENT
            length = extent[0][1] - extent[0][0]
            rays = []
            for frac in P.PROXIMITY_RAY_FRACTIONS:
                along = (frac - 0.5) * length
                rays.append(((-P.PROXIMITY_RAY_INSET, 0.0, along),
                             (P.PROXIMITY_RANGE, 0.0, along)))
            out.append(rays)
    return out


def distance_from_fraction(fraction):
    """Distance from the face for a ray hit at ``fraction`` of RAY_LENGTH, m (>= 0)."""
    return max(fraction * RAY_LENGTH - P.PROXIMITY_RAY_INSET, 0.0)
