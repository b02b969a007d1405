#pragma once
// The run's measurements, accumulated state by state.

#include <formation/controller.hpp>
#include <formation/run.hpp>
#include <formation/simulation.hpp>

#include <vector>

namespace formation::detail {

class Metrics {
 public:
  explicit Metrics(const World& w);
  // Every state of the run, in order, with the command computed from it.
  void observe(const State& s, const Clearances& c);
  // The command u is applied for one step (not called for the final state).
  void applied(const std::vector<Vec2>& u);
  bool leader_at_goal(const State& s) const;
  // Fills everything but the timing fields.
  Summary finish(const State& last, const std::vector<Contact>& contacts) const;

 private:
  const World& w_;
  std::vector<Vec2> previous_;
  std::vector<double> path_;
  double effort_ = 0;
  double min_rr_, min_ro_;
  std::optional<double> time_to_goal_;
};

// Checks world.expect against a summary; fills expect_passed and expect_failures.
void evaluate_expectations(const World& w, const std::vector<Contact>& contacts, Summary& s);

}  // namespace formation::detail
