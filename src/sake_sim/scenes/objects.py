"""Graspable objects and scenes, engine-free descriptions.

YCB sizes and masses from Calli et al. 2015 (via HW). Every object stands on
the floor centred under the gripper; a seed adds a small random offset.
"""
import random

from sake_sim.gripper import params as P

#: Palm depth along its approach axis (palm x extent), m. HW.
PALM_DEPTH = P.PALM_EXTENT[0][1]
#: Knuckle to fingertip, m (joint offset plus the tip box), with a margin.
FINGER_REACH = P.TIP_JOINT_XYZ[0] + P.TIP_LINK_EXTENT[0][1] + 0.02


class ObjectSpec:
    """A primitive (``box``, ``cylinder``, ``sphere``) or a URDF file.

    ``size``: box (x, y, z) / cylinder (diameter, height) / sphere (diameter,), m.
    The gripper's fingers close along world y.
    """

    __slots__ = ("name", "shape", "size", "mass", "urdf", "rgba")

    def __init__(self, name, shape, size=(), mass=0.1, urdf=None, rgba=(0.8, 0.3, 0.2, 1.0)):
        self.name, self.shape, self.size, self.mass = name, shape, tuple(size), mass
        self.urdf, self.rgba = urdf, rgba

    @property
    def height(self):
        if self.shape == "box":
            return self.size[2]
        if self.shape == "cylinder":
            return self.size[1]
        if self.shape == "sphere":
            return self.size[0]
        return 0.06  # URDF objects: assume a small object (pybullet_data's are ~5 cm)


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


class Scene:
    """A floor, objects, and where the gripper hangs."""

    def __init__(self, objects=(), position_noise=0.0, mount_height=None,
                 palm_clearance=P.PALM_CLEARANCE):
        self.objects = list(objects)
        self.position_noise = position_noise  # m, max |offset| in x and y per seed
        # With nothing to grasp, hang high enough that the closed fingers clear the floor.
        tallest = max([o.height for o in self.objects] or [FINGER_REACH])
        #: World z of the lift's zero: the palm face palm_clearance above the tallest object.
        self.mount_height = (mount_height if mount_height is not None
                             else tallest + palm_clearance + PALM_DEPTH)

    def placements(self, seed):
        """World (x, y, z) of each object's centre for a seed (seed 0 = no offset)."""
        rng = random.Random(seed)
        out = []
        for o in self.objects:
            dx = dy = 0.0
            if seed and self.position_noise:
                dx = rng.uniform(-self.position_noise, self.position_noise)
                dy = rng.uniform(-self.position_noise, self.position_noise)
            out.append((dx, dy, 0.5 * o.height))
        return out


def object_names():
    return sorted(YCB)


def scene_for(name, position_noise=0.0, palm_clearance=P.PALM_CLEARANCE):
    """The scene named on the command line: a YCB object, ``empty``, or a URDF path."""
    if not (0.0 <= palm_clearance < 0.5):
        raise ValueError("palm clearance must be in [0, 0.5) m, got %r" % (palm_clearance,))
    if name in (None, "", "empty", "none"):
        return Scene([], position_noise)
    if name in YCB:
        return Scene([YCB[name]], position_noise, palm_clearance=palm_clearance)
    if name.endswith(".urdf"):
        return Scene([ObjectSpec(name.rsplit("/", 1)[-1][:-5], "urdf", urdf=name)], position_noise,
                     palm_clearance=palm_clearance)
    raise ValueError("unknown object %r; choose one of: %s, empty, or a path to a .urdf"
                     % (name, ", ".join(object_names())))


def lowest_lift(scene):
    """Lift height (m, negative: down) at which the palm's face reaches the floor: the
    scene's mount height is the world z of the lift's zero, the face is PALM_DEPTH below it."""
    return PALM_DEPTH - scene.mount_height
