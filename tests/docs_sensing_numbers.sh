#!/bin/sh
# docs/sensing.md's mean shape errors of the three noise worlds are what the runs give,
# to the digits printed there. The control: a run of another noise level gives another
# figure, so a page left behind by a change of the law fails.
# Usage: docs_sensing_numbers.sh FORMATION SOURCE_DIR WORK_DIR
set -u
formation=$1 src=$2 work=$3
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work" || exit 1
figures=
for level in low mid high; do
  "$formation" run "$src/worlds/sensing/noise_$level.yaml" --out "$work/$level" --quiet --force || fail "noise_$level failed"
  mean=$(/usr/bin/python3 -c "import json, sys; print('%.3f' % json.load(open(sys.argv[1]))['formation']['shape_error']['mean'])" \
         "$work/$level/summary.json") || fail "no mean shape error in noise_$level's summary"
  figures="$figures $mean"
done
set -- $figures
grep -q "the mean shape error grows from $1 to $2 to $3 m" "$src/docs/sensing.md" ||
  fail "docs/sensing.md does not say 'from $1 to $2 to $3 m'"
echo "PASS: docs/sensing.md's figures are the runs' ($1, $2, $3 m)"
