// libFuzzer target: load, compile and run what loads, capped so that one input stays
// quick (at most 64 robots, 300 steps). A run may end in SimulationError (a state that
// is not finite in single precision, refused before Box2D sees it); a crash, an abort in
// Box2D, a NaN in a summary, or a sanitizer report is a bug.
#include <formation/run.hpp>
#include <formation/world_loader.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  formation::World w;
  try {
    w = formation::load_world_string(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  } catch (const formation::LoadError&) {
    return 0;
  }
  if (w.robots.size() > 64 || w.obstacles.size() > 256 || w.time.steps > 300) return 0;
  try {
    const formation::Summary s = formation::run_world(w);
    if (!std::isfinite(s.final_goal_distance) || !std::isfinite(s.control_effort)) std::abort();
    if (s.formation && !std::isfinite(s.formation->shape_error_final)) std::abort();
  } catch (const formation::SimulationError&) {
  }
  return 0;
}
