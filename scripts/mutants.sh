#!/usr/bin/env bash
# Mutation testing: applies each mutant of tests/mutants/ (a small, plausible bug) to the
# source tree one at a time, rebuilds a build tree, runs the test suite, puts the source
# back, and prints a table: killed or survived, and by which kinds of test.
#
# A mutant counts as killed only when a test that checks behaviour fails (a unit test, a
# world's expect block, a command-line, Python, docs, browser or MCAP reader test). A golden hash
# alone says that bytes changed, not what broke: a mutant only a golden hash catches is
# "survived (golden hash only)".
#
# Usage: scripts/mutants.sh [--build DIR] [--only REGEX] [--tests REGEX] [--unit-first]
#   --build DIR     the build tree to use (default build-mutants, configured Release)
#   --only REGEX    mutants whose file name matches (default: all)
#   --tests REGEX   ctest -R: run only the tests matching (default: the whole suite)
#   --unit-first    run formation_tests alone first, and the rest of the suite only if
#                   no unit test kills the mutant (much faster; kinds beyond "unit" are
#                   then not listed for the mutants a unit test kills)
# Each mutant file holds four lines:
#   breaks: what the bug breaks, in words
#   file: the source file, from the project's folder
#   find: one line of that file, as it stands there exactly once
#   replace: what the line becomes
# The full suite takes about 20 minutes for the ten mutants; .ci/run does not run this.
# The source is restored on exit, on an error and on Ctrl-C.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build=build-mutants only=. tests= unit_first=0
while [ $# -gt 0 ]; do
  case $1 in
    --build) build=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --tests) tests=$2; shift 2 ;;
    --unit-first) unit_first=1; shift ;;
    -h|--help) sed -n '2,27p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "mutants.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done

backup=
restore() {
  if [ -n "$backup" ] && [ -f "$backup" ]; then
    cp "$backup" "$target" && rm -f "$backup"
    backup=
  fi
}
trap 'restore' EXIT
trap 'restore; exit 130' INT TERM

# The kind of test a ctest name is.
kind() {
  case $1 in
    *GoldenHash*) echo "golden hash" ;;
    world.*) echo world ;;
    cli.*) echo CLI ;;
    python.*) echo Python ;;
    docs.*) echo docs ;;
    view.*) echo browser ;;
    mcap.*) echo MCAP ;;
    package.*) echo package ;;
    *) echo unit ;;
  esac
}

[ -f "$build/CMakeCache.txt" ] || cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
echo "building the unmutated tree in $build" >&2
cmake --build "$build" -j2 > "$build/mutants_build.log" 2>&1 || { echo "the unmutated tree does not build: $build/mutants_build.log" >&2; exit 1; }

rows=() killed=0 total=0
for m in tests/mutants/*.mutant; do
  name=$(basename "$m" .mutant)
  [[ $name =~ $only ]] || continue
  breaks=$(sed -n 's/^breaks: //p' "$m")
  target=$(sed -n 's/^file: //p' "$m")
  find=$(sed -n 's/^find: //p' "$m")
  replace=$(sed -n 's/^replace: //p' "$m")
  total=$((total + 1))
  count=$(grep -cF -- "$find" "$target" || true)
  if [ "$count" != 1 ]; then
    rows+=("$name|stale: its line stands $count times in $target|$breaks")
    continue
  fi
  backup=$(mktemp)
  cp "$target" "$backup"
  FIND=$find REPLACE=$replace python3 - "$target" <<'PY'
import os, sys
p = sys.argv[1]
s = open(p, encoding="utf-8").read()
open(p, "w", encoding="utf-8").write(s.replace(os.environ["FIND"], os.environ["REPLACE"], 1))
PY
  echo "== $name: $breaks" >&2
  if ! cmake --build "$build" -j2 > "$build/mutants_build.log" 2>&1; then
    restore
    rows+=("$name|does not build (not a mutant)|$breaks")
    continue
  fi
  log=$build/mutants_$name.log
  failed=
  if [ "$unit_first" = 1 ]; then
    "$build/tests/formation_tests" > "$log" 2>&1 || true
    failed=$(sed -n 's/^\[  FAILED  \] \([A-Za-z0-9_/]*\.[A-Za-z0-9_/]*\).*/\1/p' "$log" | sort -u)
    failed=$(printf '%s\n' "$failed" | grep -v GoldenHash || true)
  fi
  if [ -z "$failed" ]; then
    args=(--test-dir "$build" -j2)
    [ -n "$tests" ] && args+=(-R "$tests")
    ctest "${args[@]}" > "$log" 2>&1 || true
    failed=$(sed -n 's/^[[:space:]]*[0-9]* - \(.*\) (\(Failed\|Timeout\|SEGFAULT\|Child aborted\|Subprocess aborted\|Exception\|Not Run\).*/\1/p' "$log" | sort -u)
  fi
  restore
  kinds=$(for t in $failed; do kind "$t"; done | sort | uniq -c | awk '{c=$1; $1=""; sub(/^ /,""); printf "%s%s %d", (NR>1?", ":""), $0, c}')
  behaviour=$(for t in $failed; do kind "$t"; done | grep -vc "golden hash" || true)
  if [ "$behaviour" -gt 0 ]; then
    killed=$((killed + 1))
    first=$(for t in $failed; do [ "$(kind "$t")" = "golden hash" ] || echo "$t"; done | awk 'NR <= 3' | paste -sd, -)
    rows+=("$name|killed by $kinds ($first)|$breaks")
  elif [ -n "$failed" ]; then
    rows+=("$name|survived (golden hash only)|$breaks")
  else
    rows+=("$name|survived|$breaks")
  fi
done
echo "rebuilding the unmutated tree" >&2
cmake --build "$build" -j2 > "$build/mutants_build.log" 2>&1 || true

echo "| mutant | result | what it breaks |"
echo "|---|---|---|"
for r in "${rows[@]}"; do
  IFS='|' read -r a b c <<< "$r"
  echo "| $a | $b | $c |"
done
echo
echo "$killed of $total mutants killed by a test that checks behaviour"
[ "$killed" = "$total" ]
