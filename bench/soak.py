#!/usr/bin/env python3
"""Soak and goal fuzz of the simulator through ROS: its own master and
roslaunch on loopback, unpaced (real_time_factor:=0), real actionlib clients.

    python bench/soak.py soak --minutes 16 --engine bullet --interface driver
    python bench/soak.py fuzz --goals 10000 --engine dart --interface noetic
    python bench/soak.py fuzz --goals 2000 --engine bullet --mount iiwa

soak: goals (hard close, open, position, release), lifts up and down onto the object,
calibrations, cancels, in a loop for N minutes. fuzz: N goals from NaN, infinities,
huge, negative and random positions and efforts, raw goals with empty ids and
wall-clock stamps, preemption bursts, cancels of unknown ids and cancels stamped on
the wall clock or in the future, overlapping
calibrations, reset_world with a goal in flight, pause_physics with a goal in flight
(cancelled, or the world reset, while paused, or not); on the arm (--mount iiwa) also
trajectories of the arm, some pressing the palm into the object, each followed by a move
back to the arm's start that must succeed; every few goals an open that must
open (the soak also resets the world every 7 cycles). Both print the node's
resident memory growth (VmRSS after a warm-up and at the end), the joint_states
rate (per wall and per sim second), goal outcomes, hung goals (no result within
30 s wall) and NaN joint states.
"""
import argparse
import collections
import math
import os
import random
import socket
import subprocess
import sys
import tempfile
import threading
import time

