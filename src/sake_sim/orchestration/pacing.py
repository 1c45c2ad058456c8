"""Keeps simulated time in step with the wall clock, and pauses it (ROS- and engine-free).

``Pacer.after_step(sim_time)`` sleeps until the wall clock catches up with the
simulation at the requested real-time factor, and reports (at most once per
``warn_every`` s) when the engine cannot keep up. ``Pause`` stops a physics loop
between two periods from another thread, as Gazebo's pause_physics.
"""
import threading
import time

#: Fall this far behind (s of wall time) before saying so. CHOSEN: above a GC pause.
BEHIND_WARNING = 0.5
#: Say it at most this often, s of wall time. CHOSEN.
WARN_EVERY = 10.0


class Pacer:
    def __init__(self, real_time_factor, sim_start=0.0, clock=time.monotonic, sleep=time.sleep,
                 warn=None):
        if not real_time_factor >= 0.0:
            raise ValueError("real_time_factor must be >= 0 (0 = unpaced), got %r"
                             % (real_time_factor,))
        self.rate = real_time_factor
        self._clock, self._sleep, self._warn = clock, sleep, warn
        self._wall0 = clock()
        self._sim0 = sim_start
        self._warned_at = None

    def restart(self, sim_time):
        """Paces on from ``sim_time`` as from now: after a pause, the wall time it lasted
        is not made up by running unpaced."""
        self._wall0, self._sim0 = self._clock(), sim_time

    def after_step(self, sim_time):
        """Call after each step. Returns how far ahead (+, slept) or behind (-) it was, s."""
        if self.rate == 0.0:
            return 0.0
        ahead = (sim_time - self._sim0) / self.rate - (self._clock() - self._wall0)
        if ahead > 0.0:
            self._sleep(ahead)
        elif ahead < -BEHIND_WARNING and self._warn is not None:
            now = self._clock()
            if self._warned_at is None or now - self._warned_at > WARN_EVERY:
                self._warned_at = now
                self._warn("simulation is %.1f s behind real time (the engine is slower than "
                           "%.2fx real time)" % (-ahead, self.rate))
        return ahead


class Pause:
    """A physics loop's pause, asked for from any thread (a ROS service's).

    The loop calls ``hold`` at the top of each period while ``requested``; ``request``
    returns once the loop holds (the period under way finished), ``resume`` lets it go.
    """

    def __init__(self, paused=False):
        self._running, self._held = threading.Event(), threading.Event()
        if not paused:  # (paused: the loop holds from its first period)
            self._running.set()

    @property
    def requested(self):
        return not self._running.is_set()

    def request(self, loop_alive, timeout):
        """Pauses and waits (wall s, at most ``timeout``: else TimeoutError) until the loop
        holds; returns at once if it already does, if ``loop_alive()`` turns false (no
        loop to stop) or if another thread resumed meanwhile."""
        self._running.clear()
        deadline = time.monotonic() + timeout
        while not self._held.wait(0.01):
            if not loop_alive() or self._running.is_set():
                return
            if time.monotonic() > deadline:
                raise TimeoutError("the physics did not stop within %.0f s" % timeout)

    def resume(self):
        """Lets the loop run on; True if it was paused."""
        was = self.requested
        self._running.set()
        return was

    def hold(self, every, meanwhile, stop):
        """In the loop: waits until resumed or ``stop()``, calling ``meanwhile()`` every
        ``every`` s of wall time."""
        self._held.set()
        try:
            while not self._running.wait(every):
                if stop():
                    return
                meanwhile()
        finally:
            self._held.clear()
