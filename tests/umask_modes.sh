#!/bin/sh
# Outputs get the permissions the umask allows, as any tool's files: under umask 077 no
# output is readable by others (before: every one was 0644 whatever the umask), and under
# 022 they are 0644, the control. Run, sweep and figure outputs alike.
# Usage: umask_modes.sh FORMATION WORLDS_DIR WORK_DIR HAVE_RENDERER
set -u
formation=$1 worlds=$2 work=$3 renderer=$4
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work" || exit 1
printf 'base: %s/paper.yaml\nvary:\n  time.duration: [1]\n' "$worlds" > "$work/s.yaml"
for mask in 077 022; do
  want=$([ $mask = 077 ] && echo 600 || echo 644)
  d=$work/m$mask
  (umask $mask && "$formation" run "$worlds/paper.yaml" --set time.duration=1 --set expect=null --out "$d/run" -q &&
   "$formation" sweep "$work/s.yaml" --out "$d/sweep" -q) || fail "umask $mask: the commands failed"
  if [ "$renderer" = 1 ]; then
    (umask $mask && "$formation" figure "$worlds/paper.yaml" --set time.duration=1 -o "$d/figure.png" -q) ||
      fail "umask $mask: figure failed"
  fi
  files=$(find "$d" -type f)
  [ -n "$files" ] || fail "no outputs"
  for f in $files; do
    got=$(stat -c %a "$f")
    [ "$got" = "$want" ] || fail "under umask $mask, $f is $got, not $want"
  done
done
echo "PASS: outputs follow the umask (600 under 077, 644 under 022)"
