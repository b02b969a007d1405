#pragma once
// Small worlds the renderer tests draw.
#include <formation/world_loader.hpp>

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

}  // namespace formation::render::test
