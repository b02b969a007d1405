#pragma once
/// @file world.hpp
/// The world description: everything about a run that never changes while it runs
/// (the MuJoCo mjModel of this project). Built by formation::load_world_file().

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace formation {

/// 2-D vector in metres, metres per second, or metres per second squared.
using Vec2 = Eigen::Vector2d;

/// Which obstacle repulsion MODEL.md section "Accelerations", item 3 uses.
enum class ObstacleForce {
  Paper,    ///< eq 0.14 as printed: radial term scaled by rho_g^sigma.
  Gradient  ///< full negative gradient of eq 0.13: eq 0.14 plus a pull toward the goal.
};

/// APF leader-follower gains and limits (MODEL.md). All values finite.
struct ControllerParams {
  double alpha = 0.05;   ///< base attraction gain, 1/s^2, >= 0 (default of goal_gain, robot_attraction)
  double beta = 1.0;     ///< base repulsion gain, m^3/s^2, >= 0 (default of robot_repulsion, obstacle_repulsion)
  double rho0 = 2.0;     ///< base influence range, m, > 0 (default of robot_range, obstacle_range)
  double sigma = 1.0;    ///< goal-distance exponent on obstacle repulsion (eq 0.13), >= 0
  double damping = 1.0;  ///< k_d, velocity damping, 1/s, >= 0 (0 = the paper's undamped system)
  double max_accel = 2.0;  ///< a_max, saturation of |u_i|, m/s^2, > 0
  double max_speed = 2.0;  ///< v_max, speed limit on |v_i|, m/s, > 0
  ObstacleForce obstacle_force = ObstacleForce::Paper;
  double goal_gain = 0.05;           ///< alpha_g, leader-to-goal attraction, 1/s^2, >= 0
  double robot_attraction = 0.05;    ///< alpha_r, inter-robot attraction, 1/s^2, >= 0
  double robot_repulsion = 1.0;      ///< beta_r, m^3/s^2, >= 0
  double robot_range = 2.0;          ///< rho0_r, clearance below which robots repel, m, > 0
  double obstacle_repulsion = 1.0;   ///< beta_o, m^(3-sigma)/s^2, >= 0
  double obstacle_range = 2.0;       ///< rho0_o, clearance below which obstacles repel, m, > 0
};

/// One robot: a dynamic disc. Indices into World::robots identify robots everywhere.
struct Robot {
  std::string name;   ///< unique among robots and obstacles
  Vec2 position;      ///< initial centre, m
  Vec2 velocity;      ///< initial velocity, m/s
  double radius;      ///< m, > 0
  double mass;        ///< kg, > 0
};

/// One circular static obstacle.
struct Obstacle {
  std::string name;   ///< unique among robots and obstacles
  Vec2 position;      ///< centre, m
  double radius;      ///< m, > 0
};

/// The goal the leader is attracted to.
struct Goal {
  Vec2 position;          ///< m
  double tolerance = 0.5; ///< leader centre within this distance counts as reached, m, > 0
};

/// Fixed-step time line.
struct TimeSpec {
  double dt = 0.01;          ///< step h, s, > 0
  double duration = 60.0;    ///< s, > 0
  bool stop_at_goal = false; ///< end at the first state whose leader is within goal tolerance
  std::int64_t steps = 6000; ///< round(duration/dt), >= 1
};

/// Axis-aligned region of interest (figures, generators). Bodies start inside it.
struct Arena {
  Vec2 min;  ///< lower-left corner, m
  Vec2 max;  ///< upper-right corner, m
};

/// What a run must show; checked by `formation run` and `formation check`.
struct Expect {
  std::optional<bool> collision_free;       ///< true: no contact may begin; false: one must
  std::optional<double> reach_goal_within;  ///< leader within tolerance by this time, s

  /// Whether the world states any expectation at all.
  bool any() const { return collision_free.has_value() || reach_goal_within.has_value(); }
};

/// An immutable world, compiled from a validated world file.
struct World {
  std::string name;
  std::string source;        ///< file it was loaded from ("<string>" for inline text)
  std::uint64_t seed = 0;    ///< seeds the generators
  TimeSpec time;
  std::optional<Arena> arena;
  ControllerParams controller;
  Goal goal;
  std::vector<Robot> robots;
  std::size_t leader = 0;    ///< index into robots of the one leader
  std::vector<Obstacle> obstacles;
  std::int64_t record_every = 1;  ///< trajectory.csv keeps every k-th state, >= 1
  Expect expect;

  /// Largest robot radius, m (0 with no robots).
  double max_robot_radius() const;
  /// Largest obstacle radius, m (0 with no obstacles).
  double max_obstacle_radius() const;
};

}  // namespace formation
