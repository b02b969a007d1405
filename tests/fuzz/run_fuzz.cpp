// libFuzzer target: load, compile and run what loads, capped so that one input stays
// quick (at most 64 robots, 300 steps: a longer world is loaded again with its duration
// cut to 300 steps, so the shipped worlds in the seed corpus run too). A run may end in
// SimulationError (a state that is not finite in single precision, refused before Box2D
// sees it); a crash, an abort in Box2D, a NaN or infinity anywhere in the summary, or a
// sanitizer report is a bug.
#include <formation/run.hpp>
#include <formation/world_loader.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>

namespace {

void finite(double v) {
  if (!std::isfinite(v)) std::abort();
}
void finite(const std::optional<double>& v) {
  if (v) finite(*v);
}

// Every number summary.json holds (wall_seconds and steps_per_second aside: not the run's).
void check(const formation::Summary& s) {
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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  formation::World w;
  try {
    w = formation::load_world_string(text, "fuzz.yaml");
    if (w.time.steps > 300) {
      std::ostringstream d;
      d.precision(17);
      d << w.time.dt * 300;
      w = formation::load_world_string(text, "fuzz.yaml", {}, {{"time.duration", d.str()}});
    }
  } catch (const formation::LoadError&) {
    return 0;
  }
  if (w.robots.size() > 64 || w.obstacles.size() > 256 || w.time.steps > 301) return 0;
  try {
    check(formation::run_world(w));
  } catch (const formation::SimulationError&) {
  }
  return 0;
}
