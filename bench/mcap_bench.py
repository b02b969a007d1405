#!/usr/bin/env python3
"""What an MCAP log costs a run (docs/mcap.md): `formation run WORLD --out DIR` against the
same with `--mcap FILE.mcap`, interleaved, and the file's size against the run's CSVs.

    /usr/bin/python3 bench/mcap_bench.py --formation build/formation --rounds 5 [--world worlds/crowd.yaml]

Each round runs the plain command once and the one with --mcap once; the figures are the
medians of wall time per command (loading included), their ratio, and the sizes.
"""
import argparse
import glob
import os
import statistics
import subprocess
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--formation", required=True)
    ap.add_argument("--world", default=os.path.join(HERE, "..", "worlds", "crowd.yaml"))
    ap.add_argument("--rounds", type=int, default=5)
    a = ap.parse_args()
    plain, mcap = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(a.rounds):
            for times, extra in ((plain, []), (mcap, ["--mcap", os.path.join(tmp, "run.mcap")])):
                start = time.perf_counter()
                subprocess.run([a.formation, "run", a.world, "--out", os.path.join(tmp, "out"), "--force", "-q", *extra],
                               check=True)
                times.append(time.perf_counter() - start)
        csv_bytes = sum(os.path.getsize(f) for f in glob.glob(os.path.join(tmp, "out", "*.csv")))
        mcap_bytes = os.path.getsize(os.path.join(tmp, "run.mcap"))
    p, m = statistics.median(plain), statistics.median(mcap)
    print(f"world {os.path.relpath(a.world)}, {a.rounds} rounds (medians)")
    print(f"run --out            {p:.3f} s")
    print(f"run --out --mcap     {m:.3f} s   ({(m / p - 1) * 100:+.0f} %)")
    print(f"CSV files            {csv_bytes / 1e6:.2f} MB")
    print(f"MCAP file            {mcap_bytes / 1e6:.2f} MB   ({mcap_bytes / csv_bytes:.2f} of the CSVs)")


if __name__ == "__main__":
    main()
