"""The node's publishers never wait on a subscriber (sake_sim.ros.publishing).

The unit tests write through the real proxy into a real socket pair; the slow
one suspends a real subscriber process of a real simulator (roslaunch, master).
"""
import os
import signal
import socket
import struct
import subprocess
import sys
import time
import types

import pytest
from rospy.exceptions import TransportTerminated

from rosenv import ROOT, free_port, ros_env
from sake_sim.ros.publishing import _Unblocked


def frame(i, size=4000):
    """A TCPROS-like frame: a 4-byte length, then the body (its index repeated)."""
    body = struct.pack("<I", i) * (size // 4)
    return struct.pack("<I", len(body)) + body


def read_frames(sock):
    """Every whole frame the peer can read now: their indices."""
    sock.setblocking(False)
    data = b""
    while True:
        try:
            chunk = sock.recv(1 << 20)
        except BlockingIOError:
            break
        if not chunk:
            break
        data += chunk
    out = []
    while len(data) >= 4:
        (n,) = struct.unpack("<I", data[:4])
        assert len(data) >= 4 + n, "a frame was split"
        body = data[4:4 + n]
        (i,) = struct.unpack("<I", body[:4])
        assert body == struct.pack("<I", i) * (n // 4), "a frame's bytes were mixed"
        out.append(i)
        data = data[4 + n:]
    return out


@pytest.fixture
def pair():
    a, b = socket.socketpair()
    a.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, 16384)
    b.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 16384)
    conn = types.SimpleNamespace(socket=a, done=False, stat_bytes=0, stat_num_msg=0,
                                 close=lambda: setattr(conn, "done", True))
    yield _Unblocked(conn), b
    a.close()
    b.close()


def test_a_subscriber_that_does_not_read_never_blocks_and_gets_whole_messages(pair):
    proxy, peer = pair
    t0 = time.monotonic()
    for i in range(500):  # 2 MB into a socket that buffers a few tens of kB
        assert proxy.write_data(frame(i))
    assert time.monotonic() - t0 < 10.0  # hang detection: a blocking send never returns
    assert proxy.dropped > 0
    got = read_frames(peer)  # whole frames, in order, the first ones
    assert got and got == list(range(len(got)))
    # Once the subscriber reads again, the kept remainder goes first, then new frames.
    proxy.write_data(frame(1000))
    proxy.write_data(frame(1001))
    later = read_frames(peer)
    assert later[-2:] == [1000, 1001], later


def test_a_closed_subscriber_ends_its_connection(pair):
    proxy, peer = pair
    peer.close()
    with pytest.raises(TransportTerminated):
        for i in range(100):
            proxy.write_data(frame(i))
    assert proxy.done


@pytest.mark.slow
def test_a_suspended_subscriber_does_not_stop_the_simulation():
    """A subscriber process stopped with SIGSTOP (its socket fills up): /clock goes on
    for everyone else, and once resumed it receives whole messages again."""
    port = free_port()
    env = ros_env(ROS_MASTER_URI="http://127.0.0.1:%d" % port)
    sim = subprocess.Popen(["roslaunch", "-p", str(port), "sake_sim", "sim.launch",
                            "robot_state_publisher:=false", "calibrate_on_start:=false",
                            "real_time_factor:=0", "object:=empty"], env=env, cwd=ROOT,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                           start_new_session=True)
    lazy_code = (
        "import rospy, sys\n"
        "from sensor_msgs.msg import JointState\n"
        "rospy.init_node('lazy', anonymous=True)\n"
        "rospy.Subscriber('/joint_states', JointState,\n"
        "                 lambda m: print('GOT', len(m.name), flush=True), queue_size=1)\n"
        "rospy.spin()\n")
    clock_code = (
        "import rospy\n"
        "from rosgraph_msgs.msg import Clock\n"
        "rospy.init_node('watch', anonymous=True)\n"
        "for _ in range(2):\n"
        "    m = rospy.wait_for_message('/clock', Clock, timeout=30)\n"
        "    print('CLOCK', m.clock.to_sec(), flush=True)\n"
        "    rospy.rostime.wallsleep(2.0)\n")
    lazy = None
    try:
        lazy = subprocess.Popen([sys.executable, "-c", lazy_code], env=env, text=True,
                                stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
        line = lazy.stdout.readline()  # rospy says when the master is not up yet
        while line and not line.startswith("GOT "):
            line = lazy.stdout.readline()
        assert line.startswith("GOT "), "the subscriber never received"  # connected
        os.kill(lazy.pid, signal.SIGSTOP)
        time.sleep(3.0)  # unpaced, the node fills the stopped socket within this
        out = subprocess.run([sys.executable, "-c", clock_code], env=env, text=True,
                             stdout=subprocess.PIPE, timeout=120).stdout
        stamps = [float(l.split()[1]) for l in out.splitlines() if l.startswith("CLOCK")]
        assert len(stamps) == 2 and stamps[1] > stamps[0] + 1.0, out
        os.kill(lazy.pid, signal.SIGCONT)
        for _ in range(200):  # the backlog, then fresh ones: every message whole
            line = lazy.stdout.readline()
            assert line.startswith("GOT "), line
        assert lazy.poll() is None  # it deserialised everything it got
    finally:
        if lazy is not None:
            os.kill(lazy.pid, signal.SIGCONT)
            lazy.kill()
        os.killpg(sim.pid, signal.SIGINT)
        try:
            sim.wait(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(sim.pid, signal.SIGKILL)
