"""Minimum-jerk reference q*(t) for the servo (the paper's refs. 21-22).

A new command becomes a quintic from the current reference to the target with
zero start and end velocity and acceleration; its duration is the shortest
that keeps the peak speed (1.875 * distance / T) within the servo's speed.
"""
from sake_sim.gripper import params as P

#: Peak velocity of a min-jerk move is this many times its mean velocity.
PEAK_FACTOR = 1.875
#: Shortest move, s. CHOSEN: tiny steps still take a few control steps.
MIN_DURATION = 0.02


class MinimumJerk:
    """q*(t), qd*(t), qdd*(t) for one scalar coordinate."""

    __slots__ = ("start", "goal", "t0", "duration")

    def __init__(self, position=0.0, t=0.0):
        self.hold(position, t)

    def hold(self, position, t):
        self.start = self.goal = position
        self.t0 = t
        self.duration = MIN_DURATION

    def retarget(self, goal, t, max_speed=P.JOINT_VELOCITY_LIMIT):
        """Starts a move to ``goal`` at time ``t`` from where the reference is now.

        (Starting from rest is a simplification when a move is preempted: the
        reference then restarts with zero velocity.)
        """
        here = self.sample(t)[0]
        self.start, self.goal, self.t0 = here, goal, t
        self.duration = max(PEAK_FACTOR * abs(goal - here) / max_speed, MIN_DURATION)

    def finished(self, t):
        return t - self.t0 >= self.duration

    def sample(self, t):
        """Returns (position, velocity, acceleration) at time t."""
        T = self.duration
        s = (t - self.t0) / T
        if s <= 0.0:
            return self.start, 0.0, 0.0
        if s >= 1.0:
            return self.goal, 0.0, 0.0
        d = self.goal - self.start
        s2 = s * s
        s3 = s2 * s
        pos = self.start + d * (10.0 * s3 - 15.0 * s3 * s + 6.0 * s3 * s2)
        vel = d * (30.0 * s2 - 60.0 * s3 + 30.0 * s3 * s) / T
        acc = d * (60.0 * s - 180.0 * s2 + 120.0 * s3) / (T * T)
        return pos, vel, acc
