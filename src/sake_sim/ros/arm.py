"""The arm's trajectory controller on ROS: control_msgs/FollowJointTrajectory as ros_control's
joint_trajectory_controller serves it, named as iiwa_stack names it.

iiwa_stack (ROS 1, iiwa_control) runs the arm under the controller
``PositionJointInterface_trajectory_controller`` in the namespace ``iiwa``, so
MoveIt configurations and clients written for it use the action
``/iiwa/PositionJointInterface_trajectory_controller/follow_joint_trajectory``
and the state topic ``.../state``; its joints are ``iiwa_joint_1`` .. ``_7``.

Semantics of the controller (the engine-free part in
sake_sim.mounts.joint_trajectory): an invalid goal (unknown or missing joints,
NaN, times not strictly increasing, positions outside the limits, a trajectory
already over) is REJECTED with its error code and a clear error_string; a valid
goal preempts the running one (PREEMPTED), which hands over from where the arm's
reference is; a cancel holds the arm where it is (PREEMPTED); a path tolerance
violation ABORTS with PATH_TOLERANCE_VIOLATED and the arm holds; at the end the
goal SUCCEEDS within its goal tolerance or ABORTS with GOAL_TOLERANCE_VIOLATED
after goal_time_tolerance.
"""

import actionlib
import rospy
from control_msgs.msg import FollowJointTrajectoryAction, FollowJointTrajectoryResult

from sake_sim.model import iiwa
from sake_sim.mounts import joint_trajectory as JT
from sake_sim.ros.goal_guard import GoalGuard

CONTROLLER = "/%s/PositionJointInterface_trajectory_controller" % iiwa.ROBOT
ACTION = CONTROLLER + "/follow_joint_trajectory"
STATE_TOPIC = CONTROLLER + "/state"
#: The state topic's rate, Hz: joint_trajectory_controller's state_publish_rate default.
STATE_RATE = 50.0


class ArmEndpoint:
    """The FollowJointTrajectory server and state topic of one gripper's arm."""

    def __init__(self, gripper):
        self.gripper = gripper
        self.server = actionlib.ActionServer(ACTION, FollowJointTrajectoryAction,
                                             goal_cb=self.on_goal, cancel_cb=self.on_cancel,
                                             auto_start=False)
        self.guard = GoalGuard(self.server, ACTION)
        self._active = None  # (goal handle, JT.Execution)
        self._following = None  # the Mount the running goal drives

    def start(self):
        self.server.start()

    @property
    def action_server(self):
        return self.server

    @property
    def _mount(self):
        return self.gripper.controller.mount  # a divergence recovery makes a new one

    def on_goal(self, handle):
        goal = handle.get_goal()
        g = self.gripper
        with g.lock:
            mount, now = self._mount, g.backend.time
            try:
                tr = goal.trajectory
                points = [(p.time_from_start.to_sec(), p.positions, p.velocities,
                           p.accelerations) for p in tr.points]
                start, points = JT.validate(tr.joint_names, points, iiwa.JOINTS,
                                            mount.kinematics.limits, tr.header.stamp.to_sec(),
                                            now)
                path = JT.tolerances(iiwa.JOINTS, [(t.name, t.position)
                                                   for t in goal.path_tolerance],
                                     JT.DEFAULT_PATH_TOLERANCE)
                end = JT.tolerances(iiwa.JOINTS, [(t.name, t.position)
                                                  for t in goal.goal_tolerance],
                                    JT.DEFAULT_GOAL_TOLERANCE)
                goal_time = goal.goal_time_tolerance.to_sec()
            except JT.TrajectoryError as e:
                rospy.logwarn("%s: goal rejected: %s", ACTION, e)
                handle.set_rejected(FollowJointTrajectoryResult(error_code=e.code,
                                                                error_string=str(e)), str(e))
                return
            except Exception as e:  # a malformed message: never leave a goal pending
                text = "goal rejected: %s: %s" % (type(e).__name__, e)
                rospy.logerr("%s: %s", ACTION, text)
                handle.set_rejected(FollowJointTrajectoryResult(error_code=JT.INVALID_GOAL,
                                                                error_string=text), text)
                return
            # Hand over from the running reference (or from where the arm stands, at rest).
            q_from, v_from = mount.reference(now)
            trajectory = JT.JointTrajectory(start, q_from, v_from, points)
            if self._active is not None:
                old, _ = self._active
                text = "preempted by a new goal"
                old.set_canceled(FollowJointTrajectoryResult(error_code=JT.SUCCESSFUL,
                                                             error_string=text), text)
            handle.set_accepted("following %d points over %.3f s" % (
                len(points), points[-1].time))
            self._active = (handle, JT.Execution(iiwa.JOINTS, trajectory, path, end, goal_time))
            self._following = mount
            mount.follow(trajectory)

    def on_cancel(self, handle):
        with self.gripper.lock:
            if self._active is None or self._active[0] != handle:
                return
            self._mount.stop()
            self._active = None
            text = "canceled: the arm holds where it is"
            handle.set_canceled(FollowJointTrajectoryResult(error_code=JT.SUCCESSFUL,
                                                            error_string=text), text)

    def after_step(self):
        """Checks the running goal after a control period; ends it when it is done."""
        g = self.gripper
        with g.lock:
            if self._active is None:
                return
            handle, execution = self._active
            b = g.backend
            if self._mount is not self._following:  # a divergence or reset_world reset it
                outcome = (JT.INVALID_GOAL, g.reset_reason or "the simulation was reset")
            elif self._mount.overload is not None:  # stopped: its torques cannot hold
                outcome = (JT.PATH_TOLERANCE_VIOLATED, "the arm stopped: %s"
                           % self._mount.overload)
            else:
                outcome = execution.update(b.time, b.mount_positions(), b.mount_velocities())
            if outcome is None:
                return
            code, text = outcome
            self._active = None
            result = FollowJointTrajectoryResult(error_code=code, error_string=text)
            if code == JT.SUCCESSFUL:
                handle.set_succeeded(result, "reached the goal")
            else:
                self._mount.stop()
                rospy.logwarn("%s: goal aborted: %s", ACTION, text)
                handle.set_aborted(result, text)

    def abort_all(self, text):
        with self.gripper.lock:
            if self._active is not None:
                handle, _ = self._active
                self._active = None
                handle.set_aborted(FollowJointTrajectoryResult(
                    error_code=JT.INVALID_GOAL, error_string=text), text)

    def state_values(self):
        """The state topic's numbers (the relay's "controller" channel, ros/relay.py):
        the reference's positions and velocities, then the measured ones."""
        g = self.gripper
        with g.lock:
            b, mount = g.backend, self._mount
            q, qd = b.mount_positions(), b.mount_velocities()
            desired, desired_v = mount.reference(b.time)
        return tuple(desired) + tuple(desired_v) + tuple(q) + tuple(qd)
