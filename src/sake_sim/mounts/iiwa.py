"""The KUKA LBR iiwa 14 R820 carrying the gripper on its flange (the seed paper's arm).

Its joints follow their commands as the real arm's position control does: each
joint runs at the reference's speed plus its error over
POSITION_SERVO_TIME_CONSTANT (stiff: the error decays in 20 ms), within KUKA's
joint speed and torque limits. The engines move the joints exactly as commanded
(backends.prescribed), so the torque limits are kept here: each period the
torques the commanded motion needs (KDL's inverse dynamics over the arm's link
inertias, with the gripper's load on the flange as the engine reports it) are
checked against KUKA's, and a speed change that would need more is scaled down
to what the limits allow, as a torque-limited servo accelerates; a load the
limits cannot even hold still stops the arm (``overload``), as the iiwa's own
monitoring stops it. A palm move (move_palm) is a straight line in
the world at the lift's speed, minimum jerk, the palm's orientation held, each
period's joint targets by inverse kinematics (sake_sim.mounts.kinematics, KDL);
a joint trajectory (the FollowJointTrajectory server) drives the joints
directly (follow).
"""
import math

from sake_sim.gripper import params as P
from sake_sim.gripper.trajectory import PEAK_FACTOR, MinimumJerk
from sake_sim.model.iiwa import BASE_POSITION, JOINT_SPEED_LIMITS, JOINT_TORQUE_LIMITS, JOINTS, LINKS
from sake_sim.model.names import PALM_LINK
from sake_sim.mounts import kinematics
from sake_sim.mounts.base import Mount

#: IK's first guess for the home pose over the scene's origin, rad. CHOSEN: elbow up,
#: the hand pointing down (KDL finds the nearest solution to it).
HOME_SEED = (0.0, 0.6, 0.0, -1.4, 0.0, 1.1, 0.0)
#: The palm's orientation at home and in every move: as on the lift (palm x, the
#: approach, down; palm y, the fingers' axis, along world y), rotation rows.
PALM_ROTATION = ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (-1.0, 0.0, 0.0))
#: Palm speed of a move, m/s: the lift's (CHOSEN: the same moves as on the lift).
PALM_SPEED = P.LIFT_SPEED
#: How often the torque check reads the gripper's load on the flange, s. CHOSEN: a
#: load changes over a grasp's close or a lift (0.1-1 s); read every period it cost
#: DART ~8 us a step (its contacts walked in Python), a tenth of the whole step.
LOAD_PERIOD = 0.05


def kinematics_of(urdf_path):
    return kinematics.for_urdf(urdf_path, LINKS[0], PALM_LINK)


def home(scene, urdf_path):
    """The joint angles with the palm over the scene's start (its target) at its mount
    height; a start out of the arm's reach is a ValueError before anything runs."""
    kin = kinematics_of(urdf_path)
    palm = tuple(scene.start) + (scene.mount_height,)
    q = kin.inverse(tuple(p - b for p, b in zip(palm, BASE_POSITION)), PALM_ROTATION, HOME_SEED)
    if q is None:
        raise ValueError("the iiwa cannot reach the palm's start over %s at %s m (its base "
                         "stands at %s)" % (scene.target or "the scene", palm, BASE_POSITION))
    return q


def _gives_way(velocities, excess):
    """The motion yields to the load that stopped the arm, or stands: that load does no
    negative work on it. The joints must push with ``excess`` (the torques of the flange's
    load beyond what it carried freely) against it; the load pushes them with -excess, so
    its power on the motion is -excess . velocities (a palm backing out of a contact: the
    contact's force does work on it, whichever joints turn against their share)."""
    return sum(v * b for v, b in zip(velocities, excess)) <= 0.0


