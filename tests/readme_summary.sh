#!/bin/sh
# README's sample summary is what its first command prints: the run of the paper's world
# with frames and a video, in a folder of its own, compared line by line with the block
# README shows, the first line's wall-clock figures ("in 3.43 s wall, 4.38e+03 steps/s")
# masked. The control is the comparison itself: any other line that differs fails it.
# Usage: readme_summary.sh FORMATION SOURCE_DIR WORK_DIR
set -u
formation=$1 src=$2 work=$3
fail() { echo "FAIL: $*"; exit 1; }
command -v ffmpeg > /dev/null || { echo "SKIP: no ffmpeg for the video"; exit 77; }
rm -rf "$work" && mkdir -p "$work" && ln -s "$src/worlds" "$work/worlds" || exit 1
(cd "$work" && "$formation" run worlds/paper.yaml --out out/paper --frames out/paper/frames --frame-every 50 \
   --video out/paper/paper.mp4 --force > printed.txt 2> /dev/null) || fail "the run failed"
awk '$0 == "The first command prints a summary such as" {f = 1; next} f && /^```text/ {in_ = 1; next} in_ && /^```/ {exit} in_ {print}' \
  "$src/README.md" > "$work/readme.txt"
[ -s "$work/readme.txt" ] || fail "README has no sample summary"
mask() { sed '1s/ in [0-9.e+]* s wall, [0-9.e+]* steps\/s$/ in S s wall, R steps\/s/' "$1"; }
mask "$work/readme.txt" > "$work/a" && mask "$work/printed.txt" > "$work/b"
diff "$work/a" "$work/b" || fail "README's sample summary is not what the command prints"
echo "PASS: README's sample summary is the printed one"
