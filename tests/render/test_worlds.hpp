#pragma once
// Small worlds the renderer tests draw, and scratch folders for their files.
#include <formation/world_loader.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

namespace formation::render::test {

// Leader high, follower low, one rock between them and the goal; 100 steps.
inline World pixel_world() {
  return load_world_string(R"(
name: pixels
time: {dt: 0.01, duration: 1}
arena: {min: [0, 0], max: [20, 10]}
goal: {position: [18, 5]}
robots:
  - {name: L, position: [4, 8], leader: true}
  - {name: F, position: [4, 2]}
obstacles:
  - {name: rock, position: [12, 5], radius: 1.5}
)",
                           "pixels.yaml");
}

// An empty path under the temporary folder, unique to this process and `name`.
inline std::filesystem::path fresh(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("formation_render_test_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(d);
  return d;
}

// The names in a folder, sorted.
inline std::vector<std::string> entries(const std::filesystem::path& d) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(d)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace formation::render::test
