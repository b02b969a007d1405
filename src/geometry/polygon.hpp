#pragma once
// Simple polygons (docs/rooms.md "Shapes"): the checks the loader makes, and the split
// into convex pieces of at most 8 vertices that Box2D holds.

#include <formation/world.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace formation::detail {

/// Twice the signed area (positive counter-clockwise), m^2.
double twice_area(const std::vector<Vec2>& p);

/// What is wrong with a polygon's vertex list, and at which vertex.
struct PolygonProblem {
  std::string what;
  std::size_t vertex = 0;
};

/// None when `p` (at least 3 vertices, either winding) is simple: no vertex repeated, no
/// edge shorter than `min_edge`, no two edges meeting except neighbours at their shared
/// vertex, and a non-zero area.
std::optional<PolygonProblem> check_simple(const std::vector<Vec2>& p, double min_edge);

/// The same polygon counter-clockwise, with vertices on a straight line between their
/// neighbours left out (they change nothing of the shape).
std::vector<Vec2> counter_clockwise(std::vector<Vec2> p);

/// A simple counter-clockwise polygon as convex counter-clockwise pieces of at most
/// `most` vertices that tile it: ear clipping, then neighbouring pieces merged across
/// their shared diagonal while the union stays convex and small enough (Hertel and
/// Mehlhorn). A convex polygon of at most `most` vertices stays one piece.
std::vector<std::vector<Vec2>> convex_pieces(const std::vector<Vec2>& ccw, std::size_t most = 8);

}  // namespace formation::detail
