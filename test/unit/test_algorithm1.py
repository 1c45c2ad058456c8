"""Algorithm 1, one test per branch (pure logic)."""
import pytest

from sake_sim.gripper import params as P
from sake_sim.gripper.algorithm1 import FingerUnderactuation
from sake_sim.gripper.tendon import BASE_WEIGHT as WB, TIP_WEIGHT as WT, finger_closure


def closing_finger(base=0.0, tip=0.0):
    f = FingerUnderactuation(base, tip)
    f.step(f.current + 0.01, base, tip, False, False)  # establish the closing direction
    return f


def test_closing_without_contact_moves_the_base_only():  # line 26
    f = closing_finger()
    base, tip = f.step(0.5, 0.45, 0.0, False, False)
    assert (base, tip) == (pytest.approx(0.5 / WB), 0.0)  # the base takes the whole closure
    assert f.phase == "close_base"


def test_base_sensor_hands_the_closure_to_the_tip():  # lines 17-18
    f = closing_finger()
    f.step(0.6, 0.58, 0.0, False, False)
    base, tip = f.step(0.9, 0.6, 0.0, True, False)
    assert base == pytest.approx(0.6 / WB)  # the base keeps its target
    # newPos - posOfBase (measured), through the tip's pulley
    assert tip == pytest.approx((0.9 - WB * 0.6) / WT)
    assert finger_closure(0.6, tip) == pytest.approx(0.9)  # the measured base and this tip
    assert f.phase == "close_tip"
    # stays handed over even when the sensor flickers off
    base, tip = f.step(1.2, 0.6, 0.3, False, False)
    assert base == pytest.approx(0.6 / WB) and tip == pytest.approx((1.2 - WB * 0.6) / WT)


def test_tip_sensor_presses_with_both_joints():  # lines 19-24
    f = closing_finger()
    f.step(0.6, 0.6, 0.0, True, False)
    base, tip = f.step(2.0, 0.62, 0.9, True, True)
    rest = 2.0 - finger_closure(0.62, 0.9)
    assert base == pytest.approx(0.62 + rest / 2)
    assert tip == pytest.approx(0.9 + rest / 2)
    assert finger_closure(base, tip) == pytest.approx(2.0)  # half each makes up the rest
    assert f.phase == "press"


def test_a_tip_on_its_closed_stop_presses_as_if_its_sensor_fired():  # addition 2
    # The base sensor fired short of the object (0.1 rad); the tip curled past it in free
    # air to its closed stop without its own sensor firing.
    f = closing_finger()
    f.step(0.2, 0.1, 0.0, True, False)
    base, tip = f.step(3.5, 0.1, P.JOINT_UPPER - 0.001, False, False)
    assert f.phase == "press"
    rest = 3.5 - finger_closure(0.1, P.JOINT_UPPER - 0.001)
    assert base == pytest.approx(0.1 + rest / 2)  # the base closes on again
    # a tip short of its stop, its sensor quiet, still closes alone
    f = closing_finger()
    f.step(0.2, 0.1, 0.0, True, False)
    f.step(3.5, 0.1, P.ON_CLOSED_STOP - 0.01, False, False)
    assert f.phase == "close_tip"
    # a base stopped by resistance (it touches already) stays held when its tip reaches
    # its stop
    f = closing_finger()
    f.step(0.3, 0.3, 0.0, False, False)
    f.step(0.3 + P.BASE_RESISTANCE_LAG + 0.1, 0.3, 0.0, False, False)  # resisted
    base, tip = f.step(3.5, 0.3, P.JOINT_UPPER - 0.001, False, False)
    assert f.phase == "close_tip" and base == pytest.approx(0.3)


def test_resisted_base_stops_where_it_is_and_hands_over():  # addition: resistance
    f = closing_finger()
    f.step(0.3, 0.3, 0.0, False, False)
    # base target 0.3 + lag: the base stuck at 0.3 while the target ran ahead
    f.step(0.3 + P.BASE_RESISTANCE_LAG + 0.1, 0.3, 0.0, False, False)
    base, tip = f.step(0.9, 0.3, 0.0, False, False)
    assert f.phase == "close_tip"
    assert base == pytest.approx(0.3)
    assert tip == pytest.approx((0.9 - WB * 0.3) / WT)


