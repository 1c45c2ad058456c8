"""Helpers shared by the rostest nodes (clients of the simulated gripper)."""
import math
import time

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from control_msgs.msg import GripperCommand, GripperCommandAction, GripperCommandGoal
from sensor_msgs.msg import JointState
from tf2_msgs.msg import TFMessage

#: The simulated gripper's action (interface A, one gripper named main).
ACTION = "/ezgripper/main"
FINGER_JOINTS = ("left_ezgripper_knuckle_palm_L1_1", "left_ezgripper_knuckle_L1_L2_1",
                 "left_ezgripper_knuckle_palm_L1_2", "left_ezgripper_knuckle_L1_L2_2")


class JointWatcher:
    """Keeps the latest joint_states and counts messages, all in sim time."""

    def __init__(self, topic="/joint_states"):
        self.latest = None
        self.stamps = []
        self.sub = rospy.Subscriber(topic, JointState, self._cb, queue_size=100)

    def _cb(self, msg):
        self.latest = msg
        self.stamps.append(msg.header.stamp.to_sec())

    def wait(self, timeout=30.0):
        end = rospy.Time.now() + rospy.Duration(timeout)
        while self.latest is None and not rospy.is_shutdown():
            rospy.sleep(0.01)
            if rospy.Time.now() > end:
                raise AssertionError("no joint_states")
        return self.latest

    def fresh(self, timeout=10.0):
        """The first joint_states stamped at or after this node's sim time now. The
        subscriber's queue can hold up to a second of an unpaced sim's messages, so the
        latest one handled may be that old (a reading right after a result saw the
        fingers where they were before it)."""
        now = rospy.Time.now()
        end = time.monotonic() + timeout
        msg = self.wait()
        while msg.header.stamp < now and not rospy.is_shutdown():
            if time.monotonic() > end:
                raise AssertionError("no joint_states newer than %.3f s" % now.to_sec())
            time.sleep(0.002)
            msg = self.latest
        return msg

    def fingers(self):
        """Finger joint angles, rad, from a joint_states message not older than now."""
        msg = self.fresh()
        idx = [msg.name.index(j) for j in FINGER_JOINTS]
        return [msg.position[i] for i in idx]


def connected(publisher, timeout=30.0):
    """Waits (wall clock) until ``publisher`` has a subscriber, and returns it. A
    publisher's connection is made after it is created; against an unpaced simulator a
    message sent before (latched) came a second of sim time late, and the lift of
    grasp_sequence had not started when the test looked (seen in clean-clone CI runs)."""
    end = time.monotonic() + timeout
    while publisher.get_num_connections() == 0:
        if time.monotonic() > end:
            raise AssertionError("nobody subscribes to " + publisher.resolved_name)
        time.sleep(0.002)
    return publisher


def wait_for_joint(watcher, joint, reached, timeout=10.0):
    """The position of ``joint`` once ``reached(position)`` holds in a fresh joint_states,
    waiting up to ``timeout`` s of sim time; AssertionError with the last reading if not."""
    end = rospy.Time.now() + rospy.Duration(timeout)
    while not rospy.is_shutdown():
        msg = watcher.fresh()
        q = msg.position[msg.name.index(joint)]
        if reached(q):
            return q
        if rospy.Time.now() > end:
            raise AssertionError("%s at %.4f after %.0f s" % (joint, q, timeout))
        rospy.sleep(0.05)
    raise AssertionError("shut down")


def goal(position, effort):
    """A GripperCommand goal in the driver's units (interface A: percent)."""
    return GripperCommandGoal(command=GripperCommand(position=position, max_effort=effort))


def action_client(name, timeout=60.0):
    """A GripperCommand action client for ``name``, once its server is up."""
    client = actionlib.SimpleActionClient(name, GripperCommandAction)
    assert client.wait_for_server(rospy.Duration(timeout)), "no action server " + name
    return client


def finite(x):
    return x is not None and math.isfinite(x)


def wait_until_active(client, timeout=10.0):
    """Waits until ``client`` has seen its goal accepted (ACTIVE). Cancelled before that,
    actionlib's client takes any status list still queued without the goal for a lost goal
    (LOST, then "Got a result when we were already in the DONE state"): 1 in ~10 runs on
    a loaded machine."""
    end = time.monotonic() + timeout
    while client.get_state() != GoalStatus.ACTIVE:
        if time.monotonic() > end:
            raise AssertionError("goal not active after %.0f s: state %d"
                                 % (timeout, client.get_state()))
        time.sleep(0.002)


def static_transforms(children, timeout=30.0):
    """The /tf_static transforms by child frame, once every frame in ``children`` is among
    them (wall-clock ``timeout``). Each publisher of /tf_static latches its own message
    (robot_state_publisher's, the node's world -> root), so one message is not all."""
    got = {}
    sub = rospy.Subscriber("/tf_static", TFMessage,
                           lambda m: got.update({t.child_frame_id: t for t in m.transforms}))
    end = time.monotonic() + timeout
    try:
        while not set(children) <= set(got):
            if time.monotonic() > end:
                raise AssertionError("no static transforms of %s in %s"
                                     % (sorted(set(children) - set(got)), sorted(got)))
            time.sleep(0.01)
    finally:
        sub.unregister()
    return dict(got)
