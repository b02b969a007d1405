#pragma once
/// @file run.hpp
/// Running a world headless: the control loop, the recorders, the output files.

#include <formation/cancel.hpp>
#include <formation/controller.hpp>
#include <formation/output_dir.hpp>
#include <formation/recorder.hpp>
#include <formation/simulation.hpp>
#include <formation/state.hpp>
#include <formation/world.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace formation {

/// The formation metrics of a run (docs/strategies.md "Metrics"), for worlds with a shape.
struct FormationSummary {
  std::string shape;                  ///< formation.shape
  std::optional<double> formed_at;    ///< first time the shape error was within formed_tolerance, s
  double shape_error_final = 0;       ///< m, last state
  std::optional<double> shape_error_max_after_formed;  ///< m, over every state from formed_at on
  double shape_error_mean = 0;        ///< m, over every state
  double tracking_error_final = 0;    ///< RMS |r_i - p_i| over all robots, last state, m
  /// Episodes after forming in which the error rose above the tolerance and came back:
  /// (time it rose, s; how long it stayed above, s).
  std::vector<std::pair<double, double>> reformed;
};

/// The first stall of the reference body (docs/strategies.md "Metrics").
struct StallReport {
  double at = 0;                   ///< time it was detected (t_stall after it slowed), s
  Vec2 position = Vec2::Zero();    ///< where the reference body was then, m
  std::int64_t stalls = 0;         ///< stalls detected over the run
  std::int64_t escapes = 0;        ///< escapes started
};

/// A follower held still while its formation is not formed (docs/escapes.md "Every robot
/// watched"): a member other than the reference body, slower than stall.speed for
/// stall.time while the shape error E exceeds formation.formed_tolerance.
struct RobotStall {
  std::string robot;             ///< its name
  double at = 0;                 ///< time it was detected (t_stall after it slowed), s
  Vec2 position = Vec2::Zero();  ///< where it was then, m
};

/// The communication graph over the recorded states (network.csv).
struct NetworkSummary {
  double lambda2_min = 0;           ///< smallest algebraic connectivity
  std::int64_t components_max = 0;  ///< most connected components
  /// Longest stretch of recorded states in which the graph was disconnected: from the
  /// first such state to the next connected one (or the last state), s.
  double longest_disconnected = 0;
  std::optional<double> first_disconnected_at;  ///< s; none if always connected
  bool connected_at_end = true;     ///< whether the graph was connected in the last recorded state
};

/// One world event and how the formation came back from it.
struct EventSummary {
  double at = 0;                     ///< s
  std::string event;                 ///< the event's kind, as in events.csv
  std::string subject;               ///< the robot, or empty
  std::string detail;                ///< as in events.csv
  /// First time from the event on at which the shape error was within formed_tolerance, s;
  /// none if it never was again (or without a formation block).
  std::optional<double> recovered_at;
  /// Largest shape error from the event until it recovered (or the end), m; none without a formation block.
  std::optional<double> worst_shape_error;
};

/// The robots of one model in a run, and how often each of its limits bound.
struct ModelSummary {
  std::string type;          ///< double_integrator, unicycle or differential_drive
  std::int64_t robots = 0;   ///< robots of this model
  Saturation saturated;      ///< robot-steps in which each limit bound (heading models)
};

/// What a run measured; written as summary.json.
/// What the safety filter did over a run (docs/safety.md).
struct SafetySummary {
  std::string type;                 ///< cbf or orca
  std::int64_t interventions = 0;   ///< robot-steps where u != u_hat
  std::int64_t infeasible = 0;      ///< robot-steps with no feasible command (the least-violation one taken)
  std::int64_t over_max_accel = 0;  ///< orca: robot-steps whose command exceeds controller.max_accel
  double max_correction = 0;        ///< largest |u - u_hat|, m/s^2
  std::optional<double> min_barrier;  ///< cbf: the smallest h seen, m/s
};

/// The path the leader (or virtual leader) followed (docs/paths.md).
struct PathSummary {
  std::string type;                 ///< "waypoints" (written by hand) or the planner's, "grid_astar"
  double length = 0;                ///< the first path, start -> waypoints -> goal, m
  std::int64_t waypoints = 0;       ///< its vertices between start and goal
  std::optional<double> clearance;  ///< planner: the clearance it was found with, m
  bool narrowed = false;            ///< planner: found only at the leader's radius plus one cell
  std::int64_t cells = 0;           ///< planner: cells the first search expanded
  std::int64_t replans = 0;         ///< paths planned during the run (plan.replan, goal events)
  std::int64_t replans_failed = 0;  ///< of those, found none (the path before was kept)
  double seconds = 0;               ///< planning wall time, load and run, s (not deterministic)
};

