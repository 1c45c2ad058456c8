"""The action servers' periodic status, driven by the physics loop (sake_sim.ros.status).

Pure logic: a stand-in for actionlib's ActionServer (its status timer and its
publish_status_async) isolates the ticker; the rostest driver_contract checks the
real servers' status rate in sim time.
"""
import threading
import types

from sake_sim.ros.status import StatusTicker


def server(frequency):
    calls = []
    done = threading.Event()

    def publish(event):
        calls.append(event)
        done.set()

    timer = types.SimpleNamespace(stopped=False)
    timer.shutdown = lambda: setattr(timer, "stopped", True)
    return types.SimpleNamespace(status_timer=timer, status_frequency=frequency,
                                 publish_status_async=publish, calls=calls, done=done)


def test_takes_over_the_timer_and_publishes_at_its_rate_in_periods():
    ticker = StatusTicker(period=0.01)
    fast, slow = server(5.0), server(2.0)  # every 20 and every 50 periods
    ticker.take_over(fast)
    ticker.take_over(slow)
    assert fast.status_timer.stopped and slow.status_timer.stopped
    try:
        for n in range(1, 20):
            ticker.tick(n)
        assert not fast.done.wait(0.05)  # nothing due before the 20th period
        ticker.tick(20)
        assert fast.done.wait(5.0)
        assert not slow.done.is_set()
        for n in range(21, 101):
            ticker.tick(n)
        deadline = threading.Event()
        for _ in range(100):
            if len(fast.calls) == 5 and len(slow.calls) == 2:
                break
            deadline.wait(0.02)
        assert (len(fast.calls), len(slow.calls)) == (5, 2)
    finally:
        ticker.stop()


def test_a_server_without_a_timer_gets_no_status():
    """actionlib makes no timer at a status frequency of 0: none is added here either."""
    ticker = StatusTicker(period=0.01)
    quiet = server(0.0)
    del quiet.status_timer
    ticker.take_over(quiet)
    for n in range(1, 101):
        ticker.tick(n)
    assert not quiet.done.wait(0.1)
    ticker.stop()
