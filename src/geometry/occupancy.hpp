#pragma once
// Occupancy maps (docs/rooms.md "Maps"): pixels to cells, cells to 8-connected
// components, each component's boundary as merged edges, and the occupied cells merged
// into rectangles for Box2D. Pure functions of the cells, tested on their own.

#include <formation/world.hpp>

#include <cstdint>
#include <vector>

namespace formation::detail {

/// Pixel value x (0..255) to its cell: occupied, free, or unknown, as map_server reads
/// it: occupancy (255 - x) / 255 (x / 255 with negate), occupied above occupied_thresh,
/// free below free_thresh. Returns whether the cell counts as occupied.
bool occupied_pixel(std::uint8_t x, const OccupancyMap& m);

/// The square of cell (c, r), r counted from the image's top: lower-left and upper-right corners, m.
void cell_square(const OccupancyMap& m, int c, int r, Vec2& lo, Vec2& hi);

/// Labels m.label (occupied cells, row-major from the top) by 8-connected component, in
/// the order of each component's first cell; sets m.components and m.occupied.
void label_components(OccupancyMap& m, const std::vector<char>& occupied);

/// Per component (index label - 1): its boundary edges as capsules of radius 0, in world
/// coordinates, each run of collinear cell sides merged into one segment, each running
/// with the solid on its left.
std::vector<std::vector<Capsule>> boundary_edges(const OccupancyMap& m);

/// A merged rectangle of occupied cells: columns [c0, c1), rows [r0, r1) from the top.
struct CellRect {
  int c0, c1, r0, r1;
  std::uint32_t label;
};

/// The occupied cells as rectangles: each row's runs, extended down while the next rows
/// have the same run. They cover every occupied cell once, and nothing else.
std::vector<CellRect> merge_rectangles(const OccupancyMap& m);

}  // namespace formation::detail
