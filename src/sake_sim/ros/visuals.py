"""What RViz needs to draw the scene beside the robot: the objects and the table as markers.

The robot draws itself from ``robot_description`` and tf. The objects are not in it:
each object has a tf frame of its own (world -> <object name>, from the relay every
joint-state period), and its marker sits in that frame, ``frame_locked``, so it is sent
once (latched) and RViz moves it with the object. A primitive is drawn as itself; a
URDF object as the box of its collision extent, half transparent (its meshes stay the
engines' business). The table is a box in the world frame.
"""
from geometry_msgs.msg import Vector3
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

#: A URDF object's extent box is drawn this opaque. CHOSEN: the object inside is not drawn.
EXTENT_ALPHA = 0.5


def _marker(k, frame, shape, centre, size, rgba, stamp):
    m = Marker(ns="sake_sim", id=k, type=shape, action=Marker.ADD, frame_locked=True)
    m.header.frame_id, m.header.stamp = frame, stamp
    m.pose.position.x, m.pose.position.y, m.pose.position.z = centre
    m.pose.orientation.w = 1.0
    m.scale = Vector3(*size)
    m.color = ColorRGBA(*rgba)
    return m


def object_markers(scene, world_frame, stamp):
    """A MarkerArray of ``scene``'s objects (each in its own frame, named as the object)
    and its table (in ``world_frame``)."""
    markers = []
    for spec in scene.objects:
        centre, rgba = (0.0, 0.0, 0.0), spec.rgba  # a primitive: centred in its frame
        if spec.shape == "box":
            shape, size = Marker.CUBE, spec.size
        elif spec.shape == "cylinder":
            d, h = spec.size
            shape, size = Marker.CYLINDER, (d, d, h)
        elif spec.shape == "sphere":
            d = spec.size[0]
            shape, size = Marker.SPHERE, (d, d, d)
        else:  # a URDF: the box of its collision extent, in its root link's frame
            ext = spec.extent
            shape, size = Marker.CUBE, tuple(hi - lo for lo, hi in ext)
            centre = tuple(0.5 * (lo + hi) for lo, hi in ext)
            rgba = tuple(spec.rgba[:3]) + (EXTENT_ALPHA,)
        markers.append(_marker(len(markers), spec.name, shape, centre, size, rgba, stamp))
    if scene.table is not None:
        t = scene.table
        markers.append(_marker(len(markers), world_frame, Marker.CUBE, t.centre, t.size,
                               t.rgba, stamp))
    return MarkerArray(markers=markers)
