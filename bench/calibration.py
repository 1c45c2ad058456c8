#!/usr/bin/env python3
"""Where the driver's calibration stops on each engine and model: params.CALIBRATED_ZERO.

Runs the driver's own calibration (a torque-mode close at goal torque 100 of 1023
under a torque limit of 500 for 4 s, DRV) on every engine and gripper model in free
air and prints the zero it records (the tendon closure, rad), as a Python dict to
paste into params.CALIBRATED_ZERO, with the joints at the zero.

    python bench/calibration.py [--engines bullet dart] [--models boxes mesh raw-mesh]
"""
import argparse

from sake_sim import backends
from sake_sim.gripper import params as P
from sake_sim.orchestration.controller import GripperController
from sake_sim.model.geometry import MODELS
from sake_sim.scenes.objects import Scene


def calibrated_zero(engine, model):
    """(zero closure rad, the four joints at the zero rad) of one calibration in free air."""
    b = backends.create(engine, model=model)
    try:
        b.load(Scene())
        c = GripperController(b)
        c.driver.calibrate(b.time, c.tendon)
        while b.time < c.driver.calibration_duration - 0.5 * c.period:
            c.step()
        joints = b.joint_positions()
        while c.driver.calibrating:
            c.step()
        return c.driver.stroke.zero, joints
    finally:
        b.close()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--engines", nargs="+", default=list(backends.ENGINES))
    ap.add_argument("--models", nargs="+", default=list(MODELS))
    args = ap.parse_args()
    rows = []
    for engine in args.engines:
        for model in args.models:
            zero, q = calibrated_zero(engine, model)
            rows.append((engine, model, zero))
            print("%-6s %-8s zero %.4f rad (%.1f %% of CLOSURE_MAX), table %s; joints %s" % (
                engine, model, zero, 100 * zero / P.CLOSURE_MAX,
                P.CALIBRATED_ZERO.get((engine, model)), " ".join("%.3f" % x for x in q)))
    print("CALIBRATED_ZERO = {%s}" % ", ".join(
        '("%s", "%s"): %.3f' % r for r in rows))


if __name__ == "__main__":
    main()
