#pragma once
// `goal.waypoints`, `goal.lookahead` and `plan:` (docs/paths.md): their parse (stage one),
// and their compile into World::goal, World::plan and World::planned (stage two), which
// runs the planner: a world with no path fails here, at the plan's line.

#include "reader.hpp"

#include <formation/cancel.hpp>
#include <formation/world.hpp>

namespace formation::detail {

/// One of goal's path keys (`waypoints`, `lookahead`).
void parse_goal_path(const Reader& p, const std::string& key, const YAML::Node& v, PathBlock& b);
void parse_plan(const Reader& p, const YAML::Node& v, PathBlock& b);

/// Needs everything else compiled: the bodies, the formation's slots, the arena, the map.
void compile_path(const std::string& file, const PathBlock& b, World& w, const CancelCheck& cancelled);

}  // namespace formation::detail
