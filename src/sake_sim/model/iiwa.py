"""The KUKA LBR iiwa 14 R820 as the model describes it: names, KUKA's limits, where it stands.

The URDF builder (model.arm), the engines, the arm's motion (sake_sim.mounts.iiwa)
and the ROS shell all read the arm's joints and limits from here.
"""
import math

#: Joint and link names as the ROS iiwa stacks name them (iiwa_stack's
#: iiwa_description, robot name "iiwa": iiwa_joint_1 .. iiwa_joint_7, iiwa_link_0 ..).
ROBOT = "iiwa"
JOINTS = tuple("%s_joint_%d" % (ROBOT, i) for i in range(1, 8))
LINKS = tuple("%s_link_%d" % (ROBOT, i) for i in range(8))
#: Joint speed limits, rad/s: KUKA, "LBR iiwa 7 R800, LBR iiwa 14 R820 Specification",
#: section 4.3.2 Axis data, LBR iiwa 14 R820: A1 85, A2 85, A3 100, A4 75, A5 130,
#: A6 135, A7 135 deg/s (also KUKA's LBR iiwa brochure, p. 30; drake's iiwa_constants.cc).
JOINT_SPEED_LIMITS = tuple(math.radians(d) for d in (85.0, 85.0, 100.0, 75.0, 130.0, 135.0,
                                                     135.0))
#: Joint torque limits, N m: the same table, max. torque A1 320, A2 320, A3 176, A4 176,
#: A5 110, A6 40, A7 40.
JOINT_TORQUE_LIMITS = (320.0, 320.0, 176.0, 176.0, 110.0, 40.0, 40.0)
#: Link 7's frame to the media flange along its z, m (HW: 126 mm from A6 to the flange
#: in KUKA's dimension drawing, minus the model's 81 mm from A6 to link 7; drake's
#: iiwa14 URDF's iiwa_joint_ee at z 0.045).
FLANGE_OFFSET = 0.045
#: Where the arm's base stands, world m. CHOSEN: 0.55 m behind the scene's origin, so
#: the palm over an object at the origin has the wrist (A6) 0.55 m from the shoulder
#: (A2), well inside the 0.82 m between them, elbow up.
BASE_POSITION = (-0.55, 0.0, 0.0)
