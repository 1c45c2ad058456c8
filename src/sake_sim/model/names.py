"""Names of the gripper's links, joints and sensors (SAKE's URDF naming, HW)."""
from sake_sim.gripper.params import PREFIX

#: The two fingers, in SAKE's numbering (_1 at palm +y, _2 at palm -y).
FINGERS = ("1", "2")
SEGMENTS = ("base", "tip")  # L1 and L2

PALM_LINK = PREFIX + "_ezgripper_palm_link"
#: The frame of the objects' poses, and the parent of the model's root in tf: REP 105's
#: world frame (the engines' world: z up, the floor at z 0). An object cannot take it.
WORLD_FRAME = "world"
# What carries the palm names its own links and joints (sake_sim.mounts).


def joint_of(finger, segment):
    if segment == "base":
        return "%s_ezgripper_knuckle_palm_L1_%s" % (PREFIX, finger)
    return "%s_ezgripper_knuckle_L1_L2_%s" % (PREFIX, finger)


def link_of(finger, segment):
    return "%s_ezgripper_finger_%s_%s" % (PREFIX, "L1" if segment == "base" else "L2", finger)


def sensor_of(finger, segment):
    return "%s_ezgripper_prox_%s_%s" % (PREFIX, "L1" if segment == "base" else "L2", finger)


#: The four finger joints in the order used everywhere (state vectors, JointState):
#: base 1, tip 1, base 2, tip 2.
FINGER_JOINTS = tuple(joint_of(f, s) for f in FINGERS for s in SEGMENTS)
FINGER_LINKS = tuple(link_of(f, s) for f in FINGERS for s in SEGMENTS)
SENSORS = tuple(sensor_of(f, s) for f in FINGERS for s in SEGMENTS)
#: Indices of every proximity sensor in SENSORS (a sensor selection: all of them).
ALL_SENSORS = tuple(range(len(SENSORS)))
GRIPPER_LINKS = (PALM_LINK,) + FINGER_LINKS
