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


def wait_for(condition, timeout=5.0):
    end = threading.Event()
    for _ in range(int(timeout / 0.01)):
        if condition():
            return True
        end.wait(0.01)
    return condition()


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
        for n in range(20, 101):
            ticker.tick(n)
            if n % 10 == 0:  # (the thread's turn: a status due is published)
                assert wait_for(lambda: (len(fast.calls), len(slow.calls)) == (n // 20, n // 50))
        assert (len(fast.calls), len(slow.calls)) == (5, 2)
    finally:
        ticker.stop()


def test_a_server_due_again_before_the_thread_ran_gets_one_status():
    """As a late timer fires once: no burst of statuses when the thread was held up."""
    ticker = StatusTicker(period=0.01)
    fast = server(5.0)
    ticker.take_over(fast)
    try:
        with ticker._cond:  # the thread cannot take the due list meanwhile
            for n in range(1, 101):  # five times due
                ticker.tick(n)
        assert fast.done.wait(5.0)
        threading.Event().wait(0.2)
        assert len(fast.calls) == 1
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
