"""Every test/rostest/*.test, run by rostest under its own master, counted here by pytest."""
import glob
import os
import subprocess
import xml.etree.ElementTree as ET

import pytest

from rosenv import ROOT, ros_env

pytestmark = pytest.mark.slow  # launches, rostests, builds, long physics: not in make test-fast

TESTS = sorted(os.path.basename(p) for p in glob.glob(os.path.join(ROOT, "test", "rostest", "*.test")))
#: The node's real-time factor in every rostest (each .test's real_time_factor default,
#: checked below; catkin's run_tests runs them without arguments). CHOSEN:
#: fast, yet the same on any host. The clients' bounds are in sim time (a result within
#: 5 s, a cancel before a 7 s close ends) and what they wait for takes wall time (a
#: connection, a callback in a client busy with joint_states and /clock); unpaced, sim
#: time has run 70-100x on fast hosts, twice slower ones', and a 5 s bound was then
#: 50 ms of wall time: driver_contract's test_10 and the divergence test failed in clean
#: clones there. At 20x, about what a slow host reaches unpaced (the lift
#: through ROS at 17-32x, bench_ros.py), 5 s of sim is 250 ms.
PACE = 20.0


def test_there_are_rostests():
    assert len(TESTS) >= 6


@pytest.mark.parametrize("launch", TESTS)
def test_every_rostest_paces_the_node_at_the_tests_pace(launch):
    root = ET.parse(os.path.join(ROOT, "test", "rostest", launch)).getroot()
    pace = {a.get("name"): a.get("default") for a in root.findall("arg")}.get("real_time_factor")
    assert pace is not None and float(pace) == PACE, (launch, pace)
    used = [e for e in root.iter() if e.get("name") == "real_time_factor" and e.get("value")]
    assert [e.get("value") for e in used] == ["$(arg real_time_factor)"], launch


@pytest.mark.parametrize("launch", TESTS)
def test_rostest(launch):
    proc = subprocess.run(["rostest", "sake_sim", launch], env=ros_env(), cwd=ROOT,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=400)
    out = proc.stdout
    # rostest says SUCCESS with "TESTS: 0" when the node under test died before the
    # test node reported (a divergence that killed it): that is a failure.
    assert proc.returncode == 0 and "RESULT: SUCCESS" in out, out[-6000:]
    assert " * TESTS: 0" not in out, out[-6000:]
