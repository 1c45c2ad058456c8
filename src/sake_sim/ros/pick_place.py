"""Pick and place with the arm and the gripper through their two actions only.

    rosrun sake_sim pick_place _object:=soup_can _carry:=[0.0, 0.3, 0.0]

Move the palm above the object, descend to the grasp height, close with the
gripper's action (interface A: torque-mode close at 100 %), lift, carry, place,
open, retreat. Every arm motion is a control_msgs/FollowJointTrajectory goal to
the arm's trajectory controller; its joint points come from inverse kinematics
by KDL (sake_sim.mounts.kinematics over robot_description), along straight
palm lines sampled every PATH_STEP. The object's pose comes from its
``objects/<name>`` topic, its height from the simulator's object table.
"""
import math
import threading
import time

import actionlib
import rospy
from control_msgs.msg import (FollowJointTrajectoryAction, FollowJointTrajectoryGoal,
                              GripperCommand, GripperCommandAction, GripperCommandGoal)
from geometry_msgs.msg import PoseStamped
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from sake_sim.gripper import params as P
from sake_sim.model.names import PALM_LINK
from sake_sim.model import iiwa
from sake_sim.mounts import kinematics
from sake_sim.mounts.iiwa import PALM_ROTATION
from sake_sim.ros.arm import ACTION as ARM_ACTION
from sake_sim.scenes import objects

#: Palm speed along a line, m/s, and the spacing of its points, m. CHOSEN: half the
#: lift's speed (a careful pick), points every 2 cm (KDL solves each from the last).
PALM_SPEED = 0.1
PATH_STEP = 0.02
#: The palm above the object before descending, and the lift after grasping, m. CHOSEN.
APPROACH = 0.10
LIFT = 0.10
#: The palm this much higher when placing than when grasping, m. CHOSEN: the object's
#: base a hair above the floor, so it is set down, not pressed into it.
PLACE_MARGIN = 0.003
#: A joint-space move's speed, as a share of KUKA's limits. CHOSEN: a quarter.
JOINT_SPEED_SHARE = 0.25


class TrackingClient(actionlib.SimpleActionClient):
    """actionlib's SimpleActionClient without its send_goal race (ros/actionlib#206).

    Its ``send_goal`` publishes the goal before it records the goal's handle, so a
    server that accepts the goal within that window (this simulator does, unpaced)
    has the acceptance dropped, with "Got a transition callback on a goal handle that
    we're not tracking" in the log and ``active_cb`` never called. Here the goal's
    transitions and feedback wait until ``send_goal`` has recorded the handle.
    """

    def __init__(self, ns, action_spec):
        self._sending = threading.Lock()
        super().__init__(ns, action_spec)

    def send_goal(self, goal, done_cb=None, active_cb=None, feedback_cb=None):
        with self._sending:
            super().send_goal(goal, done_cb, active_cb, feedback_cb)

    def _handle_transition(self, gh):
        with self._sending:
            super()._handle_transition(gh)

    def _handle_feedback(self, gh, feedback):
        with self._sending:
            super()._handle_feedback(gh, feedback)


