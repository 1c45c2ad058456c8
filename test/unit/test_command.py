"""The drivers' scales <-> SI, converted in one place."""
import math

import pytest

from sake_sim.gripper import command as C
from sake_sim.gripper import params as P


def test_percent_is_measured_from_the_calibrated_zero_to_the_open_stops():
    stroke = C.Stroke(2.5)
    assert stroke.closure(C.percent_to_opening(100.0)) == 0.0  # 100 = open
    assert stroke.closure(C.percent_to_opening(0.0)) == pytest.approx(2.5)  # 0 = the zero
    assert stroke.closure(C.percent_to_opening(40.0)) == pytest.approx(1.5)
    assert stroke.percent(stroke.closure(C.percent_to_opening(37.5))) == pytest.approx(37.5)
    # the reading is clamped as the driver's: past the zero reads 0, past open reads 100
    assert stroke.percent(3.0) == 0.0 and stroke.percent(-0.1) == 100.0


def test_a_stroke_needs_a_closure_in_the_tendons_range():
    for bad in (0.0, -1.0, P.CLOSURE_MAX + 0.1):
        with pytest.raises(ValueError):
            C.Stroke(bad)
    with pytest.raises(C.BadCommand):
        C.Stroke(math.nan)


def test_the_default_stroke_is_the_models_calibrated_zero_on_its_engine():
    assert C.Stroke.default("dart", "mesh").zero == P.CALIBRATED_ZERO[("dart", "mesh")]
    assert C.Stroke.default("bullet", "boxes").zero == P.STROKE_CLOSURE
    # the servo's 2500 ticks span the reference model's stroke (the spool's ratio)
    assert P.SERVO_TURN_PER_CLOSURE * P.STROKE_CLOSURE == pytest.approx(P.SERVO_STROKE)


def test_effort_percent_maps_to_joint_torque():
    assert C.effort_to_torque(100.0) == pytest.approx(P.SERVO_TORQUE_AT_FULL_EFFORT)
    assert C.torque_to_effort(C.effort_to_torque(20.0)) == pytest.approx(20.0)


def test_noetic_radians_map_linearly_onto_the_same_stroke():
    stroke = C.Stroke(2.5)
    assert C.noetic_to_opening(P.NOETIC_OPEN) == pytest.approx(1.0)
    assert C.noetic_to_opening(P.NOETIC_CLOSED) == 0.0
    assert stroke.closure(C.noetic_to_opening(P.NOETIC_CLOSED)) == pytest.approx(2.5)
    assert stroke.noetic(stroke.closure(C.noetic_to_opening(-0.5))) == pytest.approx(-0.5)
    assert C.noetic_to_opening(5.0) == 0.0  # clamped
    assert C.noetic_to_opening(-5.0) == 1.0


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
