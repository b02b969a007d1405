#!/bin/sh
# The layer rules of the house (docs/library.md "Layout"), read from the include lines:
#   1. the renderer includes no controller: not <formation/controller.hpp>, nothing of src/control/;
#   2. the run layer (the loop, its writers, metrics, stall, the Box2D adapter) includes
#      nothing of the loader: no src/loader/, world_spec.hpp, world_compiler or yaml-cpp;
#   3. the libraries (src/, render/) include nothing of the command (apps/);
#   4. the public headers (include/formation/) include no private header ("...").
# Each rule is shown to fail on a copy of the tree with one such include planted.
# Usage: layers.sh SOURCE_DIR WORK_DIR
set -u
src=$1 work=$2

# Prints each broken rule's offending lines; exits 1 if any.
check() {
  root=$1 bad=0
  hits=$(grep -rnE '#include (<formation/controller\.hpp>|".*control/)' "$root/render" 2>/dev/null)
  [ -z "$hits" ] || { echo "rule 1 (the renderer includes a controller): $hits"; bad=1; }
  run_layer="$root/src/run.cpp $root/src/run_json.cpp $root/src/run_json.hpp $root/src/output.cpp $root/src/output.hpp
             $root/src/metrics.cpp $root/src/metrics.hpp $root/src/stall.cpp $root/src/stall.hpp $root/src/simulation.cpp
             $root/src/box2d_bodies.cpp $root/src/box2d_bodies.hpp"
  hits=$(grep -nE '#include (".*loader/|".*world_spec\.hpp"|".*world_compiler|<yaml-cpp)' $run_layer 2>/dev/null)
  [ -z "$hits" ] || { echo "rule 2 (the run layer includes the loader): $hits"; bad=1; }
  hits=$(grep -rnE '#include ".*apps/' "$root/src" "$root/render" 2>/dev/null)
  [ -z "$hits" ] || { echo "rule 3 (a library includes the command): $hits"; bad=1; }
  hits=$(grep -nE '#include "' "$root"/include/formation/*.hpp 2>/dev/null)
  [ -z "$hits" ] || { echo "rule 4 (a public header includes a private one): $hits"; bad=1; }
  return $bad
}

check "$src" || { echo "FAIL: the tree breaks a layer rule"; exit 1; }

# The controls: each rule fails on a copy with one include planted.
plant() {  # FILE LINE
  rm -rf "$work" && mkdir -p "$work" && cp -r "$src/src" "$src/render" "$src/include" "$work/" || exit 1
  printf '%s\n' "$2" >> "$work/$1"
  if check "$work" > /dev/null; then echo "FAIL: planting '$2' in $1 broke no rule"; exit 1; fi
}
plant render/src/scene.cpp '#include <formation/controller.hpp>'
plant render/src/draw.cpp '#include "../../src/control/avoidance.hpp"'
plant src/run.cpp '#include "loader/model_block.hpp"'
plant src/stall.cpp '#include <yaml-cpp/yaml.h>'
plant src/sweep.cpp '#include "../apps/formation/common.hpp"'
plant include/formation/run.hpp '#include "parallel.hpp"'
rm -rf "$work"
echo "PASS: every layer rule holds, and each fails on a planted include"
