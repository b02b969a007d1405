#!/usr/bin/env python3
"""The per-step cost of the robot models (issue 23, item 8): the crowd scene
(worlds/crowd.yaml rescaled, as bench/command_ab.py) at N = 100, 1,000 and 10,000 robots,
run as double_integrator, unicycle and differential_drive, side by side in one run.

    /usr/bin/python3 bench/robot_models.py [--formation build/formation] [--rounds 5] [--json FILE]

Within each round the three models run in turn at each N. Steps per second are the
run's own (its printed summary: loading excluded). Reported: the median time per step,
and the median of the ratio to double_integrator taken within each round.
Target: differential_drive at most 10% above double_integrator per step at N = 10,000.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..")
sys.path.insert(0, HERE)
from command_ab import crowd_sets  # noqa: E402

WORLD = os.path.join(ROOT, "worlds", "crowd.yaml")
MODELS = {
    "double_integrator": None,
    "unicycle": "{type: unicycle, max_speed: 1, control_point: 0.1}",
    "differential_drive": "{type: differential_drive, max_speed: 1, control_point: 0.1}",
}


def seconds_per_step(formation, n, model):
    sets = crowd_sets(n)
    sets = [s for s in sets if not s.startswith("time.duration")]
    sets.append("time.duration=" + ("3" if n >= 10000 else "10"))
    if MODELS[model]:
        sets.append("robot_defaults.model=" + MODELS[model])
    p = subprocess.run([formation, "run", WORLD] + sum([["--set", s] for s in sets], []), capture_output=True, text=True)
    m = re.search(r"([0-9.e+]+) steps/s", p.stdout)
    if not m:
        sys.exit(p.stdout + p.stderr)
    return 1.0 / float(m.group(1))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--formation", default=os.path.join(ROOT, "build", "formation"))
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--sizes", default="100,1000,10000")
    ap.add_argument("--json", help="write every time here")
    a = ap.parse_args()
    sizes = [int(x) for x in a.sizes.split(",")]
    t = {n: {m: [] for m in MODELS} for n in sizes}
    for r in range(a.rounds):
        for n in sizes:
            for m in MODELS:
                t[n][m].append(seconds_per_step(a.formation, n, m))
        print(f"round {r + 1} of {a.rounds} done", file=sys.stderr)
    print("| robots | double_integrator | unicycle | differential_drive | unicycle / DI | differential_drive / DI |")
    print("|---|---|---|---|---|---|")
    for n in sizes:
        med = {m: statistics.median(t[n][m]) for m in MODELS}
        ratio = {m: statistics.median([x / d for x, d in zip(t[n][m], t[n]["double_integrator"])]) for m in MODELS}
        print(f"| {n:,} | {med['double_integrator'] * 1e3:.3f} ms | {med['unicycle'] * 1e3:.3f} ms | "
              f"{med['differential_drive'] * 1e3:.3f} ms | {ratio['unicycle']:.3f} | {ratio['differential_drive']:.3f} |")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({str(n): t[n] for n in sizes}, f, indent=1)


if __name__ == "__main__":
    main()
