#!/usr/bin/env python3
"""The threading policy's targets (issue 21, item 2), each measured side by side in one run:

  1. `formation run worlds/paper.yaml` by default against FORMATION_THREADS=1;
  2. a 40-run sweep of worlds/paper.yaml at -j 2 (default threads) against -j 1 with
     FORMATION_THREADS=1, in runs per second; beside them, two such -j 1 sweeps started
     at once, the most this machine's two CPUs give two independent processes;
  3. at 10,000 robots (the crowd rescaled, as bench/command_ab.py), the default against
     FORMATION_THREADS=1, and against an older build of the command given as --old.

    /usr/bin/python3 bench/threads.py [--formation build/formation] [--old OLD/formation]
                                      [--rounds 7] [--json FILE]

Runs alternate within each round. Steps per second are the run's own (its printed
summary: loading excluded); sweeps are timed as whole processes. Reported: medians, and
the median of the ratio taken within each round.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..")
sys.path.insert(0, HERE)
from command_ab import crowd_sets  # noqa: E402


def env_with(threads):
    """This environment with FORMATION_THREADS=threads, or with neither thread variable (the default)."""
    env = dict(os.environ)
    env.pop("FORMATION_THREADS", None)
    env.pop("OMP_NUM_THREADS", None)
    if threads:
        env["FORMATION_THREADS"] = str(threads)
    return env


def steps_per_second(formation, world, sets, threads):
    env = env_with(threads)
    p = subprocess.run([formation, "run", world] + sum([["--set", s] for s in sets], []), env=env,
                       capture_output=True, text=True)
    m = re.search(r"([0-9.e+]+) steps/s", p.stdout)
    if not m:
        sys.exit(p.stdout + p.stderr)
    return float(m.group(1))


def sweep_seconds(formation, sweep, out, jobs, threads):
    env = env_with(threads)
    t = time.perf_counter()
    subprocess.run([formation, "sweep", sweep, "--out", out, "--force", "-j", str(jobs), "-q"], env=env,
                   check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t


def two_at_once_seconds(formation, sweep, work):
    env = env_with(1)
    t = time.perf_counter()
    ps = [subprocess.Popen([formation, "sweep", sweep, "--out", os.path.join(work, f"p{k}"), "--force", "-j", "1", "-q"],
                           env=env, stdout=subprocess.DEVNULL) for k in range(2)]
    if any(p.wait() != 0 for p in ps):
        sys.exit("a sweep failed")
    return time.perf_counter() - t


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--formation", default=os.path.join(ROOT, "build", "formation"))
    ap.add_argument("--old", help="an older build of the command, for target 3")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--json")
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="formation-threads-")
    paper = os.path.join(ROOT, "worlds", "paper.yaml")
    sweep = os.path.join(work, "sweep40.yaml")
    with open(sweep, "w") as f:
        f.write(f"base: {os.path.abspath(paper)}\nvary:\n  controller.beta: [0.5, 1, 1.5, 2]\ntrials: 10\n")
    crowd = os.path.join(ROOT, "worlds", "crowd.yaml")
    big = [s for s in crowd_sets(10000) if not s.startswith("time.duration")] + ["time.duration=3"]
    long_paper = ["time.duration=600"]  # 60,000 steps, about 60 ms: less noise than 15 ms runs
    rows = []
    for k in range(a.rounds):
        r = {"paper_default": steps_per_second(a.formation, paper, long_paper, None),
             "paper_1thread": steps_per_second(a.formation, paper, long_paper, 1),
             "sweep_j2_s": sweep_seconds(a.formation, sweep, os.path.join(work, "s2"), 2, None),
             "sweep_j1_1thread_s": sweep_seconds(a.formation, sweep, os.path.join(work, "s1"), 1, 1),
             "two_j1_sweeps_at_once_s": two_at_once_seconds(a.formation, sweep, work),
             "crowd10k_default": steps_per_second(a.formation, crowd, big, None),
             "crowd10k_1thread": steps_per_second(a.formation, crowd, big, 1)}
        if a.old:
            r["crowd10k_old_default"] = steps_per_second(a.old, crowd, big, None)
        r["paper_ratio"] = r["paper_default"] / r["paper_1thread"]
        r["sweep_ratio"] = r["sweep_j1_1thread_s"] / r["sweep_j2_s"]
        r["machine_ceiling"] = 2 * r["sweep_j1_1thread_s"] / r["two_j1_sweeps_at_once_s"]
        r["crowd10k_ratio_1thread"] = r["crowd10k_default"] / r["crowd10k_1thread"]
        if a.old:
            r["crowd10k_ratio_old"] = r["crowd10k_default"] / r["crowd10k_old_default"]
        rows.append(r)
        print(f"round {k + 1}: " + ", ".join(f"{key} {v:.3g}" for key, v in r.items()), flush=True)
    med = {key: statistics.median(r[key] for r in rows) for key in rows[0]}
    print(f"\nmedians of {a.rounds} rounds:")
    print(f"  paper.yaml: default {med['paper_default']:.3g} steps/s, FORMATION_THREADS=1 {med['paper_1thread']:.3g}; "
          f"default/one thread {med['paper_ratio']:.2f}x (target >= 1)")
    print(f"  40-run sweep: -j2 {40 / med['sweep_j2_s']:.1f} runs/s, -j1 one thread {40 / med['sweep_j1_1thread_s']:.1f}; "
          f"ratio {med['sweep_ratio']:.2f}x (target >= 1.9); two -j1 sweeps at once "
          f"{med['machine_ceiling']:.2f}x (the machine's ceiling for two jobs)")
    line = (f"  10,000 robots: default {med['crowd10k_default']:.3g} steps/s, one thread {med['crowd10k_1thread']:.3g} "
            f"({med['crowd10k_ratio_1thread']:.2f}x)")
    if a.old:
        line += f", older build {med['crowd10k_old_default']:.3g} ({med['crowd10k_ratio_old']:.2f}x, target >= 1)"
    print(line)
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"rounds": rows, "medians": med}, f, indent=1)


if __name__ == "__main__":
    main()
