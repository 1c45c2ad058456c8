"""Engine comparison: the paper's grasp sequence over engines, settings and objects.

    python -m sake_sim.compare --variants bullet dart dart-ode --objects soup_can \\
        --seeds 5 --jobs 2 --out compare_out

Writes trials.csv (one row per trial), summary.md (aggregate table),
metrics.png (plots) and filmstrip_<variant>.png (one grasp per variant,
drawn from its poses) into --out. A trial is a pure function of (object,
variant, seed), so trials run in parallel and the same seed gives the same
numbers. ``--cluster ray`` runs them on Ray (a local one, or the cluster at
``--address`` / RAY_ADDRESS) with the same results.
"""
import argparse
import os
import sys
import time

from sake_sim.orchestration import sweep
from sake_sim.backends.base import PhysicsError
from sake_sim.compare import report
from sake_sim.orchestration.trial import run_trial
from sake_sim.compare.variants import DEFAULT_OBJECTS, DEFAULT_VARIANTS, VARIANTS, resolve
from sake_sim.gripper.params import PALM_CLEARANCE
from sake_sim.model.mounts import DEFAULT_MOUNT, MOUNTS
from sake_sim.scenes.objects import object_names
from sake_sim.scenes.scene_file import load_scene


def _one(task):
    variant, options, obj, seed, clearance = task
    try:
        m, _ = run_trial(obj, seed=seed, palm_clearance=clearance, **options)
    except PhysicsError as e:  # a diverged engine is a result, not a crash
        m = {"object": obj, "seed": seed, "engine": options.get("engine"), "held": False,
             "error": str(e)[:200]}
    m["variant"] = variant
    return m


def run(variants, objects, seeds, jobs=1, progress=True, palm_clearance=PALM_CLEARANCE,
        cluster="processes", address=None):
    """Runs every (variant, object, seed) trial; returns the list of metric dicts. A
    trial that fails is a row with its ``error`` (and not held), the sweep goes on."""
    tasks = [(v, opts, o, s, palm_clearance) for v, opts in variants for o in objects
             for s in range(seeds)]
    out = []
    for task, m in zip(tasks, sweep.run_tasks(_one, tasks, jobs, cluster, address, progress,
                                              desc="grasp trials")):
        if isinstance(m, sweep.Failure):
            variant, options, obj, seed, _ = task
            print("trial " + sweep.format_failure(m), file=sys.stderr)
            m = {"object": obj, "seed": seed, "engine": options.get("engine"), "held": False,
                 "error": m.error[:200], "variant": variant}
        out.append(m)
    out.sort(key=lambda m: (m["variant"], m["object"], m["seed"]))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variants", nargs="+", default=list(DEFAULT_VARIANTS),
                    help="from: %s" % ", ".join(VARIANTS))
    ap.add_argument("--objects", nargs="+", default=list(DEFAULT_OBJECTS),
                    help="from: %s" % ", ".join(object_names()))
    ap.add_argument("--scene", help="a scene file (YAML) instead of --objects: its objects "
                    "stand where it says, and the trials grasp its first one")
    ap.add_argument("--seeds", type=int, default=3, help="trials per object and variant")
    ap.add_argument("--jobs", type=int, default=max(1, os.cpu_count() or 1),
                    help="trials at a time: processes, or a local Ray's CPUs")
    ap.add_argument("--cluster", choices=sweep.STRATEGIES, default="processes",
                    help="where trials run: a local process pool (default) or Ray")
    ap.add_argument("--address", help="with --cluster ray: a running Ray cluster's address "
                    "(default: RAY_ADDRESS, else a local Ray)")
    ap.add_argument("--out", default="compare_out")
    ap.add_argument("--palm-clearance", type=float, default=PALM_CLEARANCE,
                    help="grasp height: palm face above the object's top, m (default %(default)s)")
    ap.add_argument("--mount", default=DEFAULT_MOUNT, choices=MOUNTS,
                    help="what carries the gripper, for every variant that does not name "
                    "its own (default %(default)s)")
    ap.add_argument("--no-pictures", action="store_true", help="skip plots and filmstrips")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    args = ap.parse_args(argv)
    try:
        variants = [(n, dict({"mount": args.mount}, **opts)) for n, opts in resolve(args.variants)]
        if args.scene:
            scene = load_scene(args.scene)  # every mistake in the file is an error now
            if not scene.objects:
                raise ValueError("scene file %s has no objects to grasp" % args.scene)
            args.objects = [args.scene]
        bad = [o for o in args.objects if o not in object_names() and o != args.scene]
        if bad:
            raise ValueError("unknown object(s) %s; choose from: %s"
                             % (", ".join(bad), ", ".join(object_names())))
    except ValueError as e:
        ap.error(str(e))
    if args.seeds < 1 or args.jobs < 1:
        ap.error("--seeds and --jobs must be at least 1")
    if not 0.0 <= args.palm_clearance < 0.5:
        ap.error("--palm-clearance must be in [0, 0.5) m")
    os.makedirs(args.out, exist_ok=True)
    t0 = time.perf_counter()
    if args.address and args.cluster != "ray":
        ap.error("--address needs --cluster ray")
    try:
        trials = run(variants, args.objects, args.seeds, args.jobs, progress=not args.quiet,
                     palm_clearance=args.palm_clearance, cluster=args.cluster,
                     address=args.address)
    except RuntimeError as e:  # Ray could not start or be reached
        ap.exit(2, "%s: error: %s\n" % (ap.prog, e))
    wall = time.perf_counter() - t0
    report.write_csv(trials, os.path.join(args.out, "trials.csv"))
    table = report.summary_markdown(trials)
    with open(os.path.join(args.out, "summary.md"), "w") as f:
        where = "on Ray" if args.cluster == "ray" else "with %d jobs" % args.jobs
        f.write("# sake_sim engine comparison\n\n%d trials in %.0f s %s; palm %.0f mm "
                "above the objects.\n\n" % (len(trials), wall, where,
                                             1000 * args.palm_clearance))
        f.write(table)
    if not args.no_pictures:
        report.plot_metrics(trials, os.path.join(args.out, "metrics.png"))
        for name, opts in variants:  # one grasp per variant: first object, seed 0
            _, rec = run_trial(args.objects[0], seed=0, record=True,
                               palm_clearance=args.palm_clearance, **opts)
            report.filmstrip(rec, args.objects[0],
                             os.path.join(args.out, "filmstrip_%s.png" % name),
                             "%s: %s, seed 0" % (name, args.objects[0]))
    print(table)
    print("%d trials in %.1f s; outputs in %s" % (len(trials), wall, args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
