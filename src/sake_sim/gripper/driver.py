"""The real EZGripper driver's semantics as a small state machine (DRV).

It turns goals into a servo *setpoint* (mode, target closure, torque limit)
and decides when a goal is finished and what its result says. It knows
nothing of ROS or engines: the caller feeds it the time and the tendon
closure the servo encoder would read, so a unit test can drive it with a
fake clock.

Two rule sets, one per ROS interface:

* :class:`DriverRules` (interface A, the original driver): finished when two
  readings 0.1 s apart match, or after 5 s; then the torque drops to the
  holding torque min(13 %, effort); every goal SUCCEEDS.
* :class:`NoeticRules` (interface B): SUCCEEDED once within 0.1 rad of the
  goal (in its knuckle angle), ABORTED after 3 s.
"""
import enum

from sake_sim.gripper import command as C
from sake_sim.gripper import params as P


class Mode(enum.Enum):
    RELEASED = "released"  # torque off: the springs open the fingers
    POSITION = "position"  # go to a closure, at most the torque limit
    TORQUE = "torque"  # close until the fingers stop, pressing with the torque limit


class Outcome(enum.Enum):
    SUCCEEDED = "succeeded"
    ABORTED = "aborted"
    PREEMPTED = "preempted"


class Setpoint:
    """What the servo is told: mode, target closure (rad), torque (N m at its shaft).
    ``pwm`` is the cap the torque-limit register puts on the motor's command, as the stall
    torque it gives (N m; it caps the motor's speed): the torque itself unless the driver
    sets the two apart, as its calibration does (goal torque 100 under a limit of 500,
    DRV). ``version`` counts every change; ``move`` only those that command a move (a goal,
    a calibration, a cancel's hold), not the driver's drop to its holding torque after one."""

    __slots__ = ("mode", "closure", "torque", "pwm", "version", "move")

    def __init__(self, mode=Mode.RELEASED, closure=0.0, torque=0.0, version=0, move=0,
                 pwm=None):
        self.mode, self.closure, self.torque, self.version = mode, closure, torque, version
        self.pwm = torque if pwm is None else pwm
        self.move = move


class Goal:
    """A driver command: mode, the opening to go to (a fraction of the servo's calibrated
    stroke, 1 = open: command.Stroke; None in torque mode and release) and the servo's
    torque limit (N m). The driver that runs it turns the opening into a closure with its
    own calibration."""

    __slots__ = ("mode", "opening", "torque")

    def __init__(self, mode, opening, torque):
        self.mode, self.opening, self.torque = mode, opening, torque

    @classmethod
    def from_percent(cls, position, max_effort):
        """Interface A goal; clamps to 0..100, raises BadCommand on NaN/inf."""
        position = C.clamp_percent(position, "position")
        effort = C.clamp_percent(max_effort, "max_effort")
        if effort == 0.0:
            return cls(Mode.RELEASED, None, 0.0)
        if position == 0.0:
            return cls(Mode.TORQUE, None, C.effort_to_torque(effort))
        return cls(Mode.POSITION, C.percent_to_opening(position), C.effort_to_torque(effort))

    @classmethod
    def from_noetic(cls, position, max_effort):
        """Interface B goal (radians, effort 0..1); raises BadCommand on NaN/inf."""
        position = C.finite(position, "position")
        effort = C.clamp(C.finite(max_effort, "max_effort"), 0.0, 1.0)
        if effort == 0.0:
            return cls(Mode.RELEASED, None, 0.0)
        return cls(Mode.POSITION, C.noetic_to_opening(position), C.noetic_effort_to_torque(effort))

    def closure(self, stroke):
        """The closure this goal sends the servo to on ``stroke``, rad: a torque-mode close
        aims at every joint's closed stop (it closes until stopped), a release at open."""
        if self.mode is Mode.TORQUE:
            return P.CLOSURE_MAX
        if self.mode is Mode.RELEASED:
            return 0.0
        return stroke.closure(self.opening)


