#pragma once
// The run's measurements, accumulated state by state.

#include <formation/recorder.hpp>
#include <formation/run.hpp>

#include <vector>

namespace formation::detail {

class Metrics {
 public:
  explicit Metrics(const World& w);
  // Every state of the run, in order, with what was computed from it.
  void observe(const StepView& v);
  // The command u is applied for one step (not called for the final state).
  void applied(const std::vector<Vec2>& u);
  // Where the leader is: the leading robot, or a virtual leader.
  static Vec2 leader_position(const State& s, const Team& team);
  bool leader_at_goal(const State& s, const Team& team, const Vec2& goal) const;
  // A world event was applied before the state observed next.
  void event(const EventRecord& e);
  // Events that recovered at the state observed last (for events.csv), then forgotten.
  std::vector<std::size_t> take_recovered();
  const std::vector<EventSummary>& events() const { return events_; }
  // Fills everything but the timing fields and the stall.
  Summary finish(const State& last, const std::vector<Contact>& contacts) const;
  // The largest shape error among recorded states from forming on (for expect), m.
  std::optional<double> recorded_max_after_formed() const { return recorded_max_; }

 private:
  const World& w_;
  std::vector<Vec2> previous_;
  std::vector<double> path_;
  double effort_ = 0;
  double min_rr_, min_ro_;
  std::optional<double> time_to_goal_;
  // formation
  std::int64_t states_ = 0;
  double error_sum_ = 0, error_last_ = 0, tracking_last_ = 0;
  std::optional<double> formed_at_, max_after_, recorded_max_, above_since_;
  std::vector<std::pair<double, double>> reformed_;
  // events
  std::vector<EventSummary> events_;
  std::vector<std::size_t> pending_, recovered_now_;
  // the last state's leader, goal and followers
  Vec2 leader_last_ = Vec2::Zero(), goal_last_ = Vec2::Zero();
  std::vector<std::size_t> followers_last_;
  // network, on recorded states
  NetworkSummary net_;
  bool net_seen_ = false;
  std::optional<double> apart_since_;
  double last_time_ = 0;
};

// The tracking error: RMS over the team's members of |r_i - p_i|, m.
double tracking_error(const State& s, const Reference& ref, const Team& team);

// The shape error over the team's members and their slots, m.
double member_shape_error(const State& s, const Team& team);

// Checks world.expect against a summary; fills expect_passed and expect_failures.
void evaluate_expectations(const World& w, const std::vector<Contact>& contacts, const Metrics& m, Summary& s);

}  // namespace formation::detail
