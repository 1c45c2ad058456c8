#!/usr/bin/env python3
"""The pick-and-place episode through ROS, unpaced, per engine: its speed and its outcome.

A real roslaunch of launch/pick_place.launch (real_time_factor:=0, the arm and the
gripper, robot_state_publisher) and, in a client process, the same PickPlace as
``rosrun sake_sim pick_place``: the episode's sim time (from /clock) over its wall
time is the real-time factor; the can's distance from its target, its tilt and
the fingers after the open are its outcome. The engine's ceiling is the episode's
sim time over the wall time the node spent inside the engine's own step calls (from
the node's ~performance totals nearest the episode's ends): the most any stack
could reach on this engine in that hour; the stack's share is the rest of the
episode's wall time (1 - factor / ceiling): sake_sim's Python, ROS and the host.
The stack's cost over the engine's step on the arm at rest is bench_engines.py's:
python bench/bench_engines.py --mount iiwa.
A second table gives the CPU each process of the ROS graph spent over the
episode (from /proc, between the client's start and its result) and how many of
the machine's cores were busy on average: unpaced, the node's physics thread
keeps one core busy, and the rest of the graph shares the others.

    python bench/bench_pick_place.py [--runs 3] [--also robot_state_publisher:=false]

``--also ARG`` alternates each run with one of the launch given ARG, side by side
(a row each): the runs of the two alternate, so that the host's drift over minutes
falls on both.
"""
import argparse
import ast
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

from sake_sim import backends


PROCESSES = ("ezgripper_sim", "robot_state_publisher", "rosmaster", "rosout", "roslaunch")
#: The node's own process (ros/relay.py), a child of the node.
RELAY = "relay"


def cpu_seconds(pids):
    """CPU time (user + system, s) of each pid, by /proc/<pid>/stat."""
    tick = os.sysconf("SC_CLK_TCK")
    out = {}
    for pid in pids:
        try:
            with open("/proc/%d/stat" % pid) as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except OSError:  # ended
            continue
        out[pid] = (int(fields[11]) + int(fields[12])) / tick
    return out


def graph(launch_pid, client_pid):
    """The launch's processes, the node's relay and the client: pid -> one of PROCESSES,
    RELAY or "client"."""
    names = {launch_pid: "roslaunch", client_pid: "client"}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open("/proc/%s/stat" % entry) as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            with open("/proc/%s/cmdline" % entry, "rb") as f:
                cmd = f.read().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        if ppid == launch_pid:
            names[int(entry)] = next((p for p in PROCESSES if p in cmd), cmd[:30])
        elif "sake_sim.ros.relay" in cmd:
            names[int(entry)] = RELAY
    return names


