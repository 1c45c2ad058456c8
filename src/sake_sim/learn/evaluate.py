"""The evaluation the paper announced: for each reward function and engine, optimise the
four-parameter grasp policy (policy.py) with CMA-ES on training placements, then test every
optimum with the same held-out success test (unseen seeds, the comparison's hold and shake).

    python -m sake_sim.learn.evaluate --budget 24 --train-seeds 2 --test-seeds 10 \\
        --jobs 2 --out docs/learning

Writes results.csv (one row per reward and engine, with the baseline: the policy at the
centre of its box), summary.md (the table) and evaluation.png into --out. Every episode is
a pure function of (engine, reward, parameters, seed), run in parallel through
sake_sim.orchestration.sweep (``--jobs`` processes, or ``--cluster ray`` on a local Ray or the cluster at
``--address`` / RAY_ADDRESS) with the same results; all optimisations advance together,
one generation at a time, so a generation's episodes run as one batch.
"""
import argparse
import csv
import os
import sys
import time

import numpy as np

from sake_sim import backends
from sake_sim.orchestration import sweep
from sake_sim.orchestration.trial import HOLD_TIME
from sake_sim.learn import policy as pol
from sake_sim.learn.rewards import REWARDS

#: The first held-out seed: training placements are seeds 1..train_seeds, the test's
#: start here, so no test placement was ever seen. CHOSEN.
TEST_SEED_BASE = 1000
#: CMA-ES on the unit box: start at its centre with this step size. CHOSEN: a third of
#: the box, the usual advice (the optimum should lie within x0 +- 3 sigma).
SIGMA0 = 0.3
#: Candidates per generation. CHOSEN: below CMA-ES's default 8 for 4 parameters, so a
#: budget of a few dozen runs several generations.
POPULATION = 6
#: The object of the evaluation. CHOSEN: the 603 g mustard bottle, the comparison's
#: hardest (13-16/20 held from 35 mm); the soup can is held by almost any policy.
DEFAULT_OBJECT = "mustard_bottle"
BASELINE = "baseline"  # the row of the unoptimised policy (the box's centre)
_ENVS = {}  # per worker process: one environment per setting, reused across episodes


def episode(task):
    """One episode: ``task`` = (engine, reward, object, parameters, seed, hold_time) ->
    {"return", "held"} (a diverged engine: not held, with its error)."""
    engine, reward, obj, params, seed, hold_time = task
    key = (engine, reward, obj, hold_time)
    env = _ENVS.get(key)
    if env is None:
        from sake_sim.learn.env import EZGripperGraspEnv
        env = _ENVS[key] = EZGripperGraspEnv(engine=engine, obj=obj, reward=reward,
                                             hold_time=hold_time)
    ret, held, info = pol.run_episode(env, params, seed)
    out = {"return": ret, "held": held}
    if "error" in info:
        out["error"] = info["error"]
    return out


def _value(result, key, failed):
    return failed if isinstance(result, sweep.Failure) else result[key]


def optimise_all(settings, runner, budget, train_seeds, obj, hold_time, seed=0, bar=None):
    """CMA-ES for every (reward, engine) in ``settings`` at once, ``budget`` candidates
    each (rounded up to whole generations); returns per setting (best parameters, best
    mean training return, episodes used, failed episodes)."""
    import cma
    es = {}
    for s in settings:
        es[s] = cma.CMAEvolutionStrategy(
            [0.5] * len(pol.PARAMETERS), SIGMA0,
            {"bounds": [0.0, 1.0], "popsize": POPULATION, "seed": seed + 1, "verbose": -9})
    used = {s: 0 for s in settings}
    failures = {s: 0 for s in settings}
    best = {s: (None, -np.inf) for s in settings}
    while True:
        active = [s for s in settings if not es[s].stop() and used[s] < budget]
        if not active:
            break
        asked = {s: es[s].ask() for s in active}  # whole generations of POPULATION
        tasks = [(eng, rew, obj, pol.from_unit(u), k, hold_time)
                 for (rew, eng) in active for u in asked[(rew, eng)]
                 for k in range(1, train_seeds + 1)]
        results = iter(runner.map(episode, tasks, progress=bar if bar is not None else False))
        for s in active:
            values = []
            for u in asked[s]:
                rs = [next(results) for _ in range(train_seeds)]
                failures[s] += sum(isinstance(r, sweep.Failure) for r in rs)
                mean = float(np.mean([_value(r, "return", 0.0) for r in rs]))
                values.append(-mean)  # CMA-ES minimises
                if mean > best[s][1]:
                    best[s] = (pol.from_unit(u), mean)
            used[s] += len(asked[s])
            es[s].tell(asked[s], values)
    return {s: (best[s][0], best[s][1], used[s] * train_seeds, failures[s]) for s in settings}


