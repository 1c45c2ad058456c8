"""Where a sweep's trials run: in this process, a local process pool (``--jobs``) or Ray
(``--cluster ray``), for the comparison tool and the learning evaluation alike.

A trial is a pure function of its task (module-level, picklable arguments), so every
strategy returns the same results, in task order. One trial that raises is a
:class:`Failure` in its place, never the end of the sweep; on Ray a crashed worker
process is one too.

Ray: ``ray.init()`` starts a local Ray (``num_cpus`` = the jobs) unless ``address`` or
the environment's ``RAY_ADDRESS`` names a running cluster; every node of that cluster
needs this checkout set up at the same path (``make setup``) and ``ray start`` run
inside ``source scripts/env.sh``, so that its workers import the same sake_sim.
"""
import multiprocessing
import os
import sys

STRATEGIES = ("processes", "ray")
#: Ray's switch, read when it is imported, between binding to the machine's network
#: address (a cluster node: Linux's default) and loopback only (its macOS/Windows mode).
#: A local sweep needs no network, so a local Ray gets loopback.
_RAY_CLUSTER_MODE = "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"

#: Ray's usage statistics phone home: never (CI and this machine are offline).
os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")


class Failure:
    """A trial that raised (or whose worker died): the error, in the result's place."""

    __slots__ = ("task", "error")

    def __init__(self, task, error):
        self.task, self.error = task, error

    def __repr__(self):
        return "Failure(%r, %r)" % (self.task, self.error)


def format_failure(failure):
    """One line for a report: the task and what went wrong."""
    return "%r failed: %s" % (failure.task, failure.error)


def _guarded(fn, task):
    try:
        return fn(task)
    except Exception as e:  # a trial's bug or a diverged engine: reported, the sweep goes on
        return Failure(task, "%s: %s" % (type(e).__name__, e))


def _guarded_indexed(args):
    fn, i, task = args
    return i, _guarded(fn, task)


def import_ray(local=True):
    """The ray module; with ``local`` (before Ray's first import in this process) set up
    so that a Ray it starts talks over loopback only."""
    if local and "ray" not in sys.modules:
        os.environ.setdefault(_RAY_CLUSTER_MODE, "0")
    import ray
    return ray


class Runner:
    """One execution strategy held open for several batches of trials (one process pool,
    one Ray session): ``with Runner(jobs, cluster) as r: r.map(fn, tasks)``."""

    def __init__(self, jobs=1, cluster="processes", address=None):
        if cluster not in STRATEGIES:
            raise ValueError("cluster must be one of %s, got %r" % (STRATEGIES, cluster))
        if jobs < 1:
            raise ValueError("jobs must be at least 1, got %r" % (jobs,))
        if address and cluster != "ray":
            raise ValueError("an address needs cluster 'ray'")
        self.jobs, self.cluster, self.address = jobs, cluster, address
        self._pool = None
        self._ray = None  # the ray module while this runner holds a session
        self._started_ray = False

    def __enter__(self):
        if self.cluster == "ray":
            address = self.address or os.environ.get("RAY_ADDRESS") or None
            ray = self._ray = import_ray(local=address is None)
            if not ray.is_initialized():  # else: the caller's session, left running
                kwargs = dict(address=address, include_dashboard=False, log_to_driver=False,
                              logging_level="WARNING")
                if address is None:  # a local Ray: as many CPUs as jobs
                    kwargs["num_cpus"] = self.jobs
                try:
                    ray.init(**kwargs)
                except Exception as e:  # no cluster there: say where, not Ray's traceback
                    raise RuntimeError("could not start or reach Ray%s: %s: %s" % (
                        " at %s" % address if address else "", type(e).__name__, e)) from e
                self._started_ray = True
            self._remote = ray.remote(num_cpus=1)(_guarded)
        elif self.jobs > 1:
            # spawn: a fresh interpreter per worker (engines do not survive a fork)
            self._pool = multiprocessing.get_context("spawn").Pool(self.jobs)
        return self

    def __exit__(self, *exc):
        if self._pool is not None:
            self._pool.terminate()
            self._pool.join()
            self._pool = None
        if self._started_ray:
            self._ray.shutdown()
            self._started_ray = False
        self._ray = None
        return False

    def map(self, fn, tasks, progress=False, desc="trials", unit="trial"):
        """``[fn(t) for t in tasks]``, a Failure where one raised; a tqdm bar on stderr
        with ``progress`` (or the caller's bar, when ``progress`` is one)."""
        tasks = list(tasks)
        out = [None] * len(tasks)
        bar = own = None
        if hasattr(progress, "update"):
            bar = progress
        elif progress:
            from tqdm import tqdm
            bar = own = tqdm(total=len(tasks), unit=unit, desc=desc, file=sys.stderr)
        try:
            if self._ray is not None:
                results = self._ray_results(fn, tasks)
            elif self._pool is not None:
                results = self._pool.imap_unordered(
                    _guarded_indexed, [(fn, i, t) for i, t in enumerate(tasks)])
            else:
                results = ((i, _guarded(fn, t)) for i, t in enumerate(tasks))
            for i, r in results:
                out[i] = r
                bar and bar.update()
        finally:
            own and own.close()
        return out

    def _ray_results(self, fn, tasks):
        """(index, result) as Ray's tasks finish."""
        ray = self._ray
        pending = {self._remote.remote(fn, t): i for i, t in enumerate(tasks)}
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            for ref in done:
                i = pending.pop(ref)
                try:
                    yield i, ray.get(ref)
                except Exception as e:  # the worker died (a crash in an engine): a failure
                    last = (str(e).strip().splitlines() or [""])[-1]
                    yield i, Failure(tasks[i], "%s: %s" % (type(e).__name__, last))


def run_tasks(fn, tasks, jobs=1, cluster="processes", address=None, progress=False,
              desc="trials", unit="trial"):
    """One batch on a Runner of its own (see Runner.map)."""
    tasks = list(tasks)
    with Runner(min(jobs, max(1, len(tasks))), cluster, address) as runner:
        return runner.map(fn, tasks, progress, desc, unit)
