"""Environment for tests that start ROS processes: logs in a temp ROS_HOME, loopback."""
import os
import socket
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def ros_env(**extra):
    env = dict(os.environ)
    env["ROS_HOME"] = tempfile.mkdtemp(prefix="sake_sim_roshome_")
    env["ROS_IP"] = "127.0.0.1"
    env.pop("ROS_HOSTNAME", None)
    paths = env.get("ROS_PACKAGE_PATH", "").split(":")
    if ROOT not in paths:
        env["ROS_PACKAGE_PATH"] = ":".join([ROOT] + [p for p in paths if p])
    env.update(extra)
    return env
