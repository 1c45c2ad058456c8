"""The references: minimum jerk (the mount) and the servo's trapezoid."""
import pytest

from sake_sim.gripper.trajectory import MinimumJerk, ServoProfile

SPEED = 3.0  # rad/s


def test_starts_and_ends_at_rest():
    m = MinimumJerk(0.0, 0.0)
    m.retarget(2.0, 0.0, SPEED)
    assert m.sample(0.0) == (0.0, 0.0, 0.0)
    assert m.sample(m.duration) == (2.0, 0.0, 0.0)
    assert m.sample(m.duration + 5) == (2.0, 0.0, 0.0)
    assert m.finished(m.duration) and not m.finished(0.5 * m.duration)


def test_midpoint_and_peak_speed_is_the_given_speed():
    m = MinimumJerk(1.0, 0.0)
    m.retarget(3.0, 0.0, SPEED)
    pos, vel, acc = m.sample(0.5 * m.duration)
    assert pos == pytest.approx(2.0)
    assert vel == pytest.approx(SPEED)
    assert acc == pytest.approx(0.0, abs=1e-9)
    speeds = [abs(m.sample(i * m.duration / 200)[1]) for i in range(201)]
    assert max(speeds) <= SPEED + 1e-9


def test_retarget_starts_from_the_current_reference():
    for ref in (MinimumJerk(0.0, 0.0), ServoProfile(0.0, 0.0)):
        ref.retarget(2.0, 0.0, SPEED)
        here = ref.sample(0.3)[0]
        ref.retarget(0.0, 0.3, SPEED)
        assert ref.sample(0.3)[0] == pytest.approx(here)
        assert ref.sample(0.3 + ref.duration)[0] == pytest.approx(0.0, abs=1e-12)


def test_tiny_moves_take_the_minimum_duration():
    m = MinimumJerk(0.0, 0.0)
    m.retarget(1e-6, 0.0, SPEED)
    assert m.duration > 0.0


def test_the_servo_profile_runs_at_top_speed_after_spinning_up():
    s = ServoProfile(0.0, 0.0)
    s.retarget(3.0, 0.0, SPEED, spin_up=0.05)
    assert s.duration == pytest.approx(3.0 / SPEED + 0.05)  # half a spin-up lost at each end
    assert s.sample(0.5 * s.duration) == pytest.approx((1.5, SPEED, 0.0))
    assert s.sample(0.025)[1] == pytest.approx(0.5 * SPEED)
    samples = [s.sample(i * s.duration / 300) for i in range(301)]
    assert max(abs(v) for _, v, _ in samples) <= SPEED + 1e-9
    positions = [p for p, _, _ in samples]
    assert positions == sorted(positions) and positions[-1] == 3.0
    s.retarget(1.0, s.duration, SPEED, spin_up=0.05)  # back down
    assert s.sample(s.t0 + 0.5 * s.duration)[1] < 0.0
    assert s.sample(s.t0 + s.duration) == (1.0, 0.0, 0.0)


def test_a_short_servo_move_never_reaches_top_speed():
    s = ServoProfile(0.0, 0.0)
    s.retarget(0.01, 0.0, SPEED, spin_up=0.05)
    assert s.speed < SPEED
    assert s.sample(s.duration) == (0.01, 0.0, 0.0)
    assert s.sample(0.5 * s.duration)[0] == pytest.approx(0.005)
