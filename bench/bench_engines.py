#!/usr/bin/env python3
"""Speed of each engine alone versus the full sake_sim stack, side by side in one run.

For each engine, on the soup-can grasp scene at the same 1 ms step:
  * stack    - GripperController.step(): driver, min-jerk reference, Algorithm 1,
               servo law, proximity sensors (250 Hz), backend step with springs;
  * backend  - Backend.set_joint_torques(fixed) + Backend.step() only;
  * engine   - the time inside the engine's own step call during the stack run
               (pybullet.stepSimulation / dartpy World.step).
Measured while the gripper holds the lifted can, in alternating rounds (median
of ROUNDS), then whole grasp episodes (the paper's sequence) for the real-time
factor. Prints a Markdown table; figures go into the README.

    python bench/bench_engines.py [--rounds 5] [--steps 2000]
"""
import argparse
import statistics
import time

from sake_sim import backends
from sake_sim.compare.trial import run_trial
from sake_sim.gripper.controller import GripperController
from sake_sim.gripper.driver import Goal
from sake_sim.scenes.objects import scene_for


class _Timed:
    """Wraps a callable and adds up the time spent in it."""

    def __init__(self, fn):
        self.fn, self.total = fn, 0.0

    def __call__(self, *a, **k):
        t = time.perf_counter()
        r = self.fn(*a, **k)
        self.total += time.perf_counter() - t
        return r


class _WorldProxy:
    def __init__(self, world, timed):
        self._w, self.step = world, timed

    def __getattr__(self, name):
        return getattr(self._w, name)


def holding(engine):
    b = backends.create(engine)
    b.load(scene_for("soup_can"))
    c = GripperController(b)
    c.driver.start(Goal.from_percent(0.0, 100.0), b.time, c.tendon)
    c.run(2.0)
    c.lift_to(0.1)
    c.run(1.5)
    return b, c


def instrument(b):
    if b.name == "bullet":
        import types

        import pybullet
        from sake_sim.backends import bullet as module
        timed = _Timed(pybullet.stepSimulation)
        ns = types.SimpleNamespace(**vars(pybullet))  # the module, with a timed step
        ns.stepSimulation = timed
        module.pybullet = ns
    else:
        timed = _Timed(b._world.step)
        b._world = _WorldProxy(b._world, timed)
    return timed


def measure(engine, rounds, steps):
    b, c = holding(engine)
    timed = instrument(b)
    torques = c.torques
    stack, backend_only, engine_share = [], [], []
    for _ in range(rounds):
        timed.total = 0.0
        t = time.perf_counter()
        for _ in range(steps):
            c.step()
        dt = time.perf_counter() - t
        stack.append(steps / dt)
        engine_share.append(steps / timed.total)
        t = time.perf_counter()
        for _ in range(steps):
            b.set_joint_torques(torques)
            b.step()
        backend_only.append(steps / (time.perf_counter() - t))
    held = b.object_pose("soup_can")[0][2] > 0.12
    b.close()
    return (statistics.median(stack), statistics.median(backend_only),
            statistics.median(engine_share), held)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--episodes", type=int, default=3)
    args = ap.parse_args()
    print("| engine | engine step alone (steps/s) | backend step (steps/s) | full stack "
          "(steps/s) | stack cost over engine | stack cost over backend | grasp episode "
          "(x real time) |")
    print("|---|---|---|---|---|---|---|")
    for engine in backends.ENGINES:
        stack, backend_only, engine_alone, held = measure(engine, args.rounds, args.steps)
        rtf = statistics.median(run_trial("soup_can", engine, seed=s)[0]["real_time_factor"]
                                for s in range(args.episodes))
        print("| %s | %.0f | %.0f | %.0f | %+.0f %% | %+.0f %% | %.1f |%s" % (
            engine, engine_alone, backend_only, stack, 100 * (engine_alone / stack - 1),
            100 * (backend_only / stack - 1), rtf, "" if held else " (can dropped!)"))


if __name__ == "__main__":
    main()
