#!/usr/bin/env python3
"""The arm's FollowJointTrajectory server (mount:=iiwa): joint_trajectory_controller's
contract through a real actionlib client; the gripper's interface A beside it."""
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from control_msgs.msg import (FollowJointTrajectoryAction, FollowJointTrajectoryGoal,
                              FollowJointTrajectoryResult, GripperCommand, GripperCommandGoal,
                              JointTolerance, JointTrajectoryControllerState)
from std_srvs.srv import Empty
from tf2_msgs.msg import TFMessage
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from rostest_helpers import JointWatcher, action_client, static_transforms, wait_until_active
from sake_sim.model import iiwa

ACTION = "/iiwa/PositionJointInterface_trajectory_controller/follow_joint_trajectory"
STATE = "/iiwa/PositionJointInterface_trajectory_controller/state"
JOINTS = ["iiwa_joint_%d" % i for i in range(1, 8)]
R = FollowJointTrajectoryResult


class ArmContract(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("arm_contract")
        cls.arm = actionlib.SimpleActionClient(ACTION, FollowJointTrajectoryAction)
        assert cls.arm.wait_for_server(rospy.Duration(60))
        cls.joints = JointWatcher()
        msg = cls.joints.wait()
        cls.home = [msg.position[msg.name.index(j)] for j in JOINTS]  # the scene's start

    def arm_q(self, settle=0.5):
        """The arm's joints after ``settle`` s of sim time (the node runs unpaced: a
        joint_states message already received may be a few hundred ms old)."""
        rospy.sleep(settle)
        msg = self.joints.wait()
        return [msg.position[msg.name.index(j)] for j in JOINTS]

    def goal(self, points, names=JOINTS, path_tolerance=None, goal_tolerance=None,
             goal_time=0.0):
        traj = JointTrajectory(joint_names=list(names))
        for t, q in points:
            traj.points.append(JointTrajectoryPoint(positions=list(q),
                                                    time_from_start=rospy.Duration(t)))
        g = FollowJointTrajectoryGoal(trajectory=traj, goal_time_tolerance=rospy.Duration(goal_time))
        for name, tol in (path_tolerance or {}).items():
            g.path_tolerance.append(JointTolerance(name=name, position=tol))
        for name, tol in (goal_tolerance or {}).items():
            g.goal_tolerance.append(JointTolerance(name=name, position=tol))
        return g

    def run_goal(self, goal, timeout=30.0):
        self.arm.send_goal(goal)
        self.assertTrue(self.arm.wait_for_result(rospy.Duration(timeout)), "no result")
        return self.arm.get_state(), self.arm.get_result(), self.arm.get_goal_status_text()

    def moved(self, q, joint, delta):
        out = list(q)
        out[joint] += delta
        return out

    def test_1_names_description_and_state(self):
        msg = self.joints.wait()
        for j in JOINTS:
            self.assertIn(j, msg.name)
        self.assertIn('<robot name="ezgripper_on_iiwa">', rospy.get_param("/robot_description"))
        # tf through robot_state_publisher over the combined robot: the arm's joints and
        # the fingers move on /tf, the flange and the palm on it are on /tf_static
        moving = set()
        for _ in range(20):
            moving |= {t.child_frame_id for t in rospy.wait_for_message(
                "/tf", TFMessage, 30).transforms}
        self.assertTrue({"iiwa_link_%d" % i for i in range(1, 8)} <= moving, moving)
        self.assertIn("left_ezgripper_finger_L1_1", moving)
        static = static_transforms(("iiwa_link_ee", "left_ezgripper_palm_link", "iiwa_link_0"))
        base = static["iiwa_link_0"]  # the arm's base in the world of the objects' poses
        self.assertEqual(base.header.frame_id, "world")
        p = base.transform.translation
        for a, b in zip((p.x, p.y, p.z), iiwa.BASE_POSITION):
            self.assertAlmostEqual(a, b, places=9)
        self.assertEqual(base.transform.rotation.w, 1.0)
        state = rospy.wait_for_message(STATE, JointTrajectoryControllerState, 30)
        self.assertEqual(list(state.joint_names), JOINTS)
        self.assertEqual(len(state.actual.positions), 7)
        for a, d in zip(state.actual.positions, state.desired.positions):
            self.assertLess(abs(a - d), 0.01)  # holding its start

    def test_2_a_trajectory_is_followed_and_succeeds(self):
        q0 = self.arm_q()
        target = self.moved(self.moved(q0, 0, 0.3), 3, -0.2)
        mid = self.moved(self.moved(q0, 0, 0.15), 3, -0.1)
        state, result, _ = self.run_goal(self.goal([(1.0, mid), (2.0, target)],
                                                   path_tolerance={j: 0.05 for j in JOINTS}))
        self.assertEqual(state, GoalStatus.SUCCEEDED)
        self.assertEqual(result.error_code, R.SUCCESSFUL)
        for a, b in zip(self.arm_q(), target):
            self.assertLess(abs(a - b), 0.005)

    def test_3_bad_goals_are_rejected_with_a_clear_text(self):
        q0 = self.arm_q()
        cases = [
            (self.goal([(1.0, q0)], names=JOINTS[:6] + ["elbow"]), R.INVALID_JOINTS, "unknown"),
            (self.goal([(1.0, q0[:6])], names=JOINTS[:6]), R.INVALID_JOINTS, "missing"),
            (self.goal([(1.0, self.moved(q0, 2, float("nan")))]), R.INVALID_GOAL, "not finite"),
            (self.goal([(1.0, q0), (1.0, q0)]), R.INVALID_GOAL, "strictly increasing"),
            (self.goal([(2.0, q0), (1.0, q0)]), R.INVALID_GOAL, "strictly increasing"),
            (self.goal([(1.0, self.moved(q0, 1, 5.0))]), R.INVALID_GOAL, "outside its limits"),
            (self.goal([]), R.INVALID_GOAL, "no points"),
        ]
        for goal, code, words in cases:
            state, result, text = self.run_goal(goal, 10.0)
            self.assertEqual(state, GoalStatus.REJECTED, text)
            self.assertEqual(result.error_code, code, text)
            self.assertIn(words, result.error_string)
            self.assertIn(words, text)
        for a, b in zip(self.arm_q(), q0):
            self.assertLess(abs(a - b), 1e-3)  # nothing moved

    def test_4_a_path_tolerance_violation_aborts_and_the_arm_holds(self):
        q0 = self.arm_q()
        # 1.2 rad of A1 in 0.3 s: four times KUKA's 85 deg/s; the arm falls behind.
        goal = self.goal([(0.3, self.moved(q0, 0, 1.2))], path_tolerance={JOINTS[0]: 0.05})
        state, result, text = self.run_goal(goal)
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertEqual(result.error_code, R.PATH_TOLERANCE_VIOLATED)
        self.assertIn("iiwa_joint_1", result.error_string)
        here = self.arm_q()
        for a, b in zip(self.arm_q(1.0), here):
            self.assertLess(abs(a - b), 0.002)  # it holds

    def test_5_a_goal_not_reached_in_time_aborts(self):
        q0 = self.arm_q()
        goal = self.goal([(0.3, self.moved(q0, 0, -1.0))], goal_time=0.05)
        state, result, _ = self.run_goal(goal)
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertEqual(result.error_code, R.GOAL_TOLERANCE_VIOLATED)
        self.assertIn("goal_time_tolerance", result.error_string)

    def test_6_a_new_goal_preempts_the_running_one(self):
        q0 = self.arm_q()
        first = self.goal([(4.0, self.moved(q0, 0, 0.4))])
        # connected before the first goal: a client's connections take wall time, in
        # which an unpaced arm on a fast host could finish the first goal
        second_client = actionlib.SimpleActionClient(ACTION, FollowJointTrajectoryAction)
        self.assertTrue(second_client.wait_for_server(rospy.Duration(10)))
        self.arm.send_goal(first)
        rospy.sleep(1.0)
        wait_until_active(self.arm)
        second_client.send_goal(self.goal([(1.5, q0)]))
        self.assertTrue(self.arm.wait_for_result(rospy.Duration(10)))
        self.assertEqual(self.arm.get_state(), GoalStatus.PREEMPTED)
        self.assertIn("preempted", self.arm.get_result().error_string)
        self.assertTrue(second_client.wait_for_result(rospy.Duration(20)))
        self.assertEqual(second_client.get_state(), GoalStatus.SUCCEEDED)
        for a, b in zip(self.arm_q(), q0):
            self.assertLess(abs(a - b), 0.01)

    def test_7_cancel_holds_the_arm_where_it_is(self):
        q0 = self.arm_q()
        self.arm.send_goal(self.goal([(4.0, self.moved(q0, 0, 0.4))]))
        rospy.sleep(1.0)
        wait_until_active(self.arm)
        self.arm.cancel_goal()
        self.assertTrue(self.arm.wait_for_result(rospy.Duration(10)))
        self.assertEqual(self.arm.get_state(), GoalStatus.PREEMPTED)
        here = self.arm_q()
        self.assertGreater(abs(here[0] - q0[0]), 0.02)  # it had moved
        self.assertLess(abs(self.arm_q(1.0)[0] - here[0]), 0.002)  # and holds

    def test_8_it_keeps_serving_and_the_gripper_is_unchanged(self):
        q0 = self.arm_q()
        state, result, _ = self.run_goal(self.goal([(1.0, self.moved(q0, 5, 0.2))]))
        self.assertEqual(state, GoalStatus.SUCCEEDED)
        gripper = action_client("/ezgripper/main")
        gripper.send_goal(GripperCommandGoal(command=GripperCommand(0.0, 100.0)))
        self.assertTrue(gripper.wait_for_result(rospy.Duration(20)))
        self.assertEqual(gripper.get_state(), GoalStatus.SUCCEEDED)

    def test_9_reset_world_aborts_the_trajectory_and_takes_the_arm_home(self):
        q0 = self.arm_q()
        rospy.wait_for_service("/ezgripper/reset_world", timeout=30)  # before the goal,
        reset = rospy.ServiceProxy("/ezgripper/reset_world", Empty)  # as in test_6
        self.arm.send_goal(self.goal([(4.0, self.moved(q0, 0, 0.4))]))
        rospy.sleep(1.0)
        wait_until_active(self.arm)
        reset()
        self.assertTrue(self.arm.wait_for_result(rospy.Duration(10)))
        self.assertEqual(self.arm.get_state(), GoalStatus.ABORTED)
        self.assertIn("reset_world", self.arm.get_result().error_string)
        for a, b in zip(self.arm_q(), self.home):
            self.assertLess(abs(a - b), 1e-3)
        state, _, _ = self.run_goal(self.goal([(1.0, self.moved(self.home, 5, 0.2))]))
        self.assertEqual(state, GoalStatus.SUCCEEDED)


if __name__ == "__main__":
    rostest.rosrun("sake_sim", "arm_contract", ArmContract)
