#!/bin/sh
# The installed package works out of the tree: `cmake --install` into a temporary prefix,
# then examples/custom_controller configured with find_package(formation 0.2), built, and
# its world run both ways, through the installed `formation --plugin` and through a
# program of its own; a grazing variant of the world must fail its collision check.
# Usage: package_test.sh BUILD_DIR SOURCE_DIR WORK_DIR CXX CXX_FLAGS EXE_LINKER_FLAGS
set -u
build=$1 src=$2 work=$3 cxx=$4 cxxflags=$5 ldflags=$6
rm -rf "$work" && mkdir -p "$work" || exit 1
prefix=$work/prefix
fail() { echo "FAIL: $*"; exit 1; }

cmake --install "$build" --prefix "$prefix" > "$work/install.log" 2>&1 || { cat "$work/install.log"; fail "cmake --install"; }
for f in bin/formation include/formation/plugin.hpp include/formation/render/renderer.hpp \
         lib/cmake/formation/formationConfig.cmake lib/cmake/formation/formationConfigVersion.cmake; do
  [ -e "$prefix/$f" ] || fail "the install lacks $f"
done
# A user programs against our headers alone: none names Box2D, yaml-cpp or OSMesa.
if grep -rlE '#include <(box2d|yaml-cpp|GL)/' "$prefix/include"; then fail "an installed header needs a private dependency"; fi

cmake -S "$src/examples/custom_controller" -B "$work/example" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_CXX_FLAGS="$cxxflags" -DCMAKE_EXE_LINKER_FLAGS="$ldflags" \
  > "$work/configure.log" 2>&1 || { cat "$work/configure.log"; fail "configuring the example against the package"; }
cmake --build "$work/example" -j2 > "$work/build.log" 2>&1 || { cat "$work/build.log"; fail "building the example"; }

world=$src/examples/custom_controller/pursuit.yaml
"$prefix/bin/formation" run --plugin "$work/example/libpursuit.so" "$world" --out "$work/out" ||
  fail "formation run --plugin libpursuit.so: exit $?"
grep -q '"controller": "pursuit"' "$work/out/summary.json" || fail "summary.json does not name the plug-in's controller"
grep -q '"pursuit_gain": 0.8' "$work/out/world.json" || fail "world.json lacks the plug-in's parameters"
"$work/example/run_pursuit" "$world" "$work/pursuit.png" || fail "run_pursuit: exit $?"
# The out-of-tree program steps Box2D without its profiling timers: libbox2d's calls bind
# to the installed libformation's no-ops (src/box2d_timer.cpp), not to libbox2d's own.
LD_DEBUG=bindings LD_DEBUG_OUTPUT="$work/ld" "$work/example/run_pursuit" "$world" "$work/pursuit2.png" > /dev/null 2>&1 ||
  fail "run_pursuit under LD_DEBUG"
grep -h "binding file [^ ]*libbox2d[^ ]* .* to .*: normal symbol \`_ZNK7b2Timer15GetMillisecondsEv'" "$work"/ld.* |
  grep -q " to $prefix/lib/[^ ]*libformation" ||
  { grep -h "b2Timer" "$work"/ld.* | head -n 3; fail "the out-of-tree program keeps Box2D's timers"; }
"$prefix/bin/formation" validate --plugin "$work/example/libpursuit.so" --controllers > "$work/controllers.txt" ||
  fail "validate --controllers"
grep -q "pursuit_gain: 0.8 in (0, 100\] 1/s^2" "$work/controllers.txt" || { cat "$work/controllers.txt"; fail "the plug-in's keys are not listed"; }
# The installed command finds its drawing module (lib/formation/formation_draw.so).
"$prefix/bin/formation" figure --plugin "$work/example/libpursuit.so" "$world" -o "$work/figure.png" -q ||
  fail "the installed formation figure: exit $?"

# The installed Python module, with the same plug-in (not with sanitizers: Debian's
# python3 cannot load a sanitized module).
case "$cxxflags" in
  *sanitize*) echo "(the installed Python module is not tried in a sanitized build)" ;;
  *)
    module=$(find "$prefix/lib" -path '*dist-packages/formation/__init__.py' | head -n 1)
    [ -n "$module" ] || fail "the install lacks the Python module"
    PYTHONPATH="${module%/formation/__init__.py}" /usr/bin/python3 -c "
import formation, sys
formation.load_plugin(sys.argv[1])
r = formation.run(sys.argv[2])
assert r.summary['controller'] == 'pursuit' and r.expect_passed, r.summary
print('python: the installed module ran the plug-in:', r)" "$work/example/libpursuit.so" "$world" ||
      fail "the installed Python module" ;;
esac

# Negative controls: the same world grazes a disc with less obstacle repulsion (exit 1),
# and without the plug-in its type is unknown, at its line (exit 2).
"$prefix/bin/formation" run --plugin "$work/example/libpursuit.so" "$world" --set controller.obstacle_repulsion=0.6 \
  > "$work/graze.log" 2>&1
[ $? -eq 1 ] || { cat "$work/graze.log"; fail "the grazing variant did not fail its expect block"; }
grep -q "expected collision_free" "$work/graze.log" || fail "the grazing variant failed for another reason"
"$prefix/bin/formation" validate "$world" > "$work/unknown.log" 2>&1
[ $? -eq 2 ] || fail "a plug-in's type validated without the plug-in"
grep -q "pursuit.yaml:20:9: error: controller.type 'pursuit' is unknown" "$work/unknown.log" ||
  { cat "$work/unknown.log"; fail "no FILE:LINE:COL error for the unknown type"; }
echo "PASS: installed into $prefix, built the example against it, ran its world both ways"
