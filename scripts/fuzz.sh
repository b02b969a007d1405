#!/usr/bin/env bash
# Builds the libFuzzer targets with ASan and UBSan (clang) and runs each for SECONDS
# (default 60) from its seed corpus (tests/fuzz/corpus and every world in worlds/: world
# files for the loader and the run; tests/fuzz/sweep_corpus: a --set line and a sweep file;
# tests/fuzz/numbers_corpus: mutations of the numbers of the shipped robot, room and
# safety worlds), on a copy, so the repository is not written to. Exits non-zero on any crash or sanitizer report; libFuzzer leaves
# the input that caused it as crash-* / leak-* / timeout-* in the build folder.
#   scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
build=build-fuzz
CXX=${CXX:-clang++} cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFORMATION_BUILD_FUZZERS=ON \
  -DFORMATION_BUILD_TESTS=OFF -DFORMATION_BUILD_RENDERER=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined" > /dev/null
cmake --build "$build" -j2 --target formation_fuzz_loader formation_fuzz_run formation_fuzz_sweep formation_fuzz_numbers
# The worlds whose numbers the numbers target mutates.
export FORMATION_FUZZ_WORLDS="$PWD/worlds/robots:$PWD/worlds/rooms:$PWD/worlds/safety:$PWD/worlds/lab"
for target in loader run sweep numbers; do
  corpus=$(mktemp -d)
  # World files for the loader and the run; sweep files after a --set line for the sweep.
  if [ "$target" = sweep ]; then cp tests/fuzz/sweep_corpus/* "$corpus"/;
  elif [ "$target" = numbers ]; then cp tests/fuzz/numbers_corpus/* "$corpus"/; else
    cp tests/fuzz/corpus/* "$corpus"/
    # Every shipped world too, named by its path (worlds/faults/x.yaml: worlds_faults_x.yaml).
    find worlds -name '*.yaml' | while read -r w; do cp "$w" "$corpus/$(echo "$w" | tr / _)"; done
  fi
  echo "== fuzzing $target for $seconds s"
  log="$build/fuzz_$target.log"
  if ! (cd "$build" && UBSAN_OPTIONS=print_stacktrace=1 ./tests/fuzz/formation_fuzz_$target \
          -max_total_time="$seconds" -max_len=4096 -rss_limit_mb=4096 -timeout=10 -print_final_stats=1 \
          "$corpus" > "fuzz_$target.log" 2>&1); then
    tail -60 "$log"
    echo "fuzzing $target found a problem (input and log in $build/)" >&2
    exit 1
  fi
  grep -E "^Done|stat::number_of_executed_units|stat::peak_rss_mb" "$log"
  rm -rf "$corpus"
done