def test_base_at_its_limit_hands_over_to_the_tip():
    f = closing_finger()
    full_base = WB * P.JOINT_UPPER  # the closure of a finger whose base is at its limit
    f.step(full_base + 0.2, P.JOINT_UPPER, 0.0, False, False)  # target clipped at limit
    base, tip = f.step(full_base + 0.5, P.JOINT_UPPER, 0.0, False, False)
    assert f.phase == "close_tip"
    assert tip == pytest.approx(0.5 / WT)


def test_opening_opens_the_tip_first():  # lines 14-15
    f = closing_finger()
    f.step(0.5, 0.5, 0.0, True, False)
    f.step(1.5, 0.5, 1.0, True, False)
    base, tip = f.step(1.2, 0.5, 1.0, False, False)
    assert f.opening
    assert tip == pytest.approx((1.2 - WB * 0.5) / WT)
    assert base <= 0.5  # never driven further closed while the tip opens
    assert f.phase == "open_tip"


def test_opening_with_the_tip_open_opens_the_base():  # lines 9-13
    f = closing_finger()
    f.step(0.8, 0.8, 0.0, False, False)
    base, tip = f.step(0.4, 0.8, 0.0, False, False)
    assert (base, tip) == (pytest.approx(0.4 / WB), 0.0)
    assert f.phase == "open_base"


def test_a_still_reference_keeps_the_direction():  # PAPER SLIP 3
    f = closing_finger()
    f.step(0.8, 0.8, 0.0, True, False)
    f.step(1.6, 0.8, 0.8, True, False)
    f.step(1.2, 0.8, 0.8, False, False)  # opening: tip first
    base, tip = f.step(1.2, 0.8, 0.5, False, False)  # reference holds still
    assert f.opening and f.phase == "open_tip"
    assert base <= 0.8


def test_targets_stay_within_the_joint_limits():
    f = closing_finger()
    base, tip = f.step(10.0, 0.0, 0.0, False, False)
    assert base == P.JOINT_UPPER
    f = closing_finger()
    f.step(0.5, 0.5, 0.0, True, False)
    base, tip = f.step(10.0, 0.5, 0.0, True, False)
    assert tip == P.JOINT_UPPER


def test_a_tip_held_off_its_stop_lets_the_base_open():  # else the finger never reopens
    f = closing_finger()
    f.step(0.5, 0.5, 0.0, True, False)
    f.step(1.5, 0.5, 1.0, True, False)
    # opening, but the tip rests on something just above the "opened" tolerance
    stuck = P.TIP_OPEN_TOLERANCE + 0.01
    for ref in (1.0, 0.5, 0.0):
        base, tip = f.step(ref, 0.5, stuck, False, False)
    assert tip == P.JOINT_LOWER
    assert base == pytest.approx(0.0)  # newPos - posOfTip, clipped at the open stop
    assert f.phase == "open_tip"


def test_a_tip_that_follows_keeps_the_base_until_it_is_open():  # lines 14-15, unchanged
    f = closing_finger()
    f.step(0.5, 0.5, 0.0, True, False)
    f.step(1.5, 0.5, 1.0, True, False)
    before = f.base
    target = (1.2 - WB * 0.5) / WT  # the tip's opening target (line 15)
    base, tip = f.step(1.2, 0.5, target + 0.01, False, False)  # within tolerance of it
    assert tip == pytest.approx(target)
    assert base == before  # the base waits for the tip


def test_a_joint_past_its_stop_gives_the_tendon_no_closure():  # line 15, SLIP 6
    """A base pushed 0.18 rad past its open stop (the floor, on DART) while the finger
    opens: the tip's share is newPos less what the base holds within its travel, none,
    so the tip opens to its stop (unclipped, the base's -0.18 rad gave it 0.24 rad)."""
    f = closing_finger(0.5, 1.7)
    f.step(1.0, 0.5, 1.7, True, False)
    base, tip = f.step(0.0, -0.18, 1.7, True, False)  # opening: newPos at the open end
    assert f.phase == "open_tip"
    assert tip == P.JOINT_LOWER
