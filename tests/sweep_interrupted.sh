#!/bin/sh
# An interrupted sweep keeps the runs it finished, exits 130, and --resume finishes it
# into the same tables as a sweep that was never interrupted.
# Usage: sweep_interrupted.sh FORMATION WORLDS_DIR WORKDIR
set -u
formation=$1 worlds=$2 work=$3
rm -rf "$work" && mkdir -p "$work" || exit 1
cat > "$work/s.yaml" <<EOT
base: $worlds/sweeps/random_field.yaml
vary:
  controller.beta: [0.5, 1, 2, 4]
trials: 50
EOT
# Interrupted once some runs are recorded (however slow this build is), long before all are.
"$formation" sweep "$work/s.yaml" --out "$work/a" -j 1 -q &
pid=$!
i=0
until [ "$(ls "$work/a/runs" 2>/dev/null | grep -c '^[0-9]*\.json$')" -ge 3 ]; do
  i=$((i + 1))
  [ $i -lt 1200 ] || { kill -9 $pid; echo "FAIL: no run recorded after 120 s"; exit 1; }
  sleep 0.1
done
kill -INT $pid
wait $pid
code=$?
[ "$code" = 130 ] || { echo "FAIL: interrupted sweep exited $code, not 130"; exit 1; }
kept=$(ls "$work/a/runs" | grep -c '^[0-9]*\.json$')
[ "$kept" -gt 0 ] && [ "$kept" -lt 200 ] || { echo "FAIL: $kept runs recorded after the interrupt (want 1..199)"; exit 1; }
[ ! -e "$work/a/runs.csv" ] || { echo "FAIL: runs.csv written by an unfinished sweep"; exit 1; }
out=$("$formation" sweep "$work/s.yaml" --out "$work/a" --resume -j 2) || { echo "FAIL: --resume: $out"; exit 1; }
echo "$out" | grep -q "kept $kept recorded" || { echo "FAIL: --resume did not keep the $kept runs: $out"; exit 1; }
"$formation" sweep "$work/s.yaml" --out "$work/b" -j 2 -q || { echo "FAIL: the reference sweep"; exit 1; }
cmp "$work/a/runs.csv" "$work/b/runs.csv" && cmp "$work/a/stats.csv" "$work/b/stats.csv" ||
  { echo "FAIL: the resumed sweep's tables differ from the uninterrupted one's"; exit 1; }
echo "PASS: interrupted after $kept of 200 runs; resumed into the same tables"
