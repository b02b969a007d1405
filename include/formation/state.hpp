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
  /// Per robot, 0 once a fault removed it from the world (its position then stays where
  /// it left, its velocity 0); empty while every robot is present.
  std::vector<char> present;

  /// Per obstacle, its centre (m) and whether it is in the world, when the world has
  /// dynamic obstacles (moving, added or removed); both empty otherwise.
  std::vector<Vec2> obstacle_position;
  std::vector<char> obstacle_present;

  /// Per robot, when the world has a heading model (all empty otherwise): heading theta
  /// (rad), forward speed v (m/s), yaw rate omega (rad/s) and, for differential_drive,
  /// the wheel speeds (rad/s; 0 for other robots). A double integrator's heading is the
  /// direction of its velocity (kept while it stands), its speed |v| and its omega 0.
  std::vector<double> heading, speed, angular_velocity, wheel_left, wheel_right;

  /// Whether robot i is a body in the world.
  bool is_present(std::size_t i) const { return present.empty() || present[i] != 0; }
  /// Where obstacle k of `world` is now, and whether it is there.
  Vec2 obstacle_at(const World& world, std::size_t k) const {
    return obstacle_position.empty() ? world.obstacles[k].position : obstacle_position[k];
  }
  bool has_obstacle(std::size_t k) const { return obstacle_present.empty() || obstacle_present[k] != 0; }

  /// The initial state a world describes (step 0).
  static State initial(const World& world);
};

}  // namespace formation
