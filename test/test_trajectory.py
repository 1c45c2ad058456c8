"""Minimum-jerk reference."""
import pytest

from sake_sim.gripper import params as P
from sake_sim.gripper.trajectory import MinimumJerk


def test_starts_and_ends_at_rest():
    m = MinimumJerk(0.0, 0.0)
    m.retarget(2.0, 0.0)
    assert m.sample(0.0) == (0.0, 0.0, 0.0)
    assert m.sample(m.duration) == (2.0, 0.0, 0.0)
    assert m.sample(m.duration + 5) == (2.0, 0.0, 0.0)
    assert m.finished(m.duration) and not m.finished(0.5 * m.duration)


def test_midpoint_and_peak_speed_is_the_servo_limit():
    m = MinimumJerk(1.0, 0.0)
    m.retarget(3.0, 0.0)
    pos, vel, acc = m.sample(0.5 * m.duration)
    assert pos == pytest.approx(2.0)
    assert vel == pytest.approx(P.JOINT_VELOCITY_LIMIT)
    assert acc == pytest.approx(0.0, abs=1e-9)
    speeds = [abs(m.sample(i * m.duration / 200)[1]) for i in range(201)]
    assert max(speeds) <= P.JOINT_VELOCITY_LIMIT + 1e-9


def test_retarget_starts_from_the_current_reference():
    m = MinimumJerk(0.0, 0.0)
    m.retarget(2.0, 0.0)
    here = m.sample(0.3)[0]
    m.retarget(0.0, 0.3)
    assert m.sample(0.3)[0] == pytest.approx(here)
    assert m.sample(0.3 + m.duration)[0] == 0.0


def test_tiny_moves_take_the_minimum_duration():
    m = MinimumJerk(0.0, 0.0)
    m.retarget(1e-6, 0.0)
    assert m.duration > 0.0
