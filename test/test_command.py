"""The drivers' scales <-> SI, converted in one place."""
import math

import pytest

from sake_sim.gripper import command as C
from sake_sim.gripper import params as P


def test_percent_scale_is_the_real_drivers():
    assert C.percent_to_closure(100.0) == 0.0  # 100 = open
    assert C.percent_to_closure(0.0) == pytest.approx(P.CLOSURE_MAX)
    assert C.closure_to_percent(C.percent_to_closure(37.5)) == pytest.approx(37.5)


def test_effort_percent_maps_to_joint_torque():
    assert C.effort_to_torque(100.0) == pytest.approx(P.SERVO_TORQUE_AT_FULL_EFFORT)
    assert C.torque_to_effort(C.effort_to_torque(20.0)) == pytest.approx(20.0)


def test_noetic_scale_endpoints():
    assert C.noetic_to_closure(P.NOETIC_OPEN) == 0.0
    assert C.noetic_to_closure(P.NOETIC_CLOSED) == pytest.approx(P.CLOSURE_MAX)
    assert C.closure_to_noetic(C.noetic_to_closure(-0.5)) == pytest.approx(-0.5)
    assert C.noetic_to_closure(5.0) == pytest.approx(P.CLOSURE_MAX)  # clamped


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, "x", None])
def test_malformed_values_raise_a_clear_error(bad):
    with pytest.raises(C.BadCommand):
        C.clamp_percent(bad, "position")


def test_out_of_range_percent_is_clamped_like_the_driver():
    assert C.clamp_percent(150.0, "position") == 100.0
    assert C.clamp_percent(-3.0, "position") == 0.0


def test_tendon_closure_is_the_mean_finger_closure_through_the_pulleys():
    from sake_sim.gripper.tendon import BASE_WEIGHT, TIP_WEIGHT
    assert BASE_WEIGHT + TIP_WEIGHT == pytest.approx(2.0)
    assert BASE_WEIGHT / TIP_WEIGHT == pytest.approx(P.BASE_PULLEY_RADIUS / P.TIP_PULLEY_RADIUS)
    assert C.tendon_closure((0.5, 0.25, 0.7, 0.05)) == pytest.approx(
        0.5 * (BASE_WEIGHT * 1.2 + TIP_WEIGHT * 0.3))
    every_joint_closed = (P.JOINT_UPPER,) * 4
    assert C.tendon_closure(every_joint_closed) == pytest.approx(P.CLOSURE_MAX)
