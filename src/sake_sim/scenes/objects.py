"""Graspable objects and scenes, engine-free descriptions.

YCB sizes and masses from Calli et al. 2015 (via HW). Every object stands on
the floor by its own collision extent (a URDF's parsed from its collision
geometry), at its scene position and yaw (default: centred under the gripper);
a seed adds a small random offset and turn. A scene file (YAML) lists several
objects with their poses (:mod:`sake_sim.scenes.scene_file`).
"""
import math
import os
import random

from sake_sim.gripper import params as P
from sake_sim.scenes import validate
from sake_sim.scenes.extent import urdf_extent

#: Palm depth along its approach axis (palm x extent), m. HW.
PALM_DEPTH = P.PALM_EXTENT[0][1]
#: Knuckle to fingertip, m (joint offset plus the tip box), with a margin.
FINGER_REACH = P.TIP_JOINT_XYZ[0] + P.TIP_LINK_EXTENT[0][1] + 0.02


class ObjectSpec:
    """A primitive (``box``, ``cylinder``, ``sphere``) or a URDF file.

    ``size``: box (x, y, z) / cylinder (diameter, height) / sphere (diameter,), m.
    The gripper's fingers close along world y.
    """

    __slots__ = ("name", "shape", "size", "mass", "urdf", "rgba", "fixed")

    def __init__(self, name, shape, size=(), mass=0.1, urdf=None, rgba=(0.8, 0.3, 0.2, 1.0),
                 fixed=False):
        self.name, self.shape, self.size, self.mass = name, shape, tuple(size), mass
        self.urdf, self.rgba = urdf, rgba
        self.fixed = fixed  # welded where it is placed (a test fixture: it cannot be pushed)

    def renamed(self, name):
        return ObjectSpec(name, self.shape, self.size, self.mass, self.urdf, self.rgba)

    @property
    def extent(self):
        """Collision extent in the object's own frame, ((xmin, xmax), (ymin, ymax),
        (zmin, zmax)), m (a URDF's: its root link's frame, all fixed links)."""
        if self.shape == "urdf":
            return urdf_extent(self.urdf)
        if self.shape == "box":
            half = [0.5 * s for s in self.size]
        elif self.shape == "cylinder":
            half = [0.5 * self.size[0], 0.5 * self.size[0], 0.5 * self.size[1]]
        elif self.shape == "sphere":
            half = [0.5 * self.size[0]] * 3
        else:
            raise ValueError("unknown shape %r" % self.shape)
        return tuple((-h, h) for h in half)

    @property
    def height(self):
        (_, _), (_, _), (z0, z1) = self.extent
        return z1 - z0


_MM = 0.001
#: The YCB primitives of HW; boxes are (x, y, z) with the narrow side along y,
#: the closing direction, standing on their longest side.
YCB = {
    "soup_can": ObjectSpec("soup_can", "cylinder", (66 * _MM, 101 * _MM), 0.349, rgba=(0.8, 0.1, 0.1, 1)),
    "coffee_can": ObjectSpec("coffee_can", "cylinder", (102 * _MM, 139 * _MM), 0.414, rgba=(0.1, 0.2, 0.6, 1)),
    "cracker_box": ObjectSpec("cracker_box", "box", (158 * _MM, 60 * _MM, 210 * _MM), 0.411, rgba=(0.9, 0.7, 0.1, 1)),
    "sugar_box": ObjectSpec("sugar_box", "box", (89 * _MM, 38 * _MM, 175 * _MM), 0.514, rgba=(0.9, 0.9, 0.6, 1)),
    "mustard_bottle": ObjectSpec("mustard_bottle", "box", (95 * _MM, 58 * _MM, 190 * _MM), 0.603, rgba=(0.95, 0.85, 0.1, 1)),
    "tennis_ball": ObjectSpec("tennis_ball", "sphere", (64.7 * _MM,), 0.056, rgba=(0.8, 0.9, 0.2, 1)),
    "baseball": ObjectSpec("baseball", "sphere", (75 * _MM,), 0.148, rgba=(0.95, 0.95, 0.9, 1)),
    "foam_brick": ObjectSpec("foam_brick", "box", (75 * _MM, 50 * _MM, 50 * _MM), 0.028, rgba=(0.8, 0.2, 0.2, 1)),
    "wood_block": ObjectSpec("wood_block", "box", (85 * _MM, 85 * _MM, 200 * _MM), 0.729, rgba=(0.7, 0.5, 0.3, 1)),
}


def yaw_quaternion(yaw):
    """(x, y, z, w) of a turn by ``yaw`` rad about world z."""
    return (0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw))


