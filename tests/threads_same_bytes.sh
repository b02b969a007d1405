#!/bin/sh
# formation run writes the same bytes on one thread as on two, on a crowd of 3,000 robots:
# enough for the controller's and the clearances' loops to be split over the threads,
# and (on two) for each state to be observed beside Box2D's step.
# Then the same for a world with a formation shape (tests/data/threads_formation.yaml),
# whose formation.csv must not change either, and a sweep's runs.csv and stats.csv.
# Usage: threads_same_bytes.sh FORMATION WORLDS_DIR SCRATCH [SHAPED_WORLD]
set -u
formation=$1 worlds=$2 out=$3 shaped=${4:-}
rm -rf "$out" && mkdir -p "$out" || { echo "FAIL: cannot make $out"; exit 1; }
for t in 1 2; do
  FORMATION_THREADS=$t "$formation" run "$worlds/crowd.yaml" --set time.duration=1 --set robots.r.count=3000 \
    --out "$out/t$t" -q > /dev/null || { echo "FAIL: the run on $t thread(s) failed"; exit 1; }
done
for f in trajectory.csv clearances.csv contacts.csv network.csv events.csv world.json; do
  cmp -s "$out/t1/$f" "$out/t2/$f" || { echo "FAIL: $f differs between 1 and 2 threads"; exit 1; }
done
if [ -n "$shaped" ]; then
  for t in 1 2; do
    FORMATION_THREADS=$t "$formation" run "$shaped" --out "$out/s$t" -q > /dev/null ||
      { echo "FAIL: the shaped run on $t thread(s) failed"; exit 1; }
  done
  [ -s "$out/s1/formation.csv" ] || { echo "FAIL: the shaped run wrote no formation.csv"; exit 1; }
  for f in trajectory.csv formation.csv clearances.csv contacts.csv world.json; do
    cmp -s "$out/s1/$f" "$out/s2/$f" || { echo "FAIL: $f of the shaped world differs between 1 and 2 threads"; exit 1; }
  done
fi
# A sweep's tables, whose statistics (the bootstrap) are computed over the threads.
for t in 1 2; do
  FORMATION_THREADS=$t "$formation" sweep "$worlds/sweeps/safety_filters.yaml" --out "$out/w$t" -q > /dev/null ||
    { echo "FAIL: the sweep on $t thread(s) failed"; exit 1; }
done
for f in runs.csv stats.csv; do
  cmp -s "$out/w1/$f" "$out/w2/$f" || { echo "FAIL: the sweep's $f differs between 1 and 2 threads"; exit 1; }
done
echo "PASS: same bytes on 1 and 2 threads"
