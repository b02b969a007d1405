#pragma once
// The planner as a whole (docs/paths.md "A planner"): the grid at the clearance, the
// search, string pulling, and the fallback to a narrowed formation.

#include <formation/state.hpp>
#include <formation/world.hpp>

#include <string>
#include <vector>

namespace formation::detail {

struct PlanOutcome {
  bool found = false;
  std::vector<Vec2> waypoints;  ///< the kept cells' centres between start and goal, m
  PlanResult result;            ///< its length, clearance, narrowing and cells
  std::string why;              ///< without a path: "no path from (x, y) to (x, y) with clearance C m"
};

/// The clearance `auto` stands for: the formation's radius (its largest slot offset plus
/// the largest robot radius), or the leader's radius without a formation, m.
double auto_clearance(const World& w);

/// Plans from `start` to `goal` over the static obstacles (those present in `s`, or at the
/// start when `s` is null), as `plan` says. Throws std::length_error for a grid too large.
PlanOutcome plan_path(const World& w, const PathPlan& plan, const State* s, const Vec2& start, const Vec2& goal);

/// A point as the planner's messages write it: "(x, y)", six significant digits.
std::string point_text(const Vec2& p);

/// start -> waypoints -> goal, m.
double path_length(const Vec2& start, const std::vector<Vec2>& waypoints, const Vec2& goal);

}  // namespace formation::detail
