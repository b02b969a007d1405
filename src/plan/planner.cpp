#include "planner.hpp"

#include "astar.hpp"
#include "grid.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace formation::detail {
std::string point_text(const Vec2& p) {
  char t[96];
  std::snprintf(t, sizeof t, "(%.6g, %.6g)", p.x(), p.y());
  return t;
}

namespace {

// One search at one clearance; `found` false with the reason in `why`.
PlanOutcome search_once(const World& w, const PathPlan& plan, const State* s, const Vec2& start, const Vec2& goal,
                   double clearance) {
  PlanOutcome out;
  PlanGrid g = plan_grid(w, start, goal, plan.resolution);
  rasterize(w, s, clearance, g);
  out.result.clearance = clearance;
  out.result.grid_cells = g.size();
  char c[48];
  std::snprintf(c, sizeof c, "%.6g", clearance);
  out.why = "no path from " + point_text(start) + " to " + point_text(goal) + " with clearance " + c + " m";
  const int a = g.cell_of(start), b = g.cell_of(goal);
  if (a < 0 || b < 0) {
    out.why += a < 0 ? " (the start lies outside the plan's grid)" : " (the goal lies outside the plan's grid)";
    return out;
  }
  if (!g.free(a) || !g.free(b)) {
    out.why += !g.free(a) ? " (the start's cell is blocked)" : " (the goal's cell is blocked)";
    return out;
  }
  const GridPath found = astar(g, a, b);
  out.result.cells = found.expanded;
  if (found.cells.empty()) return out;
  const std::vector<int> kept = string_pull(g, found.cells);
  // The kept cells between the first and the last: the start and the goal themselves end
  // the path.
  for (std::size_t k = 1; k + 1 < kept.size(); ++k) out.waypoints.push_back(g.centre(kept[k]));
  out.found = true;
  out.why.clear();
  out.result.length = path_length(start, out.waypoints, goal);
  return out;
}

}  // namespace

double auto_clearance(const World& w) {
  if (w.robots.empty()) return 0;
  if (!w.formation) return w.robots[w.leader].radius;
  double slot = 0;
  for (const Vec2& d : w.formation->slots) slot = std::max(slot, d.norm());
  return slot + w.max_robot_radius();
}

double path_length(const Vec2& start, const std::vector<Vec2>& waypoints, const Vec2& goal) {
  double l = 0;
  Vec2 at = start;
  for (const Vec2& p : waypoints) {
    l += (p - at).norm();
    at = p;
  }
  return l + (goal - at).norm();
}

PlanOutcome plan_path(const World& w, const PathPlan& plan, const State* s, const Vec2& start, const Vec2& goal) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanOutcome out;
  if (plan.clearance) {
    out = search_once(w, plan, s, start, goal, *plan.clearance);
  } else {
    out = search_once(w, plan, s, start, goal, auto_clearance(w));
    if (!out.found) {
      // The formation must narrow to pass: the leader's own radius plus one cell.
      PlanOutcome narrow = search_once(w, plan, s, start, goal, w.robots[w.leader].radius + plan.resolution);
      narrow.result.narrowed = true;
      narrow.result.cells += out.result.cells;
      if (narrow.found || !out.found) out = std::move(narrow);
    }
  }
  out.result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace formation::detail
