#pragma once
/// @file safety.hpp
/// A safety filter between a law and the robots (docs/safety.md): control barrier
/// functions (`cbf`) or ORCA as RVO2 2.0 builds it (`orca`). run_world applies the
/// world's `safety:` filter under every controller; a program that steps a Simulation
/// itself calls filter() on the commands before Simulation::step.

#include <formation/state.hpp>
#include <formation/world.hpp>

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace formation {

/// What the filter did in one step.
struct SafetyStep {
  std::int64_t interventions = 0;  ///< robots whose command it changed
  std::int64_t infeasible = 0;     ///< robots for which nothing met every row (least-violation answer taken)
  std::int64_t over_max_accel = 0; ///< orca: robots whose new command exceeds controller.max_accel
  double max_correction = 0;       ///< largest |u - u_hat|, m/s^2
  double min_barrier = std::numeric_limits<double>::infinity();  ///< cbf: the smallest h, m/s (+inf: none)
};

/// The filter of a world's `safety:` block.
class SafetyFilter {
 public:
  /// `world`: as the law sees it (for heading models the world of control points, radius
  /// r + d; run_world passes it). It must outlive the filter.
  explicit SafetyFilter(const World& world);
  ~SafetyFilter();
  SafetyFilter(const SafetyFilter&) = delete;
  SafetyFilter& operator=(const SafetyFilter&) = delete;

  /// Whether `safety.type` is not none.
  bool active() const;
  /// Replaces each present robot's command u_hat_i in `u` (m/s^2, after the law's own
  /// limits) by the filtered u_i, all from the one snapshot `state` (as the law saw it):
  /// no robot sees another's filtered command. The result does not depend on the thread count.
  SafetyStep filter(const State& state, std::vector<Vec2>& u);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace formation