class Scene:
    """A floor, objects at their poses, and where the gripper hangs.

    ``poses``: per object its nominal (x, y, yaw), m and rad: where the centre of
    its collision extent stands on the floor and its turn about z (default: all
    centred under the gripper, yaw 0). ``position_noise`` (m) and ``yaw_noise``
    (rad) bound a seed's uniform random offsets (seed 0: none).
    """

    def __init__(self, objects=(), position_noise=0.0, mount_height=None,
                 palm_clearance=P.PALM_CLEARANCE, poses=None, yaw_noise=0.0, table=None,
                 target=None):
        self.objects = list(objects)
        #: A fixed table, or None: objects whose nominal centre is over its top stand on it.
        self.table = table
        self.position_noise = position_noise  # m, max |offset| in x and y per seed
        self.yaw_noise = yaw_noise  # rad, max |turn| per seed
        self.poses = [tuple(p) for p in poses] if poses is not None else [(0.0, 0.0, 0.0)] * len(
            self.objects)
        if len(self.poses) != len(self.objects):
            raise ValueError("one pose per object: %d poses for %d objects"
                             % (len(self.poses), len(self.objects)))
        #: The object the gripper is to grasp (its name; the first object by default,
        #: None in an empty scene) and where the palm starts over the floor (x, y), m:
        #: over the target's nominal place.
        self.target = self._target(target)
        self.start = (next(p[:2] for o, p in zip(self.objects, self.poses)
                           if o.name == self.target) if self.target else (0.0, 0.0))
        self.palm_clearance = palm_clearance
        #: World z of the lift's zero: the palm face palm_clearance above the tallest top
        #: under the palm's footprint at the start (tallest_under_palm).
        self.mount_height = (mount_height if mount_height is not None
                             else self.tallest_under_palm() + palm_clearance + PALM_DEPTH)

    def _target(self, name):
        if name is None:
            return self.objects[0].name if self.objects else None
        names = [o.name for o in self.objects]
        if name not in names:
            raise ValueError("target %r is not an object of the scene; its objects: %s"
                             % (name, ", ".join(names) or "none"))
        return name

    def tallest_under_palm(self):
        """The highest top among the objects whose footprint meets the palm's
        (PALM_FOOTPRINT) over the start, m: the target's, or a taller neighbour's that
        the palm would come down on (a mount's path to the start is clear: the lift and
        the gantry move straight along their axes, the arm comes down from above). With
        nothing under the palm, high enough that the closed fingers clear the surface."""
        palm = palm_footprint(self.start)
        tops = [self.surface_under(x, y) + o.height
                for o, (x, y, yaw) in zip(self.objects, self.poses)
                if o.name == self.target or validate.footprint(o, x, y, yaw).overlaps(palm)]
        return max(tops or [self.surface_under(*self.start) + FINGER_REACH])

    def surface_under(self, x, y):
        """Height of what an object at (x, y) stands on: the table's top or the floor, m."""
        t = self.table
        if t is not None and abs(x - t.position[0]) <= 0.5 * t.size[0] \
                and abs(y - t.position[1]) <= 0.5 * t.size[1]:
            return t.size[2]
        return 0.0

    def placements(self, seed):
        """World pose ((x, y, z), (qx, qy, qz, qw)) of each object's own frame for a seed
        (seed 0 = no offset): its collision extent's bottom on the floor, the extent's
        centre at the pose's x-y, turned by the pose's yaw."""
        rng = random.Random(seed)
        out = []
        for o, (x, y, yaw) in zip(self.objects, self.poses):
            surface = self.surface_under(x, y)  # by the nominal place: noise stays on it
            if seed and self.position_noise:
                x += rng.uniform(-self.position_noise, self.position_noise)
                y += rng.uniform(-self.position_noise, self.position_noise)
            if seed and self.yaw_noise:
                yaw += rng.uniform(-self.yaw_noise, self.yaw_noise)
            (x0, x1), (y0, y1), (z0, _) = o.extent
            cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)  # the extent's centre, object frame
            c, s = math.cos(yaw), math.sin(yaw)
            out.append(((x - (c * cx - s * cy), y - (s * cx + c * cy), surface - z0),
                        yaw_quaternion(yaw)))
        return out


def object_names():
    return sorted(YCB)


def check_clearance(palm_clearance):
    if not (0.0 <= palm_clearance < 0.5):
        raise ValueError("palm clearance must be in [0, 0.5) m, got %r" % (palm_clearance,))


def object_spec(name, base_dir=None):
    """A YCB object by name, or a URDF object by path (checked: it exists and parses)."""
    if name in YCB:
        return YCB[name]
    if isinstance(name, str) and name.endswith(".urdf"):
        path = name if base_dir is None else os.path.join(base_dir, name)
        if not os.path.isfile(path):
            raise ValueError("object file %s does not exist" % path)
        validate.check_urdf(path)  # a bad field is named before the extent is computed
        spec = ObjectSpec(os.path.basename(path)[:-5], "urdf", urdf=os.path.abspath(path))
        spec.extent  # noqa: B018 -- parse now: a broken file is an error before anything starts
        return spec
    raise ValueError("unknown object %r; choose one of: %s, empty, or a path to a .urdf"
                     % (name, ", ".join(object_names())))


class Table:
    """A fixed box standing on the floor: ``size`` (x, y, z) m, its centre at ``position``
    (x, y) m. The engines make it a static body beside the floor."""

    __slots__ = ("size", "position")
    #: How pictures and RViz draw it (wood). CHOSEN.
    rgba = (0.6, 0.45, 0.3, 1.0)

    def __init__(self, size, position=(0.0, 0.0)):
        self.size, self.position = tuple(size), tuple(position)

    @property
    def centre(self):
        return (self.position[0], self.position[1], 0.5 * self.size[2])


def lowest_lift(scene):
    """Lift height (m, negative: down) at which the palm's face reaches the surface under
    the palm's start (the floor, or the table's top): the scene's mount height is the world
    z of the lift's zero, the face is PALM_DEPTH below it."""
    return PALM_DEPTH - scene.mount_height + scene.surface_under(*scene.start)


#: What the palm covers over the floor at its start, about the point its fingers close
#: on, ((x0, x1), (y0, y1)) m in the world: the palm's extent across its approach (the
#: mounts hold its x down and its y, the fingers' axis, along world y, so world x is the
#: palm's z; the open fingers hang inside it).
PALM_FOOTPRINT = (tuple(P.PALM_EXTENT[2]), tuple(P.PALM_EXTENT[1]))


def palm_footprint(start):
    (x0, x1), (y0, y1) = PALM_FOOTPRINT
    x, y = start
    return validate.Footprint((x + 0.5 * (x0 + x1), y + 0.5 * (y0 + y1)), corners=[
        (x + x0, y + y0), (x + x1, y + y0), (x + x1, y + y1), (x + x0, y + y1)])
