#!/usr/bin/env python3
"""Speed of each engine alone versus the full sake_sim stack, side by side in one run.

For each engine, on the soup-can grasp scene at the same 1 ms physics step,
while the gripper holds the lifted can:
  * engine, 1 ms calls   - the engine's own step call, one per physics step
                           (pybullet.stepSimulation / dartpy World.step / mujoco.mj_step), commands held;
  * engine, 10 ms calls  - the same steps as the stack makes them: one
                           stepSimulation with 10 substeps / ten World.step calls
                           (on an arm that moves, Bullet's stack makes ten 1 ms
                           calls: the flange's target moves every substep; here
                           the arm holds still);
  * stack                - GripperController.step(): driver, min-jerk reference,
                           Algorithm 1, servo law, motor commands, proximity sensors
                           (those Algorithm 1 reads: the two tips' while holding),
                           spring torques and state reads, and the engine's steps;
  * stack, all sensors   - the same with all four sensors sampled (sense_all, as the
                           ROS node does while its Range topics have subscribers).
Each round times the four back to back (STEPS physics steps each); figures
are medians over ROUNDS, and "stack cost" is the median over rounds of the
stack's time per step over the faster engine figure of the same round (this
shared machine's speed drifts by tens of percent within a minute). Then whole grasp episodes (the paper's sequence, through
orchestration.trial.run_trial, which also reads contacts and poses for its metrics)
give the real-time factor, and the same episodes' sim time over the time spent in
the engine's own step calls alone (timed around each call) the most any stack on
this engine could reach here: the engine's ceiling. Prints a Markdown table;
figures go into docs/speed.md.

    python bench/bench_engines.py [--rounds 21] [--steps 1000] [--episodes 3] [--model mesh]
        [--mount iiwa]
"""
import argparse
import contextlib
import statistics
import time

import dartpy
import mujoco
import pybullet

from sake_sim import backends
from sake_sim.orchestration.trial import run_trial
from sake_sim.orchestration.controller import GripperController
from sake_sim.gripper.driver import Goal
from sake_sim.model.geometry import DEFAULT_MODEL, MODELS
from sake_sim.model.mounts import DEFAULT_MOUNT, MOUNTS
from sake_sim.scenes.named import scene_for


def holding(engine, model=DEFAULT_MODEL, mount=DEFAULT_MOUNT):
    b = backends.create(engine, model=model, mount=mount)
    b.load(scene_for("soup_can"))
    c = GripperController(b)
    c.command(Goal.from_percent(0.0, 100.0))
    c.run(2.0)
    c.lift_to(0.1)
    c.run(1.5)
    return b, c


def engine_call(b, substeps):
    """The bare engine call that advances ``substeps`` physics steps, commands held."""
    if b.name == "bullet":
        b.step(substeps)  # sets the engine's substeps (and scales the held motor forces)
        cid = b.client._client
        return lambda: pybullet.stepSimulation(physicsClientId=cid)
    if b.name == "mujoco":
        m, d = b._m, b._d
        return lambda: mujoco.mj_step(m, d, substeps)
    w = b._world
    if substeps == 1:
        return lambda: w.step(False)

    def steps():
        for _ in range(substeps):
            w.step(False)
    return steps


@contextlib.contextmanager
def engine_seconds():
    """Times every call of the engines' own step (pybullet.stepSimulation, dartpy's
    World.step, mujoco.mj_step) while it is open; yields a one-element list holding the seconds."""
    spent = [0.0]
    bullet_step, dart_step = pybullet.stepSimulation, dartpy.simulation.World.step
    mujoco_step = mujoco.mj_step

    def timed(fn):
        def call(*args, **kwargs):
            t = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                spent[0] += time.perf_counter() - t
        return call

    pybullet.stepSimulation = timed(bullet_step)
    dartpy.simulation.World.step = timed(dart_step)
    mujoco.mj_step = timed(mujoco_step)
    try:
        yield spent
    finally:
        pybullet.stepSimulation, dartpy.simulation.World.step = bullet_step, dart_step
        mujoco.mj_step = mujoco_step


def episode(engine, seed, model, mount):
    """One grasp episode: (its real-time factor, its sim time over the engine's own time)."""
    with engine_seconds() as spent:
        m = run_trial("soup_can", engine, seed=seed, model=model, mount=mount)[0]
    return m["real_time_factor"], m["steps"] * m["timestep"] / spent[0]


def per_step_us(fn, calls, steps_per_call):
    t = time.perf_counter()
    for _ in range(calls):
        fn()
    return 1e6 * (time.perf_counter() - t) / (calls * steps_per_call)


def measure(engine, rounds, steps, model=DEFAULT_MODEL, mount=DEFAULT_MOUNT):
    """Medians over rounds of (engine 1 ms us/step, engine n-step us/step, stack us/step,
    stack / faster engine, stack with all sensors us/step, that / faster engine): each
    round times the four back to back, so the ratios compare figures taken within a
    fraction of a second of each other."""
    b, c = holding(engine, model, mount)
    n = c.substeps
    rows = []
    for _ in range(rounds):
        stack = per_step_us(c.step, steps // n, n)
        c.sense_all = True
        stack_all = per_step_us(c.step, steps // n, n)
        c.sense_all = False
        e1 = per_step_us(engine_call(b, 1), steps, 1)
        en = per_step_us(engine_call(b, n), steps // n, n)
        c.step()  # back to the stack's own commands and substeps
        fastest = min(e1, en)
        rows.append((e1, en, stack, stack / fastest, stack_all, stack_all / fastest))
    held = b.object_pose("soup_can")[0][2] > 0.12
    b.close()
    return [statistics.median(col) for col in zip(*rows)], held


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=21)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--episodes", type=int, default=3)
    ap.add_argument("--model", default=DEFAULT_MODEL, choices=MODELS, help="gripper model")
    ap.add_argument("--mount", default=DEFAULT_MOUNT, choices=MOUNTS, help="what carries it")
    args = ap.parse_args()
    print("| engine | engine, 1 ms calls (us/step) | engine, 10 ms calls (us/step) | "
          "full stack (us/step) | stack cost over engine | stack, all four sensors "
          "(us/step) | its cost | grasp episode (x real time) | the engine's ceiling "
          "(x real time) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for engine in backends.ENGINES:
        (e1, en, stack, ratio, stack_all, ratio_all), held = measure(
            engine, args.rounds, args.steps, args.model, args.mount)
        runs = [episode(engine, s, args.model, args.mount) for s in range(args.episodes)]
        rtf = statistics.median(r[0] for r in runs)
        ceiling = statistics.median(r[1] for r in runs)
        print("| %s | %.1f | %.1f | %.1f | %+.0f %% | %.1f | %+.0f %% | %.1f | %.1f |%s" % (
            engine, e1, en, stack, 100 * (ratio - 1), stack_all, 100 * (ratio_all - 1), rtf,
            ceiling, "" if held else " (can dropped!)"))


if __name__ == "__main__":
    main()
