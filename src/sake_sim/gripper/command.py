"""The one place where the drivers' scales meet SI units.

Inside sake_sim a command is a *closure*: the finger's total rotation
base + tip in radians, Algorithm 1's ``newPos`` (0 = open, CLOSURE_MAX = every
joint on its closed stop), and the servo's torque limit in N m at its shaft. The
drivers' position scales are fractions of the servo's calibrated stroke
(:class:`Stroke`: 0 where a calibration's close stopped, 1 at the open stops), as
the real driver's percent is ticks from its calibrated zero over 2500. The ROS
boundary speaks either

* interface A (the original driver, DRV): position percent, **100 = open,
  0 = torque-mode close**, effort percent 0..100, 0 = release; or
* interface B (the noetic driver, DRV): knuckle angle in radians,
  -1.5707 = open, 0.27 = closed, effort 0..1.

The paper states its internal scale the other way round (0 = open,
100 = closed, section II-D): paper value = 100 - driver percent.
"""
import math

from sake_sim.gripper import params as P
from sake_sim.gripper import tendon


class BadCommand(ValueError):
    """A command field that is not a finite number."""


def finite(value, field):
    """Returns ``float(value)`` or raises :class:`BadCommand` for NaN/inf/non-numbers."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise BadCommand("%s must be a number, got %r" % (field, value))
    if not math.isfinite(v):
        raise BadCommand("%s must be finite, got %r" % (field, v))
    return v


def clamp(x, lo, hi):
    return lo if x < lo else hi if x > hi else x


def clamp_percent(value, field):
    """Interface A clamps out-of-range values to 0..100 as the real driver does."""
    return clamp(finite(value, field), 0.0, 100.0)


def percent_to_opening(position_percent):
    """Driver position percent (100 open .. 0 closed) -> the stroke's opening, 0..1."""
    return clamp(position_percent, 0.0, 100.0) / 100.0


def opening_to_percent(opening):
    return 100.0 * opening


def effort_to_torque(effort_percent):
    """Effort percent -> the servo's torque limit, N m at its shaft (driver: 8 e of 1023)."""
    return clamp(effort_percent, 0.0, 100.0) / 100.0 * P.SERVO_TORQUE_AT_FULL_EFFORT


def torque_to_effort(torque):
    return clamp(abs(torque) / P.SERVO_TORQUE_AT_FULL_EFFORT, 0.0, 1.0) * 100.0


_NOETIC_SPAN = P.NOETIC_CLOSED - P.NOETIC_OPEN


def noetic_to_opening(angle):
    """Interface B knuckle angle (rad, its own zero) -> the stroke's opening, 0..1: the
    driver maps its radians linearly onto the percent (NOETIC_OPEN = 100 %, NOETIC_CLOSED
    = 0 %, DRV), clamped to the range."""
    return clamp((P.NOETIC_CLOSED - angle) / _NOETIC_SPAN, 0.0, 1.0)


def opening_to_noetic(opening):
    return P.NOETIC_CLOSED - opening * _NOETIC_SPAN


class Stroke:
    """The servo's calibrated travel: closed (the zero) to open, as the driver measures it.

    The real driver's calibration closes in torque mode and sets the servo's offset so
    that the closed position reads zero; a goal is then ``zero + opening x 2500`` ticks
    and the servo's reading is its ticks from zero over 2500, clamped to 0..1 (DRV). So
    opening 0 is where a calibration's close stopped and 1 is the open stops. Here the
    zero is a tendon closure (rad): opening ``s`` is the closure ``zero (1 - s)``, which
    spans the calibrated zero to the open stops whatever the model's closed position.
    """

    __slots__ = ("zero",)

    def __init__(self, zero):
        zero = finite(zero, "calibrated zero")
        if not 0.0 < zero <= P.CLOSURE_MAX:
            raise ValueError("a calibrated zero must be a closure in (0, %.3f] rad, got %r"
                             % (P.CLOSURE_MAX, zero))
        self.zero = zero

    @classmethod
    def default(cls, engine, model):
        """The zero a calibration of ``model`` on ``engine`` finds (P.CALIBRATED_ZERO): a
        servo that was never calibrated in this run still reads as a calibrated one."""
        return cls(P.CALIBRATED_ZERO.get((engine, model), P.STROKE_CLOSURE))

    def closure(self, opening):
        """The tendon closure of an opening (0 = the zero, 1 = open), rad."""
        return self.zero * (1.0 - clamp(opening, 0.0, 1.0))

    def opening(self, closure):
        """The servo's reading: the opening at ``closure``, clamped to 0..1 as the driver's."""
        return clamp(1.0 - closure / self.zero, 0.0, 1.0)

    def percent(self, closure):
        """Interface A's position of ``closure``, percent (100 = open)."""
        return opening_to_percent(self.opening(closure))

    def noetic(self, closure):
        """Interface B's knuckle angle of ``closure``, its radians."""
        return opening_to_noetic(self.opening(closure))

    def __repr__(self):
        return "Stroke(zero=%.4f)" % self.zero


def noetic_effort_to_torque(effort):
    """Interface B effort 0..1 -> the servo's torque limit, N m at its shaft."""
    return clamp(effort, 0.0, 1.0) * P.SERVO_TORQUE_AT_FULL_EFFORT


def noetic_effort(torque):
    """The servo's torque (N m) as interface B's effort, 0..1."""
    return torque / P.SERVO_TORQUE_AT_FULL_EFFORT


def tendon_closure(positions):
    """What the servo encoder sees: the tendon's closure in rad (gripper/tendon.py).

    ``positions`` is (base 1, tip 1, base 2, tip 2). The tendon is inextensible,
    so the servo's position is a function of the finger joints.
    """
    return tendon.closure(positions)
