#!/bin/sh
# Box2D's profiling timers are the project's no-ops (src/box2d_timer.cpp) wherever
# libformation is loaded: in a program linked with it, in the command and in the Python
# module. Two checks, each with its negative control, a program with libbox2d alone:
#  1. GetProfile() after 100 steps of 1,000 discs reads exactly 0 with libformation, and
#     more than 0 without it (Box2D's own timers);
#  2. the dynamic linker binds libbox2d's calls of b2Timer to libformation in the command
#     and in the Python module (LD_DEBUG=bindings), and to libbox2d itself in the control.
# Usage: box2d_timers.sh FORMATION PROBE STOCK_PROBE WORLD PYTHON PYTHONPATH
set -u
formation=$1 probe=$2 stock=$3 world=$4 python=$5 pythonpath=$6
fail() { echo "FAIL: $*"; exit 1; }
symbol=_ZNK7b2Timer15GetMillisecondsEv

with=$("$probe" | sed -n 's/^profile_ms //p')
without=$("$stock" | sed -n 's/^profile_ms //p')
echo "GetProfile sum over 100 steps: ${with} ms with libformation, ${without} ms with libbox2d alone"
[ "$with" = 0 ] || fail "Box2D's timers still run in a program linked with libformation (${with} ms)"
awk -v t="$without" 'BEGIN { exit !(t > 0) }' || fail "the control reads no time: the probe cannot tell the two apart"

# The binding of libbox2d's call of SYMBOL in the program "$@": which library defines it.
bound_to() {
  LD_DEBUG=bindings LD_DEBUG_OUTPUT=$tmp/ld "$@" > /dev/null 2>&1
  cat "$tmp"/ld.* 2>/dev/null | grep "binding file [^ ]*libbox2d[^ ]* .* to .*: normal symbol \`$symbol'" |
    sed 's/.* to \([^ ]*\) .*/\1/' | head -n 1
  rm -f "$tmp"/ld.*
}
tmp=$(mktemp -d) || fail "mktemp"
trap 'rm -rf "$tmp"' EXIT
control=$(bound_to "$stock")
echo "control: libbox2d's call bound to ${control:-nothing}"
case "$control" in */libbox2d*) ;; *) fail "the control's binding was not read (${control:-none}): LD_DEBUG shows nothing here" ;; esac
cmd=$(bound_to "$formation" run "$world" --set time.duration=1 -q)
echo "formation run: bound to ${cmd:-nothing}"
case "$cmd" in */libformation*) ;; *) fail "the command keeps Box2D's timers (bound to ${cmd:-nothing})" ;; esac
if [ -n "$python" ]; then
  py=$(PYTHONPATH=$pythonpath bound_to "$python" -c "import formation, sys; formation.run(sys.argv[1], set={'time.duration': 1})" "$world")
  echo "python: bound to ${py:-nothing}"
  case "$py" in */libformation*) ;; *) fail "the Python module keeps Box2D's timers (bound to ${py:-nothing})" ;; esac
fi
echo "PASS: Box2D's timers are no-ops wherever libformation is loaded"
