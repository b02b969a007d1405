#!/bin/sh
# Hostile inputs from an audit, each as written there, each ending in a clear error (exit 2
# naming the place) within a few seconds, with no signal and nothing written:
#   a heading that overflows Box2D's float angle; run folders whose CSV lost a column or
#   whose world.json holds the wrong kinds; a FIFO, /dev/zero or a folder where a map,
#   its image or a run folder's file is read; view -o at a FIFO or a dangling link; a
#   PGM header of ten digits; model limits of 1e300 and 1e-300; names with control
#   characters. And the warehouse's page drawn from a run started in another folder.
# The controls: the unbroken world and folder run and view cleanly (exit 0) first, so
# each failure below is the broken input's; a timeout (10 s) stands for a hang.
# Usage: hostile_inputs.sh FORMATION WORLDS_DIR WORK_DIR
set -u
formation=$1 worlds=$2 work=$3
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work" || exit 1
cd "$work" || exit 1

base='time: {dt: 0.01, duration: 2}
goal: {position: [3, 0], tolerance: 0.2}
controller: {type: apf}'
robot='{name: leader, position: [0, 0], leader: true'
world() { printf '%s\nrobots:\n  - %s%s}\n%s' "$base" "$robot" "$1" "${2:-}" > "$3"; }

# expect CODE REGEX CMD...: the exit code and a line of the output, within 10 s.
expect() {
  want=$1 regex=$2
  shift 2
  out=$(timeout -s KILL 10 "$@" 2>&1)
  got=$?
  [ "$got" = "$want" ] || fail "'$*' exited $got, not $want: $out"
  printf '%s\n' "$out" | grep -Eq -- "$regex" || fail "'$*' did not say /$regex/: $out"
}

# The controls.
world "" "" good.yaml
expect 0 "" "$formation" run good.yaml --out good --quiet
expect 0 "wrote" "$formation" view good -o good.html

# 1. A heading of 1e41 degrees, and a model's limits out of all sense, at their lines.
world ', heading: 1e41, model: {type: unicycle}' "" heading.yaml
expect 2 "heading.yaml:5:.*heading must be within -360 to 360 degrees" "$formation" run heading.yaml --out h
expect 2 "heading must be within -360 to 360 degrees" "$formation" validate heading.yaml
world ', model: {type: unicycle, control_point: 1e300}' "" cp.yaml
expect 2 "cp.yaml:5:.*control_point must be from 0.0001 to 10 m, got 1e\\+300" "$formation" validate cp.yaml
world ', model: {type: differential_drive, wheel_base: 1e300}' "" wb.yaml
expect 2 "wheel_base must be from 0.0001 to 10 m" "$formation" validate wb.yaml
world ', model: {type: differential_drive, max_wheel_speed: 1e-300}' "" ws.yaml
expect 2 "max_wheel_speed must be from 0.001 to 100000 rad/s" "$formation" validate ws.yaml
world "" "arena: {min: [-10, -10], max: [10, 10], walls: true, wall_thickness: 1e300}" arena.yaml
expect 2 "arena.yaml:6:70: error: arena.wall_thickness must be from 0.01 to 1000 m" "$formation" run arena.yaml --out h
world "" "obstacles: [{name: w, wall: [[50, 5], [60, 5]], thickness: 1e30}]" thick.yaml
expect 2 "thick.yaml:6:.*thickness must be from 0.01 to 1000 m" "$formation" run thick.yaml --out h
[ ! -e h ] || fail "a refused run left its folder"

# 2. A run folder whose CSV lost a column, or whose world.json holds the wrong kinds.
broken() { rm -rf "$1" && cp -r good "$1"; }
broken nostep && sed -i '1s/^step,/stp,/' nostep/clearances.csv
expect 2 "clearances.csv: no column 'step'" "$formation" view nostep -o nostep.html
broken noform && sed -i '1s/^step,/stp,/' noform/formation.csv 2> /dev/null
[ -f noform/formation.csv ] || printf 'stp,t,shape_error,tracking_error,theta\n' > noform/formation.csv
expect 2 "formation.csv: no column 'step'" "$formation" view noform -o noform.html
broken numrobots && python3 -c "
import json, sys; p = 'numrobots/world.json'; w = json.load(open(p)); w['robots'] = [1, 2]; json.dump(w, open(p, 'w'))"
expect 2 "world.json: 'robots\\[0\\].name' must be a text" "$formation" view numrobots -o x.html
broken mapkinds && python3 -c "
import json; p = 'mapkinds/world.json'; w = json.load(open(p)); w['map'] = {'image': 'x.pgm', 'origin': []}; json.dump(w, open(p, 'w'))"
expect 2 "world.json: 'map.origin' must be \\[x, y\\]" "$formation" view mapkinds -o x.html
broken mapimage && python3 -c "
import json; p = 'mapimage/world.json'; w = json.load(open(p)); w['map'] = {'image': 7, 'origin': [0, 0]}; json.dump(w, open(p, 'w'))"
expect 2 "world.json: 'map.image' must be" "$formation" view mapimage -o x.html
expect 2 "world.json: 'robots\\[0\\].name' must be a text" "$formation" export numrobots -o x.mcap
expect 2 "world.json: 'map.origin' must be \\[x, y\\]" "$formation" export mapkinds -o x.mcap
[ ! -e x.html ] && [ ! -e x.mcap ] || fail "a refused view or export wrote its file"