class Report:
    """A finished goal: outcome and what the simulation measured (SI)."""

    __slots__ = ("outcome", "closure", "torque", "stalled", "reached_goal", "text")

    def __init__(self, outcome, closure, torque, stalled, reached_goal, text=""):
        self.outcome, self.closure, self.torque = outcome, closure, torque
        self.stalled, self.reached_goal = stalled, reached_goal
        self.text = text  # why, when it did not succeed

    def __repr__(self):
        return "Report(%s, closure=%.3f, torque=%.3f, stalled=%s, reached=%s)" % (
            self.outcome.value, self.closure, self.torque, self.stalled, self.reached_goal)


class DriverRules:
    """Interface A: done when motion stops (two equal polls) or after 5 s.

    One deviation: the real servo moves at full speed at once, while our
    minimum-jerk reference starts gently, so two equal readings right after a
    command would end it before the fingers moved. Equal readings count as
    "stopped" only when the reference has arrived, or is more than
    REACHED_TOLERANCE ahead of the fingers (they are blocked).
    """

    holding = True
    timeout = P.DRIVER_MOTION_TIMEOUT
    timeout_outcome = Outcome.SUCCEEDED

    def done(self, target, closure, previous, reference, arrived, stroke):
        if previous is None or abs(closure - previous) >= P.DRIVER_STILL_TOLERANCE:
            return False
        return arrived or abs(reference - closure) > P.REACHED_TOLERANCE


class NoeticRules:
    """Interface B: done within 0.1 rad of the goal (its radians, read off the servo
    through the calibrated stroke); ABORTED after 3 s."""

    holding = False
    timeout = P.NOETIC_TIMEOUT
    timeout_outcome = Outcome.ABORTED

    def done(self, target, closure, previous, reference, arrived, stroke):
        return abs(stroke.noetic(closure) - stroke.noetic(target)) < P.NOETIC_GOAL_TOLERANCE


class _Move:
    __slots__ = ("goal", "target", "started", "next_poll", "previous")

    def __init__(self, goal, target, now):
        self.goal, self.target, self.started = goal, target, now
        self.next_poll = now + P.DRIVER_POLL_PERIOD
        self.previous = None


