"""The one place where the drivers' scales meet SI units.

Inside sake_sim a command is a *closure*: the finger's total rotation
base + tip in radians, Algorithm 1's ``newPos`` (0 = open, CLOSURE_MAX = closed),
and the servo's torque limit in N m at its shaft. The ROS boundary speaks either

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


def percent_to_closure(position_percent):
    """Driver position percent (100 open .. 0 closed) -> closure in rad."""
    return (100.0 - clamp(position_percent, 0.0, 100.0)) / 100.0 * P.CLOSURE_MAX


def closure_to_percent(closure):
    return 100.0 - clamp(closure / P.CLOSURE_MAX, 0.0, 1.0) * 100.0


def effort_to_torque(effort_percent):
    """Effort percent -> the servo's torque limit, N m at its shaft (driver: 8 e of 1023)."""
    return clamp(effort_percent, 0.0, 100.0) / 100.0 * P.SERVO_TORQUE_AT_FULL_EFFORT


def torque_to_effort(torque):
    return clamp(abs(torque) / P.SERVO_TORQUE_AT_FULL_EFFORT, 0.0, 1.0) * 100.0


_NOETIC_SPAN = P.NOETIC_CLOSED - P.NOETIC_OPEN


def noetic_to_closure(angle):
    """Interface B knuckle angle (rad, its own zero) -> closure, clamped to the range."""
    s = clamp((angle - P.NOETIC_OPEN) / _NOETIC_SPAN, 0.0, 1.0)
    return s * P.CLOSURE_MAX


def closure_to_noetic(closure):
    return P.NOETIC_OPEN + clamp(closure / P.CLOSURE_MAX, 0.0, 1.0) * _NOETIC_SPAN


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
