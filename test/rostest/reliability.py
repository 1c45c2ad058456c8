#!/usr/bin/env python3
"""Reliability through a real master: every service call returns, every goal ends, a
wall-clock stamp does not block later goals, rejected goals report the measured
position, actionlib logs no uninitialized-handle errors, the node survives DART."""
import math
import threading
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalID, GoalStatus
from control_msgs.msg import GripperCommandActionGoal
from rosgraph_msgs.msg import Log
from std_msgs.msg import Float64
from std_srvs.srv import Empty

from rostest_helpers import ACTION, JointWatcher, action_client, connected, goal

class Reliability(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("reliability")
        cls.logs = []
        rospy.Subscriber("/rosout", Log, cls.logs.append, queue_size=1000)
        cls.client = action_client(ACTION)
        rospy.wait_for_service(ACTION + "/calibrate", timeout=60)
        cls.joints = JointWatcher()
        cls.joints.wait()
        cls.lift = connected(rospy.Publisher(ACTION + "/lift", Float64, queue_size=1,
                                             latch=True))

    def send(self, position, effort, timeout=30.0):
        self.client.send_goal(goal(position, effort))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(timeout)), "no result")
        return self.client.get_state(), self.client.get_result()

    def test_1_overlapping_calibrations_all_return(self):
        done = []

        def call():
            rospy.ServiceProxy(ACTION + "/calibrate", Empty)()
            done.append(rospy.Time.now())

        threads = [threading.Thread(target=call) for _ in range(3)]
        for t in threads:
            t.start()
            rospy.sleep(0.3)
        for t in threads:
            t.join(timeout=60.0)
        self.assertEqual(len(done), 3, "a calibrate call never returned")

    def test_6_a_future_stamped_goal_does_not_block_later_goals(self):
        raw = connected(rospy.Publisher(ACTION + "/goal", GripperCommandActionGoal,
                                        queue_size=1))
        msg = GripperCommandActionGoal()
        msg.goal_id.id = "wall-clock-goal"
        msg.goal_id.stamp = rospy.Time.from_sec(1.8e9)
        msg.goal = goal(100.0, 50.0)
        raw.publish(msg)
        rospy.sleep(1.0)
        state, _ = self.send(100.0, 100.0)
        self.assertEqual(state, GoalStatus.SUCCEEDED)  # was RECALLED before the fix
        state, _ = self.send(50.0, 100.0)
        self.assertEqual(state, GoalStatus.SUCCEEDED)
        warned = [l.msg for l in self.logs if "goal from" in l.msg
                  and "is it using /use_sim_time?" in l.msg]
        self.assertEqual(len(warned), 1, warned)
        self.assertIn("/reliability", warned[0])

    def test_7_a_future_stamped_cancel_does_not_shut_out_later_goals(self):
        """actionlib recalls every goal stamped before the newest cancel's stamp: a cancel
        stamped in 2027 (rostopic pub's GoalID on wall time) would recall every goal."""
        cancel = connected(rospy.Publisher(ACTION + "/cancel", GoalID, queue_size=1))
        cancel.publish(GoalID(stamp=rospy.Time(1800000000), id="x"))
        rospy.sleep(1.0)
        for position in (100.0, 50.0, 100.0):
            state, _ = self.send(position, 100.0)
            self.assertEqual(state, GoalStatus.SUCCEEDED, self.client.get_goal_status_text())
        warned = [l.msg for l in self.logs if "cancel from" in l.msg
                  and "is it using /use_sim_time?" in l.msg]
        self.assertEqual(len(warned), 1, warned)

    def test_3_a_rejected_goal_reports_the_measured_position(self):
        self.send(100.0, 100.0)
        state, result = self.send(float("nan"), 100.0)
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertTrue(math.isfinite(result.position))
        self.assertAlmostEqual(result.position, 100.0, delta=3.0)  # measured: open

    def test_4_cancels_of_unknown_ids_log_no_actionlib_errors(self):
        cancel = connected(rospy.Publisher(ACTION + "/cancel", GoalID, queue_size=10))
        for k in range(5):
            cancel.publish(GoalID(id="nobody-%d" % k))
            rospy.sleep(0.05)
            cancel.publish(GoalID())  # cancel everything
            rospy.sleep(0.05)
        state, _ = self.send(100.0, 100.0)
        self.assertEqual(state, GoalStatus.SUCCEEDED)
        rospy.sleep(1.0)
        bad = [l.msg for l in self.logs if "uninitialized ServerGoalHandle" in l.msg]
        self.assertEqual(bad, [])

    def test_5_the_dart_sequence_of_the_issue_keeps_the_node_serving(self):
        """Close, lift -0.1, open, close: DART diverged and the node died."""
        self.send(0.0, 100.0)
        self.lift.publish(Float64(-0.1))
        rospy.sleep(3.0)
        for position in (100.0, 0.0, 100.0):
            state, result = self.send(position, 100.0)
            self.assertIn(state, (GoalStatus.SUCCEEDED, GoalStatus.ABORTED))
        self.lift.publish(Float64(0.1))
        rospy.sleep(3.0)
        state, result = self.send(100.0, 100.0)
        self.assertEqual(state, GoalStatus.SUCCEEDED)
        self.assertGreater(result.position, 90.0)  # it opens again
        lift = self.joints.wait()
        z = lift.position[lift.name.index("left_ezgripper_lift")] if "left_ezgripper_lift" in \
            lift.name else None
        if z is not None:
            self.assertGreater(z, -0.02)  # the lift stopped on the can (was -0.1)


if __name__ == "__main__":
    rostest.rosrun("sake_sim", "reliability", Reliability)
