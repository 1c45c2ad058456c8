#!/usr/bin/env python3
"""A client written the way SAKE's own client library is written, run unchanged.

It waits for the action and the calibrate service with no timeout, then uses
send_goal_and_wait (no timeout) for: open, calibrate, open, hard close, open,
soft close, open. The node calibrates at startup, so the action must appear
only after about 4 s of simulated time.
"""
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from control_msgs.msg import GripperCommand, GripperCommandAction, GripperCommandGoal
from std_srvs.srv import Empty


class Gripper:
    """The shape of SAKE's ezgripper_interface.Gripper (names and calls)."""

    def __init__(self, name):
        self.name = name
        self._client = actionlib.SimpleActionClient(name, GripperCommandAction)
        self._client.wait_for_server()
        rospy.wait_for_service(name + "/calibrate")
        self._calibrate_srv = rospy.ServiceProxy(name + "/calibrate", Empty)
        self.states = []

    def _send(self, position, effort):
        self._client.send_goal_and_wait(
            GripperCommandGoal(command=GripperCommand(position=position, max_effort=effort)))
        self.states.append(self._client.get_state())

    def calibrate(self):
        self._calibrate_srv()

    def open(self):
        self._send(100.0, 100.0)

    def hard_close(self):
        self._send(0.0, 100.0)

    def soft_close(self):
        self._send(0.0, 20.0)


class SakeStyleClient(unittest.TestCase):
    def test_sequence(self):
        rospy.init_node("sake_style_client")
        gripper = Gripper("ezgripper/main")
        t_ready = rospy.Time.now().to_sec()
        self.assertGreaterEqual(t_ready, 4.0)  # calibrated before advertising
        gripper.open()
        gripper.calibrate()
        gripper.open()
        gripper.hard_close()
        gripper.open()
        gripper.soft_close()
        gripper.open()
        self.assertEqual(gripper.states, [GoalStatus.SUCCEEDED] * 6)  # six moves


if __name__ == "__main__":
    rostest.rosrun("sake_sim", "sake_style_client", SakeStyleClient)
