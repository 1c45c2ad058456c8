#!/usr/bin/env python3
"""The simulated EZGripper beside the real one: every published figure, per engine.

Runs the trials of ``sake_sim.compare.fidelity`` on each engine with the
driver's own semantics (a close at effort 100, then its min(13 %, effort)
holding torque) and prints a Markdown table: each figure beside the real
gripper's (HW: SAKE's product table, the servo's data sheet) and SAKE's MuJoCo
model's where HW gives one, with its target; writes the same rows to a CSV.

    python bench/fidelity.py [--csv docs/fidelity.csv] [--engines bullet dart mujoco]
"""
import argparse
import csv
import os
import sys
import time

from sake_sim import backends
from sake_sim.compare import fidelity as F

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def measure(engine):
    """Every figure of one engine, SI units (masses kg, forces N, times s, lengths m)."""
    free = F.free_close(engine)
    pm = F.percent_map(engine)
    grip = F.grip_force(engine)
    one, ten = F.efforts_at(engine, 1), F.efforts_at(engine, 10)
    jitter = F.hold_jitter(engine)
    pc = F.push_and_creep(engine)
    wrap, pinch = F.payload_sweep(engine, pinch=False), F.payload_sweep(engine, pinch=True)
    return {
        "free_close_still_s": free["still_after"],
        "free_close_asymmetry_rad": free["asymmetry"],
        "free_close_closure": free["closure"],
        "calibrated_zero_rad": pm["zero"],
        "calibrated_close_percent": pm["closed_percent"],
        "open_100_joint_rad": pm["open_joint"],
        "goal_error_percent": max(pm["goal_errors"]),
        "goals_reached": pm["goals_reached"],
        "grip_full_N": min(grip["full"]),
        "grip_hold_N": min(grip["hold"]),
        "wrapped_payload_kg": wrap["up_to"],
        "wrapped_heaviest_kg": wrap["heaviest"],
        "wrapped_held_share": sum(wrap["held"].values()) / len(wrap["held"]),
        "pinched_payload_kg": pinch["up_to"],
        "pinched_heaviest_kg": pinch["heaviest"],
        "pinched_held_share": sum(pinch["held"].values()) / len(pinch["held"]),
        "pinched_20kg_held": F.hold_payload(engine, 20.0, pinch=True)["held"],
        "mustard_held": jitter["held"],
        "hold_jitter_rad_s": jitter["jitter_rms"],
        "effort_base_1step_Nm": one["efforts"][0],
        "effort_base_10step_Nm": ten["efforts"][0],
        "force_1step_N": one["forces"][0],
        "force_10step_N": ten["forces"][0],
        "push_mm": 1000.0 * pc["push"],
        "creep_mm": 1000.0 * pc["creep"],
    }


