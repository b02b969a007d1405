#pragma once
// The planner's search (docs/paths.md "The search"): 8-connected A* with the octile
// heuristic on a PlanGrid, and the path shortened by line of sight on the same grid.

#include "grid.hpp"

#include <cstddef>
#include <vector>

namespace formation::detail {

struct GridPath {
  std::vector<int> cells;    ///< start cell ... goal cell; empty when none is found
  double length = 0;         ///< along the cells' centres, m
  std::size_t expanded = 0;  ///< cells taken off the open list
};

/// A shortest 8-connected path from `start` to `goal` (cell indices). A diagonal step is
/// taken only when both cells beside it are free (no corner is cut). Ties in f = g + h go
/// to the larger g, then to the lower cell index, so the same grid gives the same path.
GridPath astar(const PlanGrid& g, int start, int goal);

/// Whether the segment between the centres of cells a and b crosses only free cells (a
/// segment through a corner needs both cells beside the corner free).
bool line_of_sight(const PlanGrid& g, int a, int b);

/// String pulling: from the first cell, each kept cell is followed by the farthest cell of
/// the path still in sight of it; the kept cells, first and last included.
std::vector<int> string_pull(const PlanGrid& g, const std::vector<int>& cells);

}  // namespace formation::detail
