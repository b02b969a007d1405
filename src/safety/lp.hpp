#pragma once
// The one exact 2-D solver both safety filters share (docs/safety.md): the point nearest
// a preferred vector within half-planes and a disc, by the incremental linear programs
// of van den Berg et al. (RVO2 2.0's linearProgram1, 2 and 3), in double precision.
// Exact: a fixed sequence of closed-form steps, no iteration to a tolerance. The only
// threshold is RVO2's own for two lines being parallel.

#include <formation/world.hpp>

#include <cstddef>
#include <vector>

namespace formation::detail::safety {

/// A half-plane: the points x with det(direction, point - x) <= 0, that is, on the left
/// of the directed line through `point` along the unit vector `direction`.
struct Line {
  Vec2 point = Vec2::Zero();
  Vec2 direction = Vec2(1, 0);
};

/// RVO2's threshold under which two lines count as parallel.
inline constexpr double kParallel = 1e-5;

inline double det(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// The half-plane a . x <= b (a non-zero) as a Line.
Line half_plane(const Vec2& a, double b);

/// How far x lies outside the line (positive: violated), in the line's units.
inline double violation(const Line& l, const Vec2& x) { return det(l.direction, l.point - x); }

/// The 1-D program on line `k` within lines [0, k) and the disc |x| <= radius: the point
/// of that segment nearest `target` (or, with `direction_opt`, farthest along the unit
/// `target`). False when the segment is empty.
bool program1(const std::vector<Line>& lines, std::size_t k, double radius, const Vec2& target, bool direction_opt,
              Vec2& result);

/// The 2-D program: the point of the disc |x| <= radius within every line nearest
/// `target` (farthest along it with `direction_opt`). Returns lines.size() on success,
/// else the index of the line it failed on (`result` then holds the best point before it).
std::size_t program2(const std::vector<Line>& lines, double radius, const Vec2& target, bool direction_opt,
                     Vec2& result);

/// When program2 failed at `begin`: the point of the disc that minimises the largest
/// violation of lines [hard, size), keeping lines [0, hard) (obstacles) satisfied.
void program3(const std::vector<Line>& lines, std::size_t hard, std::size_t begin, double radius, Vec2& result);

/// program2, then program3 where it fails: the filters' solve. Returns false when it was infeasible.
bool solve(const std::vector<Line>& lines, std::size_t hard, double radius, const Vec2& target, Vec2& result);

}  // namespace formation::detail::safety