def run(engine, launch_args=()):
    import socket
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_IP="127.0.0.1",
               ROS_HOME=tempfile.mkdtemp(prefix="sake_bench_"))
    proc = subprocess.Popen(["roslaunch", "-p", str(port), "sake_sim", "pick_place.launch",
                             "engine:=%s" % engine, "real_time_factor:=0",
                             "run_pick_place:=false"] + list(launch_args),
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        client = subprocess.Popen([sys.executable, __file__, "--client"], env=env,
                                  stdout=subprocess.PIPE, text=True)
        result, before, wall = None, {}, time.monotonic()
        for line in client.stdout:  # START when the episode starts, RESULT at its end
            if line.startswith("START"):
                names = graph(proc.pid, client.pid)
                before, wall = cpu_seconds(names), time.monotonic()
            elif line.startswith("RESULT "):
                after, wall = cpu_seconds(names), time.monotonic() - wall
                result = ast.literal_eval(line[len("RESULT "):])
        client.wait(timeout=300)
        if result is None:
            raise RuntimeError("the pick-and-place client ended without a result (rc %s)"
                               % client.returncode)
        cpu = {}
        for pid, t in after.items():
            if pid in before:
                cpu[names[pid]] = cpu.get(names[pid], 0.0) + t - before[pid]
        result["cpu"], result["cpu_wall"] = cpu, wall
        return result
    finally:
        proc.terminate()
        proc.wait(timeout=30)


def client():
    import rospy
    from diagnostic_msgs.msg import DiagnosticStatus
    from geometry_msgs.msg import PoseStamped
    from sensor_msgs.msg import JointState
    from sake_sim.ros.pick_place import PickPlace

    import rosgraph
    # rospy reads /use_sim_time once, at init_node: wait until the launch has set it.
    master, deadline = rosgraph.Master("/bench_pick_place"), time.monotonic() + 60.0
    while time.monotonic() < deadline:
        try:
            if master.hasParam("/use_sim_time") and master.hasParam("/robot_description"):
                break
        except OSError:  # the master is not up yet
            pass
        time.sleep(0.05)
    rospy.init_node("bench_pick_place", disable_signals=True)
    topic = "/ezgripper/main/objects/soup_can"
    totals = []  # (sim, engine, relay wait) seconds: the node's running totals (~performance)

    def on_performance(msg):
        v = {kv.key: kv.value for kv in msg.values}
        totals.append((float(v["sim time (s)"]), float(v["engine time (s)"]),
                       float(v.get("relay wait time (s)", "nan"))))
    rospy.Subscriber("/ezgripper/performance", DiagnosticStatus, on_performance)
    pp = PickPlace("/ezgripper/main", "soup_can")
    print("START", flush=True)
    t0, w0 = rospy.get_time(), time.monotonic()
    target = pp.run((0.0, 0.3, 0.0))
    sim, wall = rospy.get_time() - t0, time.monotonic() - w0
    t1 = t0 + sim
    # the engine's ceiling over the episode: between the node's figures nearest its ends
    inside = [t for t in totals if t0 - 0.5 <= t[0] <= t1 + 0.5]
    ceiling = ((inside[-1][0] - inside[0][0]) / (inside[-1][1] - inside[0][1])
               if len(inside) > 1 else None)  # (None: the node published no figures)
    rospy.sleep(1.0)
    end = rospy.wait_for_message(topic, PoseStamped, 30).pose
    q = end.orientation
    tilt = math.degrees(math.acos(max(-1.0, min(1.0, 1.0 - 2.0 * (q.x * q.x + q.y * q.y)))))
    js = rospy.wait_for_message("/joint_states", JointState, 30)
    fingers = max(p for n, p in zip(js.name, js.position) if "knuckle" in n)
    waited = inside[-1][2] - inside[0][2] if len(inside) > 1 else None
    print("RESULT", dict(sim=sim, wall=wall, rtf=sim / wall, ceiling=ceiling, waited=waited,
                         tilt=tilt,
                         fingers=fingers,
                         miss=math.hypot(end.position.x - target[0],
                                         end.position.y - target[1])), flush=True)


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--client":
        client()
        return
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--also", metavar="ARG", help="a launch argument (name:=value) to "
                    "alternate with the plain launch, run by run")
    args = ap.parse_args()
    variants = [("", ())] + ([(", " + args.also, (args.also,))] if args.also else [])
    print("| engine | episode, sim (s) | wall (s) | unpaced (x real time) | the engine's ceiling "
          "(x real time) | the stack's share | can from target (mm) | tilt (deg) "
          "| fingers after the open (rad, largest) |")
    print("|---|---|---|---|---|---|---|---|---|")
    cpu = {}
    for engine in backends.ENGINES:
        runs = {label: [] for label, _ in variants}
        for _ in range(args.runs):
            for label, extra in variants:
                runs[label].append(run(engine, extra))
        for label, rs in runs.items():
            med = {k: statistics.median(r[k] for r in rs) for k in rs[0] if k != "cpu"}
            if any(r["ceiling"] is None for r in rs):
                raise RuntimeError("the node published no ~performance figures")
            share = statistics.median(1.0 - r["rtf"] / r["ceiling"] for r in rs)
            print("| %s%s | %.1f | %.2f | %.1f (%s) | %.1f | %.0f %% | %.1f | %.2f | %.3f |" % (
                engine, label, med["sim"], med["wall"], med["rtf"],
                ", ".join("%.1f" % r["rtf"] for r in rs), med["ceiling"], 100 * share,
                1000 * med["miss"], med["tilt"], med["fingers"]))
            cpu[engine + label] = rs
    names = PROCESSES + (RELAY, "client")
    print()
    print("| engine | %s | all | cores busy |" % " | ".join(names))
    print("|---|%s---|---|" % ("---|" * len(names)))
    for engine, rs in cpu.items():  # medians over the runs, CPU s per s of sim time
        per = {n: statistics.median(r["cpu"].get(n, 0.0) / r["sim"] for r in rs) for n in names}
        busy = statistics.median(sum(r["cpu"].values()) / r["cpu_wall"] for r in rs)
        print("| %s | %s | %.3f | %.2f |" % (engine, " | ".join("%.3f" % per[n] for n in names),
                                            sum(per.values()), busy))


if __name__ == "__main__":
    main()
