#!/usr/bin/env python3
"""`formation run` end to end on the 10,000-robot crowd, for one or more builds of the
command, interleaved, against the bare Box2D step measured between them (issue 11,
item 14). Each round runs every binary once, then BM_BareBox2DStep/10000 once.

    /usr/bin/python3 bench/command_ab.py --bench build/bench/formation_bench \
        --rounds 7 OLD=/tmp/old/formation NEW=build/formation [--json FILE]

The world is worlds/crowd.yaml rescaled as the benchmarks rescale it (bench/
formation_bench.cpp, crowd_yaml): 10,000 robots and 1,000 obstacles at the same
density, 1,000 steps (10 s) from rest, no outputs. Times are wall time per step,
loading and start-up included; ratios are bare / command (1 = as fast as bare Box2D).
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
WORLD = os.path.join(HERE, "..", "worlds", "crowd.yaml")


def crowd_sets(n):
    s = math.sqrt(n / 1000.0)
    region = f"{{min: [4, 0], max: [{4 + 64 * s!r}, {64 * s!r}]}}"
    return [f"robots.r.count={n - 1}", f"robots.r.region={region}", f"obstacles.o.count={max(1, n // 10)}",
            f"obstacles.o.region={region}", f"robots.leader.position=[2, {32 * s!r}]",
            f"goal.position=[{8 + 64 * s!r}, {32 * s!r}]", f"arena.max=[{10 + 64 * s!r}, {64 * s!r}]",
            f"controller.robot_attraction={0.01 / n!r}", "time.duration=10"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", required=True, help="formation_bench, for BM_BareBox2DStep/10000")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--robots", type=int, default=10000)
    ap.add_argument("--json", help="write every time here")
    ap.add_argument("builds", nargs="+", metavar="LABEL=PATH", help="a formation binary to time")
    a = ap.parse_args()
    builds = [b.split("=", 1) for b in a.builds]
    args = ["run", WORLD, "-q"] + [x for kv in crowd_sets(a.robots) for x in ("--set", kv)]
    steps = 1000
    times = {label: [] for label, _ in builds}
    times["bare"] = []
    for k in range(a.rounds):
        for label, path in builds:
            t = time.perf_counter()
            subprocess.run([path] + args, check=True, stdout=subprocess.DEVNULL)
            times[label].append((time.perf_counter() - t) / steps * 1e3)
        out = subprocess.run([a.bench, f"--benchmark_filter=BM_BareBox2DStep/{a.robots}/", "--benchmark_format=json"],
                             capture_output=True, text=True, check=True).stdout
        times["bare"].append(json.loads(out)["benchmarks"][0]["real_time"] / 1e3)
        print(f"round {k + 1}/{a.rounds}: " + ", ".join(f"{l} {v[-1]:.3f}" for l, v in times.items()) + " ms/step",
              file=sys.stderr, flush=True)
    med = {l: statistics.median(v) for l, v in times.items()}
    print("median ms/step: " + ", ".join(f"{l} {v:.3f}" for l, v in med.items()))
    for label, _ in builds:
        print(f"{label}: {med['bare'] / med[label]:.3f}x bare Box2D")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"ms_per_step": times, "median": med, "args": args}, f, indent=1)


if __name__ == "__main__":
    main()
