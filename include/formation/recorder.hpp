#pragma once
/// @file recorder.hpp
/// What a run observes, step by step (ARGoS's loop functions): every output is a
/// Recorder fed one StepView per state, from step 0 to the last.

#include <formation/clearance.hpp>
#include <formation/graph.hpp>
#include <formation/shape.hpp>
#include <formation/simulation.hpp>
#include <formation/safety.hpp>
#include <formation/state.hpp>
#include <formation/world.hpp>

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace formation {

struct Summary;

/// Something that happened during a run: a world event, or what it caused (a new
/// leader, a recovery). One row of events.csv.
struct EventRecord {
  std::int64_t step = 0;  ///< applied before this step (the state of that step is the first to show it)
  double t = 0;           ///< step * dt, s
  std::string event;      ///< a world event (fail, goal, push, link_down, link_up, sensor, add_obstacle, remove_obstacle), or leader, recovered
  std::string subject;    ///< the robot it concerns ("virtual" for a virtual leader), or empty
  std::string detail;     ///< key=value pairs separated by spaces (no commas)
};

/// One state of a run and what was computed from it. Valid during Recorder::step only.
struct StepView {
  const World& world;
  const State& state;
  const std::vector<Vec2>& commands;     ///< u computed from this state, m/s^2 (applied unless `last`)
  const Clearances& clearances;          ///< exact smallest gaps in this state, m
  const Reference& reference;            ///< the strategy's reference body and slots r_i at this state
  const std::vector<Obstacle>& virtual_obstacles;  ///< escape discs placed so far (controller-only)
  const std::vector<Contact>& contacts;  ///< every contact begun before this state's step
  const Team& team;                      ///< the formation as faults have left it at this state
  const Vec2& goal;                      ///< the goal now (events may move it), m
  const std::vector<EventRecord>& events;  ///< every event applied up to this state, in order
  std::optional<double> shape_error;     ///< E of this state, m; none without a formation block
  std::optional<double> tracking_error;  ///< RMS |r_i - p_i| of this state, m; none without a formation block
  std::optional<NetworkStats> network;   ///< the communication graph, on recorded states only
  bool recorded;                         ///< one of the states trajectory.csv keeps (every record.every-th, and the last)
  bool last;                             ///< the run's final state
  /// With a safety filter (docs/safety.md): the law's commands before it (`commands`
  /// are after it) and what it did at this state; both null without one.
  const std::vector<Vec2>* unfiltered = nullptr;
  const SafetyStep* safety = nullptr;
  /// With a path (docs/paths.md): its vertices, start and goal included, m (null without
  /// one), and the carrot the goal term pointed at from this state (none on the path's
  /// last lookahead or while an escape steers).
  const std::vector<Vec2>* path = nullptr;
  std::optional<Vec2> carrot = std::nullopt;
};

/// Sees every state of a run in order. An exception thrown from a recorder ends the
/// run, and nothing is written.
class Recorder {
 public:
  virtual ~Recorder() = default;
  /// Called with every state, from step 0 to the last, before the next step is taken.
  virtual void step(const StepView& view) = 0;
  /// Called once the run has completed, with what it measured, before any output file
  /// is committed; throw to fail the run.
  virtual void finish(const Summary& summary) { (void)summary; }
};

/// A recorder made of one function, for short observers.
class FunctionRecorder : public Recorder {
 public:
  explicit FunctionRecorder(std::function<void(const StepView&)> f) : f_(std::move(f)) {}
  void step(const StepView& view) override { f_(view); }

 private:
  std::function<void(const StepView&)> f_;
};

}  // namespace formation