class PickPlace:
    def __init__(self, gripper_action="/ezgripper/main", obj="soup_can"):
        self.obj = obj
        deadline = time.monotonic() + 60.0  # the launch may still be setting it
        while not rospy.has_param("/robot_description") and time.monotonic() < deadline:
            time.sleep(0.05)
        description = rospy.get_param("/robot_description")
        self.kin = kinematics.Kinematics(None, iiwa.LINKS[0], PALM_LINK, text=description)
        self.arm = TrackingClient(ARM_ACTION, FollowJointTrajectoryAction)
        self.gripper = TrackingClient(gripper_action, GripperCommandAction)
        self.object_topic = gripper_action + "/objects/" + obj
        for client, name in ((self.arm, ARM_ACTION), (self.gripper, gripper_action)):
            if not client.wait_for_server(rospy.Duration(60)):
                raise RuntimeError("no action server %s" % name)

    def joints(self):
        msg = rospy.wait_for_message("/joint_states", JointState, 30)
        return [msg.position[msg.name.index(j)] for j in iiwa.JOINTS]

    def object_position(self):
        return rospy.wait_for_message(self.object_topic, PoseStamped, 30).pose.position

    def palm(self, q):
        p, _ = self.kin.forward(q)
        return tuple(a + b for a, b in zip(p, iiwa.BASE_POSITION))

    def ik(self, palm, seed):
        target = tuple(a - b for a, b in zip(palm, iiwa.BASE_POSITION))
        q = self.kin.inverse(target, PALM_ROTATION, seed)
        if q is None:
            raise RuntimeError("no inverse kinematics for the palm at %s" % (palm,))
        return q

    def follow(self, points, what):
        goal = FollowJointTrajectoryGoal()
        goal.trajectory = JointTrajectory(joint_names=list(iiwa.JOINTS))
        for t, q in points:
            goal.trajectory.points.append(JointTrajectoryPoint(
                positions=list(q), time_from_start=rospy.Duration(t)))
        self.arm.send_goal(goal)
        if not self.arm.wait_for_result(rospy.Duration(60)):
            raise RuntimeError("%s: no result" % what)
        result = self.arm.get_result()
        if result.error_code != 0:
            raise RuntimeError("%s failed: %s" % (what, result.error_string))
        rospy.loginfo("pick_place: %s done", what)

    def line(self, start_q, end, what):
        """The palm on a straight line from where it is to ``end`` (world, m)."""
        start = self.palm(start_q)
        n = max(1, int(math.ceil(math.dist(start, end) / PATH_STEP)))
        dt = math.dist(start, end) / n / PALM_SPEED
        points, q = [], start_q
        for k in range(1, n + 1):
            s = k / n
            q = self.ik(tuple(a + s * (b - a) for a, b in zip(start, end)), q)
            points.append((k * max(dt, 0.05), q))
        self.follow(points, what)
        return q

    def move_joints(self, start_q, q, what):
        duration = max(max(abs(b - a) / (JOINT_SPEED_SHARE * v) for a, b, v in
                           zip(start_q, q, iiwa.JOINT_SPEED_LIMITS)), 0.5)
        self.follow([(duration, q)], what)
        return q

    def grip(self, position, what):
        self.gripper.send_goal(GripperCommandGoal(command=GripperCommand(position, 100.0)))
        if not self.gripper.wait_for_result(rospy.Duration(30)):
            raise RuntimeError("%s: no result" % what)
        rospy.loginfo("pick_place: %s done", what)

    def run(self, carry):
        spec = objects.YCB[self.obj]
        o = self.object_position()
        top = o.z + 0.5 * spec.height
        grasp = (o.x, o.y, top + P.PALM_CLEARANCE + objects.PALM_DEPTH)
        above = (grasp[0], grasp[1], grasp[2] + APPROACH)
        q = self.joints()
        self.grip(100.0, "open")
        q = self.move_joints(q, self.ik(above, q), "move above the object")
        q = self.line(q, grasp, "descend")
        self.grip(0.0, "close")
        lifted = (grasp[0], grasp[1], grasp[2] + LIFT)
        q = self.line(q, lifted, "lift")
        carried = tuple(a + c for a, c in zip(lifted, carry))
        q = self.line(q, carried, "carry")
        place = (carried[0], carried[1], grasp[2] + carry[2] + PLACE_MARGIN)
        q = self.line(q, place, "place")
        self.grip(100.0, "open")
        self.line(q, (place[0], place[1], place[2] + APPROACH), "retreat")
        return (o.x + carry[0], o.y + carry[1])


def main():
    rospy.init_node("pick_place")
    obj = rospy.get_param("~object", "soup_can")
    carry = [float(v) for v in rospy.get_param("~carry", [0.0, 0.3, 0.0])]
    try:
        target = PickPlace(rospy.get_param("~gripper_action", "/ezgripper/main"), obj).run(carry)
    except (RuntimeError, KeyError) as e:
        rospy.logerr("pick_place: %s", e)
        raise SystemExit(1)
    rospy.loginfo("pick_place: placed %s at (%.3f, %.3f)", obj, *target)
