#include "path_block.hpp"

#include "../geometry/capsule.hpp"
#include "../plan/planner.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace formation::detail {

void parse_goal_path(const Reader& p, const std::string& key, const YAML::Node& v, PathBlock& b) {
  if (key == "lookahead") {
    p.set(b.lookahead, v, [&](auto& n) { return p.number(n, "goal.lookahead"); });
    return;
  }
  b.has_waypoints = true;
  b.waypoints_at = p.loc(v);
  if (!v.IsSequence()) p.error(v, "goal.waypoints must be a list of points [[x, y], ...], got " + kind_of(v));
  if (v.size() > 10000) p.error(v, "goal.waypoints has " + std::to_string(v.size()) + " points; at most 10000 are allowed");
  for (std::size_t i = 0; i < v.size(); ++i) {
    b.waypoints.push_back(p.vec2(v[i], "goal.waypoints[" + std::to_string(i) + "]"));
    b.waypoint_at.push_back(p.loc(v[i]));
  }
}

void parse_plan(const Reader& p, const YAML::Node& v, PathBlock& b) {
  b.plan = true;
  b.plan_at = p.loc(v);
  for (auto& [k, x] : p.keys(v, "plan", schema_keys("plan"))) {
    const std::string key = "plan." + k;
    const YAML::Node& node = x;
    if (k == "type") p.set(b.type, node, [&](auto& n) { return p.string(n, key); });
    else if (k == "resolution") p.set(b.resolution, node, [&](auto& n) { return p.number(n, key); });
    else if (k == "replan") p.set(b.replan, node, [&](auto& n) { return p.number(n, key); });
    else if (node.IsScalar() && node.Scalar() == "auto") {
      b.clearance_auto = true;
      b.clearance_at = p.loc(node);
    } else {
      p.set(b.clearance, node, [&](auto& n) { return p.number(n, key); });
      b.clearance_at = b.clearance.at;
    }
  }
}

void compile_path(const std::string& file, const PathBlock& b, World& w, const CancelCheck& cancelled) {
  if (b.has_waypoints && b.plan)
    fail(file, b.plan_at, "plan and goal.waypoints do not combine: give the waypoints or let the planner find them");
  if (b.lookahead.set) {
    if (!b.has_waypoints && !b.plan) fail(file, b.lookahead.at, "goal.lookahead is for a path: goal.waypoints or plan");
    if (!(*b.lookahead > 0) || *b.lookahead > 1e4)
      fail(file, b.lookahead.at, "goal.lookahead must be > 0 m (and at most 1e4), got " + shown(*b.lookahead));
    w.goal.lookahead = *b.lookahead;
  }
  auto inside = [&](const Vec2& p) -> const Obstacle* {
    for (const Obstacle& o : w.obstacles)
      if (!o.dynamic && nearest(w, o, o.position, p, 0).s < 0) return &o;
    return nullptr;
  };
  if (b.has_waypoints) {
    if (b.waypoints.empty()) fail(file, b.waypoints_at, "goal.waypoints is empty; give at least one point, or leave it out");
    for (std::size_t k = 0; k < b.waypoints.size(); ++k) {
      const Vec2& p = b.waypoints[k];
      const std::string where = "goal.waypoints[" + std::to_string(k) + "] " + point_text(p);
      if (const Obstacle* o = inside(p)) fail(file, b.waypoint_at[k], where + " lies inside obstacle '" + o->name + "'");
      if (w.arena && (p.x() < w.arena->min.x() || p.y() < w.arena->min.y() || p.x() > w.arena->max.x() ||
                      p.y() > w.arena->max.y()))
        fail(file, b.waypoint_at[k], where + " is outside the arena");
    }
    w.goal.waypoints = b.waypoints;
    return;
  }
  if (!b.plan) return;
  PathPlan plan;
  const std::string type = b.type.get_or("grid_astar");
  if (type != "grid_astar") fail(file, b.type.at, "plan.type must be grid_astar, got '" + type + "'");
  if (b.resolution.set) {
    if (!(*b.resolution >= 1e-3 && *b.resolution <= 1e3))
      fail(file, b.resolution.at, "plan.resolution must be from 0.001 to 1000 m, got " + shown(*b.resolution));
    plan.resolution = *b.resolution;
  }
  if (b.clearance.set) {
    if (!(*b.clearance >= 0 && *b.clearance <= 1e4))
      fail(file, b.clearance.at, "plan.clearance must be auto or from 0 to 1e4 m, got " + shown(*b.clearance));
    plan.clearance = *b.clearance;
  }
  if (b.replan.set) {
    if (!(*b.replan >= 0 && *b.replan <= 1e6))
      fail(file, b.replan.at, "plan.replan must be from 0 (never) to 1e6 s, got " + shown(*b.replan));
    plan.replan = *b.replan;
  }
  if (cancelled && cancelled()) throw Cancelled("stopped while loading " + file);
  const Vec2 start = w.robots[w.leader].position;
  PlanOutcome found;
  try {
    found = plan_path(w, plan, nullptr, start, w.goal.position);
  } catch (const std::length_error& e) {
    fail(file, b.resolution.set ? b.resolution.at : b.plan_at, std::string("plan: ") + e.what());
  }
  if (!found.found) fail(file, b.plan_at, "plan: " + found.why);
  w.plan = plan;
  w.goal.waypoints = found.waypoints;
  w.planned = found.result;
  if (found.result.narrowed) {
    char t[256];
    std::snprintf(t, sizeof t,
                  "plan: no path with clearance auto (%.6g m, the formation's radius); planned with %.6g m, the "
                  "leader's radius plus one cell: the formation must narrow to pass",
                  auto_clearance(w), found.result.clearance);
    w.warnings.push_back(warning_text(file, b.clearance_auto ? b.clearance_at : b.plan_at, t));
  }
}

}  // namespace formation::detail