class Driver:
    """Setpoint, calibration and running goal of one gripper's servo.

    ``stroke`` (command.Stroke) is the servo's calibrated travel: every goal's opening
    and every reading is measured on it. A calibration replaces it with the one it
    finds; until then it is the one given (the model's on its engine: Stroke.default).
    """

    def __init__(self, rules=None, calibration_duration=P.CALIBRATION_DURATION, stroke=None):
        self.rules = rules or DriverRules()
        self.calibration_duration = calibration_duration
        self.stroke = stroke or C.Stroke(P.STROKE_CLOSURE)
        self.setpoint = Setpoint()
        self._move = None
        self._calibration_until = None
        self._calibration_open = False

    @property
    def busy(self):
        return self._move is not None

    @property
    def waiting(self):
        """A goal runs or a calibration's opening is due: update() has something to decide."""
        return self._move is not None or self._calibration_until is not None

    def _set(self, mode, closure, torque, move=True, pwm=None):
        sp = self.setpoint
        self.setpoint = Setpoint(mode, closure, torque, sp.version + 1, sp.move + bool(move), pwm)

    def start(self, goal, now, closure):
        """Starts a goal; returns the report of a goal it preempts, or None.

        A release finishes at once (the real driver returns immediately).
        """
        preempted = self._finish(Outcome.PREEMPTED, closure) if self._move else None
        self._calibration_until = None
        target = goal.closure(self.stroke)
        self._set(goal.mode, target, goal.torque)
        self._move = _Move(goal, target, now)
        self._move.previous = closure if isinstance(self.rules, DriverRules) else None
        return preempted

    def cancel(self, closure):
        """Cancel holds the current position (at the goal's torque) and ends the goal."""
        if self._move is None:
            return None
        goal = self._move.goal
        if goal.mode != Mode.RELEASED:
            self._set(Mode.POSITION, closure, goal.torque)
        return self._finish(Outcome.PREEMPTED, closure)

    def calibrate(self, now, closure):
        """Starts calibration: close in torque mode at the calibration's torque (4 s by
        default), record where the servo stopped as its zero, then open (DRV).

        Ends (preempts) a running goal.
        """
        preempted = self._finish(Outcome.PREEMPTED, closure) if self._move else None
        self._set(Mode.TORQUE, P.CLOSURE_MAX, P.CALIBRATION_TORQUE, pwm=P.CALIBRATION_PWM)
        self._calibration_until = now + self.calibration_duration
        self._calibration_open = False
        return preempted

    @property
    def calibrating(self):
        """True from calibrate() until the opening move that follows it has finished."""
        return self._calibration_until is not None or self._calibration_open

    def update(self, now, closure, torque=0.0, reference=None, arrived=True):
        """Advances to ``now``; returns a Report when the running goal finished.

        Args:
          now: time, s.
          closure: the tendon closure the servo reads, rad.
          torque: the torque the servo applies now, N m at its shaft.
          reference: where the servo's reference is now, rad (default: the goal).
          arrived: the reference has reached the goal.
        """
        if reference is None:
            reference = self.setpoint.closure
        if self._calibration_until is not None and now >= self._calibration_until:
            self._calibration_until = None  # closed for 4 s: that is zero; now open (DRV)
            self.stroke = C.Stroke(closure)
            self.start(Goal.from_percent(100.0, 100.0), now, closure)
            self._calibration_open = True
        move = self._move
        if move is None:
            return None
        goal = move.goal
        elapsed = now - move.started
        if goal.mode == Mode.RELEASED:
            return self._finish(Outcome.SUCCEEDED, closure, torque)
        if isinstance(self.rules, NoeticRules):
            if self.rules.done(move.target, closure, None, reference, arrived, self.stroke):
                return self._finish(Outcome.SUCCEEDED, closure, torque)
        elif now >= move.next_poll:  # the real driver polls every 0.1 s
            move.next_poll += P.DRIVER_POLL_PERIOD
            if self.rules.done(move.target, closure, move.previous, reference, arrived,
                               self.stroke):
                return self._finish(Outcome.SUCCEEDED, closure, torque)
            move.previous = closure
        if elapsed >= self.rules.timeout:
            report = self._finish(self.rules.timeout_outcome, closure, torque)
            if report.outcome == Outcome.ABORTED:
                report.text = "not within %.2f rad of the goal after %.1f s" % (
                    P.NOETIC_GOAL_TOLERANCE, self.rules.timeout)
            return report
        return None

    def _finish(self, outcome, closure, torque=0.0):
        goal, target = self._move.goal, self._move.target
        self._move = None
        self._calibration_open = False
        if self.rules.holding and goal.mode != Mode.RELEASED and outcome != Outcome.PREEMPTED:
            # DRV: after every move the servo drops to min(13 %, effort).
            hold = min(goal.torque, P.HOLDING_EFFORT_FRACTION * P.SERVO_TORQUE_AT_FULL_EFFORT)
            self._set(self.setpoint.mode, self.setpoint.closure, hold, move=False)
        shortfall = target - closure
        if goal.mode == Mode.TORQUE:
            reached = True  # a torque-mode close's goal is to close until stopped
            stalled = shortfall > P.REACHED_TOLERANCE
        elif goal.mode == Mode.RELEASED:
            reached, stalled = True, False
        else:
            reached = abs(shortfall) < P.REACHED_TOLERANCE
            stalled = not reached and outcome != Outcome.PREEMPTED
        return Report(outcome, closure, torque, stalled, reached)
