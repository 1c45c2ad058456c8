"""The mounts as the model describes them: their names, joints, links and travel.

What carries the gripper moves it (sake_sim.mounts); what the URDF builder, the
engines and the ROS shell need to know about a mount, its name and its joints,
is here, below all of them. The KUKA iiwa's description is in model.arm.
"""
import collections

from sake_sim.gripper import params as P
from sake_sim.gripper.params import PREFIX

MOUNTS = ("lift", "gantry", "iiwa")
DEFAULT_MOUNT = "lift"
#: The mounts that are arms: the engines move their joints as prescribed (exactly
#: as commanded, sake_sim.backends.prescribed) and hold the gripper as a body of its
#: own on the flange; the Cartesian mounts are joints of the gripper's body.
ARMS = ("iiwa",)


def check_mount(name):
    if name not in MOUNTS:
        raise ValueError("unknown mount %r; choose one of: %s" % (name, ", ".join(MOUNTS)))
    return name


#: The root link of a Cartesian mount, welded to the world at the scene's mount height.
MOUNT_LINK = PREFIX + "_ezgripper_mount"
LIFT_JOINT = PREFIX + "_ezgripper_lift"
GANTRY_X_JOINT = PREFIX + "_ezgripper_gantry_x"
GANTRY_Y_JOINT = PREFIX + "_ezgripper_gantry_y"
#: The gantry's carriages: x carries y, y carries the lift.
GANTRY_X_LINK = PREFIX + "_ezgripper_gantry_x_carriage"
GANTRY_Y_LINK = PREFIX + "_ezgripper_gantry_y_carriage"
#: Travel of the gantry's x and y axes from the start, m. CHOSEN: the lift's
#: +-0.5 m, a table top's reach around the object.
GANTRY_TRAVEL = 0.5
#: Mass of each gantry carriage, kg. CHOSEN: light against the axes' force
#: (LIFT_FORCE), so the palm's moves are the servo's, not the carriages'.
GANTRY_CARRIAGE_MASS = 0.1

AXIS_NAMES = ("x", "y", "z")
#: The index of world z, the lift's axis.
VERTICAL = 2

#: One prismatic axis: its joint, which world axis it moves the palm along
#: (0 x, 1 y, 2 z), its travel (m), speed (m/s) and force (N) limits.
Axis = collections.namedtuple("Axis", "joint index lower upper speed force")

LIFT = Axis(LIFT_JOINT, VERTICAL, P.LIFT_LOWER, P.LIFT_UPPER, P.LIFT_SPEED, P.LIFT_FORCE)
GANTRY_X = Axis(GANTRY_X_JOINT, 0, -GANTRY_TRAVEL, GANTRY_TRAVEL, P.LIFT_SPEED, P.LIFT_FORCE)
GANTRY_Y = Axis(GANTRY_Y_JOINT, 1, -GANTRY_TRAVEL, GANTRY_TRAVEL, P.LIFT_SPEED, P.LIFT_FORCE)
#: The axes of each Cartesian mount, from the root down to the palm.
AXES = {"lift": (LIFT,), "gantry": (GANTRY_X, GANTRY_Y, LIFT)}

