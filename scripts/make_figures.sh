#!/usr/bin/env bash
# Regenerates every figure in README.md and docs/, and the sample page docs/paper_view.html,
# from the worlds in the repository:
#   scripts/make_figures.sh [BUILD_DIR]     (default: build)
# Each figure is drawn in a temporary folder and moved into docs/ once it is whole. The
# runs are deterministic, so the same build gives the same pictures. Look at each one
# after a change to the renderer or to a world.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-build}
case $build in /*) ;; *) build=$top/$build ;; esac
f=$build/formation
[ -x "$f" ] || { echo "no $f: build first (cmake -S . -B build && cmake --build build -j2)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$top"
say() { echo "== $*"; }

say "docs/paper_figure.png: the paper's scene"
"$f" figure worlds/paper.yaml -o "$tmp/paper_figure.png" --at 0,40,60,95 --size 960x600 --quiet

say "docs/compare.png: the six strategies on the paper's scene"
"$f" compare worlds/compare/*.yaml --out "$tmp/compare" --size 560x280 --quiet
mv "$tmp/compare/compare.png" "$tmp/compare.png"

say "docs/fault_figure.png: the leader fails and the next robot leads"
"$f" figure worlds/faults/leader_fails_next_in_order.yaml -o "$tmp/fault_figure.png" --at 0,25,30,45,63 \
  --size 960x600 --quiet

say "docs/sweep_beta.png: success against beta over random obstacle fields"
"$f" sweep worlds/sweeps/paper_beta.yaml --out "$tmp/beta" --quiet
"$f" sweep --figure "$tmp/beta/runs.csv" --x controller.beta --y success -o "$tmp/sweep_beta.png" --size 1280x720 \
  --title "apf (the paper's controller): success over 20 random obstacle fields per beta" --quiet

say "docs/sweep_filters.png, docs/sweep_filters_effort.png: three safety filters over ten random starts"
"$f" sweep worlds/sweeps/safety_filters.yaml --out "$tmp/filters" --quiet
"$f" sweep --figure "$tmp/filters/runs.csv" --x safety.type --y success -o "$tmp/sweep_filters.png" --size 960x540 \
  --title "A wedge from random starts, the law's repulsion off: success per safety filter" --quiet
"$f" sweep --figure "$tmp/filters/runs.csv" --x safety.type --y control_effort --kind box \
  -o "$tmp/sweep_filters_effort.png" --size 960x540 --title "Control effort per safety filter (ten seeds each)" --quiet

say "docs/rooms_corridor.png: a wedge narrows to pass a corridor"
"$f" figure worlds/rooms/corridor.yaml -o "$tmp/rooms_corridor.png" --size 960x600 --quiet

say "docs/safety_circle.png: RVO2's circle of 20 under orca (a shipped plug-in drives each for the point opposite)"
"$f" figure --plugin "$build/examples/safety/libtraffic.so" examples/safety/circle.yaml --set safety.type=orca \
  -o "$tmp/safety_circle.png" --at 0,30,64 --no-links --size 960x600 --title "RVO2's circle of 20 under orca" --quiet

say "docs/paths_door.png, docs/paths_warehouse.png: a planned path through a door and down a warehouse aisle"
"$f" figure worlds/paths/door.yaml -o "$tmp/paths_door.png" --at 0,14,27,41,55 --viewport -14,-7,16,14 --size 960x600 --quiet
"$f" figure worlds/paths/warehouse.yaml -o "$tmp/paths_warehouse.png" --at 0,22,45,67,90 --size 960x600 --quiet

say "docs/plot_consensus.png: time series of one run"
"$f" run worlds/compare/consensus.yaml --out "$tmp/consensus" --quiet
"$f" plot "$tmp/consensus" --y shape_error,clearance,speed -o "$tmp/plot_consensus.png" --size 960x300 \
  --title "consensus on the paper's scene" --quiet

say "docs/paper_view.html: the paper's run, to replay in a browser"
"$f" run worlds/paper.yaml --out "$tmp/paper" --quiet
"$f" view "$tmp/paper" -o "$tmp/paper_view.html" --title "The paper's scene (worlds/paper.yaml)" --quiet

for png in paper_figure compare fault_figure sweep_beta sweep_filters sweep_filters_effort rooms_corridor safety_circle paths_door paths_warehouse plot_consensus; do
  mv "$tmp/$png.png" "docs/$png.png"
  echo "wrote docs/$png.png"
done
mv "$tmp/paper_view.html" docs/paper_view.html
echo "wrote docs/paper_view.html"