struct Summary {
  std::string world;
  std::string controller;           ///< controller.type
  std::int64_t steps = 0;           ///< steps taken (fewer than time.steps if it stopped at the goal)
  double sim_time = 0;              ///< s
  double dt = 0;                    ///< s
  bool reached_goal = false;        ///< the leader came within goal.tolerance in some state
  bool at_goal_at_end = false;     ///< the leader is within goal.tolerance in the last state (reached it and stayed, or came back)
  std::optional<double> time_to_goal;  ///< first such time, s
  double final_goal_distance = 0;   ///< leader centre to goal in the last state, m
  std::string leader_at_end;        ///< the robot leading in the last state, or "virtual"
  std::int64_t contacts_robot_robot = 0;
  std::int64_t contacts_robot_obstacle = 0;
  std::optional<double> min_clearance_robot_robot;     ///< smallest surface gap over the run, m
  std::optional<double> min_clearance_robot_obstacle;  ///< m; none without obstacles
  std::vector<std::pair<std::string, double>> path_length;  ///< per robot, world order, m
  std::optional<double> max_follower_distance;  ///< largest follower-leader centre distance, last state, m
  double control_effort = 0;        ///< sum over robots of the integral of |u|^2 dt, m^2/s^3
  double path_length_total = 0;     ///< sum of path_length, m
  std::optional<FormationSummary> formation;  ///< with a formation block only
  std::optional<StallReport> stall;           ///< none if the reference body never stalled
  /// Every follower stall, in time order (one per robot and episode: it must move, or
  /// the shape form, before it counts again); empty without a formation block.
  std::vector<RobotStall> robot_stalls;
  std::vector<EventSummary> events;           ///< the world's events, in the order they applied
  NetworkSummary network;
  std::vector<ModelSummary> models;  ///< per model that ran, in the order double_integrator, unicycle, differential_drive
  std::optional<SafetySummary> safety;  ///< with a safety filter only
  std::optional<PathSummary> plan;      ///< with goal.waypoints or plan only
  double wall_seconds = 0;          ///< not deterministic
  double steps_per_second = 0;      ///< not deterministic
  bool expect_passed = true;
  std::vector<std::string> expect_failures;
  std::vector<std::string> expect_failed;  ///< the expect keys that failed (collision_free, ...), each once, in order
};

/// How to run.
struct RunOptions {
  /// Folder for summary.json, world.json, trajectory.csv, clearances.csv, contacts.csv,
  /// events.csv, network.csv, obstacles.csv and, with a formation block, formation.csv;
  /// empty writes nothing.
  std::string out_dir;
  /// Overwrite into a non-empty out_dir.
  bool force = false;
  /// Before the run, refuse (OutputError) when the outputs' least size exceeds the free
  /// space where out_dir goes. A write that fails during the run throws OutputError at once.
  bool space_check = true;
  /// Called after every step with (steps done, steps planned).
  std::function<void(std::int64_t, std::int64_t)> progress;
  /// Checked after every step; once it returns true the run stops with RunCancelled.
  CancelCheck cancelled;
  /// Fed every state of the run in order, after the built-in writers; not owned. For
  /// renderers and recorders of your own.
  std::vector<Recorder*> recorders;
  /// The team size from which the run uses threads (the observer beside Box2D's step, the
  /// loops split over the cores); 0: the library's own threshold, 64 robots. For
  /// measuring the break-even; the bytes of a run do not depend on it.
  std::size_t threaded_robots = 0;
  /// Makes the run's controller instead of world.controller.type (for a law written in
  /// a host language, see make_custom_controller); empty: make_controller(world).
  std::function<std::unique_ptr<Controller>(const World&)> controller;
};

/// The run was stopped through RunOptions::cancelled; nothing is written.
using RunCancelled = Cancelled;

/// Runs `world` to its end and returns what it measured. Output files appear only
/// when the run completes, each whole (written aside, then renamed into place).
Summary run_world(const World& world, const RunOptions& options = {});

/// summary.json's text for a summary.
std::string summary_json(const Summary& summary);

/// world.json's text: the compiled world (every generated body, every default filled in).
std::string world_json(const World& world);

}  // namespace formation
