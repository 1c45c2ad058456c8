#!/usr/bin/env python3
"""Interface B (noetic-era driver): names, radians, feedback, the 3 s rule."""
import math
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from control_msgs.msg import (GripperCommand, GripperCommandActionFeedback,
                              GripperCommandActionGoal, GripperCommandActionResult,
                              GripperCommandGoal)
from std_srvs.srv import Empty
from tf2_msgs.msg import TFMessage

from rostest_helpers import JointWatcher, action_client

NS = "/ezgripper_single_mount"
ACTION = NS + "/ezgripper_controller/gripper_cmd"
CLOSED, OPEN = 0.27, -1.5707
FINGER_JOINTS = ["left_ezgripper_knuckle_palm_L1_1", "left_ezgripper_knuckle_L1_L2_1",
                 "left_ezgripper_knuckle_palm_L1_2", "left_ezgripper_knuckle_L1_L2_2"]
BASE_LINK = "left_ezgripper_finger_L1_1"


class NoeticContract(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("noetic_contract")
        cls.client = action_client(ACTION)
        rospy.wait_for_service(ACTION + "/calibrate", timeout=30)
        cls.joints = JointWatcher(NS + "/joint_states")
        cls.joints.wait()

    def send(self, position, effort):
        feedback = []
        self.client.send_goal(GripperCommandGoal(command=GripperCommand(position, effort)),
                              feedback_cb=feedback.append)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(20)))
        return self.client.get_state(), self.client.get_result(), feedback

    def test_1_joint_states(self):
        msg = self.joints.wait()
        self.assertEqual(msg.name, ["left_ezgripper_knuckle_palm_L1_1"])
        n0 = len(self.joints.stamps)
        rospy.sleep(1.0)
        stamps = self.joints.stamps[n0:]
        rate = (len(stamps) - 1) / (stamps[-1] - stamps[0])
        self.assertAlmostEqual(rate, 50.0, delta=3.0)

    def test_2_open_in_radians_with_feedback(self):
        state, res, feedback = self.send(OPEN, 1.0)
        self.assertEqual(state, GoalStatus.SUCCEEDED)
        self.assertLess(abs(res.position - OPEN), 0.1)
        self.assertLess(abs(self.joints.wait().position[0] - OPEN), 0.15)

    def test_3_grasp_stopped_by_the_object_aborts_after_3_s(self):
        self.send(OPEN, 1.0)
        # Sim-time bounds on the server's abort (its result's stamp). Not early: at least
        # 3 s after the client's clock just before sending. Not late: at most 3 s (plus a
        # step) after the server's first feedback, which it sends once the goal runs.
        # From the client's clock alone the goal's dispatch would count against the upper
        # bound: unpaced, a loaded machine's wall-time delay is whole seconds of sim.
        started, results = [], []
        subs = [rospy.Subscriber(ACTION + "/feedback", GripperCommandActionFeedback,
                                 lambda m: started.append(m.header.stamp)),
                rospy.Subscriber(ACTION + "/result", GripperCommandActionResult,
                                 lambda m: results.append(m.header.stamp))]
        ready = rospy.Time.now() + rospy.Duration(10.0)  # connected before the goal goes
        while min(sub.get_num_connections() for sub in subs) == 0 and rospy.Time.now() < ready:
            rospy.sleep(0.01)
        t0 = rospy.Time.now()
        state, res, feedback = self.send(CLOSED, 1.0)
        self.assertEqual(state, GoalStatus.ABORTED)  # the soup can stops the fingers
        self.assertIn("after 3.0 s", self.client.get_goal_status_text())
        end = rospy.Time.now() + rospy.Duration(5.0)
        while not results and rospy.Time.now() < end:
            rospy.sleep(0.05)
        for sub in subs:
            sub.unregister()
        self.assertGreaterEqual((results[-1] - t0).to_sec(), 3.0)
        late = (results[-1] - started[0]).to_sec()
        self.assertLess(late, 3.2, "abort %.2f s after the goal's first feedback" % late)
        self.assertGreater(len(feedback), 5)  # feedback while moving
        self.assertGreater(res.position, OPEN + 0.3)

    def test_5_malformed_goals_are_rejected_with_the_reason_and_the_measured_position(self):
        self.send(OPEN, 1.0)
        for bad in ((math.nan, 1.0), (0.0, math.inf), (-math.inf, 0.5)):
            state, res, _ = self.send(*bad)
            self.assertEqual(state, GoalStatus.ABORTED)
            self.assertIn("finite", self.client.get_goal_status_text())
            # where the fingers are, in B's radians: open, on the calibrated stroke
            self.assertAlmostEqual(res.position, OPEN, delta=0.1)
            self.assertFalse(res.reached_goal)
        state, res, _ = self.send(-5.0, 2.0)  # out of range: clamped onto the stroke (open)
        self.assertEqual(state, GoalStatus.SUCCEEDED)
        self.assertAlmostEqual(res.position, OPEN, delta=0.1)

    def test_6_the_fingers_tf_follows_the_goals_through_robot_state_publisher(self):
        """B's driver publishes its one knuckle joint; robot_state_publisher reads
        /joint_states, which carries every joint of the model on both interfaces."""
        full = JointWatcher("/joint_states")
        self.assertTrue(set(FINGER_JOINTS) <= set(full.wait().name))
        self.send(OPEN, 1.0)
        opened = self.base_link_tf()
        self.send(CLOSED, 1.0)  # the soup can stops the fingers: ABORTED after 3 s
        closed = self.base_link_tf()
        turned = abs(opened.w * closed.w + opened.x * closed.x + opened.y * closed.y
                     + opened.z * closed.z)
        self.assertLess(turned, math.cos(0.2 / 2))  # the base link turned > 0.2 rad
        self.send(OPEN, 1.0)

    def base_link_tf(self):
        """The newest rotation of finger 1's base link on /tf, sent after now."""
        now = rospy.Time.now()
        end = now + rospy.Duration(10.0)
        while rospy.Time.now() < end:
            msg = rospy.wait_for_message("/tf", TFMessage, 10)
            for t in msg.transforms:
                if t.child_frame_id == BASE_LINK and t.header.stamp >= now:
                    return t.transform.rotation
        raise AssertionError("no tf of %s from robot_state_publisher" % BASE_LINK)

    def test_4_topic_goal_as_the_shipped_shell_scripts_do(self):
        pub = rospy.Publisher(ACTION + "/goal", GripperCommandActionGoal, queue_size=1,
                              latch=True)
        msg = GripperCommandActionGoal()
        msg.goal.command.position, msg.goal.command.max_effort = OPEN, 0.5
        pub.publish(msg)
        end = rospy.Time.now() + rospy.Duration(10)
        while abs(self.joints.wait().position[0] - OPEN) > 0.15 and rospy.Time.now() < end:
            rospy.sleep(0.01)
        self.assertLess(abs(self.joints.wait().position[0] - OPEN), 0.15)
        rospy.ServiceProxy(ACTION + "/calibrate", Empty)()


if __name__ == "__main__":
    rostest.rosrun("sake_sim", "noetic_contract", NoeticContract)
