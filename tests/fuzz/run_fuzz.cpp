// libFuzzer target: load, compile and run what loads, capped so that one input stays
// quick (at most 64 robots, 300 steps: a longer world is loaded again with its duration
// cut to 300 steps, so the shipped worlds in the seed corpus run too). A run may end in
// SimulationError (a state that is not finite in single precision, refused before Box2D
// sees it); a crash, an abort in Box2D, a NaN or infinity anywhere in the summary, or a
// sanitizer report is a bug.
#include <formation/run.hpp>
#include <formation/world_loader.hpp>

#include "summary_check.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>

using formation::fuzz::check;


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
