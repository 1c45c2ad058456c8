#!/usr/bin/env python3
"""Pick and place on the arm (launch/pick_place.launch): the soup can ends within 2 cm of
its target, upright within 10 deg, and the gripper opened."""
import math
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped

from rostest_helpers import JointWatcher
from sake_sim.ros.pick_place import PickPlace

TOPIC = "/ezgripper/main/objects/soup_can"


class PickPlaceCheck(unittest.TestCase):
    def test_the_can_is_carried_30_cm_and_set_down_upright(self):
        rospy.init_node("pick_place_check")
        joints = JointWatcher()
        start = rospy.wait_for_message(TOPIC, PoseStamped, 60).pose.position
        target = PickPlace("/ezgripper/main", "soup_can").run((0.0, 0.3, 0.0))
        # (0.1 mm: the can, read twice, may have settled by a micrometre in between)
        self.assertAlmostEqual(target[1] - start.y, 0.3, delta=1e-4)
        rospy.sleep(1.0)  # sim time: the can settles
        end = rospy.wait_for_message(TOPIC, PoseStamped, 30).pose
        miss = math.hypot(end.position.x - target[0], end.position.y - target[1])
        self.assertLess(miss, 0.02, "the can ended %.3f m from its target" % miss)
        q = end.orientation  # upright: its z axis within 10 deg of the world's
        tilt = math.degrees(math.acos(max(-1.0, min(1.0, 1.0 - 2.0 * (q.x * q.x + q.y * q.y)))))
        self.assertLess(tilt, 10.0)
        self.assertLess(abs(end.position.z - start.z), 0.01)  # on the floor
        msg = joints.wait()
        fingers = [msg.position[msg.name.index(n)] for n in msg.name if "knuckle" in n]
        self.assertEqual(len(fingers), 4)
        self.assertLess(max(fingers), 0.15)  # opened


if __name__ == "__main__":
    rostest.rosrun("sake_sim", "pick_place_check", PickPlaceCheck)
