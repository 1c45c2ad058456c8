"""actionlib's periodic goal status, at its rate in sim time, woken by the physics loop.

Each actionlib ActionServer publishes its status list at ``actionlib_status_frequency``
(5 Hz by default) from a ``rospy.Timer``: a thread asleep on rospy's sim-time
condition. The node sets its rospy time at every 10 ms period (node.own_clock), and
rospy wakes every sim-time sleeper at every time it sets, to check its deadline:
unpaced, each server's timer thread woke ~2.7 times a period, some 50 times for each
status it published (one every 20 periods), and each wake took the interpreter from
the physics thread.
:class:`StatusTicker` stops those timers and publishes the same status
(``ActionServer.publish_status_async``, what the timer calls) at the same sim-time
rate from one thread of its own, which the physics loop wakes only when a status is
due. Nothing a client sees changes: the status lists, their rate, their stamps.
"""
import threading

from sake_sim.orchestration.controller import ticks

#: How long the ticker's thread waits for a wake before looking at the shutdown
#: flag again, s of wall time. CHOSEN: rospy's own sleepers wait 0.5 s at a time.
WAIT = 0.5


class StatusTicker:
    def __init__(self, period):
        self.period = period  # the physics loop's control period, s of sim time
        self._every = []  # (action server, publish every this many periods)
        self._due = []
        self._cond = threading.Condition()
        self._stopped = False
        self._thread = None

    def take_over(self, action_server):
        """Stops the started ``action_server``'s status timer and publishes its status
        here instead, at the same rate in sim time (none if it has no timer: a
        frequency of 0 turns the periodic status off in actionlib too)."""
        timer = getattr(action_server, "status_timer", None)
        if timer is None:
            return
        timer.shutdown()  # (its thread ends at its next deadline, without publishing)
        self._every.append((action_server, ticks(1.0 / action_server.status_frequency,
                                                 self.period)))
        if self._thread is None:
            self._thread = threading.Thread(target=self._run, name="sake_sim_status",
                                            daemon=True)
            self._thread.start()

    def tick(self, n):
        """The physics loop's n-th period has ended: wakes the thread if a status is due.
        A server due again before the thread has run gets one status, as a late timer
        fires once (unpaced, the thread can wait for the interpreter for several
        periods: the statuses came in bursts)."""
        self._make_due([s for s, every in self._every if n % every == 0])

    def tick_all(self):
        """Every server's status is due (the physics paused: no periods to count)."""
        self._make_due([s for s, _ in self._every])

    def _make_due(self, servers):
        if servers:
            with self._cond:
                self._due += [s for s in servers if s not in self._due]
                self._cond.notify()

    def stop(self):
        with self._cond:
            self._stopped = True
            self._cond.notify()

    def _run(self):
        while True:
            with self._cond:
                while not self._due and not self._stopped:
                    self._cond.wait(WAIT)
                if self._stopped:
                    return
                due, self._due = self._due, []
            for server in due:
                server.publish_status_async(None)
