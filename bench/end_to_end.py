#!/usr/bin/env python3
"""`formation run` end to end at 10,000 robots beside two bare Box2D loops of the same
bodies (issue 21, item 3): stock libbox2d, as a user's own loop runs it, and libbox2d
with the project's no-op profiling timers (src/box2d_timer.cpp), as the simulator runs.

    /usr/bin/python3 bench/end_to_end.py --build build [--rounds 5] [--robots 10000] [--json FILE]

needs a build with -DFORMATION_BUILD_BENCHMARKS=ON (for build/bench/formation_bare_box2d*).

The scene is worlds/crowd.yaml rescaled to N robots at the same density (as
bench/formation_bench.cpp's crowd_yaml and bench/command_ab.py), run for 100 steps from
rest so the robots move and touch, then written out as a world of its own: every robot at
its position and velocity after those steps, every obstacle where it was placed. Each
round runs, back to back:
  1. `formation run SCENE --out DIR --force` (apf, STEPS steps, trajectory and
     clearances every 50 steps): the whole process, loading and writing included;
  2. the stock bare loop, STEPS steps of the scene's bodies from world.json;
  3. the timer-free bare loop, the same.
The bare loops move the bodies at their velocities with no forces (Box2D's share alone).
Reported: medians over rounds of steps per second, and the median over rounds of each
ratio taken within its round, so a slow spell of this shared machine falls on both sides.
"""
import argparse
import csv
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from command_ab import crowd_sets  # noqa: E402


def scene(formation, n, work):
    """The crowd after 100 steps from rest, as a world file (JSON is YAML)."""
    warm = os.path.join(work, "warm")
    sets = [s for s in crowd_sets(n) if not s.startswith("time.duration")]
    sets += ["time.duration=1", "record.every=100"]
    subprocess.run([formation, "run", os.path.join(HERE, "..", "worlds", "crowd.yaml"), "-q", "--out", warm, "--force"]
                   + sum([["--set", s] for s in sets], []), check=True)
    w = json.load(open(os.path.join(warm, "world.json")))
    last = {}
    with open(os.path.join(warm, "trajectory.csv")) as f:
        for row in csv.DictReader(f):
            last[row["robot"]] = row  # the last recorded step wins
    robots = []
    for r in w["robots"]:
        s = last[r["name"]]
        robots.append({"name": r["name"], "position": [float(s["x"]), float(s["y"])],
                       "velocity": [float(s["vx"]), float(s["vy"])], **({"leader": True} if r["leader"] else {})})
    c = dict(w["controller"])
    c.pop("type", None)
    world = {"name": f"crowd{n}_moving", "seed": w["seed"], "time": {"dt": w["time"]["dt"], "duration": 1.0},
             "arena": w["arena"], "controller": c, "goal": w["goal"],
             "robot_defaults": {"radius": w["robots"][1]["radius"], "mass": w["robots"][1]["mass"]},
             "robots": robots,
             "obstacles": [{"name": o["name"], "position": o["position"], "radius": o["radius"]} for o in w["obstacles"]],
             "record": {"every": 50}}
    path = os.path.join(work, "scene.yaml")
    with open(path, "w") as f:
        json.dump(world, f)
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build", help="the build folder (default: build)")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--robots", type=int, default=10000)
    ap.add_argument("--steps", type=int, default=500)
    ap.add_argument("--json", help="write the raw figures here")
    a = ap.parse_args()
    formation = os.path.join(a.build, "formation")
    stock = os.path.join(a.build, "bench", "formation_bare_box2d")
    untimed = os.path.join(a.build, "bench", "formation_bare_box2d_untimed")
    for p in (formation, stock, untimed):
        if not os.access(p, os.X_OK):
            sys.exit(f"{p}: not built (configure with -DFORMATION_BUILD_BENCHMARKS=ON)")
    work = tempfile.mkdtemp(prefix="formation-e2e-")
    path = scene(formation, a.robots, work)
    out = os.path.join(work, "run")
    duration = a.steps * 0.01
    rounds = []
    for k in range(a.rounds):
        t = time.perf_counter()
        p = subprocess.run([formation, "run", path, "--out", out, "--force", "--set", f"time.duration={duration!r}"],
                           capture_output=True, text=True)
        wall = time.perf_counter() - t
        if p.returncode not in (0, 1):
            sys.exit(p.stdout + p.stderr)
        inner = float(re.search(r"([0-9.e+]+) steps/s", p.stdout).group(1))
        world_json = os.path.join(out, "world.json")
        bare = {}
        for name, exe in (("stock", stock), ("untimed", untimed)):
            b = subprocess.run([exe, world_json, str(a.steps)], capture_output=True, text=True, check=True)
            bare[name] = float(b.stdout.split()[1])
        r = {"run_steps_per_second": a.steps / wall, "run_inner_steps_per_second": inner,
             "stock_steps_per_second": bare["stock"], "untimed_steps_per_second": bare["untimed"]}
        r["run_over_stock"] = r["run_steps_per_second"] / r["stock_steps_per_second"]
        r["run_over_untimed"] = r["run_steps_per_second"] / r["untimed_steps_per_second"]
        rounds.append(r)
        print(f"round {k + 1}: run {r['run_steps_per_second']:.0f} steps/s (process; {inner:.0f} inside the run), "
              f"stock bare {bare['stock']:.0f}, timer-free bare {bare['untimed']:.0f}; "
              f"run/stock {r['run_over_stock']:.2f}x, run/timer-free {r['run_over_untimed']:.2f}x", flush=True)
    med = {key: statistics.median(r[key] for r in rounds) for key in rounds[0]}
    print(f"medians of {a.rounds} rounds, {a.robots} robots, {a.steps} steps: run {med['run_steps_per_second']:.0f} "
          f"steps/s, stock bare {med['stock_steps_per_second']:.0f}, timer-free bare {med['untimed_steps_per_second']:.0f}; "
          f"run/stock {med['run_over_stock']:.2f}x (target 1.5x), run/timer-free {med['run_over_untimed']:.2f}x "
          f"(target 0.6x)")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"robots": a.robots, "steps": a.steps, "rounds": rounds, "medians": med}, f, indent=1)


if __name__ == "__main__":
    main()