# 4. FIFOs, /dev/zero and a folder where a regular file must be.
mkfifo fifo.pgm fifo_map.yaml
world "" "map: {image: fifo.pgm, resolution: 0.1, origin: [10, 10, 0]}" fifo_image.yaml
expect 2 "fifo.pgm.*not a regular file" "$formation" validate fifo_image.yaml
world "" "map: {image: /dev/zero, resolution: 0.1, origin: [10, 10, 0]}" zero_image.yaml
expect 2 "/dev/zero.*not a regular file" "$formation" validate zero_image.yaml
mkdir dir.pgm
world "" "map: {image: dir.pgm, resolution: 0.1, origin: [10, 10, 0]}" dir_image.yaml
expect 2 "dir.pgm.*not a regular file" "$formation" validate dir_image.yaml
world "" "map: fifo_map.yaml" fifo_mapfile.yaml
expect 2 "fifo_map.yaml.*not a regular file" "$formation" validate fifo_mapfile.yaml
world "" "map: /dev/zero" zero_mapfile.yaml
expect 2 "/dev/zero.*not a regular file" "$formation" validate zero_mapfile.yaml
mkdir dir_map.yaml
world "" "map: dir_map.yaml" dir_mapfile.yaml
expect 2 "dir_map.yaml.*(not a regular file|directory)" "$formation" validate dir_mapfile.yaml
broken fifojson && rm fifojson/world.json && mkfifo fifojson/world.json
expect 2 "world.json: not a regular file" "$formation" view fifojson -o x.html
broken zerocsv && rm zerocsv/trajectory.csv && ln -s /dev/zero zerocsv/trajectory.csv
expect 2 "trajectory.csv: not a regular file" "$formation" view zerocsv -o x.html
broken fifocsv && rm fifocsv/clearances.csv && mkfifo fifocsv/clearances.csv
expect 2 "clearances.csv: not a regular file" "$formation" view fifocsv -o x.html
broken dircsv && rm dircsv/events.csv && mkdir dircsv/events.csv
expect 2 "events.csv: not a regular file" "$formation" view dircsv -o x.html
broken dirplot && rm dirplot/trajectory.csv && mkdir dirplot/trajectory.csv
expect 2 "trajectory.csv: not a regular file" "$formation" plot dirplot --y speed -o x.png

# 14. view -o at a FIFO or a dangling link: refused without --force, without blocking.
mkfifo out_fifo.html
ln -s nowhere/at/all.html dangling.html
expect 2 "out_fifo.html: exists; pass --force" "$formation" view good -o out_fifo.html
expect 2 "dangling.html: exists; pass --force" "$formation" view good -o dangling.html
[ -p out_fifo.html ] && [ -L dangling.html ] || fail "a refused view replaced what stood at -o"

# 16a. A PGM header of ten digits is shown as written.
printf 'P5\n4294967296 4294967296\n255\n' > huge.pgm
world "" "map: {image: huge.pgm, resolution: 0.1, origin: [10, 10, 0]}" huge.yaml
expect 2 "is 4294967296 x 4294967296 cells" "$formation" validate huge.yaml

# 5. A polygon of 4,096 vertices (a circle of radius 100) and a comb of 4,095, as the docs
# allow: they validate (the split into convex pieces took 47 s here, cubic in the count).
python3 -c "
import math
n = 4096
c = [[round(100 * math.cos(2 * math.pi * k / n), 6), round(100 * math.sin(2 * math.pi * k / n), 6)] for k in range(n)]
comb = [p for k in range(1023) for p in ([k, 1], [k, 5], [k + 0.5, 5], [k + 0.5, 1])] + [[1023, 1], [1023, 0], [0, 0]]
for name, pts in (('circle', c), ('comb', comb)):
    open(name + '.yaml', 'w').write('goal: {position: [300, -50]}\\nrobots:\\n  - {name: a, position: [200, -50], leader: true}\\n'
                                    'obstacles:\\n  - {name: big, polygon: ' + str(pts) + '}\\n')
" || fail "could not write the polygons"
expect 0 "OK circle.yaml: apf, 1 robots, 1 obstacles" "$formation" validate circle.yaml
expect 0 "OK comb.yaml: apf, 1 robots, 1 obstacles" "$formation" validate comb.yaml

# 11. 2,000 x 2,000 cells with a million isolated occupied ones (within the cell cap): the
# components are counted and refused before any is built (it took 11.8 s and 2.5 GB).
python3 -c "
import sys
w = h = 2000
rows = [bytes(0 if (r % 2 == 0 and c % 2 == 0) else 255 for c in range(w)) for r in range(h)]
open('specks.pgm', 'wb').write(b'P5\\n%d %d\\n255\\n' % (w, h) + b''.join(rows))
" || fail "could not write the speckled map"
world "" "map: {image: specks.pgm, resolution: 0.05, origin: [10, 10, 0]}" specks.yaml
expect 2 "specks.pgm' holds 1000000 separate groups of occupied cells; at most 50000" "$formation" validate specks.yaml

# 10. Control characters in a name, at its line.
printf '%s\nrobots:\n  - {name: "lead\\ner", position: [0, 0], leader: true}\n' "$base" > newline.yaml
expect 2 "newline.yaml:5:12: error: robots\[0\].name must not hold a control character" "$formation" validate newline.yaml

# 9. The warehouse's page, its run started in the project's folder, drawn from here.
(cd "$worlds/.." && timeout 60 "$formation" run worlds/rooms/warehouse.yaml --set time.duration=1 --set expect=null \
   --out "$work/wh" --quiet) || fail "the warehouse run failed"
expect 0 "wrote" "$formation" view wh -o wh.html
echo "PASS: every hostile input refused at its place"
