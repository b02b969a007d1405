#pragma once
// The `expect:` block (what a run must show; docs/worlds.md "expect"): its parse (stage
// one) and its compile into World::expect, with its errors at the line (stage two).

#include "reader.hpp"

#include <formation/world.hpp>

namespace formation::detail {

/// Reads expect: into w's expect_* fields.
void parse_expect(const Reader& p, const YAML::Node& v, WorldSpec& w);

/// Checks the expectations against the rest of the compiled world (a shape to measure,
/// a fault to recover from, a robot to lead) and sets world.expect. `world` must have
/// its robots, formation and events compiled.
void compile_expect(const std::string& file, const WorldSpec& s, World& world);

}  // namespace formation::detail
