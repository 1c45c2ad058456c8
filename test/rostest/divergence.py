#!/usr/bin/env python3
"""Divergence recovery through a real master: a divergence (the object thrown at 900 m/s) ends the
goal in flight ABORTED with the cause, /diagnostics goes to ERROR with it, the world is
reset, sim time runs on, and the node keeps serving."""
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PoseStamped
from rosgraph_msgs.msg import Clock
from std_srvs.srv import Empty

from rostest_helpers import ACTION, JointWatcher, action_client, goal

class Divergence(unittest.TestCase):
    def test_a_divergence_aborts_the_goal_reports_and_recovers(self):
        rospy.init_node("divergence")
        client = action_client(ACTION)
        joints = JointWatcher()
        joints.wait()
        rospy.wait_for_service("/test/throw_object", timeout=60)
        throw = rospy.ServiceProxy("/test/throw_object", Empty)
        clock = []
        rospy.Subscriber("/clock", Clock, lambda m: clock.append(m.clock), queue_size=1)
        while not clock:
            rospy.rostime.wallsleep(0.01)
        # A slow close (10 %, ~7 s of sim time, as in driver_contract's test_09): at 100 %
        # the unpaced node could finish it (~1 s of sim, tens of wall ms on a fast host)
        # before the throw lands, and the goal would end SUCCEEDED, not in flight.
        client.send_goal(goal(0.0, 10.0))
        end = rospy.Time.now() + rospy.Duration(10)
        while sum(joints.fingers()) < 0.3 and rospy.Time.now() < end:
            rospy.sleep(0.01)
        before = clock[-1]
        throw()
        self.assertTrue(client.wait_for_result(rospy.Duration(20)))
        self.assertEqual(client.get_state(), GoalStatus.ABORTED)
        text = client.get_goal_status_text()
        self.assertIn("diverged", text)
        self.assertIn("soup_can", text)
        errors = []
        for _ in range(10):
            d = rospy.wait_for_message("/diagnostics", DiagnosticArray, timeout=10)
            errors += [s for s in d.status if s.level == DiagnosticStatus.ERROR]
            if errors:
                break
        self.assertTrue(errors, "no ERROR on /diagnostics")
        self.assertIn("diverged", errors[0].message)
        after = rospy.wait_for_message("/clock", Clock, timeout=10).clock
        self.assertGreaterEqual(after, before)  # the clock never went back
        can = rospy.wait_for_message(ACTION + "/objects/soup_can", PoseStamped, timeout=10)
        self.assertAlmostEqual(can.pose.position.z, 0.0505, delta=0.005)  # back on the floor
        client.send_goal(goal(0.0, 100.0))  # the node keeps serving
        self.assertTrue(client.wait_for_result(rospy.Duration(20)))
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED)
        client.send_goal(goal(100.0, 100.0))
        self.assertTrue(client.wait_for_result(rospy.Duration(20)))
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED)
        self.assertGreater(client.get_result().position, 90.0)


if __name__ == "__main__":
    rostest.rosrun("sake_sim", "divergence", Divergence)