def held_out(rows, runner, test_seeds, obj, hold_time, bar=None):
    """Each row's success on the held-out seeds (the sparse test: held at the end)."""
    seeds = range(TEST_SEED_BASE, TEST_SEED_BASE + test_seeds)
    tasks = [(r["engine"], "sparse", obj, r["params"], k, hold_time) for r in rows for k in seeds]
    results = iter(runner.map(episode, tasks, progress=bar if bar is not None else False))
    for r in rows:
        rs = [next(results) for _ in seeds]
        r["held"] = sum(bool(_value(x, "held", False)) for x in rs)
        r["tested"] = len(rs)
        r["test_failures"] = sum(isinstance(x, sweep.Failure) or "error" in x for x in rs)
    return rows


def evaluate(engines=backends.ENGINES, reward_names=tuple(REWARDS), budget=24, train_seeds=2,
             test_seeds=10, obj=DEFAULT_OBJECT, hold_time=HOLD_TIME, jobs=1, cluster="processes",
             address=None, progress=True, seed=0):
    """The whole evaluation; returns its rows (one per reward and engine, and a baseline
    per engine): parameters, training return, evaluations used, held-out success."""
    settings = [(r, e) for r in reward_names for e in engines]
    generations = -(-budget // POPULATION)
    total = (len(settings) * generations * POPULATION * train_seeds
             + (len(settings) + len(engines)) * test_seeds)
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=total, unit="episode", desc="grasp episodes", file=sys.stderr)
    try:
        with sweep.Runner(jobs, cluster, address) as runner:
            optima = optimise_all(settings, runner, budget, train_seeds, obj, hold_time, seed,
                                  bar)
            rows = [{"reward": BASELINE, "engine": e, "params": pol.from_unit([0.5] * 4),
                     "train_return": float("nan"), "evaluations": 0, "failures": 0}
                    for e in engines]
            for (rew, eng), (params, ret, used, failed) in optima.items():
                rows.append({"reward": rew, "engine": eng, "params": params,
                             "train_return": ret, "evaluations": used, "failures": failed})
            held_out(rows, runner, test_seeds, obj, hold_time, bar)
    finally:
        bar and bar.close()
    return rows


FIELDS = ["reward", "engine", "held", "tested", "evaluations", "train_return"] + [
    n for n, _, _ in pol.PARAMETERS] + ["failures", "test_failures"]


def write_csv(rows, path):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, FIELDS)
        w.writeheader()
        for r in rows:
            d = {k: r.get(k) for k in FIELDS}
            d.update({n: "%.4g" % v for (n, _, _), v in zip(pol.PARAMETERS, r["params"])})
            d["train_return"] = "%.4g" % r["train_return"]
            w.writerow(d)


