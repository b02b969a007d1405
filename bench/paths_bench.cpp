// The planner (docs/paths.md) alone, run on purpose (docs/performance.md "Paths"): the
// map is loaded first, then only plan_path is timed (the grid rasterized at the clearance,
// A*, string pulling), each round from scratch.
//
//  1. worlds/paths/warehouse.yaml at 0.05 m (1,200 x 800 cells). Target: under 0.2 s.
//  2. The rooms benchmark's 4,000 x 4,000-cell map (scripts/make_warehouse_map.py, 0.1 m),
//     from the dock to the far aisle, at the map's resolution. Targets: under 2 s, and
//     under 300 MB more than the loaded map (the peak resident size while planning, less
//     the resident size before, in a fresh process per round).
//
//     build/bench/formation_paths_bench [--rounds 5]
#include "median.hpp"
#include "plan/grid.hpp"
#include "plan/planner.hpp"

#include <formation/world_loader.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using formation::World;

namespace {

using formation::bench::median;

// kB of a /proc/self/status line (VmRSS, VmHWM).
long status_kb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::atol(line.c_str() + std::string(key).size() + 1);
  return -1;
}

struct Planned {
  double seconds = 0, extra_mb = 0, grid_seconds = 0;
  bool found = false;
  double length = 0;
  std::size_t cells = 0, expanded = 0;
};

Planned plan_once(const World& w, double resolution) {
  formation::PathPlan plan = w.plan ? *w.plan : formation::PathPlan{};
  plan.resolution = resolution;
  if (!w.plan) plan.clearance = 0.5;
  // The peak from here on: the loaded map's memory is the floor.
  { std::ofstream("/proc/self/clear_refs") << "5"; }
  const long before = status_kb("VmRSS:");
  const auto t0 = std::chrono::steady_clock::now();
  const auto out = formation::detail::plan_path(w, plan, nullptr, w.robots[w.leader].position, w.goal.position);
  Planned p;
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  p.extra_mb = static_cast<double>(status_kb("VmHWM:") - before) / 1024.0;
  p.found = out.found;
  p.length = out.result.length;
  p.cells = out.result.grid_cells;
  p.expanded = out.result.cells;
  // Where the time goes: the grid alone (rasterized at the clearance used), after the plan.
  const auto g0 = std::chrono::steady_clock::now();
  formation::detail::PlanGrid g = formation::detail::plan_grid(w, w.robots[w.leader].position, w.goal.position, resolution);
  formation::detail::rasterize(w, nullptr, out.result.clearance, g);
  p.grid_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - g0).count();
  return p;
}

// One round in a fresh process (so that the peak is this plan's), its result through a pipe.
Planned in_child(const std::string& world, double resolution) {
  int fd[2];
  if (::pipe(fd) != 0) std::exit(1);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fd[0]);
    const World w = formation::load_world_file(world);
    const Planned p = plan_once(w, resolution);
    if (::write(fd[1], &p, sizeof p) != static_cast<ssize_t>(sizeof p)) ::_exit(1);
    ::_exit(0);
  }
  ::close(fd[1]);
  Planned p;
  const bool got = ::read(fd[0], &p, sizeof p) == static_cast<ssize_t>(sizeof p);
  ::close(fd[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "planning %s failed\n", world.c_str());
    std::exit(1);
  }
  return p;
}

void report(const char* what, const std::string& world, double resolution, int rounds, double target_s,
            double target_mb) {
  std::vector<double> secs, mb, grid;
  Planned last;
  for (int r = 0; r < rounds; ++r) {
    last = in_child(world, resolution);
    secs.push_back(last.seconds);
    mb.push_back(last.extra_mb);
    grid.push_back(last.grid_seconds);
    std::fprintf(stderr, "%s round %d of %d: %.3f s, +%.0f MB\n", what, r + 1, rounds, last.seconds, last.extra_mb);
  }
  std::printf("%s at %g m (%zu cells, %zu expanded, path %s %.2f m), median of %d:\n", what, resolution, last.cells,
              last.expanded, last.found ? "found," : "NOT found,", last.length, rounds);
  std::printf("  %.3f s (target < %g s)", median(secs), target_s);
  if (target_mb > 0) std::printf(", +%.0f MB over the loaded map (target < %g MB)", median(mb), target_mb);
  else std::printf(", +%.0f MB over the loaded map", median(mb));
  std::printf("\n  of which the grid (rasterizing the obstacles at the clearance) %.3f s, the search and string pulling the rest\n",
              median(grid));
}

}  // namespace

int main(int argc, char** argv) {
  int rounds = 5;
  for (int i = 1; i + 1 < argc; i += 2)
    if (std::string(argv[i]) == "--rounds") rounds = std::atoi(argv[i + 1]);
  report("worlds/paths/warehouse.yaml", std::string(FORMATION_SOURCE_DIR) + "/worlds/paths/warehouse.yaml", 0.05, rounds,
         0.2, 0);

  const fs::path dir = fs::temp_directory_path() / ("formation_paths_bench_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cmd = "/usr/bin/python3 " + std::string(FORMATION_SOURCE_DIR) + "/scripts/make_warehouse_map.py " +
                          (dir / "big").string() + " --cells 4000 4000 > /dev/null";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "could not run %s\n", cmd.c_str());
    return 1;
  }
  // From the dock, up the cross aisle, into an aisle of the far rack block (as the
  // warehouse world's route, scaled to the 400 m floor).
  std::ofstream(dir / "big_world.yaml") << "goal: {position: [100, 260]}\nrobots:\n"
                                           "  - {name: a, position: [170, 30], leader: true, radius: 0.25}\n"
                                           "map: big.yaml\n";  // no plan: the load plans nothing
  report("the 4,000 x 4,000-cell map", (dir / "big_world.yaml").string(), 0.1, rounds, 2.0, 300);
  fs::remove_all(dir);
  return 0;
}