HUNG = 30.0  # s wall: a goal without a result by then counts as hung
ODD = [math.nan, math.inf, -math.inf, 1e300, -1e300, -5.0, 250.0, 0.0, 100.0, 50.0]
STATE = {0: "PENDING", 1: "ACTIVE", 2: "PREEMPTED", 3: "SUCCEEDED", 4: "ABORTED",
         5: "REJECTED", 6: "PREEMPTING", 7: "RECALLING", 8: "RECALLED", 9: "LOST"}


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def rss_kb(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("mode", choices=["soak", "fuzz"])
    ap.add_argument("--engine", default="bullet")
    ap.add_argument("--interface", default="driver", choices=["driver", "noetic"])
    ap.add_argument("--object", default="soup_can")
    ap.add_argument("--mount", default="lift", choices=["lift", "gantry", "iiwa"])
    ap.add_argument("--minutes", type=float, default=2.0)
    ap.add_argument("--goals", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_IP="127.0.0.1",
               ROS_HOME=tempfile.mkdtemp(prefix="sake_soak_"))
    os.environ.update(env)
    sim = subprocess.Popen(["roslaunch", "-p", str(port), "sake_sim", "sim.launch",
                            "engine:=" + a.engine, "interface:=" + a.interface,
                            "object:=" + a.object, "mount:=" + a.mount,
                            "real_time_factor:=0",
                            "calibrate_on_start:=false", "calibration_duration:=1.0",
                            "robot_state_publisher:=false"],
                           env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                           start_new_session=True)
    try:
        return run(a)
    finally:
        sim.terminate()
        sim.wait(timeout=60)


def run(a):
    import actionlib
    import rosgraph
    import rosnode
    import rospy
    from actionlib_msgs.msg import GoalID
    from control_msgs.msg import (GripperCommand, GripperCommandAction,
                                  GripperCommandActionGoal, GripperCommandGoal)
    from rosgraph_msgs.msg import Log
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64
    from std_srvs.srv import Empty
    from xmlrpc.client import ServerProxy

    noetic = a.interface == "noetic"
    action = ("/ezgripper_single_mount/ezgripper_controller/gripper_cmd" if noetic
              else "/ezgripper/main")
    js_topic = "/ezgripper_single_mount/joint_states" if noetic else "/joint_states"
    node_name = "/ezgripper_controller" if noetic else "/ezgripper"
    master = rosgraph.Master("/soak")
    for _ in range(600):
        try:
            master.getPid()
            if master.hasParam("/use_sim_time"):
                break
        except Exception:
            pass
        time.sleep(0.1)
    rospy.init_node("soak", disable_signals=True)
    client = actionlib.SimpleActionClient(action, GripperCommandAction)
    assert client.wait_for_server(rospy.Duration(120)), "no action server"
    pid = ServerProxy(rosnode.get_api_uri(master, node_name)).getPid("/soak")[2]
    raw = rospy.Publisher(action + "/goal", GripperCommandActionGoal, queue_size=10)
    cancel = rospy.Publisher(action + "/cancel", GoalID, queue_size=10)
    lift = rospy.Publisher(action + "/lift", Float64, queue_size=1)
    calibrate = rospy.ServiceProxy(action + "/calibrate", Empty)
    reset_world = rospy.ServiceProxy(node_name + "/reset_world", Empty)
    pause = rospy.ServiceProxy(node_name + "/pause_physics", Empty)
    unpause = rospy.ServiceProxy(node_name + "/unpause_physics", Empty)
    js = {"n": 0, "nan": 0, "first": None, "last": None, "q": None}

    def on_js(msg):
        js["n"] += 1
        if not all(math.isfinite(x) for x in msg.position):
            js["nan"] += 1
        js["last"] = msg.header.stamp.to_sec()
        js["q"] = msg.position
        if js["first"] is None:
            js["first"] = js["last"]

    rospy.Subscriber(js_topic, JointState, on_js, queue_size=1000)
    logs = {"divergences": 0, "tracebacks": 0}
    repeated = __import__("re").compile(r"and (\d+) more times like it")

    def on_log(msg):
        """The node's own errors: divergences (once per cause, then counted: the count
        is added) and tracebacks (an exception the node logged)."""
        if msg.name != node_name or msg.level < Log.ERROR:
            return
        if "simulation diverged" in msg.msg:
            more = repeated.search(msg.msg)
            logs["divergences"] += 1 + (int(more.group(1)) - 1 if more else 0)
        if "Traceback" in msg.msg or "Error processing request" in msg.msg:
            logs["tracebacks"] += 1

    rospy.Subscriber("/rosout", Log, on_log, queue_size=1000)
    rng = random.Random(a.seed)
    outcomes, hung, reopen = collections.Counter(), 0, collections.Counter()
    arm = Arm(a, rospy) if a.mount == "iiwa" else None

    def to_msg(position, effort):
        if noetic:  # percent-like draw -> interface B's radians and 0..1
            if math.isfinite(position):
                position = -1.5707 + (0.27 + 1.5707) * (1.0 - position / 100.0)
            effort = effort / 100.0 if math.isfinite(effort) else effort
        return GripperCommandGoal(command=GripperCommand(position=position, max_effort=effort))

    def send(position, effort, wait=True):
        nonlocal hung
        client.send_goal(to_msg(position, effort))
        if not wait:
            return None
        if not client.wait_for_result(rospy.Duration(HUNG)):
            hung += 1
            return None
        state = client.get_state()
        outcomes[STATE.get(state, state)] += 1
        return client.get_result()

    def must_open():
        """Up clear of the object (closed fingers resting on its top cannot open: they
        would sweep into it), then an open that must open. A goal superseded by a raw
        goal still in flight (RECALLED/PREEMPTED: plain actionlib ordering) is resent."""
        lift.publish(Float64(0.2))
        time.sleep(1.5)
        for _ in range(3):
            result = send(100.0, 100.0)
            if client.get_state() not in (2, 8):
                break
        # Interface A ends a goal when two polls match, which a finger pausing while its
        # tip hands the opening to its base can satisfy: judge by the joints after it.
        time.sleep(1.0)
        q = js["q"]
        opened = q is not None and (q[0] < -1.4 if noetic else max(q[:4]) < 0.1)
        reopen["opened" if opened else "did not open"] += 1
        if not opened:
            print("  an open did not open: %s %s, joints %s"
                  % (STATE.get(client.get_state()), result, q))

    send(100.0, 100.0)
    time.sleep(5.0)  # warm-up before the first memory reading
    rss0, wall0, n0, sim0 = rss_kb(pid), time.monotonic(), js["n"], js["last"] or 0.0
    goals = cycles = pauses = 0
    while True:
        if a.mode == "soak" and time.monotonic() - wall0 > 60.0 * a.minutes:
            break
        if a.mode == "fuzz" and goals >= a.goals:
            break
        if a.mode == "soak":  # one pick-and-place-like cycle
            send(100.0, 100.0)
            send(0.0, 100.0)
            lift.publish(Float64(0.1))
            time.sleep(0.4)
            send(50.0, 60.0)
            lift.publish(Float64(0.0))
            time.sleep(0.4)
            send(100.0, 0.0)
            goals += 4
            cycles += 1
            if cycles % 10 == 0:
                calibrate()
            if cycles % 7 == 0:
                reset_world()
            if cycles % 5 == 0:
                send(0.0, 100.0, wait=False)
                client.cancel_goal()
                if client.wait_for_result(rospy.Duration(HUNG)):
                    outcomes[STATE.get(client.get_state())] += 1
                else:
                    hung += 1
                goals += 1
                must_open()
            continue
        r = rng.random()
        pick = (lambda: rng.choice(ODD)) if rng.random() < 0.5 else (lambda: rng.uniform(0, 100))
        if arm is not None and rng.random() < 0.1:  # the arm: a move, then back home
            hung += arm.fuzz(rng)
            goals += 2
        elif r < 0.68:
            send(pick(), pick(), wait=rng.random() < 0.8)
            goals += 1
        elif r < 0.76:  # a burst of preempting goals
            for _ in range(rng.randint(2, 6)):
                send(pick(), pick(), wait=False)
                goals += 1
            send(pick(), 100.0)
            goals += 1
        elif r < 0.82:  # raw goals: empty ids, wall-clock and zero stamps
            msg = GripperCommandActionGoal()
            msg.goal_id.id = rng.choice(["", "raw-%d" % goals])
            msg.goal_id.stamp = rospy.Time.from_sec(rng.choice([0.0, 1.8e9, time.time()]))
            msg.goal = to_msg(pick(), pick())
            raw.publish(msg)
            goals += 1
        elif r < 0.88:  # cancels: unknown ids, and stamped on the wall clock or in 2027
            stamp = rospy.Time.from_sec(rng.choice([0.0, 0.0, time.time(), 1.8e9]))
            cancel.publish(GoalID(stamp=stamp, id=rng.choice(["", "nobody-%d" % goals])))
            client.cancel_goal()
        elif r < 0.93:
            lift.publish(Float64(rng.choice([0.1, 0.0, -0.1, -0.5, 0.5, rng.uniform(-0.5, 0.5)])))
            time.sleep(0.2)
        elif r < 0.95:  # the world reset under a goal in flight: the goal must still end
            send(pick(), pick(), wait=False)
            goals += 1
            reset_world()
            if client.wait_for_result(rospy.Duration(HUNG)):
                outcomes[STATE.get(client.get_state())] += 1
            else:
                hung += 1
        elif r < 0.97:  # paused with a goal in flight, cancelled or reset meanwhile or
            send(pick(), pick(), wait=False)  # not: once unpaused the goal must still end
            goals += 1
            pause()
            time.sleep(rng.uniform(0.0, 0.3))  # (wall time: sim time stands)
            meanwhile = rng.random()
            if meanwhile < 0.3:
                client.cancel_goal()
            elif meanwhile < 0.5:
                reset_world()
            if rng.random() < 0.3:
                pause()  # a paused world paused again
            unpause()
            pauses += 1
            if client.wait_for_result(rospy.Duration(HUNG)):
                outcomes[STATE.get(client.get_state())] += 1
            else:
                hung += 1
        else:  # two overlapping calibrations
            done = []
            ts = [threading.Thread(target=lambda: done.append(calibrate())) for _ in range(2)]
            for t in ts:
                t.start()
                time.sleep(0.1)
            for t in ts:
                t.join(HUNG)
            hung += 2 - len(done)
        if goals % 25 == 0:
            must_open()
    must_open()
    wall = time.monotonic() - wall0
    rss1 = rss_kb(pid)
    sim_s = (js["last"] or 0.0) - sim0
    msgs = js["n"] - n0
    print("%s %s/%s over %s: %.0f s wall, %.0f s sim, %d goals"
          % (a.mode, a.engine, a.interface, a.object, wall, sim_s, goals))
    print("  joint_states: %d msgs, %.0f per wall s, %.1f per sim s; NaN: %d"
          % (msgs, msgs / wall, msgs / max(sim_s, 1e-9), js["nan"]))
    print("  outcomes:", dict(outcomes), " hung:", hung, " final opens:", dict(reopen),
          " pauses:", pauses)
    print("  node VmRSS: %.1f MB after warm-up, %.1f MB at the end (%+.2f %%)"
          % (rss0 / 1024.0, rss1 / 1024.0, 100.0 * (rss1 - rss0) / rss0))
    print("  the node's log: %d divergences, %d tracebacks" % (logs["divergences"],
                                                             logs["tracebacks"]))
    if arm is not None:
        print("  arm: moves %s, back home %s" % (dict(arm.moves), dict(arm.home_outcomes)))
        for reason, n in arm.home_reasons.most_common(5):
            print("  arm: a move home ended %d times with: %s" % (n, reason))
        for text, n in arm.after.most_common(3):
            print("  arm: ... after a move that ended with: %s (%d)" % (text, n))
    rospy.signal_shutdown("done")
    return 0 if (hung == 0 and js["nan"] == 0 and not reopen["did not open"]
                 and not logs["tracebacks"] and (arm is None or arm.all_home())) else 1


class Arm:
    """The arm's trajectory action under the fuzz (mount iiwa): a one-point move from
    where the arm stands, every joint offset alike (+0.1 rad presses the palm into the
    can standing under it: an overload stop) or at random, then a move back to the
    arm's start, which must succeed whatever the first did."""

    def __init__(self, a, rospy):
        import actionlib
        from control_msgs.msg import FollowJointTrajectoryAction
        from sake_sim.ros import arm as arm_ros
        self.rospy = rospy
        self.client = actionlib.SimpleActionClient(arm_ros.ACTION, FollowJointTrajectoryAction)
        assert self.client.wait_for_server(rospy.Duration(60)), "no arm action server"
        from control_msgs.msg import JointTrajectoryControllerState
        state = rospy.wait_for_message(arm_ros.STATE_TOPIC, JointTrajectoryControllerState,
                                       timeout=30)
        self.joints, self.home = list(state.joint_names), list(state.actual.positions)
        self.moves, self.home_outcomes = collections.Counter(), collections.Counter()
        self.home_reasons, self.after = collections.Counter(), collections.Counter()

    def _go(self, positions, seconds):
        from control_msgs.msg import FollowJointTrajectoryGoal
        from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
        goal = FollowJointTrajectoryGoal(trajectory=JointTrajectory(
            joint_names=self.joints, points=[JointTrajectoryPoint(
                positions=positions, time_from_start=self.rospy.Duration(seconds))]))
        self.client.send_goal(goal)
        if not self.client.wait_for_result(self.rospy.Duration(HUNG)):
            return None
        return STATE.get(self.client.get_state())

    def fuzz(self, rng):
        """Returns the number of hung goals (0-2)."""
        if rng.random() < 0.5:
            offsets = [rng.choice([0.1, 0.05, 0.2])] * len(self.joints)
        else:
            offsets = [rng.uniform(-0.2, 0.2) for _ in self.joints]
        moved = self._go([q + d for q, d in zip(self.home, offsets)], rng.choice([0.5, 1.0]))
        moved_text = self.client.get_goal_status_text()
        back = self._go(self.home, 2.0)
        self.moves[moved or "hung"] += 1
        self.home_outcomes[back or "hung"] += 1
        if back not in (None, "SUCCEEDED"):  # why a move home did not run (the first line)
            result = self.client.get_result()
            self.home_reasons[(self.client.get_goal_status_text() or
                               (result.error_string if result else ""))[:70]] += 1
            self.after[moved_text[:40]] += 1
        return (moved is None) + (back is None)

    def all_home(self):
        return set(self.home_outcomes) <= {"SUCCEEDED"}


if __name__ == "__main__":
    sys.exit(main())
