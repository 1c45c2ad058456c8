"""Runs the paper's grasp sequence on one engine, no ROS needed, and says what happened.

    python -m sake_sim.run --engine dart --object soup_can
"""
import argparse
import sys

from sake_sim import backends
from sake_sim.orchestration.trial import run_trial
from sake_sim.gripper.actuation import ACTUATIONS
from sake_sim.gripper.servo import FORMS
from sake_sim.model.geometry import DEFAULT_MODEL, MODELS
from sake_sim.model.mounts import DEFAULT_MOUNT, MOUNTS
from sake_sim.scenes.objects import object_names


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--engine", default="bullet", choices=backends.ENGINES)
    ap.add_argument("--object", default="soup_can", help="one of %s, a .urdf path, or a "
                    "scene file (.yaml: grasps its first object)" % ", ".join(object_names()))
    ap.add_argument("--model", default=DEFAULT_MODEL, choices=MODELS, help="gripper model")
    ap.add_argument("--mount", default=DEFAULT_MOUNT, choices=MOUNTS, help="what carries it")
    ap.add_argument("--seed", type=int, default=0, help="object placement offset seed")
    ap.add_argument("--actuation", default="algorithm1", choices=ACTUATIONS)
    ap.add_argument("--servo-form", default="standard", choices=FORMS)
    ap.add_argument("--effort", type=float, default=100.0, help="close effort, percent")
    args = ap.parse_args(argv)
    try:
        m, rec = run_trial(args.object, args.engine, seed=args.seed, actuation=args.actuation,
                           servo_form=args.servo_form, effort=args.effort, record=True,
                           model=args.model, mount=args.mount)
    except ValueError as e:
        ap.error(str(e))
    phases = []
    for row in rec.rows:
        if row["stage"] == "close" and (not phases or phases[-1] != row["phase"]):
            phases.append(row["phase"])
    print("sake_sim: %s on %s, seed %d (%s model, %s, servo law %s)" % (
        args.object, args.engine, args.seed, args.model, args.actuation, args.servo_form))
    print("  closing phases (finger 1, finger 2): " + " -> ".join(
        "/".join(p) for p in phases))
    print("  closed in %.2f s, closure %.2f rad, %s" % (
        m["closing_time"], m["final_closure"],
        "stopped on the object" if m["close_stalled"] else "fully closed"))
    if "held" in m:
        print("  pushed until grasped %.2f mm; lifted %.1f mm; creep over the hold %.2f mm; "
              "slip %.2f mm; held: %s; released: %s" % (m["pushed_mm"], m["lifted_mm"],
                                                       m["creep_mm"], m["slip_mm"],
                                "yes" if m["held"] else "NO",
                                "yes" if m["released"] else "NO"))
        print("  object turned %.1f deg in the grasp; largest penetration %.2f mm; finger "
              "jitter while holding %.3f rad/s RMS"
              % (m["tilt_deg"], m["max_penetration_mm"], m["jitter_rms"]))
    print("  %d steps, %.0f steps/s, %.1fx real time" % (m["steps"], m["steps_per_s"],
                                                          m["real_time_factor"]))
    return 0 if m.get("held", True) else 1


if __name__ == "__main__":
    sys.exit(main())
