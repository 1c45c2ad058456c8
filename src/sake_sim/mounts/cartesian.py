"""Cartesian mounts: prismatic axes along world x, y, z carrying the palm.

``lift`` is one vertical axis; ``gantry`` puts that lift under an x and a y
axis (x carries y carries the lift). Every axis is at zero at the mount's
start, so a palm offset is the axes' positions. Each axis runs the same servo
law as the lift always has: a velocity motor at the reference's speed plus its
error over POSITION_SERVO_TIME_CONSTANT, at most the axis's speed and force.
"""
import math

from sake_sim.gripper import params as P
from sake_sim.gripper.trajectory import PEAK_FACTOR, MinimumJerk
from sake_sim.model.mounts import AXIS_NAMES, VERTICAL
from sake_sim.mounts.base import Mount

class CartesianMount(Mount):
    """The lift or the gantry: one min-jerk reference, stall check and servo per axis."""

    def __init__(self, backend, axes, name):
        super().__init__(backend)
        self.name = name
        by_joint = {a.joint: a for a in axes}
        if set(by_joint) != set(self.joints):
            raise ValueError("the %s mount has the joints %s, but the loaded model declares %s"
                             % (name, sorted(by_joint), sorted(self.joints)))
        #: The axes in the backend's joint order.
        self.axes = tuple(by_joint[j] for j in self.joints)
        t = backend.time
        q = backend.mount_positions()
        self.references = tuple(MinimumJerk(qi, t) for qi in q)
        self._targets = list(q)  # where the servo holds each axis now, m
        self._feed = [0.0] * len(q)  # its feed-forward speed, m/s
        self._forces = [a.force for a in self.axes]

    def palm_offset(self):
        out = [0.0, 0.0, 0.0]
        for a, q in zip(self.axes, self.backend.mount_positions()):
            out[a.index] = q
        return tuple(out)

    def clip(self, target, floor=-math.inf):
        """``target`` (x, y, z) within the axes' travel, z no lower than ``floor``; an
        offset along an axis the mount does not have is an error."""
        target = tuple(float(v) for v in target)
        if len(target) != 3 or not all(math.isfinite(v) for v in target):
            raise ValueError("a palm target is three finite offsets (x, y, z) in m, got %r"
                             % (target,))
        moved = {a.index for a in self.axes}
        fixed = [(AXIS_NAMES[i], v) for i, v in enumerate(target) if i not in moved and v != 0.0]
        if fixed:
            raise ValueError("the %s mount moves the palm only along %s; the offset along %s "
                             "must be 0 (got %s)" % (
                                 self.name, ", ".join(AXIS_NAMES[i] for i in sorted(moved)),
                                 ", ".join(n for n, _ in fixed),
                                 ", ".join("%s=%g" % f for f in fixed)))
        out = list(target)
        for a in self.axes:
            lo = max(a.lower, floor) if a.index == VERTICAL else a.lower
            out[a.index] = min(max(out[a.index], lo), a.upper)
        return tuple(out)

    def move_palm(self, target, t, floor=-math.inf):
        goal = self.clip(target, floor)
        if not self.moving:  # start from where the palm is, not where an old reference ended
            for r, q in zip(self.references, self.backend.mount_positions()):
                r.hold(q, t)
        # One duration for every axis (the longest at its speed): a straight line.
        duration = max(PEAK_FACTOR * abs(goal[a.index] - r.sample(t)[0]) / a.speed
                       for a, r in zip(self.axes, self.references))
        for a, r in zip(self.axes, self.references):
            r.retarget(goal[a.index], t, max_speed=a.speed, min_duration=duration)
        self.moving = True
        self.stalled = None
        return goal

    def servo_to(self, target, velocity=(0.0, 0.0, 0.0)):
        self.moving = False
        for k, a in enumerate(self.axes):
            self._targets[k] = min(max(target[a.index], a.lower), a.upper)
            self._feed[k] = velocity[a.index]

    def step(self, t, period, pressing):
        if self.moving:
            self._follow(t, period, pressing)
        self._servo()

    def _follow(self, t, period, pressing):
        """One period of a move; a move blocked by something (the palm or the closed
        fingers pressed on an object) stops where it is, as an arm's collision detection
        stops the arm: pushing on at the lift's force crushed the fingers past their stops
        (Bullet: jammed fingers that could no longer open) or made DART diverge."""
        measured = self.backend.mount_positions()
        here = [r.sample(t)[0] for r in self.references]
        then = [r.sample(t + period)[0] for r in self.references]
        lagging = any(abs(h - m) > P.LIFT_STALL_LAG for h, m in zip(here, measured))
        descending = any(a.index == VERTICAL and n < h for a, h, n in zip(self.axes, here, then))
        if lagging or (descending and pressing()):
            for k, (r, m) in enumerate(zip(self.references, measured)):
                r.hold(m, t)
                self._targets[k], self._feed[k] = m, 0.0
            self.moving = False
            self.stalled = self.palm_offset()
            return
        for k, (h, n) in enumerate(zip(here, then)):  # where it is now, at its mean speed
            self._targets[k], self._feed[k] = h, (n - h) / period
        self.moving = not all(r.finished(t) for r in self.references)

    def _servo(self):
        tc = P.POSITION_SERVO_TIME_CONSTANT
        v = []
        for a, target, feed, q in zip(self.axes, self._targets, self._feed,
                                      self.backend.mount_positions()):
            s = feed + (target - q) / tc
            v.append(max(-a.speed, min(a.speed, s)))
        self.backend.set_mount_velocities(v, self._forces)
