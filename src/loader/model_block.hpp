#pragma once
// The `model:` block of robot_defaults and of a robot (docs/robots.md): its parse (stage
// one) and its compile into a RobotModel with the presets and limits (stage two).

#include "reader.hpp"

#include <formation/world.hpp>

#include <string>

namespace formation::detail {

/// Reads a model: mapping at `where` (robot_defaults.model, robots[3].model) into m.
void parse_model(const Reader& p, const YAML::Node& v, const std::string& where, ModelBlock& m);

/// A robot's resolved model from robot_defaults' block and its own (its keys win). The
/// robot's radius is set from a preset unless `radius_explicit`. `dt` bounds the limits:
/// Box2D moves a body at most 2 m and turns it at most pi/2 a step. `where` names the
/// robot in messages; errors point at the key that is wrong.
RobotModel compile_model(const std::string& file, const ModelBlock& defaults, const ModelBlock& own, double& radius,
                         bool radius_explicit, double dt, const std::string& where);

}  // namespace formation::detail
