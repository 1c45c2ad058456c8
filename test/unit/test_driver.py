"""The driver's semantics, driven with a fake clock (pure logic)."""
import math

import pytest

from sake_sim.gripper import command as C
from sake_sim.gripper import params as P
from sake_sim.gripper.driver import Driver, Goal, Mode, NoeticRules, Outcome

FULL = P.SERVO_TORQUE_AT_FULL_EFFORT
STROKE = C.Stroke(2.5)


class FakeServo:
    """Steps a driver at 1 ms; the fingers follow a scripted closure."""

    def __init__(self, driver):
        self.d, self.t = driver, 0.0

    def run_until_report(self, closure_of_t, arrived_after=0.5, limit=10.0):
        start = self.t
        while self.t - start < limit:
            self.t += 0.001
            c = closure_of_t(self.t - start)
            r = self.d.update(self.t, c, 0.1, reference=c, arrived=self.t - start >= arrived_after)
            if r is not None:
                return r, self.t - start
        return None, limit


def test_goal_semantics_of_interface_a():
    assert Goal.from_percent(50.0, 0.0).mode == Mode.RELEASED  # effort 0 = release
    g = Goal.from_percent(0.0, 20.0)  # exactly 0 = torque mode
    assert g.mode == Mode.TORQUE and g.closure(STROKE) == P.CLOSURE_MAX
    assert g.torque == pytest.approx(0.2 * FULL)
    g = Goal.from_percent(0.01, 100.0)  # anything above 0 = position mode
    assert g.mode == Mode.POSITION
    g = Goal.from_percent(250.0, 300.0)  # clamped like the real driver
    assert g.closure(STROKE) == 0.0 and g.torque == pytest.approx(FULL)
    with pytest.raises(C.BadCommand):
        Goal.from_percent(math.nan, 50.0)
    with pytest.raises(C.BadCommand):
        Goal.from_percent(50.0, math.inf)


def test_release_finishes_at_once():
    d = Driver()
    d.start(Goal.from_percent(100, 0), 0.0, 1.0)
    r = d.update(0.001, 1.0)
    assert r.outcome == Outcome.SUCCEEDED
    assert d.setpoint.mode == Mode.RELEASED


def test_finishes_when_two_polls_match_after_the_reference_arrived():
    d = Driver()
    s = FakeServo(d)
    d.start(Goal.from_percent(50, 100), 0.0, 0.0)
    target = d.stroke.closure(0.5)
    # moves for 0.5 s, then sits at the target
    r, t = s.run_until_report(lambda t: target * min(t / 0.5, 1.0))
    assert r.outcome == Outcome.SUCCEEDED and r.reached_goal and not r.stalled
    assert 0.5 < t <= 0.7 + 1e-6  # first matching pair of 0.1 s polls after arrival


def test_not_finished_while_the_reference_is_still_on_its_way():
    d = Driver()
    d.start(Goal.from_percent(50, 100), 0.0, 0.0)
    for i in range(1, 400):  # fingers barely move, reference just behind them
        assert d.update(i * 0.001, 0.0, reference=0.001, arrived=False) is None


def test_a_blocked_close_finishes_stalled_and_drops_to_the_holding_torque():
    d = Driver()
    s = FakeServo(d)
    d.start(Goal.from_percent(0, 100), 0.0, 0.0)
    assert d.setpoint.torque == pytest.approx(FULL)
    stuck = 1.2
    start = s.t
    r = None
    while r is None:
        s.t += 0.001
        r = d.update(s.t, min(stuck, 5 * (s.t - start)), reference=3.0, arrived=False)
    assert r.outcome == Outcome.SUCCEEDED and r.stalled and r.reached_goal
    assert d.setpoint.torque == pytest.approx(P.HOLDING_EFFORT_FRACTION * FULL)
    assert d.setpoint.mode == Mode.TORQUE  # a torque-mode close keeps squeezing


def test_a_goal_is_a_new_move_even_to_the_same_place_the_holding_torque_is_not():
    """Setpoint.move counts commanded moves: the servo's reference restarts (at the new
    goal's speed) on each, and not on the drop to the holding torque."""
    d = Driver()
    d.start(Goal.from_percent(100, 1), 0.0, 1.0)
    first = d.setpoint.move
    d.start(Goal.from_percent(100, 100), 0.05, 1.0)  # the same closure, its own speed
    assert d.setpoint.move == first + 1
    s = FakeServo(d)
    s.t = 0.05
    s.run_until_report(lambda t: 0.0)
    assert d.setpoint.torque == pytest.approx(P.HOLDING_EFFORT_FRACTION * FULL)
    assert d.setpoint.move == first + 1  # the hold is not a move


