#pragma once
// The filters behind formation::SafetyFilter, one file each (cbf.cpp, orca.cpp), both on
// the one solver of lp.hpp.

#include <formation/safety.hpp>

#include <memory>

namespace formation::detail::safety {

// One robot's result.
struct RobotResult {
  Vec2 u = Vec2::Zero();
  bool feasible = true;
  double min_barrier = std::numeric_limits<double>::infinity();
  bool over_max_accel = false;
};

class Filter {
 public:
  virtual ~Filter() = default;
  // Before the robots of `s` are filtered: whatever the filter builds once a step (grids).
  virtual void prepare(const State& s) = 0;
  // Robot i's filtered command from its u_hat, reading only `s` (and what prepare built).
  virtual RobotResult robot(const State& s, std::size_t i, const Vec2& u_hat) const = 0;
};

std::unique_ptr<Filter> make_cbf(const World& w);
std::unique_ptr<Filter> make_orca(const World& w);

}  // namespace formation::detail::safety
