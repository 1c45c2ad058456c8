"""A repeated error logged once per cause, then as a count (no ROS here: unit-tested).

A scene that keeps diverging put the same line into the log every period (2,379
times in 20 s); a reader needs the cause once and how often it came back.
"""
import re

#: The numbers in a message (times, speeds, positions) are not part of its cause.
_NUMBER = re.compile(r"[-+]?\d+(\.\d+)?([eE][-+]?\d+)?")


def cause_of(text):
    """The message with its numbers blanked: equal for the same cause."""
    return _NUMBER.sub("#", text)


class RepeatedLog:
    """Decides which lines to log: a cause's first message in full; while it recurs, one
    line every ``period`` s (of the caller's clock) saying how often it came since."""

    def __init__(self, period=10.0):
        self.period = period
        self._seen = {}  # cause -> [time of the last line, repeats since it]

    def line(self, text, now):
        """The line to log for ``text`` at ``now``, or None to log nothing."""
        cause = cause_of(text)
        seen = self._seen.get(cause)
        if seen is None:
            self._seen[cause] = [now, 0]
            return text
        seen[1] += 1
        if now - seen[0] < self.period:
            return None
        count, seen[0], seen[1] = seen[1], now, 0
        return "%s (and %d more times like it in the last %.0f s)" % (text, count,
                                                                     self.period)
