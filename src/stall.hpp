#pragma once
// Stall detection (STRATEGIES.md "Metrics") and the two escapes (world key `stall`).

#include <formation/controller.hpp>
#include <formation/run.hpp>

#include "random.hpp"

#include <optional>

namespace formation::detail {

class StallMonitor {
 public:
  StallMonitor(const World& w, Controller& c) : w_(w), c_(c), rng_(w.seed, Stream::Escape), goal_(w.goal.position) {}

  // The goal moved (an event): escapes end there from now on.
  void set_goal(const Vec2& g) { goal_ = g; }

  // After the controller computed state s: detects a stall of the reference body and,
  // if an escape is set, starts one, which acts from the next step on.
  void observe(const State& s, const Reference& ref);
  const std::optional<StallReport>& report() const { return report_; }

 private:
  void escape(const State& s, const Reference& ref);

  const World& w_;
  Controller& c_;
  Rng rng_;
  Vec2 goal_;
  std::optional<double> slow_since_, walk_until_;
  std::optional<StallReport> report_;
  std::int64_t stalls_ = 0, escapes_ = 0;
  bool reached_ = false;
};

}  // namespace formation::detail
