"""The ROS side of one gripper: the driver's action and calibrate service, and the
topics that move its mount.

One class serves both driver eras; what differs between them (units, feedback) is its
units object (ros/interface.py). A goal always ends: a malformed one is rejected with
the reason and the measured position, a preempt or cancel ends it with where the
fingers are, and a shutdown aborts it.
"""
import math

import actionlib
import rospy
from control_msgs.msg import GripperCommandAction
from geometry_msgs.msg import Point
from sensor_msgs.msg import Range
from std_msgs.msg import Float64
from std_srvs.srv import Empty, EmptyResponse

from sake_sim.gripper import command as C
from sake_sim.gripper import params as P
from sake_sim.gripper.driver import Outcome
from sake_sim.model import names
from sake_sim.ros import publishing
from sake_sim.ros.goal_guard import GoalGuard

FEEDBACK_PERIOD = 0.05  # s of sim time between interface B feedback messages. CHOSEN.
#: How long a finished goal stays in the action's status list, s of sim time (actionlib's
#: ``status_list_timeout``, default 5). CHOSEN: unpaced, the sim runs ~15x real time, so
#: the default kept a finished goal listed for ~0.3 s of wall time; a client that falls
#: further behind (its status queue dropping the list with the terminal state) finds its
#: active goal missing from the next list and calls it LOST. 60 s keeps it listed for
#: seconds of wall time at any pace.
STATUS_LIST_TIMEOUT = 60.0


class GripperEndpoint:
    """One gripper's ROS side: its action, calibrate service and sensor, lift, palm and
    object topics, in one driver era's units (ros/interface.py)."""

    def __init__(self, gripper, base, units):
        self.gripper = gripper
        self.base = base
        self.units = units
        if not rospy.has_param(base + "/status_list_timeout"):  # a user's setting wins
            rospy.set_param(base + "/status_list_timeout", STATUS_LIST_TIMEOUT)
        self.server = actionlib.SimpleActionServer(base, GripperCommandAction,
                                                   execute_cb=self.execute, auto_start=False)
        self.ranges = [publishing.publisher("%s/proximity/%s" % (base, s), Range)
                       for s in names.SENSORS]
        #: The objects whose poses go out on <base>/objects/<object> (through the relay).
        self.objects = [o.name for o in gripper.backend.scene.objects]
        rospy.Subscriber(base + "/lift", Float64, self.on_lift, queue_size=1)
        rospy.Subscriber(base + "/palm", Point, self.on_palm, queue_size=1)
        self.calibrate_srv = rospy.Service(base + "/calibrate", Empty, self.on_calibrate)
        self.guard = GoalGuard(self.server.action_server, base)

    def start(self):
        self.server.start()

    @property
    def action_server(self):
        return self.server.action_server  # (the SimpleActionServer's ActionServer)

    def result(self, report):
        return self.units.result(report, self.gripper.stroke)

    def feedback(self):
        """Feedback while moving, or None: the real interface A driver sends none (nothing
        is read for it then)."""
        if not self.units.sends_feedback:
            return None
        g = self.gripper
        return self.units.feedback(g.closure(), g.controller.mean_torque(), g.stroke)

    def rejected_result(self):
        """A rejected goal's result: what the gripper measures now (it did not move)."""
        g = self.gripper
        with g.lock:
            return self.units.rejected_result(g.closure(), g.controller.mean_torque(), g.stroke)

    def on_lift(self, msg):
        h = msg.data
        if not math.isfinite(h):
            rospy.logerr("%s: lift height must be finite, got %r; ignored", self.base, h)
            return
        with self.gripper.lock:
            target = self.gripper.controller.lift_to(h)
        if target != h:
            rospy.logwarn("%s: lift %.3f m is outside [%.3f, %.3f] m (the palm at the floor, "
                          "the lift's travel); going to %.3f m", self.base, h,
                          self.gripper.controller.lowest_lift(), P.LIFT_UPPER, target)

    def on_palm(self, msg):
        target = (msg.x, msg.y, msg.z)
        try:
            with self.gripper.lock:
                clipped = self.gripper.controller.move_palm(*target)
        except ValueError as e:  # not finite, or an axis the mount does not have
            rospy.logerr("%s: palm target %s ignored: %s", self.base, target, e)
            return
        if clipped != target:
            rospy.logwarn("%s: palm target %s is outside the %s mount's travel (or the palm "
                          "below the floor); going to %s", self.base, target,
                          self.gripper.controller.mount.name, clipped)

    def on_calibrate(self, _req):
        """Calibrates; a call while a calibration runs returns when that one has ended."""
        done = self.gripper.calibrate()
        while not done.wait(0.05):
            if rospy.is_shutdown():
                break
        return EmptyResponse()

    def execute(self, goal):
        try:
            sim_goal = self.units.goal(goal.command)
        except C.BadCommand as e:
            rospy.logerr("%s: rejected goal: %s", self.base, e)
            self.server.set_aborted(self.rejected_result(), text=str(e))
            return
        try:
            self._follow(self.gripper.start(sim_goal))
        except rospy.ROSException:
            if not rospy.is_shutdown():
                raise  # shutting down: the goal was aborted, the topics are gone

    def _follow(self, ticket):
        """Waits for the goal's report, relaying preemption, cancel and feedback."""
        next_feedback = 0.0
        while not ticket.done.wait(0.005):
            if self.server.is_preempt_requested():
                if not self.server.is_new_goal_available():
                    self.gripper.cancel()  # a cancel: hold where the fingers are
                ticket.done.wait(0.05)
                self.server.set_preempted(self.result(ticket.report) if ticket.report else None,
                                          text="preempted")
                return
            if rospy.is_shutdown():
                self.server.set_aborted(text="simulator shutting down")
                return
            now = self.gripper.sim_time()
            if now >= next_feedback:
                next_feedback = now + FEEDBACK_PERIOD
                fb = self.feedback()
                if fb is not None:
                    self.server.publish_feedback(fb)
        report = ticket.report
        result = self.result(report)
        if report.outcome == Outcome.SUCCEEDED:
            self.server.set_succeeded(result)
        elif report.outcome == Outcome.PREEMPTED:
            self.server.set_preempted(result, text=report.text or "preempted")
        else:
            self.server.set_aborted(result, text=report.text or "aborted")
