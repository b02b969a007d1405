#pragma once
// `safety:` (docs/safety.md): its parse (stage one) and its compile into World::safety,
// errors at the key (stage two).

#include "reader.hpp"

#include <formation/world.hpp>

namespace formation::detail {

void parse_safety(const Reader& p, const YAML::Node& v, SafetyBlock& b);

/// Needs the controller compiled (its max_accel and max_speed bound what the filters do).
void compile_safety(const std::string& file, const SafetyBlock& b, World& w);

}  // namespace formation::detail
