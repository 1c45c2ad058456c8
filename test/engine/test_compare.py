"""The comparison tool: metrics on constructed cases, and a tiny real run."""
import csv
import math
import os

import pytest

from sake_sim.orchestration import metrics as M
from sake_sim.compare.cli import main


def test_an_object_that_falls_is_a_failure():
    start = (0.0, 0.0, 0.05)
    assert not M.held(start, (0.0, 0.0, 0.05), lift_height=0.1)  # left on the floor
    assert not M.held(start, (0.2, 0.0, 0.033), lift_height=0.1)  # fell and rolled away


def test_a_held_object_is_a_success():
    assert M.held((0.0, 0.0, 0.05), (0.003, -0.002, 0.149), lift_height=0.1)


def test_an_object_lifted_but_off_to_the_side_is_not_held():
    assert not M.held((0.0, 0.0, 0.05), (0.0, 0.09, 0.15), lift_height=0.1)


def test_a_known_displacement_gives_the_known_slip():
    assert M.slip_mm((0.1, 0.0, 0.0), (0.1, 0.003, 0.004)) == pytest.approx(5.0)


def test_slip_is_measured_in_the_palm_frame():
    # the palm turned 90 deg about z and moved; the object moved with it: no slip
    q = (0.0, 0.0, math.sin(math.pi / 4), math.cos(math.pi / 4))
    before = M.in_frame(((0, 0, 0), (0, 0, 0, 1)), (0.1, 0.0, 0.0))
    after = M.in_frame(((1.0, 2.0, 0.5), q), (1.0, 2.1, 0.5))
    assert M.slip_mm(before, after) == pytest.approx(0.0, abs=1e-9)


def test_rotation_of_a_known_tilt():
    assert M.rotation_deg((0, 0, 0, 1), (0, 0, 0, 1)) == pytest.approx(0.0)
    q = (math.sin(math.radians(12.5)), 0.0, 0.0, math.cos(math.radians(12.5)))  # 25 deg about x
    assert M.rotation_deg((0, 0, 0, 1), q) == pytest.approx(25.0)
    assert M.rotation_deg(q, tuple(-c for c in q)) == pytest.approx(0.0)  # same rotation


def test_pushed_counts_only_the_floor_plane():
    assert M.pushed_mm((0, 0, 0.05), (0.003, 0.004, 0.09)) == pytest.approx(5.0)


def test_push_counts_until_both_fingers_press_not_until_first_contact():
    """Finger 1 touches first and shoves the object 6 mm into finger 2; the grasp
    holds only when finger 2 presses too: all of that shove is push-away."""
    track = [((0.000, 0.000, 0.05), set()),            # start of the close
             ((0.000, 0.001, 0.05), set()),            # pushed 1 mm before any contact
             ((0.000, 0.001, 0.05), {"1"}),            # first contact: finger 1
             ((0.000, 0.004, 0.05), {"1"}),            # pushed after first contact
             ((0.000, 0.007, 0.05), {"1"}),
             ((0.000, 0.007, 0.05), {"1", "2"}),       # both press: the grasp holds
             ((0.000, 0.009, 0.07), {"1", "2"})]       # (moves with the grasp: not counted)
    pushed, at = M.push_until_grasp(track)
    assert pushed == pytest.approx(7.0)
    assert at == 5
    first_contact = next(i for i, (_, f) in enumerate(track) if f)
    assert M.pushed_mm(track[0][0], track[first_contact][0]) == pytest.approx(1.0)  # the old metric


def test_push_of_a_grasp_that_never_holds_runs_to_the_end():
    track = [((0.0, 0.0, 0.05), set()), ((0.003, 0.004, 0.05), {"2"})]
    assert M.push_until_grasp(track) == (pytest.approx(5.0), None)
    assert M.push_until_grasp([]) == (0.0, None)


def test_jitter_rms():
    assert M.rms([3.0, -4.0, 0.0, 0.0]) == pytest.approx(2.5)
    assert M.rms([]) == 0.0


def test_aggregate_success_rate_and_spread():
    trials = [{"held": True, "slip_mm": 1.0}, {"held": False, "slip_mm": 3.0}]
    a = M.aggregate(trials, ["slip_mm"])
    assert a["success_rate"] == 0.5
    assert a["slip_mm"] == (2.0, 1.0)


def test_a_tiny_comparison_writes_every_output(tmp_path):
    out = tmp_path / "cmp"
    assert main(["--variants", "bullet", "dart", "--objects", "tennis_ball", "--seeds", "1",
                 "--jobs", "2", "--out", str(out), "--quiet"]) == 0
    for f in ("trials.csv", "summary.md", "metrics.png", "filmstrip_bullet.png",
              "filmstrip_dart.png"):
        assert (out / f).stat().st_size > 0, f
    rows = list(csv.DictReader(open(out / "trials.csv")))
    assert {r["variant"] for r in rows} == {"bullet", "dart"}
    for r in rows:
        assert r["held"] == "yes"  # a tennis ball is an easy grasp on both engines
        assert float(r["steps_per_s"]) > 0
    table = (out / "summary.md").read_text()
    assert "| bullet | tennis_ball | 1 | 1/1 |" in table
    assert float(rows[0]["tilt_deg"]) >= 0.0


def test_same_seed_same_numbers():
    from sake_sim.orchestration.trial import run_trial
    a, _ = run_trial("soup_can", "dart", seed=3)
    b, _ = run_trial("soup_can", "dart", seed=3)
    for k in ("slip_mm", "pushed_mm", "lifted_mm", "max_penetration_mm", "jitter_rms"):
        assert a[k] == b[k]


def test_unknown_variant_is_a_clear_error(capsys):
    with pytest.raises(SystemExit):
        main(["--variants", "vortex", "--out", os.devnull])
    assert "choose from" in capsys.readouterr().err
