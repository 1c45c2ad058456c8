"""Where sweeps run (sake_sim.orchestration.sweep): the process pool and Ray give the same trials, and a
failing trial is reported in its place without ending the sweep."""
import math

import pytest

from sake_sim.orchestration import sweep
from sake_sim.compare import cli
from sake_sim.compare.variants import resolve

#: Measured with the wall clock, so they differ between any two runs.
WALL_CLOCK_KEYS = ("steps_per_s", "real_time_factor")
#: An engine that does not exist: backends.create raises in the trial.
BROKEN = ("broken", dict(engine="no_such_engine"))


def _comparable(trials):
    return [{k: v for k, v in t.items() if k not in WALL_CLOCK_KEYS} for t in trials]


def test_a_failing_trial_is_a_failure_in_its_place():
    out = sweep.run_tasks(math.sqrt, [4.0, -1.0, 9.0])
    assert out[0] == 2.0 and out[2] == 3.0
    assert isinstance(out[1], sweep.Failure) and out[1].task == -1.0
    assert "ValueError" in out[1].error


def test_unknown_strategy_is_a_clear_error():
    with pytest.raises(ValueError, match="cluster must be one of"):
        sweep.run_tasks(math.sqrt, [1.0], cluster="slurm")


def test_a_broken_variant_is_reported_and_the_sweep_goes_on(capsys):
    trials = cli.run(resolve(["bullet"]) + [BROKEN], ["soup_can"], 1, jobs=1, progress=False)
    by_variant = {t["variant"]: t for t in trials}
    assert by_variant["bullet"]["held"] is True
    assert by_variant["broken"]["held"] is False
    assert "no_such_engine" in by_variant["broken"]["error"]
    assert "no_such_engine" in capsys.readouterr().err


@pytest.fixture
def local_ray():
    ray = sweep.import_ray()  # a local Ray on loopback only
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


@pytest.mark.slow
def test_ray_gives_the_process_pools_trials(local_ray):
    variants = resolve(["bullet", "dart"]) + [BROKEN]
    pool = cli.run(variants, ["soup_can"], 2, jobs=2, progress=False)
    on_ray = cli.run(variants, ["soup_can"], 2, jobs=2, progress=False, cluster="ray")
    assert len(pool) == 6
    assert sum(bool(t["held"]) for t in pool) == 4  # the broken variant's two are errors
    assert _comparable(on_ray) == _comparable(pool)
    assert local_ray.is_initialized()  # the sweep used the running Ray and left it running
