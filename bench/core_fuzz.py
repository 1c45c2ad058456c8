"""Unpaced soak and goal fuzz of the simulation core, no ROS (bench/soak.py is
the same through ROS).

    python bench/core_fuzz.py soak --minutes 16 --engine bullet --interface driver
    python bench/core_fuzz.py fuzz --goals 10000 --engine dart --interface noetic

soak: goals, cancels, lifts and calibrations in a loop for N wall-clock minutes;
prints the resident memory growth, the control-step rate (the node publishes
joint_states every control step on interface A, every second one on B) and the
goal outcomes. fuzz: random and malformed goals (NaN, infinities, huge, negative),
preemption bursts, cancels and world resets (reset_world); every goal must end, nothing may be NaN, and every
sequence ends with an open that must open (objects taken away and the lift up).
"""
import argparse
import collections
import math
import random
import resource
import time

from sake_sim.gripper import command as C
from sake_sim.gripper import params as P
from sake_sim.gripper.driver import Goal
from sake_sim.scenes import named
from sake_sim.orchestration.simulation import Simulation

ODD = [math.nan, math.inf, -math.inf, 1e300, -1e300, -5.0, 250.0, 0.0, 100.0]


def rss_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def make(engine, interface, obj):
    return Simulation({"main": [1]}, engine=engine, scene=named.scene_for(obj),
                      interface=interface, calibration_duration=1.0)


def random_goal(rng, interface, odd):
    pick = (lambda: rng.choice(ODD)) if odd else (lambda: rng.uniform(0.0, 100.0))
    position, effort = pick(), rng.choice([pick(), 100.0, 50.0, 0.0])
    if interface == "noetic":
        position = P.NOETIC_OPEN + (P.NOETIC_CLOSED - P.NOETIC_OPEN) * (1.0 - position / 100.0) \
            if math.isfinite(position) else position
        return Goal.from_noetic(position, effort / 100.0 if math.isfinite(effort) else effort)
    return Goal.from_percent(position, effort)


def follow(sim, ticket, seconds):
    steps = 0
    for _ in range(int(round(seconds / sim.period))):
        if ticket.done.is_set():
            break
        sim.step()
        steps += 1
    return steps


def action(sim, g, rng, interface, outcomes, odd):
    """One random action; returns the control steps it ran."""
    a = rng.random()
    if a < 0.6:
        try:
            goal = random_goal(rng, interface, odd)
        except C.BadCommand:
            outcomes["rejected"] += 1
            return 0
        ticket = g.start(goal)
        steps = follow(sim, ticket, rng.choice([0.02, 0.3, 1.0, 6.5]))
        if ticket.done.is_set():
            outcomes[ticket.report.outcome.value] += 1
        else:
            outcomes["preempted by the next action"] += 1
        return steps
    if a < 0.7:
        g.cancel()
        return 0
    if a < 0.8:
        with g.lock:
            g.controller.lift_to(rng.choice([0.0, 0.5, -0.1, -0.5, rng.uniform(-0.5, 0.5)]))
        n = int(rng.choice([0.5, 3.0]) / sim.period)
        for _ in range(n):
            sim.step()
        return n
    if a < 0.95:
        g.reset_world()  # whatever is in flight: a goal left running, a calibration
        outcomes["world resets"] += 1
        return 0
    g.calibrate()
    n = int(rng.choice([0.3, 2.5]) / sim.period)
    for _ in range(n):
        sim.step()
    return n


def goals_ended(outcomes):
    return sum(n for k, n in outcomes.items() if k != "world resets")


def must_open(sim, g, interface):
    goal = Goal.from_noetic(P.NOETIC_OPEN, 1.0) if interface == "noetic" else \
        Goal.from_percent(100.0, 100.0)
    ticket = g.start(goal)
    follow(sim, ticket, 6.5)
    b = g.backend
    for o in b.scene.objects:
        b.set_object_pose(o.name, (2.0, 2.0, 0.5))
    with g.lock:
        g.controller.lift_to(P.LIFT_UPPER)
    for _ in range(int(6.0 / sim.period)):
        sim.step()
    opened = max(b.joint_positions()) < 0.1
    if not opened:
        print("  not open: q=%s targets=%s report=%s" % (
            tuple(round(x, 3) for x in b.joint_positions()),
            tuple(round(x, 3) for x in g.controller.targets), ticket.report))
    return ticket.done.is_set(), opened


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("mode", choices=["soak", "fuzz"])
    ap.add_argument("--engine", default="bullet")
    ap.add_argument("--interface", default="driver", choices=["driver", "noetic"])
    ap.add_argument("--object", default="soup_can")
    ap.add_argument("--minutes", type=float, default=1.0)
    ap.add_argument("--goals", type=int, default=1000)
    ap.add_argument("--sequence", type=int, default=20, help="fuzz: actions before an open")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    sim = make(a.engine, a.interface, a.object)
    g = sim.grippers["main"]
    outcomes = collections.Counter()
    t0, mem0, steps, n_goals = time.monotonic(), rss_mb(), 0, 0
    reopen = collections.Counter()
    nan_states = 0
    while True:
        if a.mode == "soak" and time.monotonic() - t0 > 60.0 * a.minutes:
            break
        if a.mode == "fuzz" and n_goals >= a.goals:
            break
        for _ in range(a.sequence):
            before = goals_ended(outcomes)
            steps += action(sim, g, rng, a.interface, outcomes, odd=(a.mode == "fuzz"))
            n_goals += goals_ended(outcomes) - before
            if not all(math.isfinite(x) for x in g.backend.joint_positions()):
                nan_states += 1
        ended, opened = must_open(sim, g, a.interface)
        steps += int(12.5 / sim.period)
        reopen["ended" if ended else "never ended"] += 1
        reopen["opened" if opened else "did not open"] += 1
    wall = time.monotonic() - t0
    print("%s %s/%s over %s: %.1f s wall, %.0f s sim, %d goals, %d control steps (%.0f /s)"
          % (a.mode, a.engine, a.interface, a.object, wall, sim.time, n_goals, steps,
             steps / wall))
    print("  outcomes:", dict(outcomes))
    print("  final opens:", dict(reopen), " divergences recovered:", len(g.faults),
          " NaN joint states:", nan_states)
    for t, text in g.faults:  # the latest ten (SimGripper keeps those)
        print("    at %.1f s: %s" % (t, text))
    print("  max RSS: %.1f MB at start, %.1f MB at end (+%.2f %%)"
          % (mem0, rss_mb(), 100.0 * (rss_mb() - mem0) / mem0))
    sim.close()


if __name__ == "__main__":
    main()
