// Rooms (docs/rooms.md) at scale, run on purpose (docs/performance.md):
//
//  1. 1,000 robots (apf) on a 1,000 x 1,000-cell warehouse map (scripts/make_warehouse_map.py
//     at 0.1 m), against the same robots among discs of the same total occupied area (one
//     disc per merged rectangle, at its centre, of its area), in one run: the controller
//     plus the clearances per step, each scene's median over rounds, and the median of
//     the per-round ratio. Target: at most 2x the disc scene's cost.
//  2. Loading a 4,000 x 4,000-cell map (the same generator): wall time and peak memory of
//     `formation validate`, each a fresh process. Targets: under 1 s and under 200 MB.
//
//     build/bench/formation_rooms_bench [--rounds 5] [--steps 200]
#include "median.hpp"
#include <formation/controller.hpp>
#include <formation/clearance.hpp>
#include <formation/simulation.hpp>
#include <formation/world_loader.hpp>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using formation::Obstacle;
using formation::Vec2;
using formation::World;

namespace {

using formation::bench::median;

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

void make_map(const fs::path& stem, int w, int h) {
  const std::string cmd = "/usr/bin/python3 " + std::string(FORMATION_SOURCE_DIR) + "/scripts/make_warehouse_map.py " +
                          stem.string() + " --cells " + std::to_string(w) + " " + std::to_string(h) + " > /dev/null";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "could not run %s\n", cmd.c_str());
    std::exit(1);
  }
}

const char* kController =
    "controller: {type: apf, alpha: 0.00001, goal_gain: 0.1, beta: 1.0, rho0: 1.5, obstacle_repulsion: 0.02, "
    "obstacle_range: 0.8, damping: 0.3, max_accel: 1.0, max_speed: 1.0}\n";

// The two scenes, with the same robots: lattice points 1.2 m apart clear of both the map
// and the discs, the first 1,000.
std::pair<World, World> scenes(const fs::path& map_yaml) {
  const std::string head = "time: {dt: 0.01, duration: 10}\ngoal: {position: [50, 80], tolerance: 0.5}\n" +
                           std::string(kController) + "robot_defaults: {radius: 0.25}\n";
  const World probe = formation::load_world_string(
      head + "robots:\n  - {name: probe, position: [50, 5], leader: true}\nmap: " + map_yaml.string() + "\n", "probe.yaml");
  const formation::OccupancyMap& m = *probe.map;
  // Discs of the same area as the rectangles, one each.
  std::string discs = "obstacles:\n";
  std::vector<std::pair<Vec2, double>> placed;
  std::size_t k = 0;
  double area = 0;
  for (const Obstacle& o : probe.obstacles)
    for (const auto& r : o.pieces) {
      const Vec2 lo = r[0], hi = r[2];
      const double a = (hi - lo).x() * (hi - lo).y();
      area += a;
      const double radius = std::sqrt(a / 3.14159265358979);
      const Vec2 c = (lo + hi) / 2;
      placed.push_back({c, radius});
      discs += "  - {name: d" + std::to_string(k++) + ", position: [" + fmt(c.x()) + ", " + fmt(c.y()) +
               "], radius: " + fmt(radius) + "}\n";
    }
  std::string robots = "robots:\n";
  int n = 0;
  for (double y = 2; y < 98 && n < 1000; y += 1.2)
    for (double x = 2; x < 98 && n < 1000; x += 1.2) {
      const Vec2 p(x, y);
      bool clear = true;
      for (double dx : {-0.4, 0.0, 0.4})
        for (double dy : {-0.4, 0.0, 0.4}) clear = clear && m.label_at(p + Vec2(dx, dy)) == 0;
      for (const auto& [c, r] : placed) clear = clear && (p - c).norm() > r + 0.4;
      if (!clear) continue;
      robots += "  - {name: r" + std::to_string(n) + ", position: [" + fmt(x) + ", " + fmt(y) + "]" +
                (n == 0 ? ", leader: true" : "") + "}\n";
      ++n;
    }
  std::printf("scene: %d robots; map %d x %d cells, %zu components, %zu rectangles, occupied %.0f m^2; "
              "%zu discs of the same area\n",
              n, m.width, m.height, m.components, m.rectangles, area, placed.size());
  World on_map = formation::load_world_string(head + robots + "map: " + map_yaml.string() + "\n", "map.yaml");
  World among_discs = formation::load_world_string(head + robots + discs, "discs.yaml");
  return {std::move(on_map), std::move(among_discs)};
}

// Seconds per step of controller plus clearances over `steps` steps of a fresh run.
double per_step(const World& w, int steps) {
  formation::Simulation sim(w);
  auto controller = formation::make_controller(w);
  formation::ClearanceMeter meter(w);
  std::vector<Vec2> u;
  double spent = 0, sink = 0;
  for (int s = 0; s < steps; ++s) {
    const auto t0 = std::chrono::steady_clock::now();
    controller->compute(sim.state(), u);
    sink += meter.measure(sim.state()).robot_obstacle;
    spent += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sim.step(u);
  }
  if (sink == 12345.678) std::puts("");
  return spent / steps;
}



}  // namespace

int main(int argc, char** argv) {
  int rounds = 5, steps = 200;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::string(argv[i]) == "--rounds") rounds = std::atoi(argv[i + 1]);
    else if (std::string(argv[i]) == "--steps") steps = std::atoi(argv[i + 1]);
  }
  const fs::path dir = fs::temp_directory_path() / ("formation_rooms_bench_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  make_map(dir / "warehouse", 1000, 1000);
  const auto [on_map, among_discs] = scenes(dir / "warehouse.yaml");
  std::vector<double> tm, td, ratio;
  for (int r = 0; r < rounds; ++r) {
    const double a = per_step(on_map, steps), b = per_step(among_discs, steps);
    tm.push_back(a);
    td.push_back(b);
    ratio.push_back(a / b);
    std::fprintf(stderr, "round %d of %d: map %.3f ms, discs %.3f ms\n", r + 1, rounds, a * 1e3, b * 1e3);
  }
  std::printf("controller + clearances per step, median of %d rounds of %d steps:\n", rounds, steps);
  std::printf("  map    %.3f ms\n  discs  %.3f ms\n  ratio  %.2f (median of per-round ratios; target <= 2)\n",
              median(tm) * 1e3, median(td) * 1e3, median(ratio));

  // Loading a 4,000 x 4,000-cell map, each time a fresh `formation validate`.
  make_map(dir / "big", 4000, 4000);
  {
    std::ofstream(dir / "big_world.yaml") << "goal: {position: [200, 350]}\nrobots:\n"
                                             "  - {name: a, position: [200, 50], leader: true}\nmap: big.yaml\n";
  }
  std::vector<double> secs, peaks;
  for (int r = 0; r < rounds; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid = ::fork();
    if (pid == 0) {
      const int null = ::open("/dev/null", O_WRONLY);
      ::dup2(null, 1);
      ::execl(FORMATION_BINARY, FORMATION_BINARY, "validate", (dir / "big_world.yaml").c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    int status = 0;
    struct rusage ru {};
    ::wait4(pid, &status, 0, &ru);
    secs.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    peaks.push_back(static_cast<double>(ru.ru_maxrss) / 1024.0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::fprintf(stderr, "formation validate failed on the 4,000 x 4,000 map\n");
      return 1;
    }
  }
  std::printf("loading a 4,000 x 4,000-cell map (formation validate, whole process), median of %d:\n", rounds);
  std::printf("  %.3f s (target < 1 s), peak %.0f MB (target < 200 MB)\n", median(secs), median(peaks));
  fs::remove_all(dir);
  return 0;
}
