#!/usr/bin/env bash
# Makes a copy of RVO2 2.0's sources in double precision, for bench/rvo2_bench.cpp: with
# the same inputs, orca's new velocities must then equal RVO2's to rounding in the last
# places (docs/safety.md, "Against RVO2 2.0 itself").
#   scripts/rvo2_double.sh RVO2_CHECKOUT DEST
# then configure the benchmarks with -DFORMATION_RVO2_SOURCE=DEST.
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 RVO2_CHECKOUT DEST" >&2; exit 2; }
src=$1/src
[ -f "$src/Agent.cc" ] || { echo "$0: $src/Agent.cc not found: give a checkout of RVO2 2.0" >&2; exit 2; }
mkdir -p "$2/src"
cp "$src"/*.h "$src"/*.cc "$2/src/"
# float -> double, and single-precision literals (0.5F) -> double ones.
sed -i -E 's/\bfloat\b/double/g; s/\b([0-9]+\.[0-9]*)F\b/\1/g' "$2/src"/*.h "$2/src"/*.cc
echo "wrote $2/src (RVO2 in double precision)"
