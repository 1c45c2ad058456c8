"""Shared set-up. Tests run from the checkout with the venv of scripts/setup.sh.

The tests are filed by what they need: ``unit/`` neither an engine nor ROS (the
mechanism, the driver, the layers' rule), ``engine/`` a physics engine but no ROS,
``ros/`` ROS (a master, messages, launches), ``rostest/`` the .test files rostest runs
and their clients. Each folder's tests carry the folder's marker. When only unit tests
are asked for (``make test-unit``), the engines and ROS cannot be imported at all, so a
unit test that reaches one fails instead of quietly becoming slow.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
for p in (os.path.join(ROOT, "src"), os.path.join(ROOT, "gen")):
    if p not in sys.path:
        sys.path.insert(0, p)

KINDS = ("unit", "engine", "ros")
#: What a unit test must not reach: the engines' bindings and the ROS client libraries.
NOT_IN_UNIT_TESTS = ("pybullet", "dartpy", "rospy", "actionlib", "roslaunch", "rostest")


def _kind(path):
    rel = os.path.relpath(str(path), HERE).split(os.sep)
    return rel[0] if rel[0] in KINDS else None


def pytest_configure(config):
    paths = [os.path.abspath(a.split("::")[0]) for a in config.args] or [os.getcwd()]
    config.unit_only = all(_kind(p) == "unit" for p in paths)
    if config.unit_only:
        for name in NOT_IN_UNIT_TESTS:
            sys.modules.setdefault(name, None)  # import raises ImportError


def pytest_collection_modifyitems(config, items):
    import pytest
    for item in items:
        kind = _kind(item.fspath)
        if kind:
            item.add_marker(getattr(pytest.mark, kind))
