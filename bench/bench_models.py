#!/usr/bin/env python3
"""The gripper models side by side: step cost, free close, and what collides.

    python bench/bench_models.py [--models boxes mesh] [--parts cost close hollow]

* cost   - the full stack's time per 1 ms physics step while it closes on the
           soup can, lifts it and holds it 3 s (median of 3 runs), and the
           largest gripper-object penetration in those runs;
* close  - a torque close from open in free air (3 s): the closure reached
           (of CLOSURE_MAX), the fingertip ends' distance, the joints; then,
           after opening, a 50 % position goal: reached within the driver's
           tolerance or not;
* hollow - a 4 mm ball in a hollow of the palm (between two layers of its
           solid, 3 mm from any surface): which links it touches, per engine,
           for the mesh pieces and the raw mesh. An engine that takes a moving
           mesh as its convex hull reports the palm.
Figures go into urdf/README.md. To compare piece counts, change
``decompose.SETTINGS``, run ``python -m sake_sim.model.decompose`` and
``python -m sake_sim.model.build_urdf``, then this script.
"""
import argparse
import os
import statistics
import time

import numpy as np

from sake_sim import backends
from sake_sim.orchestration.metrics import rotate
from sake_sim.orchestration.trial import tip_gap
from sake_sim.gripper import params as P
from sake_sim.orchestration.controller import GripperController
from sake_sim.gripper.driver import Goal
from sake_sim.model import decompose, geometry, names
from sake_sim.scenes.objects import ObjectSpec, Scene
from sake_sim.scenes.named import scene_for


def command(c, position, effort, seconds):
    c.reports.clear()
    c.command(Goal.from_percent(position, effort))
    c.run(seconds)
    return c.reports[-1] if c.reports else None


def cost(engine, model, runs=3):
    times, pens = [], []
    for _ in range(runs):
        b = backends.create(engine, model=model)
        b.load(scene_for("soup_can"))
        c = GripperController(b)
        c.command(Goal.from_percent(0.0, 100.0))
        pen = 0.0
        t = time.perf_counter()
        for i in range(450):  # 1.5 s close, then lift and hold
            if i == 150:
                c.lift_to(0.1)
            c.step()
            if i % 10 == 0:
                pen = max([pen] + [ct.penetration for ct in b.contacts()])
        times.append(1e6 * (time.perf_counter() - t) / (450 * c.substeps))
        pens.append(pen)
        b.close()
    return "stack %.1f us/step (runs %s), largest penetration %.2f mm" % (
        statistics.median(times), " ".join("%.0f" % x for x in times), 1000 * max(pens))


def close(engine, model):
    b = backends.create(engine, model=model)
    b.load(scene_for("empty"))
    c = GripperController(b)
    command(c, 0.0, 100.0, 3.0)
    out = "free close: closure %.0f %%, fingertip ends %.1f mm apart, joints %s" % (
        100 * c.tendon / P.CLOSURE_MAX, 1000 * tip_gap(b),
        " ".join("%.2f" % q for q in b.joint_positions()))
    command(c, 100.0, 100.0, 1.5)
    r = command(c, 50.0, 100.0, 3.0)
    err = abs(c.tendon - c.driver.stroke.closure(0.5))
    out += "; 50 %% goal: %s, %.3f rad off" % (
        "reached" if r is not None and r.reached_goal else "NOT reached", err)
    b.close()
    return out


def _palm_hollow(clearance=0.003):
    """A point of the palm frame between two layers of its solid, ``clearance`` from both
    and from the solid around it (vertical lines through a 3 x 3 grid around it)."""
    import trimesh
    tri = trimesh.load(os.path.join(decompose.VISUAL_DIR, decompose.PALM_MESH)).triangles

    def free(x, y, z):
        for dx in (-clearance, 0.0, clearance):
            for dy in (-clearance, 0.0, clearance):
                h = geometry.column_hits(tri, x + dx, y + dy)
                k = int(np.searchsorted(h, z))
                if k % 2 == 1 or k == 0 or k == len(h):
                    return False  # inside the solid, or not between two layers
                if z - h[k - 1] < clearance or h[k] - z < clearance:
                    return False
        return True
    for x in np.linspace(0.005, 0.08, 31):
        for y in np.linspace(-0.035, 0.035, 29):
            h = geometry.column_hits(tri, x, y)
            for k in range(1, len(h) - 1, 2):
                z = 0.5 * (h[k] + h[k + 1])
                if free(x, y, z):
                    return (float(x), float(y), float(z))
    raise RuntimeError("no hollow found")


def hollow(engine, model, spot):
    b = backends.create(engine, model=model)
    b.load(Scene([ObjectSpec("ball", "sphere", (0.004,), 0.001)], mount_height=0.3))
    (x, y, z), q = b.link_pose(names.PALM_LINK)
    d = rotate(q, spot)
    b.set_object_pose("ball", (x + d[0], y + d[1], z + d[2]))
    b.step(1)
    touched = sorted({ct.link for ct in b.contacts()})
    b.close()
    return "ball in the palm's hollow at %s mm (palm frame) touches: %s" % (
        " ".join("%.1f" % (1000 * v) for v in spot), ", ".join(touched) or "nothing")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--models", nargs="+", default=list(geometry.MODELS), choices=geometry.MODELS)
    ap.add_argument("--parts", nargs="+", default=["cost", "close", "hollow"],
                    choices=["cost", "close", "hollow"])
    args = ap.parse_args()
    spot = _palm_hollow() if "hollow" in args.parts else None
    for model in args.models:
        for engine in backends.ENGINES:
            for part in args.parts:
                if part == "hollow" and model == "boxes":
                    continue
                text = (cost(engine, model) if part == "cost" else close(engine, model)
                        if part == "close" else hollow(engine, model, spot))
                print("%s, %s: %s" % (model, engine, text), flush=True)


if __name__ == "__main__":
    main()
