"""The tests' tiers: ``make test-unit`` runs test/unit alone, sealed from the engines and
ROS, and passes (test/conftest.py)."""
import subprocess
import sys

from conftest import ROOT


def test_the_unit_tier_runs_alone_without_engines_or_ros():
    proc = subprocess.run([sys.executable, "-m", "pytest", "test/unit", "-q", "-rs",
                           "-p", "no:cacheprovider"], cwd=ROOT, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout[-4000:]
    # the sealing tests ran (were not skipped): one per module kept out
    assert "skipped" not in proc.stdout.splitlines()[-1], proc.stdout[-2000:]
    assert "test_engines_and_ros_cannot_be_imported" not in proc.stdout  # (none failed)