def summary_markdown(rows):
    """Success of each optimum on the held-out seeds, reward x engine, and its cost."""
    engines = sorted({r["engine"] for r in rows})
    rewards = [BASELINE] + [k for k in REWARDS if any(r["reward"] == k for r in rows)]
    by = {(r["reward"], r["engine"]): r for r in rows}
    head = "| reward | " + " | ".join("%s: held (evaluations)" % e for e in engines) + " |"
    lines = [head, "|" + "---|" * (len(engines) + 1)]
    for k in rewards:
        cells = []
        for e in engines:
            r = by.get((k, e))
            cells.append("%d/%d (%d)" % (r["held"], r["tested"], r["evaluations"]) if r else "")
        lines.append("| %s | %s |" % (k, " | ".join(cells)))
    lines.append("")
    lines.append("| reward | engine | " + " | ".join(
        "%s" % n for n, _, _ in pol.PARAMETERS) + " | best training return |")
    lines.append("|" + "---|" * (len(pol.PARAMETERS) + 3))
    for r in rows:
        p = r["params"]
        lines.append("| %s | %s | %.1f mm | %.0f %% | %.1f mm | %.2f s | %.3g |" % (
            r["reward"], r["engine"], 1000 * p[0], p[1], 1000 * p[2], p[3], r["train_return"]))
    return "\n".join(lines) + "\n"


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    engines = sorted({r["engine"] for r in rows})
    rewards = [BASELINE] + [k for k in REWARDS if any(r["reward"] == k for r in rows)]
    by = {(r["reward"], r["engine"]): r for r in rows}
    fig, ax = plt.subplots(figsize=(7, 3.6))
    width = 0.8 / len(engines)
    for j, e in enumerate(engines):
        xs, ys, labels = [], [], []
        for i, k in enumerate(rewards):
            r = by.get((k, e))
            if r:
                xs.append(i + (j - 0.5 * (len(engines) - 1)) * width)
                ys.append(r["held"] / r["tested"])
                labels.append("%d/%d\n%d ep." % (r["held"], r["tested"], r["evaluations"]))
        bars = ax.bar(xs, ys, width, label=e)
        for b, text in zip(bars, labels):
            ax.annotate(text, (b.get_x() + 0.5 * b.get_width(), b.get_height()),
                        ha="center", va="bottom", fontsize=7)
    ax.set_xticks(range(len(rewards)), rewards)
    ax.set_ylim(0, 1.3)
    ax.set_ylabel("held on unseen seeds")
    ax.set_title("grasp policy optimised per reward: held-out success, training episodes",
                 fontsize=10)
    ax.legend(loc="upper right", fontsize=8, ncol=len(engines))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--engines", nargs="+", default=list(backends.ENGINES),
                    choices=backends.ENGINES)
    ap.add_argument("--rewards", nargs="+", default=list(REWARDS), choices=list(REWARDS))
    ap.add_argument("--object", default=DEFAULT_OBJECT)
    ap.add_argument("--budget", type=int, default=24,
                    help="candidate policies per optimisation (each run on every training seed)")
    ap.add_argument("--train-seeds", type=int, default=2)
    ap.add_argument("--test-seeds", type=int, default=10)
    ap.add_argument("--hold-time", type=float, default=HOLD_TIME,
                    help="s of the lifted hold before the shake (default: the comparison's)")
    ap.add_argument("--seed", type=int, default=0, help="the optimiser's seed")
    ap.add_argument("--jobs", type=int, default=max(1, os.cpu_count() or 1),
                    help="episodes at a time: processes, or a local Ray's CPUs")
    ap.add_argument("--cluster", choices=sweep.STRATEGIES, default="processes")
    ap.add_argument("--address", help="with --cluster ray: a running Ray cluster's address "
                    "(default: RAY_ADDRESS, else a local Ray)")
    ap.add_argument("--out", default="learn_out")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    args = ap.parse_args(argv)
    if min(args.budget, args.train_seeds, args.test_seeds, args.jobs) < 1:
        ap.error("--budget, --train-seeds, --test-seeds and --jobs must be at least 1")
    if not args.hold_time >= 0:
        ap.error("--hold-time must be >= 0")
    if args.address and args.cluster != "ray":
        ap.error("--address needs --cluster ray")
    os.makedirs(args.out, exist_ok=True)
    t0 = time.perf_counter()
    try:
        rows = evaluate(args.engines, args.rewards, args.budget, args.train_seeds,
                        args.test_seeds, args.object, args.hold_time, args.jobs, args.cluster,
                        args.address, not args.quiet, args.seed)
    except RuntimeError as e:  # Ray could not start or be reached
        ap.exit(2, "%s: error: %s\n" % (ap.prog, e))
    wall = time.perf_counter() - t0
    episodes = sum(r["evaluations"] for r in rows) + sum(r["tested"] for r in rows)
    where = "on Ray" if args.cluster == "ray" else "with %d jobs" % args.jobs
    table = summary_markdown(rows)
    write_csv(rows, os.path.join(args.out, "results.csv"))
    with open(os.path.join(args.out, "summary.md"), "w") as f:
        f.write("# Grasp policies optimised per reward function\n\n%s: %d episodes in %.0f s %s; "
                "budget %d candidates x %d training seeds, %d held-out seeds from %d.\n\n"
                % (args.object, episodes, wall, where, args.budget, args.train_seeds,
                   args.test_seeds, TEST_SEED_BASE))
        f.write(table)
    plot(rows, os.path.join(args.out, "evaluation.png"))
    print(table)
    print("%d episodes in %.1f s; outputs in %s" % (episodes, wall, args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
