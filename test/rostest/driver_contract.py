#!/usr/bin/env python3
"""Interface A contract against the running simulator (no object in the scene)."""
import math
import time
import unittest

import actionlib
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from control_msgs.msg import GripperCommandAction
from diagnostic_msgs.msg import DiagnosticArray
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Range
from std_srvs.srv import Empty

from rostest_helpers import (ACTION, FINGER_JOINTS, JointWatcher, action_client, goal,
                             wait_until_active)

class DriverContract(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("driver_contract")
        cls.client = action_client(ACTION)
        rospy.wait_for_service(ACTION + "/calibrate", timeout=60)
        cls.joints = JointWatcher()
        cls.joints.wait()

    def send(self, position, effort, timeout=20.0):
        self.client.send_goal(goal(position, effort))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(timeout)), "no result")
        return self.client.get_state(), self.client.get_result()

    def test_01_names_and_topics(self):
        self.assertTrue(rospy.get_param("/use_sim_time"))
        description = rospy.get_param("/robot_description")
        self.assertIn('<robot name="ezgripper_on_lift">', description)
        # an inertia-free root link, so robot_state_publisher's KDL does not warn
        mount = description.split('<link name="left_ezgripper_mount">')[1].split("</link>")[0]
        self.assertNotIn("<inertial>", mount)
        c1 = rospy.wait_for_message("/clock", Clock, timeout=10).clock
        rospy.sleep(0.2)
        c2 = rospy.wait_for_message("/clock", Clock, timeout=10).clock
        self.assertGreater(c2, c1)
        diag = rospy.wait_for_message("/diagnostics", DiagnosticArray, timeout=10)
        st = diag.status[0]
        self.assertEqual(st.name, "Gripper 'main' servo 1")
        self.assertEqual(st.hardware_id, "1")
        self.assertEqual([kv.key for kv in st.values], ["Temperature", "Voltage"])
        rng = rospy.wait_for_message(ACTION + "/proximity/left_ezgripper_prox_L1_1", Range,
                                     timeout=10)
        self.assertEqual(rng.header.frame_id, "left_ezgripper_prox_L1_1")
        # A tip sensor is sampled for Algorithm 1 only once its base stopped: a
        # subscriber makes the node sample it anyway, and it gets real readings.
        tip = rospy.wait_for_message(ACTION + "/proximity/left_ezgripper_prox_L2_1", Range,
                                     timeout=10)
        for r in (rng, tip):
            self.assertFalse(math.isnan(r.range))
            self.assertTrue(math.isinf(r.range) or 0.0 <= r.range <= r.max_range)

    def test_02_joint_states_rate_and_names(self):
        msg = self.joints.wait()
        for j in FINGER_JOINTS:
            self.assertIn(j, msg.name)
        n0 = len(self.joints.stamps)
        end = time.monotonic() + 20.0  # wall time: a loaded machine delivers fewer per second
        while len(self.joints.stamps) - n0 < 50 and time.monotonic() < end:
            time.sleep(0.01)
        stamps = self.joints.stamps[n0:]
        # Published every 10 ms of sim time. The sim runs unpaced here (~700 msgs per
        # wall second), so a subscriber may drop some: judge the publisher by the
        # spacing of the stamps it sent, not by how many arrived.
        gaps = sorted(round(b - a, 6) for a, b in zip(stamps, stamps[1:]))
        self.assertGreater(len(gaps), 20)
        self.assertAlmostEqual(gaps[len(gaps) // 2], 0.01, delta=1e-4)  # median: 100 Hz
        self.assertGreaterEqual(gaps[0], 0.01 - 1e-4)  # never faster

    def test_03_open(self):
        state, res = self.send(100.0, 100.0)
        self.assertEqual(state, GoalStatus.SUCCEEDED)
        self.assertGreater(res.position, 97.0)
        self.assertTrue(res.reached_goal)
        self.assertLess(max(self.joints.fingers()), 0.05)

    def test_04_hard_close_then_soft_close(self):
        state, res = self.send(0.0, 100.0)
        self.assertEqual(state, GoalStatus.SUCCEEDED)
        # the servo's zero is where a calibration's close stops (here the model's, as
        # the node did not calibrate): a free hard close reads 0-3 %, as on the hardware
        self.assertLessEqual(res.position, 3.0)
        closed = self.joints.fingers()
        self.assertGreater(min(closed), 0.5)
        self.send(100.0, 100.0)
        state, res = self.send(0.0, 20.0)  # soft close
        self.assertEqual(state, GoalStatus.SUCCEEDED)
        self.assertLess(res.position, 50.0)
        q = self.joints.fingers()  # each finger closed (at 20 % the curled tips may push
        self.assertGreater(q[0] + q[1], 1.5)  # the weak bases back: DART ends ~0.2 rad
        self.assertGreater(q[2] + q[3], 1.5)  # base, 1.9 rad tip)
        self.assertLessEqual(res.effort, 20.0 + 1.0)  # squeezes with at most its 20 %

    def test_05_position_mode_in_free_space(self):
        self.send(100.0, 100.0)
        state, res = self.send(70.0, 100.0)
        self.assertEqual(state, GoalStatus.SUCCEEDED)
        self.assertAlmostEqual(res.position, 70.0, delta=3.0)
        self.assertTrue(res.reached_goal)
        self.assertFalse(res.stalled)

    def test_06_release_returns_at_once_and_springs_open(self):
        self.send(0.0, 100.0)
        state, res = self.send(0.0, 0.0)
        self.assertEqual(state, GoalStatus.SUCCEEDED)
        self.assertLess(res.position, 50.0)  # answered before the springs opened the fingers
        # The springs open them, turning the servo backwards through the tendon: 0.7 s.
        end = rospy.Time.now() + rospy.Duration(10.0)
        while max(self.joints.fingers()) >= 0.05 and rospy.Time.now() < end:
            rospy.sleep(0.1)
        self.assertLess(max(self.joints.fingers()), 0.05)

    def test_07_calibrate_service(self):
        self.send(50.0, 100.0)
        duration = rospy.get_param("/ezgripper/calibration_duration", 4.0)
        t0 = rospy.Time.now()
        rospy.ServiceProxy(ACTION + "/calibrate", Empty)()
        self.assertGreaterEqual((rospy.Time.now() - t0).to_sec(), duration)  # closed that long
        self.assertLess(max(self.joints.fingers()), 0.05)  # then opened
        state, res = self.send(0.0, 100.0)  # percent is measured from the zero it recorded
        self.assertEqual(state, GoalStatus.SUCCEEDED)
        self.assertLessEqual(res.position, 3.0)
        state, res = self.send(100.0, 100.0)
        self.assertGreater(res.position, 97.0)

    def test_08_new_goal_preempts(self):
        self.send(100.0, 100.0)
        first = actionlib.SimpleActionClient(ACTION, GripperCommandAction)
        first.wait_for_server(rospy.Duration(10))
        # A slow close (10 %, ~7 s of sim time, as in test_09): at 100 % the unpaced node
        # could finish it (~0.7 s of sim, tens of wall ms) before the second goal lands.
        first.send_goal(goal(0.0, 10.0))
        end = rospy.Time.now() + rospy.Duration(10)
        while first.get_state() != GoalStatus.ACTIVE and rospy.Time.now() < end:
            rospy.sleep(0.005)  # preempt a goal that is really running
        state, res = self.send(100.0, 100.0)
        first.wait_for_result(rospy.Duration(10))
        self.assertEqual(first.get_state(), GoalStatus.PREEMPTED)
        self.assertEqual(state, GoalStatus.SUCCEEDED)

    def test_09_cancel_holds_position(self):
        self.send(100.0, 100.0)
        # A slow close (10 %: the servo's speed scales with its PWM, ~7 s of sim time to
        # close), so that the cancel lands while it moves: at 100 % the unpaced node
        # closed in 0.8 s of sim time, ~50 ms of wall time, and a late cancel found it done.
        self.client.send_goal(goal(0.0, 10.0))
        end = rospy.Time.now() + rospy.Duration(10)
        while sum(self.joints.fingers()) < 0.3 and rospy.Time.now() < end:
            rospy.sleep(0.01)  # cancel once the fingers are on their way, not by the clock
        wait_until_active(self.client)  # ... and this client has seen it accepted
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(10)))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        rospy.sleep(0.3)  # let the fingers' momentum settle
        held = self.joints.fingers()
        rospy.sleep(1.0)
        later = self.joints.fingers()
        self.assertGreater(sum(held), 0.2)  # it had started closing
        self.assertLess(sum(held), 3.0)  # and had not closed yet
        for a, b in zip(held, later):
            self.assertAlmostEqual(a, b, delta=0.03)  # then it holds

    def test_10_malformed_goals_get_a_terminal_state_and_the_node_keeps_serving(self):
        self.assertEqual(self.send(100.0, 50.0)[0], GoalStatus.SUCCEEDED)  # open
        for bad in ((math.nan, 50.0), (50.0, math.inf), (-math.inf, 10.0)):
            state, res = self.send(*bad, timeout=5.0)
            self.assertEqual(state, GoalStatus.ABORTED)
            self.assertIn("finite", self.client.get_goal_status_text())
            # where the fingers are, in A's percent: open, on the calibrated stroke
            self.assertAlmostEqual(res.position, 100.0, delta=3.0)
            self.assertFalse(res.reached_goal)
        state, _ = self.send(150.0, 300.0)  # out of range: clamped, as the real driver
        self.assertEqual(state, GoalStatus.SUCCEEDED)
        # fingers() reads a joint_states newer than the result (a partly open reading in
        # ~1 of 15 runs was the subscriber's backlog: up to 1 s of an unpaced sim's messages).
        self.assertLess(max(self.joints.fingers()), 0.05)

    def test_11_the_node_is_its_own_clock(self):
        """The node publishes /clock and does not subscribe to it (it sets its own time),
        yet its own stamps are sim time: the action server's status tracks /clock."""
        import rosgraph
        from actionlib_msgs.msg import GoalStatusArray
        pubs, subs, _ = rosgraph.Master(rospy.get_name()).getSystemState()
        sources = dict(pubs)["/clock"]
        self.assertEqual(len(sources), 1, sources)
        self.assertNotIn(sources[0], dict(subs)["/clock"])
        self.assertIn(rospy.get_name(), dict(subs)["/clock"])
        # Each status as it arrives, with this node's sim time then (from /clock). The
        # sim runs unpaced: a few wall ms of delivery are ~0.1 s of sim.
        got = []
        sub = rospy.Subscriber(ACTION + "/status", GoalStatusArray,
                               lambda m: got.append((m.header.stamp.to_sec(), rospy.get_time())))
        end = time.monotonic() + 30.0
        while len(got) < 16 and time.monotonic() < end:
            time.sleep(0.01)
        sub.unregister()
        self.assertGreaterEqual(len(got), 16)
        for (s0, _), (s1, _) in zip(got, got[1:]):
            self.assertGreaterEqual(s1, s0)  # a status on a change can share a period's stamp
        self.assertGreater(got[-1][0], got[0][0])  # its time advances (not frozen where set)
        for stamp, now in got:  # and it is sim time (not the wall clock's 1.7e9 s); the
            # status and /clock come over two connections, either may arrive first
            self.assertLess(abs(stamp - now), 5.0)
        # Periodic statuses keep coming (16 above), at actionlib's 5 Hz of sim time, not at
        # every period (the physics loop wakes the publisher, ros/status.py). Statuses of
        # goal transitions come on top (up to twice as many in this window, on the old
        # code too), so only a bound: under 25 Hz, far from every period's 100 Hz.
        mean_gap = (got[-1][0] - got[0][0]) / (len(got) - 1)
        self.assertGreater(mean_gap, 0.04, [round(s1 - s0, 3) for (s0, _), (s1, _)
                                            in zip(got, got[1:])])


if __name__ == "__main__":
    rostest.rosrun("sake_sim", "driver_contract", DriverContract)
