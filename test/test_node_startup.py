"""Unknown names stop the node at startup with the valid choices (roslaunch, real master)."""
import subprocess

import pytest

from rosenv import ROOT, free_port, ros_env


def launch(*args, timeout=60):
    port = free_port()
    env = ros_env(ROS_MASTER_URI="http://127.0.0.1:%d" % port)
    return subprocess.run(["roslaunch", "-p", str(port), "sake_sim", "sim.launch",
                           "robot_state_publisher:=false"] + list(args),
                          env=env, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=timeout)


@pytest.mark.parametrize("arg, listed", [
    ("engine:=ode", "valid: bullet, dart"),
    ("object:=banana", "soup_can"),
    ("interface:=ros2", "valid: driver, noetic"),
])
def test_unknown_names_stop_the_node_with_the_choices(arg, listed):
    proc = launch(arg)
    assert "unknown" in proc.stdout and listed in proc.stdout, proc.stdout[-3000:]
    assert "process has died" in proc.stdout or "has died" in proc.stdout
