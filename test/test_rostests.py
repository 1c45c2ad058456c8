"""Every test/*.test, run by rostest under its own master, counted here by pytest."""
import glob
import os
import subprocess

import pytest

from rosenv import ROOT, ros_env

pytestmark = pytest.mark.slow  # launches, rostests, builds, long physics: not in make test-fast

TESTS = sorted(os.path.basename(p) for p in glob.glob(os.path.join(ROOT, "test", "*.test")))


def test_there_are_rostests():
    assert len(TESTS) >= 6


@pytest.mark.parametrize("launch", TESTS)
def test_rostest(launch):
    proc = subprocess.run(["rostest", "sake_sim", launch], env=ros_env(), cwd=ROOT,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=400)
    out = proc.stdout
    # rostest says SUCCESS with "TESTS: 0" when the node under test died before the
    # test node reported (issue 13's divergence): that is a failure.
    assert proc.returncode == 0 and "RESULT: SUCCESS" in out, out[-6000:]
    assert " * TESTS: 0" not in out, out[-6000:]
