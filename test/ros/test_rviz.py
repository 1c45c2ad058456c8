"""``rviz:=true``: RViz comes up over the simulation with its config and listens to what
the node publishes for it, on either interface (a real roslaunch, a real master, RViz on
a virtual screen)."""
import os
import signal
import subprocess
import time

import pytest

from rosenv import ROOT, free_port, ros_env

pytestmark = pytest.mark.slow  # launches, rostests, builds, long physics: not in make test-fast

SENSORS = ("L1_1", "L2_1", "L1_2", "L2_2")


@pytest.fixture
def screen():
    """A virtual X screen (Xvfb picks a free display and says which on a pipe)."""
    r, w = os.pipe()
    xvfb = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", "1024x768x24",
                             "-nolisten", "tcp"], pass_fds=(w,), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    os.close(w)
    with os.fdopen(r) as f:
        display = ":" + f.readline().strip()
    yield display
    xvfb.terminate()
    xvfb.wait(timeout=10)


def subscriptions(env, node, topics, timeout=60.0):
    """The topics of ``topics`` that ``node`` subscribes to, once it has them all (or at
    ``timeout``, wall s)."""
    import rosgraph
    master = rosgraph.Master("/test_rviz", master_uri=env["ROS_MASTER_URI"])
    end = time.monotonic() + timeout
    while True:
        try:
            _, subs, _ = master.getSystemState()
            got = {t for t, nodes in subs if node in nodes} & set(topics)
        except OSError:  # the master not up yet
            got = set()
        if got == set(topics) or time.monotonic() > end:
            return got
        time.sleep(0.2)


@pytest.mark.parametrize("mount, interface, base", (
    ("lift", "driver", "/ezgripper/main"), ("iiwa", "driver", "/ezgripper/main"),
    ("lift", "noetic", "/ezgripper_single_mount/ezgripper_controller/gripper_cmd")))
def test_rviz_listens_to_the_robot_the_objects_and_the_sensors(screen, mount, interface, base):
    port = free_port()
    env = ros_env(ROS_MASTER_URI="http://127.0.0.1:%d" % port, DISPLAY=screen)
    sim = subprocess.Popen(["roslaunch", "-p", str(port), "sake_sim", "sim.launch", "rviz:=true",
                            "mount:=" + mount, "interface:=" + interface,
                            "calibrate_on_start:=false"],
                           env=env, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True, start_new_session=True)
    try:
        topics = {"/tf", "/tf_static", base + "/objects/markers"} | {
            base + "/proximity/left_ezgripper_prox_" + s for s in SENSORS}
        got = subscriptions(env, "/rviz", topics)
        alive = sim.poll() is None
    finally:
        os.killpg(sim.pid, signal.SIGINT)
        out = sim.communicate(timeout=60)[0]
    assert alive, out[-3000:]
    assert got == topics, (sorted(topics - got), out[-3000:])
    assert "process has died" not in out, out[-3000:]


@pytest.mark.parametrize("mount, view", (("lift", "gripper"), ("gantry", "gripper"),
                                         ("iiwa", "arm")))
def test_the_launch_opens_the_mounts_view(mount, view):
    cmd = subprocess.run(["roslaunch", "--args", "/rviz", "sake_sim", "sim.launch", "rviz:=true",
                          "mount:=" + mount], env=ros_env(), cwd=ROOT, capture_output=True,
                         text=True, timeout=60, check=True).stdout
    assert "-d %s/rviz/%s.rviz" % (ROOT, view) in cmd, cmd
