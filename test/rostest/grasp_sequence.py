#!/usr/bin/env python3
"""Grasp the soup can over ROS: close in torque mode, lift, hold, open; the node's
pause_physics stops sim time with a goal waiting; then reset_world puts the scene back."""
import time
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus, GoalStatusArray
from control_msgs.msg import GripperCommand, GripperCommandGoal
from geometry_msgs.msg import PoseStamped
from std_msgs.msg import Float64
from std_srvs.srv import Empty
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

from rostest_helpers import (ACTION, JointWatcher, action_client, connected, static_transforms,
                             wait_for_joint, wait_until_active)
from sake_sim.scenes.named import scene_for

LIFT_JOINT = "left_ezgripper_lift"
RESET = "/ezgripper/reset_world"  # the node's ~reset_world (sim.launch names it ezgripper)
PAUSE, UNPAUSE = "/ezgripper/pause_physics", "/ezgripper/unpause_physics"


class GraspSequence(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("grasp_sequence")
        cls.client = action_client(ACTION)
        cls.pose = None
        rospy.Subscriber(ACTION + "/objects/soup_can", PoseStamped, cls._on_pose, queue_size=5)
        cls.joints = JointWatcher()
        cls.joints.wait()
        while cls.pose is None and not rospy.is_shutdown():
            rospy.sleep(0.05)
        cls.start = cls.pose  # where the scene put the can
        cls.lift = connected(rospy.Publisher(ACTION + "/lift", Float64, queue_size=1,
                                             latch=True))

    @classmethod
    def _on_pose(cls, msg):
        cls.pose = msg.pose.position

    def send(self, position, effort):
        self.client.send_goal_and_wait(
            GripperCommandGoal(command=GripperCommand(position=position, max_effort=effort)),
            execute_timeout=rospy.Duration(20))
        return self.client.get_state(), self.client.get_result()

    def test_grasp_lift_hold_open(self):
        while self.pose is None and not rospy.is_shutdown():
            rospy.sleep(0.05)
        z0 = self.pose.z
        state, _ = self.send(100.0, 100.0)
        self.assertEqual(state, GoalStatus.SUCCEEDED)
        state, res = self.send(0.0, 100.0)  # torque-mode close on the can
        self.assertEqual(state, GoalStatus.SUCCEEDED)
        self.assertTrue(res.stalled)  # stopped on the object, short of closed
        self.lift.publish(Float64(0.10))
        # The lift's own time (a 10 cm minimum-jerk move at 0.2 m/s, ~0.95 s), not a
        # fixed sleep: an unpaced simulator runs on while the message travels.
        wait_for_joint(self.joints, LIFT_JOINT, lambda z: z > 0.099)
        rospy.sleep(0.2)
        self.assertGreater(self.pose.z - z0, 0.08)
        rospy.sleep(2.0)  # hold
        self.assertGreater(self.pose.z - z0, 0.08)
        self.assertLess(abs(self.pose.y), 0.02)  # still between the fingers
        self.assertLess(abs(self.pose.x), 0.02)
        state, _ = self.send(100.0, 100.0)
        self.assertEqual(state, GoalStatus.SUCCEEDED)
        rospy.sleep(1.0)
        self.assertLess(self.pose.z - z0, 0.02)  # released: back on the floor

    def test_pause_physics_stops_sim_time_and_the_goal_waits(self):
        """After the grasp test: paused, sim time stands (at 20x half a wall second would
        be 10 s of it), a close sent meanwhile waits, the servers' status goes on; unpaused,
        the close runs and succeeds. Pausing or unpausing twice does nothing more; a
        reset_world while paused acts and leaves the world paused."""
        for name in (PAUSE, UNPAUSE):
            rospy.wait_for_service(name, timeout=30)
        pause, unpause = rospy.ServiceProxy(PAUSE, Empty), rospy.ServiceProxy(UNPAUSE, Empty)
        pause()
        pause()
        time.sleep(0.3)  # wall time (rospy.sleep would wait for sim time): the last /clock in
        t0 = rospy.get_time()
        self.client.send_goal(GripperCommandGoal(command=GripperCommand(0.0, 100.0)))
        status = rospy.wait_for_message(ACTION + "/status", GoalStatusArray, 5)  # wall s
        time.sleep(0.5)
        self.assertEqual(rospy.get_time(), t0)
        self.assertEqual(rospy.wait_for_message(ACTION + "/status", GoalStatusArray, 5)
                         .header.stamp, status.header.stamp)  # stamped at the standing time
        self.assertIn(self.client.get_state(), (GoalStatus.PENDING, GoalStatus.ACTIVE))
        unpause()
        unpause()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(20)))
        self.assertEqual(self.client.get_state(), GoalStatus.SUCCEEDED)
        self.assertGreater(rospy.get_time(), t0)
        state, _ = self.send(100.0, 100.0)
        self.assertEqual(state, GoalStatus.SUCCEEDED)
        # reset_world acts while paused, and leaves the world paused
        rospy.wait_for_service(RESET, timeout=30)
        pause()
        time.sleep(0.3)
        t1 = rospy.get_time()
        rospy.ServiceProxy(RESET, Empty)()
        time.sleep(0.3)
        self.assertEqual(rospy.get_time(), t1)
        unpause()

    def test_reset_world_puts_the_scene_back(self):
        """After the grasp test: the palm 5 cm up, a slow close in flight; reset_world ends
        that goal ABORTED (saying why), takes the lift home, opens the fingers and puts
        the can back where the scene put it, the clock running on; the node serves on."""
        self.lift.publish(Float64(0.05))
        wait_for_joint(self.joints, LIFT_JOINT, lambda z: abs(z - 0.05) < 0.002)
        rospy.wait_for_service(RESET, timeout=30)  # before the goal, which an unpaced
        reset = rospy.ServiceProxy(RESET, Empty)  # node runs on while a client connects
        self.client.send_goal(GripperCommandGoal(command=GripperCommand(0.0, 10.0)))
        wait_until_active(self.client)
        t0 = rospy.get_time()
        reset()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(10)))
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        self.assertIn("reset_world", self.client.get_goal_status_text())
        wait_for_joint(self.joints, LIFT_JOINT, lambda z: abs(z) < 0.001)
        self.assertGreaterEqual(rospy.get_time(), t0)  # ROS time never went back
        end = rospy.Time.now() + rospy.Duration(5)  # the springs open the released fingers
        while max(self.joints.fingers()) >= 0.05 and rospy.Time.now() < end:
            rospy.sleep(0.05)
        self.assertLess(max(self.joints.fingers()), 0.05)
        rospy.sleep(0.2)
        for a, b in ((self.pose.x, self.start.x), (self.pose.y, self.start.y),
                     (self.pose.z, self.start.z)):
            self.assertAlmostEqual(a, b, delta=0.002)
        state, _ = self.send(100.0, 100.0)
        self.assertEqual(state, GoalStatus.SUCCEEDED)


    def test_the_world_frame_holds_the_lift_where_the_scene_stands_it(self):
        """tf's world -> the model's root (the node's /tf_static): the frame of the objects'
        poses meets the robot's, the lift's base over the origin at the scene's mount
        height."""
        root = static_transforms(("left_ezgripper_mount",))["left_ezgripper_mount"]
        self.assertEqual(root.header.frame_id, "world")
        p = root.transform.translation
        self.assertEqual((p.x, p.y), (0.0, 0.0))
        self.assertAlmostEqual(p.z, scene_for("soup_can").mount_height, places=9)
        self.assertGreater(p.z, self.pose.z)  # above the can's centre (its pose, world)
        # the can's own frame on /tf, where its pose topic puts it (the same period's
        # numbers through the relay), and its marker for RViz in that frame
        pose = rospy.wait_for_message(ACTION + "/objects/soup_can", PoseStamped, 10)
        can = None
        while can is None or can.header.stamp < pose.header.stamp:
            msg = rospy.wait_for_message("/tf", TFMessage, 10)
            can = next((t for t in msg.transforms if t.child_frame_id == "soup_can"), can)
        if can.header.stamp == pose.header.stamp:
            self.assertEqual(can.header.frame_id, "world")
            self.assertEqual(can.transform.translation.z, pose.pose.position.z)
        self.assertAlmostEqual(can.transform.translation.z, pose.pose.position.z, delta=1e-3)
        markers = rospy.wait_for_message(ACTION + "/objects/markers", MarkerArray, 10)
        marker = [m for m in markers.markers if m.header.frame_id == "soup_can"]
        self.assertEqual(len(marker), 1)
        self.assertEqual(marker[0].type, marker[0].CYLINDER)
        self.assertTrue(marker[0].frame_locked)


if __name__ == "__main__":
    rostest.rosrun("sake_sim", "grasp_sequence", GraspSequence)
