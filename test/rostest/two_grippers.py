#!/usr/bin/env python3
"""Several names in ~grippers give several independent simulated grippers."""
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from control_msgs.msg import GripperCommand, GripperCommandAction, GripperCommandGoal
from diagnostic_msgs.msg import DiagnosticArray

from rostest_helpers import JointWatcher


class TwoGrippers(unittest.TestCase):
    def test_independent_grippers(self):
        rospy.init_node("two_grippers")
        left = actionlib.SimpleActionClient("/ezgripper/left", GripperCommandAction)
        right = actionlib.SimpleActionClient("/ezgripper/right", GripperCommandAction)
        self.assertTrue(left.wait_for_server(rospy.Duration(60)))
        self.assertTrue(right.wait_for_server(rospy.Duration(60)))
        for name in ("left", "right"):
            rospy.wait_for_service("/ezgripper/%s/calibrate" % name, timeout=10)
        joints = JointWatcher()
        msg = joints.wait()
        self.assertIn("left/left_ezgripper_knuckle_palm_L1_1", msg.name)
        self.assertIn("right/left_ezgripper_knuckle_palm_L1_1", msg.name)
        left.send_goal_and_wait(GripperCommandGoal(command=GripperCommand(0.0, 100.0)),
                                execute_timeout=rospy.Duration(20))
        self.assertEqual(left.get_state(), GoalStatus.SUCCEEDED)
        msg = joints.wait()
        pos = dict(zip(msg.name, msg.position))
        self.assertGreater(pos["left/left_ezgripper_knuckle_palm_L1_1"], 0.5)  # left closed
        self.assertLess(pos["right/left_ezgripper_knuckle_palm_L1_1"], 0.05)  # right untouched
        diag = rospy.wait_for_message("/diagnostics", DiagnosticArray, timeout=10)
        names = {s.name for s in diag.status}
        self.assertEqual(names, {"Gripper 'left' servo 1", "Gripper 'right' servo 2"})


if __name__ == "__main__":
    rostest.rosrun("sake_sim", "two_grippers", TwoGrippers)
