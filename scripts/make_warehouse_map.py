#!/usr/bin/env python3
"""Writes a warehouse floor as a ROS map_server map: an 8-bit binary PGM (P5) and its YAML.

The floor is what a SLAM run of a small warehouse would save: outer walls with a loading
door, rows of shelving racks with aisles between them, a few pillars, a sensor-noise
speckle on the walls' faces, ghost returns in open space, and unknown space (grey 205)
outside the building. Everything is a
function of the arguments, so the files are the same bytes on every run.

    scripts/make_warehouse_map.py worlds/maps/warehouse          # 600 x 400 cells, 0.1 m
    scripts/make_warehouse_map.py /tmp/big --cells 1000 1000     # the benchmark's floor

Standard library only (no numpy), so that it runs anywhere Python 3 does.
"""
import argparse
import os
import random

FREE, OCCUPIED, UNKNOWN = 254, 0, 205


def warehouse(width, height, seed):
    """Rows of pixels, top row first, each a bytearray of grey values."""
    rng = random.Random(seed)
    img = [bytearray([UNKNOWN]) * width for _ in range(height)]
    m = max(4, width // 60)          # margin of unknown space round the building
    t = max(2, width // 150)         # wall thickness, cells

    def box(x0, y0, x1, y1, v):      # [x0, x1) x [y0, y1), rows from the top
        for y in range(max(y0, 0), min(y1, height)):
            img[y][max(x0, 0):min(x1, width)] = bytes([v]) * (min(x1, width) - max(x0, 0))

    box(m, m, width - m, height - m, OCCUPIED)
    box(m + t, m + t, width - m - t, height - m - t, FREE)
    # A loading door in the south wall, a fifth of the width, left of centre.
    door = width // 5
    box(width // 3, height - m - t, width // 3 + door, height - m, FREE)
    # Racks: long rows running east-west, in two blocks with a cross aisle between.
    inner_w, inner_h = width - 2 * (m + t), height - 2 * (m + t)
    rack = max(3, inner_h // 40)          # a rack's depth, cells
    aisle = max(8, inner_h // 9)          # between racks
    top = m + t + inner_h // 8
    bottom = m + t + inner_h * 5 // 8     # racks stop here: the dock area below is open
    cross = inner_w // 2                  # the cross aisle's centre
    cross_w = max(8, inner_w // 10)
    y = top
    while y + rack <= bottom:
        box(m + t + inner_w // 12, y, m + t + cross - cross_w // 2, y + rack, OCCUPIED)
        box(m + t + cross + cross_w // 2, y, width - m - t - inner_w // 12, y + rack, OCCUPIED)
        y += rack + aisle
    # Pillars in the dock area.
    p = max(2, inner_w // 100)
    for k in range(1, 4):
        x = m + t + inner_w * k // 4
        box(x - p, m + t + inner_h * 3 // 4, x + p, m + t + inner_h * 3 // 4 + 2 * p, OCCUPIED)
    # Speckle: about 2 in 100 cells along the walls' and racks' faces seen dark or grey by
    # the scanner, and ghost returns in open space (1 cell in 5,000), each its own component.
    faces = []
    for y in range(1, height - 1):
        row, up, down = img[y], img[y - 1], img[y + 1]
        for x in range(1, width - 1):
            if row[x] == FREE and (row[x - 1] == OCCUPIED or row[x + 1] == OCCUPIED or up[x] == OCCUPIED or
                                   down[x] == OCCUPIED):
                faces.append((x, y))
    for x, y in faces:
        if rng.random() < 0.02:
            img[y][x] = OCCUPIED if rng.random() < 0.5 else UNKNOWN
    for _ in range(width * height // 5000):
        x, y = rng.randrange(2, width - 2), rng.randrange(2, height - 2)
        if all(img[y + dy][x + dx] == FREE for dx in (-2, -1, 0, 1, 2) for dy in (-2, -1, 0, 1, 2)):
            img[y][x] = OCCUPIED
    return img


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("stem", help="output path without extension: writes STEM.pgm and STEM.yaml")
    ap.add_argument("--cells", nargs=2, type=int, default=[600, 400], metavar=("W", "H"))
    ap.add_argument("--resolution", type=float, default=0.1, help="metres per cell (default 0.1)")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    w, h = a.cells
    img = warehouse(w, h, a.seed)
    os.makedirs(os.path.dirname(os.path.abspath(a.stem)), exist_ok=True)
    with open(a.stem + ".pgm", "wb") as f:
        f.write(b"P5\n# CREATOR: scripts/make_warehouse_map.py\n%d %d\n255\n" % (w, h))
        for row in img:
            f.write(row)
    name = os.path.basename(a.stem) + ".pgm"
    with open(a.stem + ".yaml", "w") as f:
        f.write("# A map_server map, written by scripts/make_warehouse_map.py (do not edit by hand).\n")
        f.write("image: %s\nresolution: %g\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n" % (name, a.resolution))
    print("wrote %s.pgm (%d x %d cells, %g m each) and %s.yaml" % (a.stem, w, h, a.resolution, a.stem))


if __name__ == "__main__":
    main()
