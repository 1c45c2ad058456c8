#!/usr/bin/env python3
"""Speed of the Gymnasium grasp environment (sake_sim.learn.env) on each engine, one core.

For each engine, whole episodes of the four-parameter policy at the centre of its box
(approach, close, lift, the comparison's 10 s hold and shake), timed by the wall clock
around env.step only (reset excluded, reported apart), interleaved with the comparison's
own trial (orchestration.trial.run_trial) in the same session as the reference of the bare
stack's speed on this shared machine. Medians over the episodes. Prints a Markdown
table; figures go into docs/speed.md.

    python bench/bench_env.py [--episodes 5] [--mount gantry|lift]

The trial runs on the same mount (the environment's default is the gantry, for its x/y
action; the comparison's is the lift).
"""
import argparse
import statistics
import time

from sake_sim import backends
from sake_sim.orchestration.trial import run_trial
from sake_sim.learn import policy as pol
from sake_sim.learn.env import ACTION_PERIOD, EZGripperGraspEnv
from sake_sim.model.mounts import MOUNTS


def timed_episode(env, params, seed):
    policy = pol.GraspPolicy(*params)
    t0 = time.perf_counter()
    env.reset(seed=seed)
    reset = time.perf_counter() - t0
    sim0, steps, stepping = env.backend.time, 0, 0.0
    done = False
    while not done:
        a = policy.action(steps)
        t = time.perf_counter()
        _, _, done, _, info = env.step(a)
        stepping += time.perf_counter() - t
        steps += 1
    return (env.backend.time - sim0) / stepping, steps / stepping, reset, info.get("held")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=5)
    ap.add_argument("--mount", choices=MOUNTS, default="gantry")
    args = ap.parse_args(argv)
    params = pol.from_unit([0.5] * len(pol.PARAMETERS))
    print("| engine | mount | env steps (x real time) | env steps per s (%g s each) | "
          "reset (ms) | held | comparison trial, same session (x real time) |" % ACTION_PERIOD)
    print("|---|---|---|---|---|---|---|")
    for engine in backends.ENGINES:
        env = EZGripperGraspEnv(engine=engine, reward="grasp_quality", mount=args.mount)
        timed_episode(env, params, 0)  # warm-up: the world is built on the first reset
        rtf, rate, resets, held, trials = [], [], [], [], []
        for k in range(1, args.episodes + 1):
            r, s, dt, h = timed_episode(env, params, k)
            rtf.append(r)
            rate.append(s)
            resets.append(dt)
            held.append(bool(h))
            trials.append(run_trial("soup_can", engine, seed=k,
                                    mount=args.mount)[0]["real_time_factor"])
        env.close()
        med = statistics.median
        print("| %s | %s | %.1f (min %.1f) | %.0f | %.1f | %d/%d | %.1f |" % (
            engine, args.mount, med(rtf), min(rtf), med(rate), 1000 * med(resets), sum(held), len(held),
            med(trials)))


if __name__ == "__main__":
    main()
