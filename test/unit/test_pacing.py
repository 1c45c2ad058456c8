"""Real-time pacing, with a fake wall clock."""
import pytest

import threading

from sake_sim.orchestration.pacing import BEHIND_WARNING, Pacer, Pause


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


class Loop:
    """A physics loop in a thread: counts its periods, holds when paused."""

    def __init__(self, pause):
        self.pause, self.periods, self.ticks = pause, 0, 0
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        while not self.stop.is_set():
            if self.pause.requested:
                self.pause.hold(0.01, self.tick, self.stop.is_set)
                continue
            self.periods += 1

    def tick(self):
        self.ticks += 1

    def end(self):
        self.stop.set()
        self.thread.join(10)
        assert not self.thread.is_alive()


def test_a_requested_pause_holds_the_loop_until_resumed():
    pause = Pause()
    loop = Loop(pause)
    try:
        pause.request(loop.thread.is_alive, timeout=10)
        held = loop.periods
        while loop.ticks < 3:  # held a while, calling meanwhile
            threading.Event().wait(0.01)
        assert loop.periods == held
        pause.request(loop.thread.is_alive, timeout=10)  # paused again: returns at once
        assert pause.resume() and not pause.resume()  # True only when it was paused
        while loop.periods == held:
            threading.Event().wait(0.01)
    finally:
        loop.end()


def test_a_request_without_a_loop_or_resumed_meanwhile_returns():
    pause = Pause()
    pause.request(lambda: False, timeout=10)  # no loop: nothing to wait for
    assert pause.requested
    pause.resume()
    other = threading.Timer(0.05, pause.resume)  # resumed before any loop held
    other.start()
    pause.request(lambda: True, timeout=10)
    assert not pause.requested
    other.join()


def test_a_loop_that_never_holds_is_a_timeout_and_stop_ends_a_hold():
    pause = Pause()
    with pytest.raises(TimeoutError):
        pause.request(lambda: True, timeout=0.05)
    loop = Loop(pause)  # paused from its start
    while loop.ticks < 1:
        threading.Event().wait(0.01)
    assert loop.periods == 0
    loop.end()  # stop() ends the hold: the thread finishes
    started_paused = Loop(Pause(paused=True))  # (paused:=true: held from the first period)
    while started_paused.ticks < 1:
        threading.Event().wait(0.01)
    assert started_paused.periods == 0
    started_paused.end()
