#pragma once
/// @file state.hpp
/// Everything that changes during a run (the MuJoCo mjData of this project).

#include <formation/world.hpp>

#include <cstdint>
#include <vector>

namespace formation {

/// Kinematic state of every robot at one instant. Indices match World::robots.
struct State {
  std::int64_t step = 0;       ///< steps taken since the initial state
  double time = 0.0;           ///< step * dt, s
  std::vector<Vec2> position;  ///< disc centres, m
  std::vector<Vec2> velocity;  ///< m/s

  /// The initial state a world describes (step 0).
  static State initial(const World& world);
};

}  // namespace formation
