#pragma once
// The safety benchmarks' scene (bench/safety_bench.cpp, bench/rvo2_bench.cpp): N robots
// (radius 0.4 m) on a jittered lattice 2 m apart, the crowd scene's density, with random
// velocities (up to 0.8 m/s an axis), and, with `discs`, N/100 small discs at the centres
// of lattice squares, between four robots.
#include <formation/world_loader.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>

namespace formation::bench {

inline World scene(int n, const std::string& type, bool discs = true) {
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.15, 0.15), vel(-0.8, 0.8);
  std::ostringstream y;
  y.precision(10);
  y << "time: {dt: 0.02, duration: 1}\ngoal: {position: [-20, -20]}\n"
       "controller: {type: apf, max_speed: 1.5, max_accel: 2}\nrobot_defaults: {radius: 0.4}\n"
       "safety: {type: " << type << "}\nrobots:\n";
  for (int k = 0; k < n; ++k) {
    const double x = 2.0 * (k % side) + jitter(rng), yy = 2.0 * (k / side) + jitter(rng);
    y << "  - {name: r" << k << ", position: [" << x << ", " << yy << "], velocity: [" << vel(rng) << ", " << vel(rng)
      << "]" << (k == 0 ? ", leader: true" : "") << "}\n";
  }
  if (discs) {
    y << "obstacles:\n";
    for (int k = 0; k < std::max(1, n / 100); ++k)
      y << "  - {name: o" << k << ", position: [" << 2.0 * ((k % 10) * side / 10 + 0.5) << ", "
        << 2.0 * ((k / 10 % 10) * side / 10 + (k / 100) % 7 + 0.5) << "], radius: 0.1}\n";
  }
  return load_world_string(y.str(), "safety_bench.yaml");
}

// The commands the benchmarks filter: uniform in [-2, 2]^2, cut to |u| <= 2 m/s^2.
inline std::vector<Vec2> commands(std::size_t n) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> a(-2, 2);
  std::vector<Vec2> u(n);
  for (Vec2& x : u) {
    x = Vec2(a(rng), a(rng));
    if (x.norm() > 2) x *= 2 / x.norm();
  }
  return u;
}

}  // namespace formation::bench
