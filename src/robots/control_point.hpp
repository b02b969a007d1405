#pragma once
// What the controllers see of robots with a heading model (docs/robots.md, "The control
// point"): each such robot as its control point xi = p + d e, moving with
// xi_dot = v e + d omega e_perp, with radius r + d. Double integrators are seen as they are.

#include <formation/state.hpp>
#include <formation/world.hpp>

namespace formation::detail {

/// The world the controllers are built on: heading robots' radius r + d and initial
/// position their control point, with its initial velocity.
World control_world(const World& world);

/// The state the controllers are given: heading robots at their control points. Only
/// what differs is rewritten into `out` (which keeps its storage from step to step).
/// `dirs`: each robot's (cos theta, sin theta) for s (Simulation::heading_directions()).
void to_control(const World& world, const State& s, const std::vector<Vec2>& dirs, State& out);

}  // namespace formation::detail
