#pragma once
// Following a path (docs/paths.md "Waypoints"): the leader's progress along the polyline,
// which never goes back, and the carrot the goal term points at.

#include <formation/world.hpp>

#include <vector>

namespace formation::detail {

class PathFollower {
 public:
  /// The polyline start -> waypoints -> goal; progress 0.
  void reset(const Vec2& start, const std::vector<Vec2>& waypoints, const Vec2& goal);
  /// One step: the progress becomes the arc length of the point of the path nearest p
  /// within [s, s + reach] (reach = lookahead + max_speed dt), so it never goes back and
  /// never jumps to a later leg passing near.
  void advance(const Vec2& p, double reach);
  /// After an escape: the nearest point of the whole path ahead of the progress.
  void resume(const Vec2& p) { advance(p, total()); }

  /// Whether reset() gave it a path yet.
  bool started() const { return !v_.empty(); }
  double total() const { return arc_.back(); }
  double progress() const { return s_; }
  /// The path's point at arc length t (clamped to the path), m.
  Vec2 at(double t) const;
  /// The vertices, start and goal included.
  const std::vector<Vec2>& vertices() const { return v_; }
  /// The inner vertices not yet passed (arc length beyond the progress).
  std::vector<Vec2> ahead() const;

 private:
  std::vector<Vec2> v_;
  std::vector<double> arc_;  // arc length at each vertex
  double s_ = 0;
};

}  // namespace formation::detail
