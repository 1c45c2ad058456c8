"""Keeps simulated time in step with the wall clock (ROS- and engine-free).

``Pacer.after_step(sim_time)`` sleeps until the wall clock catches up with the
simulation at the requested real-time factor, and reports (at most once per
``warn_every`` s) when the engine cannot keep up.
"""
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
