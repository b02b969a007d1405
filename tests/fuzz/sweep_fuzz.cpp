// libFuzzer target: a sweep file and a --set argument. The input's first line is the
// --set argument (KEY=VALUE), the rest the sweep file, written beside a small base world
// (base.yaml, two robots) that it may name. Loading the sweep either gives a Sweep or
// throws LoadError (or Cancelled: the per-run world checks stop after 200 worlds, so one
// input cannot ask for ten million); the --set argument applied to the base world either
// loads or throws LoadError. Anything else, and every sanitizer report, is a bug.
#include <formation/sweep.hpp>
#include <formation/world_loader.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace {

const std::string& folder() {
  static const std::string dir = [] {
    char name[] = "/tmp/formation-fuzz-sweep-XXXXXX";
    const char* made = ::mkdtemp(name);
    if (!made) std::abort();
    std::ofstream(std::string(made) + "/base.yaml")
        << "time: {dt: 0.01, duration: 0.05}\ngoal: {position: [5, 0]}\n"
           "robots:\n  - {name: a, position: [0, 0], leader: true}\n  - {name: b, position: [0, 2]}\n";
    return std::string(made);
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t eol = input.find('\n');
  const std::string set = input.substr(0, eol);
  const std::string sweep = eol == std::string::npos ? std::string() : input.substr(eol + 1);
  const std::string path = folder() + "/sweep.yaml";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << sweep;
  }
  int worlds = 0;
  const formation::CancelCheck enough = [&worlds] { return ++worlds > 200; };
  try {
    formation::load_sweep_file(path, enough);
  } catch (const formation::LoadError&) {
  } catch (const formation::Cancelled&) {
  }
  try {
    formation::load_world_file(folder() + "/base.yaml", {}, {formation::parse_override(set)});
  } catch (const formation::LoadError&) {
  }
  return 0;
}
