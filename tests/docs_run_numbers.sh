#!/bin/sh
# The figures docs/escapes.md, docs/cli.md and docs/safety.md quote from runs are what the
# runs give, to the digits printed there: the lab door's held followers, the tight wedge's
# warning, the weak team's arrival out of u_large_north, and cbf's default gain for
# GRITSbots. Each check fails on a page left behind by a change of the code.
# Usage: docs_run_numbers.sh FORMATION SOURCE_DIR WORK_DIR
set -u
formation=$1 src=$2 work=$3
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work" || exit 1
cd "$src" || exit 1

held=$("$formation" run worlds/lab/door_held.yaml | grep '^  held ') || fail "door_held printed no held line"
grep -qxF -- "$held" docs/escapes.md || fail "docs/escapes.md does not hold the run's line: $held"

warning=$("$formation" validate worlds/lab/tight_wedge.yaml 2>&1 >/dev/null) || fail "validate failed"
grep -qxF -- "$warning" docs/cli.md || fail "docs/cli.md does not hold the warning: $warning"

"$formation" run worlds/traps/u_large_north.yaml --set controller.alpha=0.02 --set stall.escape=random_walk \
  --set expect=null --set time.duration=400 --out "$work/weak" --quiet --force || fail "u_large_north failed"
arrival=$(/usr/bin/python3 -c "import json, sys; print('%d' % round(json.load(open(sys.argv[1]))['time_to_goal'], -1))" \
          "$work/weak/summary.json") || fail "no arrival"
grep -q "the team arrives at $arrival s under" docs/escapes.md || fail "docs/escapes.md does not say 'arrives at $arrival s'"

for accel in 2 0.5; do
  printf 'goal: {position: [1, 0]}\nsafety: {type: cbf}\ncontroller: {max_accel: %s}\nrobot_defaults: {model: {preset: gritsbot}}\nrobots:\n  - {position: [0, 0], leader: true}\n' \
    "$accel" > "$work/g.yaml"
  "$formation" run "$work/g.yaml" --set time.duration=0.01 --out "$work/g$accel" --quiet --force || fail "gritsbot world failed"
  gain=$(/usr/bin/python3 -c "import json, sys; print('%.1f' % json.load(open(sys.argv[1]))['safety']['gain'])" \
         "$work/g$accel/world.json") || fail "no gain"
  grep -q "at $accel m/s^2 it is $gain s/m^2" docs/safety.md || fail "docs/safety.md does not say 'at $accel m/s^2 it is $gain s/m^2'"
done
echo "PASS: the pages' run figures are the runs' (held line, warning, arrival $arrival s, cbf gains)"