class IiwaMount(Mount):
    name = "iiwa"

    def __init__(self, backend):
        super().__init__(backend)
        if self.joints != JOINTS:
            raise ValueError("the iiwa mount has the joints %s, but the loaded model declares %s"
                             % (JOINTS, self.joints))
        self.kinematics = kinematics_of(backend.urdf_path)
        #: The arm's inverse dynamics to the palm with the gripper's palm massless: the
        #: gripper enters as its load on the flange (Backend.flange_load).
        self.dynamics = kinematics.for_urdf(backend.urdf_path, LINKS[0], PALM_LINK,
                                            massless=(PALM_LINK,))
        #: Why the arm stopped under a load its torque limits cannot hold; None if not.
        self.overload = None
        #: The joints whose load stopped the arm, while it lasts (_within_torque_limits).
        self._stopped_by = None
        self._free_load = None  # the flange's last load within the limits
        #: The worst joint's load over its limit at the last check while over: a motion
        #: under which it shrinks relieves the overload.
        self._overload_ratio = math.inf
        q = backend.mount_positions()
        self._velocities = (0.0,) * len(q)  # what the last period commanded
        self._load, self._load_time = None, 0.0  # the flange's load, when it was read
        self._torques_of, self._torques = None, None  # the last inverse dynamics, of what
        self._targets = list(q)
        self._feed = [0.0] * len(q)
        self._forces = list(JOINT_TORQUE_LIMITS)
        #: The palm at the mount's start (world): palm offsets are from here.
        self.start = self._world(self.kinematics.forward(backend.mount_home)[0])
        self.references = tuple(MinimumJerk() for _ in range(3))  # palm x, y, z offsets
        self._seed = tuple(q)
        self._trajectory = None  # a joint trajectory being followed (follow)

    def _world(self, p):
        return tuple(a + b for a, b in zip(p, BASE_POSITION))

    def _ik(self, offset, seed):
        target = tuple(s + o - b for s, o, b in zip(self.start, offset, BASE_POSITION))
        return self.kinematics.inverse(target, PALM_ROTATION, seed)

    def palm_offset(self):
        p = self._world(self.kinematics.forward(self.backend.mount_positions())[0])
        return tuple(a - s for a, s in zip(p, self.start))

    def clip(self, target, floor=-math.inf):
        target = tuple(float(v) for v in target)
        if len(target) != 3 or not all(math.isfinite(v) for v in target):
            raise ValueError("a palm target is three finite offsets (x, y, z) in m, got %r"
                             % (target,))
        goal = (target[0], target[1], max(target[2], floor))
        if self._ik(goal, self.backend.mount_positions()) is None:
            raise ValueError("the iiwa cannot reach the palm offset %s (world %s) with the "
                             "palm pointing down" % (goal, tuple(
                                 s + g for s, g in zip(self.start, goal))))
        return goal

    def move_palm(self, target, t, floor=-math.inf):
        goal = self.clip(target, floor)
        if not self.moving:
            for r, p in zip(self.references, self.palm_offset()):
                r.hold(p, t)
        duration = max(PEAK_FACTOR * math.dist(goal, [r.sample(t)[0] for r in self.references])
                       / PALM_SPEED, 0.0)
        for r, g in zip(self.references, goal):
            r.retarget(g, t, max_speed=PALM_SPEED, min_duration=duration)
        self._seed = self.backend.mount_positions()
        self._trajectory = None
        self.overload = None
        self.moving = True
        self.stalled = None
        return goal

    def follow(self, trajectory):
        """Drives the joints along ``trajectory`` (an object whose ``sample(t)`` gives
        joint positions and velocities, and ``finished(t)``), ending any palm move."""
        self._trajectory = trajectory
        self.moving = False
        self.overload = None

    def reference(self, t):
        """The joints' reference (positions, velocities) now: a running trajectory's,
        else what the servo holds."""
        if self._trajectory is not None:
            return self._trajectory.sample(t)
        return tuple(self._targets), tuple(self._feed)

    def stop(self):
        """Holds the joints where they are now (a preempted or aborted trajectory)."""
        self._trajectory = None
        self.moving = False
        q = self.backend.mount_positions()
        self._targets, self._feed = list(q), [0.0] * len(q)

    def servo_to(self, target, velocity=(0.0, 0.0, 0.0)):
        self.moving = False
        self._trajectory = None
        q = self._ik(target, self._seed)
        if q is None:
            return
        dt = P.CONTROL_PERIOD
        ahead = self._ik(tuple(p + v * dt for p, v in zip(target, velocity)), q) or q
        self._targets = list(q)
        self._feed = [(b - a) / dt for a, b in zip(q, ahead)]
        self._seed = q

    def step(self, t, period, pressing):
        if self._trajectory is not None:
            q, qd = self._trajectory.sample(t)
            self._targets, self._feed = list(q), list(qd)
        elif self.moving:
            self._follow(t, period, pressing)
        self._servo()

    def _follow(self, t, period, pressing):
        """One period of a palm move; stops where it is blocked, as the lift does."""
        here = [r.sample(t)[0] for r in self.references]
        then = [r.sample(t + period)[0] for r in self.references]
        q_here = self._ik(here, self._seed)
        q_then = self._ik(then, q_here) if q_here is not None else None
        measured = self.palm_offset()
        lagging = math.dist(here, measured) > P.LIFT_STALL_LAG
        if q_then is None or lagging or (then[2] < here[2] and pressing()):
            for r, m in zip(self.references, measured):
                r.hold(m, t)
            self.stop()
            self.stalled = measured
            return
        self._seed = q_here
        self._targets = list(q_here)
        self._feed = [(b - a) / period for a, b in zip(q_here, q_then)]
        self.moving = not all(r.finished(t) for r in self.references)

    def _servo(self):
        tc = P.POSITION_SERVO_TIME_CONSTANT
        q = self.backend.mount_positions()
        v = []
        for limit, target, feed, p in zip(JOINT_SPEED_LIMITS, self._targets, self._feed, q):
            s = feed + (target - p) / tc
            v.append(max(-limit, min(limit, s)))
        v = self._within_torque_limits(q, v)
        self._velocities = tuple(v)
        self.backend.set_mount_velocities(v, self._forces)

    def _excess(self, q, v0, bias):
        """The joint torques of the flange's load beyond the last load it carried within the
        limits (the gripper's weight and what it holds), N m: the contact's share of
        ``bias`` (inverse dynamics is affine in the flange's wrench)."""
        if self._free_load is None:
            return bias
        free = self.dynamics.torques(q, v0, [0.0] * len(q), *self._free_load)
        return [b - f for b, f in zip(bias, free)]

    def _within_torque_limits(self, q, v):
        """The period's velocities, their change from the last period's scaled down so
        that no joint needs more than KUKA's torque (the torque is affine in the
        acceleration: bias + M qdd); all zero, and ``overload`` set, when the bias
        alone (gravity, the gripper's load, the motion's velocity terms) is over: the
        motion that met it ends, as the iiwa's collision stop ends it. A later motion
        that gives way to that load (it does no negative work on it) or relieves it (the
        worst joint's share of its limit shrinks) runs: the arm stopped pressing the palm
        into an object may move back out, though the contact's load stays over the limits
        until it does, and a finger dragging on the object's side on the way is no
        reason to stop; one that pushes on against it stops as the first did."""
        now = self.backend.time
        if self._load is None or now - self._load_time >= LOAD_PERIOD - 1e-9:
            self._load, self._load_time = self.backend.flange_load(), now
        if self._load is None:
            return v
        force, torque = self._load
        period = P.CONTROL_PERIOD
        v0 = self._velocities
        qdd = [(b - a) / period for a, b in zip(v0, v)]
        limits = JOINT_TORQUE_LIMITS
        key = (q, v0, tuple(qdd), self._load)
        if key != self._torques_of:  # at rest under a steady load: as last period
            self._torques_of = key
            self._torques = self.dynamics.torques(q, v0, qdd, force, torque)
        full = self._torques
        if all(-limit <= t <= limit for t, limit in zip(full, limits)):
            self._stopped_by = None  # (the load that stopped the arm is gone)
            self._free_load = self._load  # what the flange carries when nothing presses it
            self._overload_ratio = math.inf
            return v  # (one inverse dynamics a period, the usual case)
        bias = (self.dynamics.torques(q, v0, [0.0] * len(q), force, torque) if any(qdd)
                else full)
        over = [i for i, (b, limit) in enumerate(zip(bias, limits)) if abs(b) > limit]
        ratio = max(abs(b) / limit for b, limit in zip(bias, limits))
        relieved, self._overload_ratio = ratio < self._overload_ratio, ratio
        if over and self._stopped_by is not None and (
                relieved or _gives_way(v, self._excess(q, v0, bias))):
            return v  # a new motion that yields to, or relieves, the load that stopped the last
        if over:
            self._stopped_by = tuple(over)
            worst = max(range(len(q)), key=lambda i: abs(bias[i]) / limits[i])
            self.overload = ("%s needs %.0f N m to hold, over KUKA's %.0f N m" % (
                JOINTS[worst], abs(bias[worst]), limits[worst]))
            self.stop()
            return [0.0] * len(q)
        scale = 1.0
        for b, t, limit in zip(bias, full, limits):
            if abs(t) > limit:  # b + s (t - b) reaches +-limit at s
                scale = min(scale, ((limit if t > 0 else -limit) - b) / (t - b))
        return [a + scale * (b - a) for a, b in zip(v0, v)]

