#pragma once
// The Box2D bodies of a world, shared by the Simulation and the bare-Box2D benchmark.

#include <formation/world.hpp>

#include <box2d/box2d.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace formation::detail {

// Fixture user data: robots are 1..N, obstacles are -1..-M.
inline std::intptr_t tag_robot(std::size_t i) { return static_cast<std::intptr_t>(i) + 1; }
inline std::intptr_t tag_obstacle(std::size_t k) { return -static_cast<std::intptr_t>(k) - 1; }
inline std::size_t robot_of_tag(std::intptr_t t) { return static_cast<std::size_t>(t - 1); }        // t > 0
inline std::size_t obstacle_of_tag(std::intptr_t t) { return static_cast<std::size_t>(-t - 1); }   // t < 0

// Throws SimulationError saying "WHAT is not finite in single precision".
[[noreturn]] void not_finite(const std::string& what);

// Converts for Box2D; where the value is not finite in float, throws through
// not_finite(what()). `what` is called only then, so hot paths build no message.
template <class What>
float to_float(double v, What&& what) {
  const auto f = static_cast<float>(v);
  if (!std::isfinite(f)) not_finite(what());
  return f;
}
template <class What>
b2Vec2 to_b2(const Vec2& v, What&& what) {
  return b2Vec2(to_float(v.x(), what), to_float(v.y(), what));
}

// Static bodies for the obstacles, each of its shape (a disc, a box, a polygon's convex
// pieces, a wall's capsules, a map's merged cells; kinematic for one that moves), then
// dynamic discs for the robots (awake, fixed
// rotation, no damping, no gravity, frictionless, the world's mass). Returns the
// robots' bodies in World::robots order.
// Moving obstacles are kinematic bodies at their velocity; those an event adds start
// disabled. `obstacle_bodies`, if given, receives the obstacles' bodies in order.
std::vector<b2Body*> add_bodies(b2World& b2, const World& w, std::vector<b2Body*>* obstacle_bodies = nullptr);

// The world settings the model needs: no gravity, no sleeping, discrete contacts.
void configure(b2World& b2);

}  // namespace formation::detail
