"""A repeated error is logged once per cause, then as a count (pure logic)."""
from sake_sim.ros.repeats import RepeatedLog, cause_of


def test_numbers_are_not_part_of_a_cause():
    assert cause_of("object can at 888.5 m/s, 1e3 m") == cause_of("object can at 12 m/s, 4 m")
    assert cause_of("object can left") != cause_of("object cup left")


def test_a_cause_is_logged_once_then_counted_every_period():
    log = RepeatedLog(period=10.0)
    assert log.line("diverged at 1.0 s", 0.0) == "diverged at 1.0 s"
    assert [log.line("diverged at %d s" % t, t) for t in range(1, 10)] == [None] * 9
    assert log.line("diverged at 10 s", 10.0) == (
        "diverged at 10 s (and 10 more times like it in the last 10 s)")
    assert log.line("another cause 3", 10.5) == "another cause 3"
    assert log.line("diverged at 11 s", 11.0) is None
