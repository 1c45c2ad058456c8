"""joint_trajectory_controller's semantics in the core (pure logic): validation with its
error codes, the splines, the path and goal tolerance checks."""
import math

import pytest

from sake_sim.mounts import joint_trajectory as JT

JOINTS = ("a", "b")
LIMITS = ((-2.0, 2.0), (-1.0, 1.0))


def check(names, points, stamp=0.0, now=10.0):
    return JT.validate(names, points, JOINTS, LIMITS, stamp, now)


def test_points_are_reordered_to_the_controllers_joints_and_start_now():
    start, points = check(["b", "a"], [(1.0, [0.5, 1.5], [], [])])
    assert start == 10.0 and points[0].positions == (1.5, 0.5) and points[0].velocities is None


@pytest.mark.parametrize("names, points, code, words", [
    (["a", "c"], [(1.0, [0, 0], [], [])], JT.INVALID_JOINTS, "unknown: ['c']"),
    (["a"], [(1.0, [0], [], [])], JT.INVALID_JOINTS, "missing: ['b']"),
    (["a", "a"], [(1.0, [0, 0], [], [])], JT.INVALID_JOINTS, "repeat"),
    (["a", "b"], [], JT.INVALID_GOAL, "no points"),
    (["a", "b"], [(1.0, [0, math.nan], [], [])], JT.INVALID_GOAL, "not finite"),
    (["a", "b"], [(math.inf, [0, 0], [], [])], JT.INVALID_GOAL, "not finite"),
    (["a", "b"], [(1.0, [0, 0], [], []), (1.0, [0, 0], [], [])], JT.INVALID_GOAL,
     "strictly increasing"),
    (["a", "b"], [(0.0, [0, 0], [], [])], JT.INVALID_GOAL, "strictly increasing"),
    (["a", "b"], [(1.0, [0], [], [])], JT.INVALID_GOAL, "need 2 values"),
    (["a", "b"], [(1.0, [0, 0], [], [1, 1])], JT.INVALID_GOAL, "accelerations without"),
    (["a", "b"], [(1.0, [0, 1.5], [], [])], JT.INVALID_GOAL, "outside its limits"),
])
def test_bad_goals_get_the_controllers_code_and_a_clear_text(names, points, code, words):
    with pytest.raises(JT.TrajectoryError) as e:
        check(names, points)
    assert e.value.code == code and words in str(e.value)


def test_a_trajectory_already_over_is_an_old_header():
    with pytest.raises(JT.TrajectoryError) as e:
        check(JOINTS, [(1.0, [0, 0], [], [])], stamp=5.0, now=10.0)
    assert e.value.code == JT.OLD_HEADER_TIMESTAMP and "ended 4.000 s ago" in str(e.value)


def test_splines_pass_through_their_points_linear_cubic_quintic():
    for vel, acc in (([], []), ([0.2, 0.0], []), ([0.2, 0.0], [0.0, 0.1])):
        start, pts = check(JOINTS, [(1.0, [1.0, 0.5], vel, acc), (2.0, [0.0, 0.0], [], [])])
        tr = JT.JointTrajectory(start, (0.0, 0.0), (0.0, 0.0), pts)
        assert tr.sample(start)[0] == pytest.approx((0.0, 0.0))
        q, v = tr.sample(start + 1.0 - 1e-9)
        assert q == pytest.approx((1.0, 0.5), abs=1e-6)
        if vel:
            assert v == pytest.approx(tuple(vel), abs=1e-5)
        assert tr.sample(start + 5.0) == ((0.0, 0.0), (0.0, 0.0))
    # before a future start the reference waits at the start state
    start, pts = check(JOINTS, [(1.0, [1.0, 0.5], [], [])], stamp=12.0)
    tr = JT.JointTrajectory(start, (0.3, 0.0), (0.0, 0.0), pts)
    assert tr.sample(11.0)[0] == (0.3, 0.0)


def execution(path=(), goal=(), goal_time=0.0):
    start, pts = check(JOINTS, [(1.0, [1.0, 0.0], [], [])])
    tr = JT.JointTrajectory(start, (0.0, 0.0), (0.0, 0.0), pts)
    return JT.Execution(JOINTS, tr, JT.tolerances(JOINTS, path, JT.DEFAULT_PATH_TOLERANCE),
                        JT.tolerances(JOINTS, goal, JT.DEFAULT_GOAL_TOLERANCE), goal_time)


def test_the_path_tolerance_aborts_and_none_means_none():
    ex = execution(path=[("a", 0.1)])
    assert ex.update(10.5, (0.45, 0.0), (1.0, 0.0)) is None  # 0.05 behind
    code, text = ex.update(10.5, (0.3, 0.0), (1.0, 0.0))
    assert code == JT.PATH_TOLERANCE_VIOLATED and "a is -0.2000 rad off its path" in text
    assert execution().update(10.5, (-3.0, 0.0), (0.0, 0.0)) is None  # no path tolerance


def test_the_goal_succeeds_within_tolerance_at_rest_else_aborts_after_goal_time():
    ex = execution(goal=[("b", 0.05)], goal_time=0.2)
    assert ex.update(11.0, (1.0, 0.04), (0.0, 0.0)) == (JT.SUCCESSFUL, "")
    assert ex.update(11.1, (1.0, 0.04), (0.3, 0.0)) is None  # still moving: wait
    assert ex.update(11.1, (1.02, 0.0), (0.0, 0.0)) is None  # a: 0.02 > 0.01 default
    code, text = ex.update(11.3, (1.02, 0.0), (0.0, 0.0))
    assert code == JT.GOAL_TOLERANCE_VIOLATED and "a is 0.0200 rad from its goal" in text


def test_tolerances_zero_default_negative_none_and_unknown_names():
    assert JT.tolerances(JOINTS, [("a", 0.0), ("b", -1.0)], 0.01) == [0.01, math.inf]
    with pytest.raises(JT.TrajectoryError) as e:
        JT.tolerances(JOINTS, [("z", 0.1)], 0.01)
    assert e.value.code == JT.INVALID_JOINTS
