"""The relay process that publishes the node's every-period topics (sake_sim.ros.relay).

The ring's layout is pure logic; the rest starts a real rosmaster, the real relay
process and a real subscriber (rostopic).
"""
import os
import signal
import subprocess
import threading
import time

import pytest

from rosenv import free_port, ros_env
from sake_sim.ros import relay as R


def channels():
    return [R.Channel("clock", "/clock"),
            R.Channel("joints", "/relay_test/joints", names=["a", "b"]),
            R.Channel("joints", "/relay_test/one", names=["k"], fields=("position",)),
            R.Channel("pose", "/relay_test/pose", frame="world"),
            R.Channel("controller", "/relay_test/state", names=["j1", "j2"])]


def test_a_slot_reads_back_what_was_written_and_only_the_channels_present():
    ring = R.Ring(channels())
    try:
        reader = R.Ring(channels(), name=ring.name)
        ring.write(1, 0.01, {0: (), 1: (1.0, 2.0, 3.0, 4.0, 5.0, 6.0), 3: tuple(range(7))})
        ring.write(2, 0.02, {0: (), 2: (0.5,), 4: tuple(float(v) for v in range(8))})
        stamp, present = reader.read(1)
        assert stamp == 0.01 and sorted(present) == [0, 1, 3]
        assert present[1] == (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)
        assert present[3] == tuple(float(v) for v in range(7))
        stamp, present = reader.read(2)
        assert stamp == 0.02 and sorted(present) == [0, 2, 4]
        assert present[2] == (0.5,) and present[4] == tuple(float(v) for v in range(8))
        assert reader.counters()[0] == 2
        reader.close()
    finally:
        ring.close()


def test_a_tf_channel_is_one_transform_per_name_from_its_frame():
    import rospy
    c = R.Channel("tf", "/tf", names=["can", "box"], frame="world")
    assert c.size == 14
    msg = R._message(c, rospy.Time(3, 0), [1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0,
                                            4.0, 5.0, 6.0, 0.5, 0.5, 0.5, 0.5])
    assert [t.child_frame_id for t in msg.transforms] == ["can", "box"]
    assert all(t.header.frame_id == "world" and t.header.stamp == rospy.Time(3, 0)
               for t in msg.transforms)
    box = msg.transforms[1].transform
    assert (box.translation.x, box.translation.y, box.translation.z) == (4.0, 5.0, 6.0)
    assert (box.rotation.x, box.rotation.y, box.rotation.z, box.rotation.w) == (0.5,) * 4


def test_an_unknown_channel_kind_or_a_wrong_count_of_values_is_refused():
    with pytest.raises(ValueError):
        R.Channel("twist", "/x")
    ring = R.Ring(channels())
    try:
        with pytest.raises(ValueError, match="takes 6 values"):
            ring.write(1, 0.01, {1: (1.0, 2.0)})
        assert ring.counters()[0] == 0  # nothing counted written
    finally:
        ring.close()


@pytest.fixture
def master():
    port = free_port()
    env = ros_env(ROS_MASTER_URI="http://127.0.0.1:%d" % port)
    proc = subprocess.Popen(["rosmaster", "--core", "-p", str(port)], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    old = dict(os.environ)
    os.environ.update(env)  # the relay process inherits the node's environment
    try:
        yield env
    finally:
        os.environ.clear()
        os.environ.update(old)
        proc.terminate()
        proc.wait(timeout=10)


@pytest.mark.slow
def test_the_relay_publishes_every_period_in_order_and_the_node_waits_for_it(master):
    relay = R.Relay(channels(), "/relay_test_node")
    echo = subprocess.Popen(["rostopic", "echo", "-p", "/relay_test/joints"],
                            env=dict(master, PYTHONUNBUFFERED="1"), stdout=subprocess.PIPE,
                            text=True)
    try:
        deadline = time.monotonic() + 30.0  # until the echo has subscribed
        while time.monotonic() < deadline:
            out = subprocess.run(["rostopic", "info", "/relay_test/joints"], env=master,
                                 capture_output=True, text=True).stdout
            if "/rostopic_" in out:
                break
            time.sleep(0.2)
        time.sleep(0.5)  # (the connection made)
        for k in range(1, 201):  # unpaced: the relay polls
            relay.publish(0.01 * k, {0: (), 1: (k, -k, 0.0, 0.0, 0.0, 0.0)})
        for k in range(201, 221):  # paced: it waits on the pipe, and the node wakes it
            time.sleep(0.02)
            relay.publish(0.01 * k, {0: (), 1: (k, -k, 0.0, 0.0, 0.0, 0.0)})
        time.sleep(0.05)
        assert relay.ring.counters()[3] == 1  # an idle relay waits on the pipe, not polling
        # A stopped relay: the node runs at most MAX_AHEAD periods ahead, then waits.
        os.kill(relay.process.pid, signal.SIGSTOP)
        time.sleep(0.3)  # (it finishes the periods it holds)
        published = relay.ring.counters()[1]
        done = []

        def write():
            for k in range(221, 231):
                relay.publish(0.01 * k, {0: ()})
            done.append(True)
        writer = threading.Thread(target=write)
        writer.start()
        time.sleep(0.5)
        assert relay.ring.counters()[0] <= published + R.MAX_AHEAD
        assert not done
        os.kill(relay.process.pid, signal.SIGCONT)
        writer.join(timeout=10.0)
        assert done
    finally:
        relay.close()
    assert relay.process.returncode == 0  # it stopped when told, after the last period
    time.sleep(1.0)  # (its last messages on their way)
    echo.send_signal(signal.SIGINT)
    header, *lines = echo.communicate(timeout=10)[0].splitlines()
    column = header.split(",").index("field.position0")
    got = [float(ln.split(",")[column]) for ln in lines]  # in order and none lost
    assert got == [float(k) for k in range(int(got[0]), 221)], got[:5]
    assert len(got) > 150