#: (key, what, real gripper, SAKE's MuJoCo model, target, check(value) -> met)
ROWS = (
    ("free_close_still_s", "free close from open at 100 %: still after (s)",
     "~0.745 (2500 ticks at 49 rpm, the PWM cap of 800 of 1023; HW, derived)", "0.40",
     "0.56-0.93 (+- 25 %)", lambda v: 0.745 * 0.75 <= v <= 0.745 * 1.25),
    ("free_close_asymmetry_rad", "free close: largest finger 1 - finger 2 (rad)", "", "",
     "<= 0.05", lambda v: v <= 0.05),
    ("free_close_closure", "free close: closure reached (of CLOSURE_MAX)", "", "", "", None),
    ("calibrated_zero_rad", "calibration's zero: where its close stopped (closure, rad)", "", "",
     "", None),
    ("calibrated_close_percent", "after it, a free torque close at 100 % reads (%)", "~0", "",
     "0-3", lambda v: 0.0 <= v <= 3.0),
    ("open_100_joint_rad", "a 100 % goal: the joint farthest from open (rad)", "0 (open)", "",
     "<= 0.05", lambda v: v <= 0.05),
    ("goal_error_percent", "goals of 10-90 % in free air: largest error (%)", "", "",
     "within REACHED_TOLERANCE (~1.8 %)",
     lambda v: v <= 100.0 * F.P.REACHED_TOLERANCE / F.P.STROKE_CLOSURE),
    ("goals_reached", "... every one reached", "", "", "yes", lambda v: v),
    ("grip_full_N", "grip force at 100 %, each finger, fixed 60 mm box (N)", "35", "",
     "35 +- 15 %", lambda v: 29.75 <= v <= 40.25),
    ("grip_hold_N", "grip force under the holding torque (13 %) after it (N)", "", "", "", None),
    ("wrapped_payload_kg", "payload, 90 mm pipe wrapped: every mass up to (kg)", "5", "",
     ">= 4.5", lambda v: v >= 4.5),
    ("wrapped_heaviest_kg", "... heaviest held (kg, of 0.5..10 in 0.5 steps)", "", "", "", None),
    ("wrapped_held_share", "... share of those masses held", "", "", "", None),
    ("pinched_payload_kg", "payload, 90 mm pipe pinched, palm 40 mm higher: every mass up to (kg)",
     "2.5", "", ">= 2.2", lambda v: v >= 2.2),
    ("pinched_heaviest_kg", "... heaviest held (kg, of 0.25..5 in 0.25 steps)", "", "", "", None),
    ("pinched_held_share", "... share of those masses held", "", "", "", None),
    ("pinched_20kg_held", "20 kg pipe pinched is held", "no", "", "no", lambda v: not v),
    ("mustard_held", "mustard bottle (603 g) held after a lift", "yes", "", "yes", lambda v: v),
    ("hold_jitter_rad_s", "hold jitter, joint speed RMS over 5 s (rad/s)", "", "", "<= 0.01",
     lambda v: v <= 0.01),
    ("effort_base_1step_Nm", "base joint effort, read after 1 engine step (N m)", "", "", "", None),
    ("effort_base_10step_Nm", "... after 10 substeps (N m)", "", "", "= 1-step read",
     None),
    ("force_1step_N", "finger 1 contact force, 1 engine step (N)", "", "", "", None),
    ("force_10step_N", "... after 10 substeps (N)", "", "", "= 1-step read", None),
    ("push_mm", "free soup can: pushed by 1.5 s of a full close (mm)", "", "1.45", "", None),
    ("creep_mm", "free soup can: creep over a 10 s hold (mm)", "", "3.0", "", None),
)


def fmt(v):
    if isinstance(v, bool):
        return "yes" if v else "no"
    return "%.3g" % v


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--engines", nargs="+", default=list(backends.ENGINES),
                    choices=backends.ENGINES)
    ap.add_argument("--csv", default=os.path.join(ROOT, "docs", "fidelity.csv"))
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    results = {e: measure(e) for e in args.engines}
    print("| figure | real EZGripper | SAKE's MuJoCo | " + " | ".join(args.engines)
          + " | target |")
    print("|---|---|---|" + "---|" * len(args.engines) + "---|")
    rows = []
    for key, what, real, mujoco, target, check in ROWS:
        cells = []
        for e in args.engines:
            v = results[e][key]
            mark = "" if check is None else (" ok" if check(v) else " **not met**")
            cells.append(fmt(v) + mark)
        print("| %s | %s | %s | %s | %s |" % (what, real, mujoco, " | ".join(cells), target))
        rows.append([key, what, real, mujoco, target] + [fmt(results[e][key])
                                                         for e in args.engines])
    os.makedirs(os.path.dirname(args.csv), exist_ok=True)
    with open(args.csv, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["key", "figure", "real", "sake_mujoco", "target"] + args.engines)
        w.writerows(rows)
    print("\n(%.0f s; written to %s)" % (time.perf_counter() - t0, os.path.relpath(args.csv)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
