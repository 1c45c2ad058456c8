"""Unknown names stop the node at startup with the valid choices (roslaunch, real master)."""
import os
import signal
import subprocess

import pytest

from rosenv import ROOT, free_port, ros_env

pytestmark = pytest.mark.slow  # launches, rostests, builds, long physics: not in make test-fast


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
    ("model:=wood", "valid: boxes, mesh, raw-mesh"),
    ("mount:=crane", "valid: lift, gantry, iiwa"),
])
def test_unknown_names_stop_the_node_with_the_choices(arg, listed):
    proc = launch(arg)
    assert "unknown" in proc.stdout and listed in proc.stdout, proc.stdout[-3000:]
    assert "process has died" in proc.stdout or "has died" in proc.stdout


def test_shutdown_with_a_goal_in_flight_ends_the_goal_and_every_process():
    """SIGINT to roslaunch while a client waits: the client gets a terminal state,
    the node and master exit (no stuck threads, no orphans)."""
    import os
    import signal
    import sys
    import time

    port = free_port()
    env = ros_env(ROS_MASTER_URI="http://127.0.0.1:%d" % port)
    sim = subprocess.Popen(["roslaunch", "-p", str(port), "sake_sim", "sim.launch",
                            "robot_state_publisher:=false", "calibrate_on_start:=false",
                            "object:=empty"], env=env, cwd=ROOT, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, start_new_session=True)
    client_code = (
        "import rospy, actionlib\n"
        "from control_msgs.msg import *\n"
        "rospy.init_node('c')\n"
        "ac = actionlib.SimpleActionClient('/ezgripper/main', GripperCommandAction)\n"
        "assert ac.wait_for_server(rospy.Duration(60))\n"
        "ac.send_goal(GripperCommandGoal(command=GripperCommand(0.0, 100.0)))\n"
        "print('SENT', flush=True)\n"
        "ok = ac.wait_for_result(rospy.Duration(30))\n"
        "print('STATE', ok, ac.get_state(), flush=True)\n")
    client = subprocess.Popen([sys.executable, "-c", client_code], env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        line = client.stdout.readline()
        while line and "SENT" not in line:
            line = client.stdout.readline()
        assert "SENT" in line
        os.killpg(sim.pid, signal.SIGINT)
        out, _ = sim.communicate(timeout=60)  # hang detection, not a speed check
        assert sim.returncode == 0, out[-3000:]
        assert "Traceback" not in out, out[-6000:]
        rest, _ = client.communicate(timeout=60)
        # the goal reached a terminal state before the server went away:
        # ABORTED (4) by the shutdown, or SUCCEEDED (3) if the close finished first
        assert "STATE True 4" in rest or "STATE True 3" in rest, rest[-2000:]
    finally:
        for p in (sim, client):
            if p.poll() is None:
                p.kill()
    time.sleep(0.5)
    # roslaunch ran in its own session: nothing of that session may be left
    leftovers = subprocess.run(["pgrep", "-s", str(sim.pid)], stdout=subprocess.PIPE,
                               text=True).stdout
    assert leftovers == "", leftovers


def test_gui_without_a_display_is_a_clear_error():
    port = free_port()
    env = ros_env(ROS_MASTER_URI="http://127.0.0.1:%d" % port)
    env.pop("DISPLAY", None)
    proc = subprocess.run(["roslaunch", "-p", str(port), "sake_sim", "sim.launch",
                           "robot_state_publisher:=false", "gui:=true"], env=env, cwd=ROOT,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=60)
    assert "gui needs a display" in proc.stdout, proc.stdout[-3000:]


def test_a_bad_scene_file_stops_the_node_before_anything_starts(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("objects:\n  - object: soup_can\n    colour: red\n")
    for arg, says in (("scene:=%s" % bad, "unknown key(s) colour"),
                      ("scene:=%s" % (tmp_path / "none.yaml"), "none.yaml does not exist")):
        proc = launch(arg)
        assert says in proc.stdout, proc.stdout[-3000:]
        assert "has died" in proc.stdout


def launch_and_run(launch_args, code):
    """Starts sim.launch (unpaced, no calibration) with ``launch_args``, runs the client
    ``code`` against it; returns (the client's output, the launch's log)."""
    import sys
    port = free_port()
    env = ros_env(ROS_MASTER_URI="http://127.0.0.1:%d" % port)
    sim = subprocess.Popen(["roslaunch", "-p", str(port), "sake_sim", "sim.launch",
                            "robot_state_publisher:=false", "calibrate_on_start:=false",
                            "real_time_factor:=0"] + list(launch_args),
                           env=env, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True, start_new_session=True)
    try:
        out = subprocess.run([sys.executable, "-c", code], env=env, stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True, timeout=120).stdout
    finally:
        os.killpg(sim.pid, signal.SIGINT)
        log = sim.communicate(timeout=60)[0]
    return out, log


def test_a_scene_file_and_a_model_through_the_launch_file():
    """scene:= places the file's objects (poses published), model:= picks the
    gripper model and its robot_description."""
    scene = os.path.join(ROOT, "test", "assets", "scene_two.yaml")
    code = (
        "import rospy\n"
        "from geometry_msgs.msg import PoseStamped\n"
        "rospy.init_node('c')\n"
        "for name in ('pipe_90mm', 'can'):\n"
        "    m = rospy.wait_for_message('/ezgripper/main/objects/' + name, PoseStamped, 60)\n"
        "    p = m.pose.position\n"
        "    print('POSE', name, round(p.x, 3) + 0.0, round(p.y, 3) + 0.0, round(p.z, 2) + 0.0, flush=True)\n"
        "d = rospy.get_param('/robot_description')\n"
        "print('BOXES', '<box' in d, 'SAKE_Finger_L2_Gen2' in d, flush=True)\n")
    out, _ = launch_and_run(["model:=mesh", "scene:=" + scene], code)
    assert "POSE pipe_90mm 0.0 0.0 0.0" in out, out[-2000:]
    assert "POSE can 0.15 0.05 0.05" in out, out[-2000:]
    assert "BOXES False True" in out, out  # the mesh model's description: SAKE's meshes


def test_the_gantry_through_the_launch_file_moves_the_palm_sideways():
    """mount:=gantry: its joints in /joint_states, its robot_description, and a palm
    target on <base>/palm moves the palm in x, y and z; a non-finite target is refused
    (the node keeps serving)."""
    code = (
        "import math, rospy\n"
        "from geometry_msgs.msg import Point\n"
        "from sensor_msgs.msg import JointState\n"
        "rospy.init_node('c')\n"
        "m = rospy.wait_for_message('/joint_states', JointState, 60)\n"
        "print('NAMES', ' '.join(m.name[4:]), flush=True)\n"
        "print('DESC', '<robot name=\"ezgripper_on_gantry\">' in rospy.get_param('/robot_description'), flush=True)\n"
        "pub = rospy.Publisher('/ezgripper/main/palm', Point, queue_size=1, latch=True)\n"
        "while pub.get_num_connections() == 0:\n"
        "    rospy.sleep(0.05)\n"
        "pub.publish(Point(float('nan'), 0.0, 0.0))\n"
        "rospy.sleep(0.5)\n"
        "pub.publish(Point(0.1, -0.05, 0.02))\n"
        "rospy.sleep(2.0)\n"
        "m = rospy.wait_for_message('/joint_states', JointState, 30)\n"
        "print('AT', ' '.join('%.3f' % abs(q) for q in m.position[4:]), flush=True)\n")
    out, log = launch_and_run(["mount:=gantry", "object:=empty"], code)
    assert "NAMES left_ezgripper_gantry_x left_ezgripper_gantry_y left_ezgripper_lift" \
        in out, out[-2000:]
    assert "DESC True" in out, out[-2000:]
    assert "AT 0.100 0.050 0.020" in out, out[-2000:]
    assert "palm target (nan, 0.0, 0.0) ignored" in log, log[-3000:]


@pytest.mark.parametrize("launch", ("sim.launch", "pick_place.launch"))
def test_robot_state_publisher_starts_unless_told_not_to(launch):
    def nodes(*args):
        return subprocess.run(["roslaunch", "--nodes", "sake_sim", launch] + list(args),
                              env=ros_env(), cwd=ROOT, capture_output=True, text=True,
                              timeout=60, check=True).stdout.split()
    assert "/robot_state_publisher" in nodes() and "/ezgripper" in nodes()
    assert nodes("robot_state_publisher:=false") == [n for n in nodes()
                                                     if n != "/robot_state_publisher"]


@pytest.mark.parametrize("calibrate", ("false", "true"))
def test_paused_starts_the_physics_paused_until_unpaused(calibrate):
    """paused:=true: sim time stands once the node is ready (at its start, or after the
    startup calibration), the gripper's action is served, and ~unpause_physics runs it."""
    code = (
        "import time, actionlib, rosgraph, rospy\n"
        "from control_msgs.msg import GripperCommandAction\n"
        "from std_srvs.srv import Empty\n"
        "master = rosgraph.Master('/c')\n"
        "while True:  # rospy reads /use_sim_time once, at init_node: after the launch set it\n"
        "    try:\n"
        "        if master.hasParam('/use_sim_time'):\n"
        "            break\n"
        "    except OSError:  # the master not up yet\n"
        "        pass\n"
        "    time.sleep(0.05)\n"
        "rospy.init_node('c')\n"
        "rospy.wait_for_service('/ezgripper/unpause_physics', 60)\n"
        "c = actionlib.SimpleActionClient('/ezgripper/main', GripperCommandAction)\n"
        "while c.action_client.last_status_msg is None:  # (wall time: sim time stands)\n"
        "    time.sleep(0.05)\n"
        "t0 = rospy.get_time()\n"
        "time.sleep(1.0)\n"
        "print('STOOD', rospy.get_time() == t0, '%.2f' % t0, flush=True)\n"
        "rospy.ServiceProxy('/ezgripper/unpause_physics', Empty)()\n"
        "end = time.monotonic() + 30\n"
        "while rospy.get_time() <= t0 + 0.5 and time.monotonic() < end:\n"
        "    time.sleep(0.05)\n"
        "print('RAN', rospy.get_time() > t0 + 0.5, flush=True)\n")
    out, log = launch_and_run(["paused:=true", "calibrate_on_start:=" + calibrate,
                               "calibration_duration:=1.0"], code)
    assert "STOOD True" in out, out[-2000:]
    assert "RAN True" in out, out[-2000:]
    stood = float(out.split("STOOD True ")[1].split()[0])
    if calibrate == "true":
        assert stood >= 1.0  # paused after the calibration's 1 s close, and its open
    else:
        assert stood == 0.0  # paused from the start
    assert "paused: call /ezgripper/unpause_physics to run" in log, log[-3000:]