def test_holding_torque_is_min_of_13_percent_and_effort():
    d = Driver()
    d.start(Goal.from_percent(60, 5), 0.0, 1.0)
    s = FakeServo(d)
    s.run_until_report(lambda t: 1.0)
    assert d.setpoint.torque == pytest.approx(0.05 * FULL)


def test_gives_up_after_five_seconds():
    d = Driver()
    s = FakeServo(d)
    d.start(Goal.from_percent(10, 100), 0.0, 0.0)
    r, t = s.run_until_report(lambda t: 0.3 * math.sin(20 * t) + 0.5, arrived_after=99)
    assert r.outcome == Outcome.SUCCEEDED
    assert t == pytest.approx(P.DRIVER_MOTION_TIMEOUT, abs=0.002)


def test_a_new_goal_preempts_the_running_one():
    d = Driver()
    d.start(Goal.from_percent(10, 100), 0.0, 0.0)
    old = d.start(Goal.from_percent(90, 100), 0.5, 0.4)
    assert old.outcome == Outcome.PREEMPTED
    assert d.busy and d.setpoint.closure == pytest.approx(d.stroke.closure(0.9))


def test_cancel_holds_the_current_position():
    d = Driver()
    d.start(Goal.from_percent(0, 80), 0.0, 0.0)
    r = d.cancel(0.7)
    assert r.outcome == Outcome.PREEMPTED
    assert d.setpoint.mode == Mode.POSITION and d.setpoint.closure == 0.7
    assert d.setpoint.torque == pytest.approx(0.8 * FULL)
    assert not d.busy


def test_calibration_closes_for_four_seconds_records_zero_then_opens():
    d = Driver(stroke=STROKE)
    d.calibrate(0.0, 0.0)
    assert d.calibrating and d.setpoint.mode == Mode.TORQUE
    # the driver's torque: goal torque 100 of 1023, its PWM capped by the limit 500 (DRV)
    assert d.setpoint.torque == pytest.approx(P.SERVO_STALL_TORQUE * 100 / 1023)
    assert d.setpoint.pwm == pytest.approx(P.SERVO_STALL_TORQUE * 500 / 1023)
    d.update(3.9, 2.0)
    assert d.setpoint.mode == Mode.TORQUE and d.stroke is STROKE
    d.update(P.CALIBRATION_DURATION, 2.2)
    assert d.stroke.zero == 2.2  # where it stopped is now zero
    assert d.setpoint.mode == Mode.POSITION and d.setpoint.closure == 0.0  # opening
    assert d.calibrating
    s = FakeServo(d)
    s.t = P.CALIBRATION_DURATION
    r, _ = s.run_until_report(lambda t: 0.0)
    assert r.outcome == Outcome.SUCCEEDED and not d.calibrating


def test_noetic_rules_succeed_within_tolerance_and_abort_after_3_s():
    d = Driver(NoeticRules())
    goal = Goal.from_noetic(P.NOETIC_CLOSED, 1.0)
    d.start(goal, 0.0, 0.0)
    assert d.update(0.1, 0.0) is None
    r = d.update(0.2, goal.closure(d.stroke) - 0.01)
    assert r.outcome == Outcome.SUCCEEDED
    d.start(goal, 1.0, 0.0)
    r = None
    t = 1.0
    while r is None:
        t += 0.001
        r = d.update(t, 1.0)  # blocked by an object
    assert r.outcome == Outcome.ABORTED and t - 1.0 == pytest.approx(P.NOETIC_TIMEOUT, abs=0.002)


def test_noetic_goal_scale_and_release():
    assert Goal.from_noetic(P.NOETIC_OPEN, 0.5).closure(STROKE) == 0.0
    assert Goal.from_noetic(P.NOETIC_CLOSED, 0.5).closure(STROKE) == STROKE.zero
    assert Goal.from_noetic(0.0, 0.0).mode == Mode.RELEASED
    with pytest.raises(C.BadCommand):
        Goal.from_noetic(math.nan, 0.5)


def test_goals_and_readings_are_measured_on_the_drivers_own_stroke():
    d = Driver(stroke=C.Stroke(2.0))
    d.start(Goal.from_percent(25.0, 100.0), 0.0, 0.0)
    assert d.setpoint.closure == pytest.approx(1.5)
    d.calibrate(1.0, 1.5)
    d.update(1.0 + P.CALIBRATION_DURATION, 2.8)
    d.start(Goal.from_percent(25.0, 100.0), 6.0, 0.0)
    assert d.setpoint.closure == pytest.approx(2.1)  # the same percent on the new zero


def test_a_torque_close_past_the_zero_reports_zero_percent():
    d = Driver(stroke=C.Stroke(2.0))
    s = FakeServo(d)
    d.start(Goal.from_percent(0.0, 100.0), 0.0, 0.0)
    r, _ = s.run_until_report(lambda t: min(2.05, 4.0 * t))
    assert d.stroke.percent(r.closure) == 0.0 and r.reached_goal
