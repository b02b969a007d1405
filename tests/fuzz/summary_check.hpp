#pragma once
// What a fuzzed run must give: every number of its summary finite (wall_seconds and
// steps_per_second aside: not the run's); a NaN or infinity aborts, which libFuzzer reports.
#include <formation/run.hpp>

#include <cmath>
#include <cstdlib>
#include <optional>

namespace formation::fuzz {

inline void finite(double v) {
  if (!std::isfinite(v)) std::abort();
}
inline void finite(const std::optional<double>& v) {
  if (v) finite(*v);
}

inline void check(const formation::Summary& s) {
  finite(s.sim_time);
  finite(s.time_to_goal);
  finite(s.final_goal_distance);
  finite(s.min_clearance_robot_robot);
  finite(s.min_clearance_robot_obstacle);
  for (const auto& [name, metres] : s.path_length) finite(metres);
  finite(s.max_follower_distance);
  finite(s.control_effort);
  finite(s.path_length_total);
  if (s.formation) {
    const formation::FormationSummary& f = *s.formation;
    finite(f.formed_at);
    finite(f.shape_error_final);
    finite(f.shape_error_max_after_formed);
    finite(f.shape_error_mean);
    finite(f.tracking_error_final);
    for (const auto& [at, duration] : f.reformed) {
      finite(at);
      finite(duration);
    }
  }
  if (s.stall) {
    finite(s.stall->at);
    finite(s.stall->position.x());
    finite(s.stall->position.y());
  }
  for (const formation::EventSummary& e : s.events) {
    finite(e.at);
    finite(e.recovered_at);
    finite(e.worst_shape_error);
  }
  finite(s.network.lambda2_min);
  finite(s.network.longest_disconnected);
  finite(s.network.first_disconnected_at);
}


}  // namespace formation::fuzz
