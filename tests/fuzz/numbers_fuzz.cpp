// libFuzzer target: the numbers of the shipped robot, room and safety worlds, mutated.
// The input picks a world (its first byte) and then, three bytes a mutation, a number of
// its text (two bytes, modulo their count) and what it becomes (a byte): an extreme from
// the table below, or the number scaled by a power of ten. The world is loaded (from its
// own path, so that a map beside it is found), its run cut to 300 steps and run. A
// LoadError is the answer for a bad number; a SimulationError one for a state Box2D
// cannot hold. A crash, an abort inside Box2D, a NaN or infinity in the summary, a hang
// (libFuzzer's -timeout) or a sanitizer report is a bug.
// The worlds: every *.yaml below the folders FORMATION_FUZZ_WORLDS names (colon-separated;
// scripts/fuzz.sh gives worlds/robots, worlds/rooms and worlds/safety).
#include <formation/run.hpp>
#include <formation/world_loader.hpp>

#include "summary_check.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

struct Source {
  std::string path, text;
  std::vector<std::pair<std::size_t, std::size_t>> numbers;  // [begin, end) of each number in text
};
std::vector<Source> worlds;

// Where the numbers of a YAML text stand: a run of digits, with its sign, point and
// exponent, that does not continue a name.
std::vector<std::pair<std::size_t, std::size_t>> numbers_of(const std::string& t) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; };
  for (std::size_t i = 0; i < t.size();) {
    const bool start = (std::isdigit(static_cast<unsigned char>(t[i])) ||
                        ((t[i] == '-' || t[i] == '+') && i + 1 < t.size() && std::isdigit(static_cast<unsigned char>(t[i + 1])))) &&
                       (i == 0 || !word(t[i - 1]));
    if (!start) {
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    while (j < t.size() && (std::isdigit(static_cast<unsigned char>(t[j])) || t[j] == '.' || t[j] == 'e' || t[j] == 'E' ||
                            ((t[j] == '-' || t[j] == '+') && (t[j - 1] == 'e' || t[j - 1] == 'E'))))
      ++j;
    if (j == t.size() || !std::isalpha(static_cast<unsigned char>(t[j])) || t[j] == 'e' || t[j] == 'E') out.emplace_back(i, j);
    i = j;
  }
  return out;
}

const char* const kExtremes[] = {"0",    "-0",       "1e300",  "-1e300", "1e-300", "-1e-300", "1e41",      "-1e41",
                                 "3.5e38", "1e5",    "100001", "-100001", "1e9",   "1e12",    "4294967296", "-1",
                                 "1e-7", "360.0001", "-360",   "90.0001", "0.5",   "2",       "1e-3",      "1e4"};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dirs = std::getenv("FORMATION_FUZZ_WORLDS");
  if (!dirs) {
    std::fprintf(stderr, "numbers_fuzz: set FORMATION_FUZZ_WORLDS to the folders of the worlds to mutate\n");
    std::exit(2);
  }
  std::stringstream list(dirs);
  std::vector<std::string> paths;
  for (std::string d; std::getline(list, d, ':');)
    for (const auto& e : std::filesystem::recursive_directory_iterator(d))
      if (e.is_regular_file() && e.path().extension() == ".yaml") paths.push_back(e.path().string());
  std::sort(paths.begin(), paths.end());
  for (const std::string& p : paths) {
    std::ifstream in(p);
    std::stringstream b;
    b << in.rdbuf();
    Source s{p, b.str(), {}};
    s.numbers = numbers_of(s.text);
    if (!s.numbers.empty()) worlds.push_back(std::move(s));
  }
  if (worlds.empty()) {
    std::fprintf(stderr, "numbers_fuzz: no world with a number below %s\n", dirs);
    std::exit(2);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const Source& src = worlds[data[0] % worlds.size()];
  // The mutations, applied from the last number to the first so the places stay valid.
  std::vector<std::pair<std::size_t, std::string>> edits;
  for (std::size_t k = 1; k + 2 < size && edits.size() < 8; k += 3) {
    const std::size_t which = (static_cast<std::size_t>(data[k]) << 8 | data[k + 1]) % src.numbers.size();
    const std::uint8_t how = data[k + 2];
    const auto [b, e] = src.numbers[which];
    std::string value;
    if (how < 2 * std::size(kExtremes)) {
      value = kExtremes[how % std::size(kExtremes)];
    } else {
      // The number scaled by 10^p, p from -12 to 12.
      std::ostringstream v;
      v.precision(17);
      v << std::strtod(src.text.substr(b, e - b).c_str(), nullptr) * std::pow(10.0, static_cast<int>(how % 25) - 12);
      value = v.str();
    }
    edits.emplace_back(which, value);
  }
  std::sort(edits.begin(), edits.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  std::string text = src.text;
  std::size_t last = SIZE_MAX;
  for (const auto& [which, value] : edits) {
    if (which == last) continue;
    last = which;
    const auto [b, e] = src.numbers[which];
    text.replace(b, e - b, value);
  }
  formation::World w;
  try {
    w = formation::load_world_string(text, src.path);
    if (w.time.steps > 300) {
      std::ostringstream d;
      d.precision(17);
      d << w.time.dt * 300;
      w = formation::load_world_string(text, src.path, {}, {{"time.duration", d.str()}});
    }
  } catch (const formation::LoadError&) {
    return 0;
  }
  if (w.robots.size() > 64 || w.time.steps > 301) return 0;
  try {
    formation::fuzz::check(formation::run_world(w));
  } catch (const formation::SimulationError&) {
  }
  return 0;
}
