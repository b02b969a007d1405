#!/usr/bin/env python3
"""Start-up cost of the `formation` command (issue 11, item 13): wall time and peak
memory of whole processes, each command run --repeats times, interleaved, medians.

    /usr/bin/python3 bench/startup.py [--formation build/formation] [--repeats 21] [--json out.json]

Targets: `formation validate worlds/paper.yaml` under 20 ms and 15 MB peak. For scale,
the same run also times /bin/true (the cost of starting any process here, through
/usr/bin/time as every command is) and a command that draws (it loads the drawing
module, OSMesa and LLVM). Needs GNU time (Debian: the `time` package).
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]


def measure(cmd):
    """Wall time (s) and peak resident memory (MB) of one process. The peak comes from
    GNU time, whose child is exec'd from a small process (a child forked from Python
    would report Python's own pages as its peak)."""
    t = time.perf_counter()
    p = subprocess.run(["/usr/bin/time", "-f", "%M"] + cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                       text=True)
    wall = time.perf_counter() - t
    if p.returncode != 0:
        raise SystemExit("%s failed: %s" % (" ".join(cmd), p.stderr))
    return wall, int(p.stderr.strip().splitlines()[-1]) / 1024.0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--formation", default=str(ROOT / "build" / "formation"))
    ap.add_argument("--repeats", type=int, default=21)
    ap.add_argument("--json")
    a = ap.parse_args()
    f, paper = a.formation, str(ROOT / "worlds" / "paper.yaml")
    out = "/tmp/formation-startup.png"
    commands = {
        "/bin/true": ["/bin/true"],
        "formation --version": [f, "--version"],
        "formation validate worlds/paper.yaml": [f, "validate", paper],
        "formation run worlds/paper.yaml (1 s, no outputs)": [f, "run", paper, "--set", "time.duration=1",
                                                              "--set", "expect=null", "-q"],
        "formation figure (1 s, 64x64: loads the drawing module)": [
            f, "figure", paper, "--set", "time.duration=1", "--set", "expect=null", "-o", out, "--size", "64x64",
            "--force", "-q"],
    }
    samples = {k: [] for k in commands}
    for _ in range(a.repeats):
        for k, cmd in commands.items():
            samples[k].append(measure(cmd))
    rows = []
    base = statistics.median(x[0] for x in samples["/bin/true"]) * 1e3
    print("%-58s %9s %14s %9s" % ("command", "wall", "beyond true", "peak"))
    for k, s in samples.items():
        wall = statistics.median(x[0] for x in s) * 1e3
        rss = statistics.median(x[1] for x in s)
        rows.append({"command": k, "wall_ms": wall, "beyond_true_ms": wall - base, "peak_mb": rss})
        print("%-58s %6.1f ms %11.1f ms %6.1f MB" % (k, wall, wall - base, rss))
    if a.json:
        with open(a.json, "w") as fh:
            json.dump({"date": time.strftime("%Y-%m-%d"), "repeats": a.repeats, "rows": rows}, fh, indent=1)


if __name__ == "__main__":
    main()
