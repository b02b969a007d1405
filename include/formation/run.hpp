#pragma once
/// @file run.hpp
/// Running a world headless: the control loop, the recorders, the output files.

#include <formation/simulation.hpp>
#include <formation/state.hpp>
#include <formation/world.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace formation {

/// What a run measured; written as summary.json.
struct Summary {
  std::string world;
  std::int64_t steps = 0;           ///< steps taken (fewer than time.steps if it stopped at the goal)
  double sim_time = 0;              ///< s
  double dt = 0;                    ///< s
  bool reached_goal = false;        ///< the leader came within goal.tolerance in some state
  std::optional<double> time_to_goal;  ///< first such time, s
  double final_goal_distance = 0;   ///< leader centre to goal in the last state, m
  std::int64_t contacts_robot_robot = 0;
  std::int64_t contacts_robot_obstacle = 0;
  std::optional<double> min_clearance_robot_robot;     ///< smallest surface gap over the run, m
  std::optional<double> min_clearance_robot_obstacle;  ///< m; none without obstacles
  std::vector<std::pair<std::string, double>> path_length;  ///< per robot, world order, m
  std::optional<double> max_follower_distance;  ///< largest follower-leader centre distance, last state, m
  double control_effort = 0;        ///< sum over robots of the integral of |u|^2 dt, m^2/s^3
  double wall_seconds = 0;          ///< not deterministic
  double steps_per_second = 0;      ///< not deterministic
  bool expect_passed = true;
  std::vector<std::string> expect_failures;
};

/// How to run.
struct RunOptions {
  /// Folder for summary.json, world.json, trajectory.csv, clearances.csv and contacts.csv;
  /// empty writes nothing.
  std::string out_dir;
  /// Overwrite into a non-empty out_dir.
  bool force = false;
  /// Called after every step with (steps done, steps planned).
  std::function<void(std::int64_t, std::int64_t)> progress;
  /// Checked after every step; once it returns true the run stops with RunCancelled.
  std::function<bool()> cancelled;
  /// Called with every state of the run in order, from step 0 to the last (`last`
  /// true), before the next step is taken. For renderers and custom recorders; an
  /// exception thrown here ends the run, and nothing is written.
  std::function<void(const State& state, bool last)> observe;
};

/// The run was stopped through RunOptions::cancelled; nothing is written.
class RunCancelled : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The out folder cannot be used (exists and non-empty without force, not writable...).
class OutputError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Runs `world` to its end and returns what it measured. Output files appear only
/// when the run completes, each whole (written aside, then renamed into place).
Summary run_world(const World& world, const RunOptions& options = {});

/// summary.json's text for a summary.
std::string summary_json(const Summary& summary);

/// world.json's text: the compiled world (every generated body, every default filled in).
std::string world_json(const World& world);

}  // namespace formation
