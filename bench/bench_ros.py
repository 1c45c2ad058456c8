#!/usr/bin/env python3
"""ROS-level figures of the simulated driver, per engine (a real roslaunch, real clients).

  * goal -> first joint motion: wall time from send_goal to the first joint_states
    showing the fingers moving (also in sim time, from the /clock at sending);
  * motion stop -> result: sim time from the joint_states sample where the fingers
    stopped to the result (the driver waits for two equal 0.1 s polls, by design);
  * joint_states rate and jitter (wall-clock inter-arrival) paced at real time;
  * real-time factor reached unpaced (real_time_factor:=0).

    python bench/bench_ros.py [--goals 5]
"""
import argparse
import ast
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import time

from sake_sim import backends


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def launch(engine, rtf, port):
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_IP="127.0.0.1",
               ROS_HOME=tempfile.mkdtemp(prefix="sake_bench_"))
    return subprocess.Popen(["roslaunch", "-p", str(port), "sake_sim", "sim.launch",
                             "engine:=%s" % engine, "object:=empty", "calibrate_on_start:=false",
                             "robot_state_publisher:=false", "real_time_factor:=%s" % rtf],
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def client_run(engine, rtf, goals):
    """Runs in a fresh process (rospy allows one node per process)."""
    port = free_port()
    proc = launch(engine, rtf, port)
    try:
        out = subprocess.run([sys.executable, __file__, "--client", engine, str(rtf), str(goals)],
                             env=dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port,
                                      ROS_IP="127.0.0.1"),
                             stdout=subprocess.PIPE, text=True, timeout=300)
        line = [l for l in out.stdout.splitlines() if l.startswith("RESULT ")][-1]
        return ast.literal_eval(line[len("RESULT "):])  # the dict printed by client()
    finally:
        proc.terminate()
        proc.wait(timeout=30)


def client(engine, rtf, goals):
    import actionlib
    import rospy
    from control_msgs.msg import GripperCommand, GripperCommandAction, GripperCommandGoal
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import JointState

    rospy.init_node("bench_ros", disable_signals=True)
    samples = []  # (wall, stamp, positions)
    clock = [0.0]
    rospy.Subscriber("/joint_states", JointState,
                     lambda m: samples.append((time.monotonic(), m.header.stamp.to_sec(),
                                               m.position[:4])), queue_size=1000)
    rospy.Subscriber("/clock", Clock, lambda m: clock.__setitem__(0, m.clock.to_sec()),
                     queue_size=1)
    ac = actionlib.SimpleActionClient("/ezgripper/main", GripperCommandAction)
    ac.wait_for_server()
    while not samples or clock[0] == 0.0:
        time.sleep(0.05)
    res = {}
    if rtf == 0:  # unpaced: real-time factor only
        w0, s0 = time.monotonic(), clock[0]
        time.sleep(5.0)
        res["rtf"] = (clock[0] - s0) / (time.monotonic() - w0)
        print("RESULT", res)
        return
    to_motion, to_motion_sim, to_result = [], [], []
    for i in range(goals):
        for position in (0.0, 100.0):
            n0 = len(samples)
            ref = samples[-1][2]
            t_send, sim_send = time.monotonic(), clock[0]
            ac.send_goal(GripperCommandGoal(command=GripperCommand(position, 100.0)))
            ac.wait_for_result()
            sim_result = clock[0]
            new = samples[n0:]
            moving = [s for s in new if max(abs(a - b) for a, b in zip(s[2], ref)) > 1e-3]
            if moving:
                to_motion.append(moving[0][0] - t_send)
                to_motion_sim.append(moving[0][1] - sim_send)
            # the last sample at which the fingers were still moving
            last_move = None
            for a, b in zip(new, new[1:]):
                if max(abs(x - y) for x, y in zip(a[2], b[2])) > 1e-3:
                    last_move = b[1]
            if last_move is not None:
                to_result.append(sim_result - last_move)
    n0 = len(samples)
    time.sleep(5.0)
    walls = [s[0] for s in samples[n0:]]
    gaps = [b - a for a, b in zip(walls, walls[1:])]
    res.update(motion_ms=1000 * statistics.median(to_motion),
               motion_sim_ms=1000 * statistics.median(to_motion_sim),
               result_ms=1000 * statistics.median(to_result),
               js_rate=len(gaps) / sum(gaps), js_jitter_ms=1000 * statistics.pstdev(gaps),
               js_max_gap_ms=1000 * max(gaps))
    print("RESULT", res)


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--client":
        client(sys.argv[2], float(sys.argv[3]), int(sys.argv[4]))
        return
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--goals", type=int, default=5)
    args = ap.parse_args()
    print("| engine | goal -> motion, wall (ms) | goal -> motion, sim (ms) | stop -> result, "
          "sim (ms) | joint_states rate (Hz) | jitter (ms, sd) | largest gap (ms) | "
          "unpaced (x real time) |")
    print("|---|---|---|---|---|---|---|---|")
    for engine in backends.ENGINES:
        paced = client_run(engine, 1.0, args.goals)
        unpaced = client_run(engine, 0, args.goals)
        print("| %s | %.1f | %.1f | %.0f | %.1f | %.2f | %.1f | %.1f |" % (
            engine, paced["motion_ms"], paced["motion_sim_ms"], paced["result_ms"],
            paced["js_rate"], paced["js_jitter_ms"], paced["js_max_gap_ms"], unpaced["rtf"]))


if __name__ == "__main__":
    main()
