"""The package builds in a catkin workspace, and runs from its devel space."""
import os
import subprocess

from rosenv import ROOT, ros_env
import pytest

pytestmark = pytest.mark.slow  # launches, rostests, builds, long physics: not in make test-fast


def test_catkin_make_builds_and_the_devel_space_works(tmp_path):
    ws = tmp_path / "ws"
    (ws / "src").mkdir(parents=True)
    os.symlink(ROOT, ws / "src" / "sake_sim")
    env = ros_env()
    env.pop("ROS_PACKAGE_PATH", None)
    env.pop("PYTHONPATH", None)
    env["PWD"] = str(ws)  # catkin_make reads the shell's PWD, not the process cwd
    build = subprocess.run(["catkin_make", "-C", str(ws), "-DCATKIN_ENABLE_TESTING=ON"],
                           cwd=ws, env=env,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                           timeout=600)
    assert build.returncode == 0, build.stdout[-4000:]
    script = ("source devel/setup.bash && rospack find sake_sim && "
              "/usr/bin/python3 -c 'import control_msgs.msg as m; print(m.__file__)' && "
              "rostest sake_sim noetic_bullet.test")
    run = subprocess.run(["bash", "-c", script], cwd=ws, env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True, timeout=400)
    out = run.stdout
    assert run.returncode == 0, out[-4000:]
    lines = out.splitlines()
    assert lines[0].endswith("src/sake_sim")  # found through the workspace
    assert str(ws / "devel") in lines[1]  # control_msgs generated into devel
    assert "RESULT: SUCCESS" in out
