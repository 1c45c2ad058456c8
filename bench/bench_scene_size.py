#!/usr/bin/env python3
"""The grasp episode's speed with objects resting around it: 0, 4, 16, 64 of them.

The standard trial (orchestration.trial.run_trial) grasps a soup can at the origin;
around it, 30-90 cm away on a grid (none touching), rest cracker boxes and tennis
balls that nothing touches. Per engine and scene size: the episode's real-time factor
(median of the rounds, the sizes alternated within each round, as this host's speed
drifts), its ratio to the episode alone, and whether the can's grasp came out the
same (held, and slip within 1 mm of the episode alone).

    python bench/bench_scene_size.py [--engines bullet dart mujoco] [--sizes 0 4 16 64]
        [--rounds 3]
"""
import argparse
import math
import os
import statistics
import tempfile

from sake_sim import backends
from sake_sim.orchestration.trial import run_trial


def resting_positions(n, inner=0.3, pitch=0.2):
    """``n`` grid points at least ``inner`` m from the origin, ``pitch`` m apart."""
    points, k = [], 1
    while len(points) < n:
        ring = [(i * pitch, j * pitch) for i in range(-k, k + 1) for j in range(-k, k + 1)
                if max(abs(i), abs(j)) == k and math.hypot(i * pitch, j * pitch) >= inner]
        points += ring
        k += 1
    return points[:n]


def scene_file(n, folder):
    lines = ["objects:", "  - {object: soup_can, position: [0.0, 0.0]}"]
    for i, (x, y) in enumerate(resting_positions(n)):
        kind = "cracker_box" if i % 2 == 0 else "tennis_ball"
        lines.append("  - {object: %s, name: rest_%d, position: [%.3f, %.3f]}" % (kind, i, x, y))
    path = os.path.join(folder, "scene_%d.yaml" % n)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--engines", nargs="+", default=list(backends.ENGINES))
    ap.add_argument("--sizes", nargs="+", type=int, default=[0, 4, 16, 64])
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    folder = tempfile.mkdtemp(prefix="sake_scenes_")
    files = {n: scene_file(n, folder) for n in args.sizes}
    print("| engine | resting objects | episode (x real time) | of the episode alone | "
          "held | slip (mm) |")
    print("|---|---|---|---|---|---|")
    for engine in args.engines:
        runs = {n: [] for n in args.sizes}
        for _ in range(args.rounds):
            for n in args.sizes:
                runs[n].append(run_trial(files[n], engine, seed=0)[0])
        alone = statistics.median(m["real_time_factor"] for m in runs[args.sizes[0]])
        slip0 = runs[args.sizes[0]][0]["slip_mm"]
        for n in args.sizes:
            rtf = statistics.median(m["real_time_factor"] for m in runs[n])
            m = runs[n][0]
            same = m["held"] and abs(m["slip_mm"] - slip0) <= 1.0
            print("| %s | %d | %.1f | %.2f | %s | %.2f%s |" % (
                engine, n, rtf, rtf / alone, "yes" if m["held"] else "no", m["slip_mm"],
                "" if same else " (differs)"))


if __name__ == "__main__":
    main()
