"""The few-parameter grasp policy and the evaluation script (tiny budgets), on the process
pool and on a local Ray with the same results."""
import csv

import pytest

from sake_sim.orchestration import sweep
from sake_sim.orchestration.trial import LIFT_HEIGHT
from sake_sim.learn import evaluate as ev
from sake_sim.learn import policy as pol

TINY_HOLD = 0.5  # s: the tests' lifted hold


def test_unit_box_maps_onto_the_parameter_box():
    lows = pol.from_unit([0.0] * 4)
    highs = pol.from_unit([2.0, 1.0, 1.0, -1.0])  # clipped into the box
    assert lows == tuple(lo for _, lo, _ in pol.PARAMETERS)
    assert highs[:3] == tuple(hi for _, _, hi in pol.PARAMETERS)[:3]
    assert highs[3] == pol.PARAMETERS[3][1]


def test_the_policy_approaches_open_then_closes_then_lifts():
    p = pol.GraspPolicy(approach_depth=0.02, effort=60.0, x_offset=0.005, lift_delay=0.5)
    steps = lambda t: int(round(t / 0.05))  # noqa: E731 (the env's action period)
    assert list(p.action(0)) == [100.0, 100.0, 0.005, 0.0, -0.02]
    closing = p.action(steps(pol.APPROACH_TIME + 0.1))
    assert list(closing) == [0.0, 60.0, 0.005, 0.0, -0.02]  # torque-mode close, palm down
    lifting = p.action(steps(pol.APPROACH_TIME + 0.5))
    assert list(lifting) == [0.0, 60.0, 0.005, 0.0, LIFT_HEIGHT]


@pytest.mark.slow
def test_a_tiny_evaluation_writes_its_table_and_plot(tmp_path):
    out = tmp_path / "learn"
    assert ev.main(["--engines", "bullet", "dart", "--rewards", "sparse", "grasp_quality",
                    "--budget", "6", "--train-seeds", "1", "--test-seeds", "1",
                    "--hold-time", str(TINY_HOLD), "--jobs", "2", "--quiet",
                    "--out", str(out)]) == 0
    rows = list(csv.DictReader(open(out / "results.csv")))
    got = {(r["reward"], r["engine"]) for r in rows}
    assert got == {(k, e) for k in ("baseline", "sparse", "grasp_quality")
                   for e in ("bullet", "dart")}
    for r in rows:
        assert int(r["tested"]) == 1 and 0 <= int(r["held"]) <= 1
        assert int(r["evaluations"]) == (0 if r["reward"] == "baseline" else ev.POPULATION)
    summary = (out / "summary.md").read_text()
    assert "| sparse |" in summary and "dart: held (evaluations)" in summary
    assert (out / "evaluation.png").stat().st_size > 10000


@pytest.mark.slow
def test_the_evaluation_on_ray_gives_the_process_pools_result():
    ray = sweep.import_ray()  # a local Ray on loopback only
    kw = dict(engines=("bullet",), reward_names=("shaped",), budget=ev.POPULATION,
              train_seeds=1, test_seeds=2, hold_time=TINY_HOLD, jobs=2, progress=False)
    pool = ev.evaluate(**kw)
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        on_ray = ev.evaluate(cluster="ray", **kw)
    finally:
        ray.shutdown()
    assert len(pool) == 2 and pool[1]["evaluations"] == ev.POPULATION
    assert repr(on_ray) == repr(pool)  # every figure, to the last digit (nan included)
