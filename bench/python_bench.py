#!/usr/bin/env python3
"""Per-step cost of a controller written in Python (a vectorised NumPy law) against the
same law built in (leader_follower with k_f = 0), at N = 10, 100 and 1,000 robots.

Both runs are whole `formation.run` calls on the same world (Box2D step, contacts,
clearances and metrics included), so the ratio is what a user sees. Each size is run
`--repeats` times, the two kinds interleaved, and the medians are compared.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--repeats 7] [--json out.json]
"""
import argparse
import json
import statistics
import time

import formation
import numpy as np


GRIDS = {10: (3, 3), 100: (9, 11), 1000: (27, 37)}  # followers: rows x cols = N - 1


def world(n, steps):
    rows, cols = GRIDS[n]
    return formation.load({
        "name": "python_bench_%d" % n,
        "time": {"dt": 0.01, "duration": steps * 0.01},
        "goal": {"position": [200, 0], "tolerance": 1.0},
        "robot_defaults": {"radius": 0.25, "mass": 1.0},
        "robots": [{"name": "leader", "position": [0, 0], "leader": True},
                   {"generate": "grid", "name": "f", "origin": [-3 - 1.5 * cols, -0.75 * rows], "rows": rows,
                    "cols": cols, "spacing": 1.5}],
        "formation": {"shape": "column", "spacing": 1.0},
        "controller": {"type": "leader_follower", "robot_range": 1.0, "obstacle_range": 1.0},
        "record": {"every": 1000000},
    })


def law(view):
    """leader_follower (docs/strategies.md section 2, k_f = 0, k_p = 1, k_v = 2) in NumPy."""
    p, v = view.positions, view.velocities
    u = 1.0 * (view.slots - p) + 2.0 * (view.leader_velocity - v)
    k = view.leader
    u[k] = 0.05 * (view.goal - p[k]) - 1.0 * v[k]  # goal_gain = alpha, damping = 1 (the defaults)
    return u + view.avoidance()


def timed(fn):
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--json", help="write the figures here")
    a = ap.parse_args()
    rows = []
    for n, steps in ((10, 4000), (100, 2000), (1000, 400)):
        w = world(n, steps)
        assert len(w) == n, len(w)
        # Same law, same bits? (a check that the comparison is fair, not a benchmark)
        built = formation.run(w).positions
        py = formation.run(w, controller=law).positions
        diff = float(np.max(np.abs(built - py)))
        builtin, python = [], []
        for _ in range(a.repeats):
            builtin.append(timed(lambda: formation.run(w)) / w.steps)
            python.append(timed(lambda: formation.run(w, controller=law)) / w.steps)
        b, p = statistics.median(builtin), statistics.median(python)
        rows.append({"robots": len(w), "steps": w.steps, "builtin_us_per_step": b * 1e6,
                     "python_us_per_step": p * 1e6, "ratio": p / b, "max_position_difference_m": diff})
        print("N = %5d: built in %8.1f us/step, Python %8.1f us/step, ratio %.2fx (paths differ by %.1e m)"
              % (len(w), b * 1e6, p * 1e6, p / b, diff))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"date": time.strftime("%Y-%m-%d"), "repeats": a.repeats, "rows": rows}, f, indent=1)


if __name__ == "__main__":
    main()
