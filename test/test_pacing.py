"""Real-time pacing, with a fake wall clock."""
import pytest

from sake_sim.pacing import BEHIND_WARNING, Pacer


class FakeWall:
    def __init__(self):
        self.t = 100.0
        self.slept = []

    def clock(self):
        return self.t

    def sleep(self, s):
        self.slept.append(s)
        self.t += s


def test_sleeps_until_the_wall_clock_catches_up():
    w = FakeWall()
    p = Pacer(1.0, clock=w.clock, sleep=w.sleep)
    w.t += 0.0004  # the step took 0.4 ms of wall time
    assert p.after_step(0.001) == pytest.approx(0.0006)
    assert w.slept == [pytest.approx(0.0006)]


def test_a_real_time_factor_of_two_runs_twice_as_fast():
    w = FakeWall()
    p = Pacer(2.0, clock=w.clock, sleep=w.sleep)
    p.after_step(1.0)
    assert w.t - 100.0 == pytest.approx(0.5)


def test_after_a_restart_the_wall_time_before_it_is_not_made_up():
    w = FakeWall()
    p = Pacer(1.0, clock=w.clock, sleep=w.sleep)
    p.after_step(0.001)
    w.t += 5.0  # paused for 5 s of wall time at 1 ms of sim
    p.restart(0.001)
    w.t += 0.0004
    assert p.after_step(0.002) == pytest.approx(0.0006)  # paced again, not 5 s behind


def test_unpaced_never_sleeps():
    w = FakeWall()
    p = Pacer(0.0, clock=w.clock, sleep=w.sleep)
    assert p.after_step(50.0) == 0.0 and w.slept == []


def test_says_so_when_it_cannot_keep_up_but_not_every_step():
    w = FakeWall()
    said = []
    p = Pacer(1.0, clock=w.clock, sleep=w.sleep, warn=said.append)
    for i in range(1, 2001):  # every 1 ms step takes 2 ms of wall time
        w.t += 0.002
        p.after_step(0.001 * i)
    assert w.slept == []
    assert len(said) == 1 and "behind real time" in said[0]  # once per WARN_EVERY
    assert -p.after_step(2.0) > BEHIND_WARNING


def test_rejects_negative_or_nan_rates():
    for bad in (-1.0, float("nan")):
        with pytest.raises(ValueError):
            Pacer(bad)
