#pragma once
// The planner's grid (docs/paths.md "The grid"): the static obstacles rasterized at the
// plan's resolution, a cell blocked when its centre lies inside an obstacle or within the
// clearance of its surface.

#include <formation/state.hpp>
#include <formation/world.hpp>

#include <cstdint>
#include <vector>

namespace formation::detail {

struct PlanGrid {
  double x0 = 0, y0 = 0;  ///< world position of cell (0, 0)'s lower-left corner, m
  double res = 0.1;       ///< cell side, m
  int nx = 0, ny = 0;     ///< columns, rows
  std::vector<std::uint8_t> blocked;  ///< row-major, cell (i, j) at j * nx + i; 1 blocked

  std::size_t size() const { return blocked.size(); }
  int index(int i, int j) const { return j * nx + i; }
  /// The cell holding p, or -1 outside the grid.
  int cell_of(const Vec2& p) const;
  Vec2 centre(int c) const { return Vec2(x0 + (c % nx + 0.5) * res, y0 + (c / nx + 0.5) * res); }
  bool free(int c) const { return blocked[static_cast<std::size_t>(c)] == 0; }
};

/// The grid's extent (docs/paths.md): the arena, or with none the bounding box of the
/// static obstacles, the goal and the start, grown by 5 m. Cells of `res` m; throws
/// std::length_error past 2e7 cells (the search holds 14 bytes a cell).
PlanGrid plan_grid(const World& w, const Vec2& start, const Vec2& goal, double res);

/// Marks every cell within `clearance` (m) of an obstacle present and not moving: those
/// of the world at the start when `s` is null, else those present in `s` (an event may
/// have added or removed some). Moving obstacles never count.
void rasterize(const World& w, const State* s, double clearance, PlanGrid& g);

}  // namespace formation::detail
