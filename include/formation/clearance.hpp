#pragma once
/// @file clearance.hpp
/// Surface gaps between the discs of one state: what a run reports as clearances.

#include <formation/state.hpp>
#include <formation/world.hpp>

#include <limits>
#include <memory>

namespace formation {

/// Clearances at or below this are treated as this (contact or overlap), m.
inline constexpr double kClearanceEpsilon = 1e-6;

/// Smallest surface gaps in one state, m; +infinity where there is no such pair.
struct Clearances {
  double robot_robot = std::numeric_limits<double>::infinity();
  double robot_obstacle = std::numeric_limits<double>::infinity();
};

/// Exact smallest gaps by direct O(N^2 + N*M) search.
Clearances clearances_naive(const World& world, const State& state);

/// Exact smallest gaps through uniform grids: O(N + M) for bounded density.
class ClearanceMeter {
 public:
  /// `world` must outlive the meter.
  explicit ClearanceMeter(const World& world);
  ~ClearanceMeter();
  ClearanceMeter(const ClearanceMeter&) = delete;
  ClearanceMeter& operator=(const ClearanceMeter&) = delete;

  /// The smallest robot-robot and robot-obstacle surface gaps in `state`.
  Clearances measure(const State& state);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace formation
