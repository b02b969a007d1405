#!/bin/sh
# The escapes on the U traps of worlds/traps/: for each world and each escape, seeds 0-9,
# how many runs reach the goal with no contact. Each must be at least 9 of 10; and the
# control, no escape, must reach the goal in none (the trap holds without an escape).
# Usage: escape_rates.sh FORMATION WORLDS_DIR SCRATCH
set -u
formation=$1 worlds=$2 out=$3
rm -rf "$out" && mkdir -p "$out" || { echo "FAIL: cannot make $out"; exit 1; }
status=0
for w in "$worlds"/traps/*.yaml; do
  name=$(basename "$w" .yaml)
  for escape in none random_walk virtual_obstacle; do
    good=0
    for seed in 0 1 2 3 4 5 6 7 8 9; do
      dir="$out/$name.$escape.$seed"
      "$formation" run "$w" --set seed=$seed --set stall.escape=$escape --out "$dir" -q > /dev/null 2>&1
      [ -f "$dir/summary.json" ] || { echo "FAIL: $name $escape seed $seed wrote no summary"; exit 1; }
      if grep -q '"reached_goal": true' "$dir/summary.json" && grep -q '"collision_free": true' "$dir/summary.json"; then
        good=$((good + 1))
      fi
    done
    echo "$name $escape: $good of 10 seeds reach the goal collision-free"
    if [ "$escape" = none ]; then
      [ "$good" -eq 0 ] || { echo "FAIL: $name holds no trap: without an escape $good of 10 got out"; status=1; }
    elif [ "$good" -lt 9 ]; then
      echo "FAIL: $name $escape: $good of 10, below 9"
      status=1
    fi
  done
done
[ "$status" -eq 0 ] && echo "PASS: every escape gets out of every trap for at least 9 of 10 seeds"
exit "$status"
