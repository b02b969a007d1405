#include <formation/clearance.hpp>

#include "../parallel.hpp"
#include "neighbor_grid.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>

namespace formation {
namespace {

double min_robot_gap(const World& world, const State& state) {
  double m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < world.robots.size(); ++i)
    for (std::size_t j = i + 1; j < world.robots.size(); ++j)
      if (state.is_present(i) && state.is_present(j))
        m = std::min(m, (state.position[i] - state.position[j]).norm() - world.robots[i].radius -
                          world.robots[j].radius);
  return m;
}

double min_obstacle_gap(const World& world, const State& state) {
  double m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < world.robots.size(); ++i)
    for (std::size_t k = 0; k < world.obstacles.size(); ++k)
      if (state.is_present(i) && state.has_obstacle(k))
        m = std::min(m, detail::nearest(world, world.obstacles[k], state.obstacle_at(world, k), state.position[i],
                                        world.robots[i].radius)
                            .s);
  return m;
}

// Robot count from which the search is split over threads.
constexpr std::size_t kParallelRobots = 2048;

}  // namespace

Clearances clearances_naive(const World& world, const State& state) {
  return Clearances{min_robot_gap(world, state), min_obstacle_gap(world, state)};
}

struct ClearanceMeter::Impl {
  const World& world;
  std::vector<double> radius;
  double reach_rr, reach_ro;
  detail::PointGrid robots;
  detail::ObstacleGrid obstacles;

  explicit Impl(const World& w) : world(w) {
    for (const Robot& r : w.robots) radius.push_back(r.radius);
    // Gaps up to this are found through the grids; a state with none that close is searched in full.
    reach_rr = std::max(w.controller.robot_range, 4 * w.max_robot_radius());
    reach_ro = std::max(w.controller.obstacle_range, 2 * w.max_robot_radius());
    obstacles.build(w, reach_ro + w.max_robot_radius());
  }
};

ClearanceMeter::ClearanceMeter(const World& world) : impl_(std::make_unique<Impl>(world)) {}
ClearanceMeter::~ClearanceMeter() = default;

Clearances ClearanceMeter::measure(const State& state) {
  Impl& m = *impl_;
  const World& w = m.world;
  m.robots.build(state.position, m.radius, m.reach_rr + 2.0 * w.max_robot_radius(), state.present);
  const std::size_t n = m.robots.size();
  double min_rr = std::numeric_limits<double>::infinity();
  double min_ro = std::numeric_limits<double>::infinity();
  const detail::PointGrid& grid = m.robots;
  auto gaps = [&](std::size_t slot, double& rr, double& ro) {
    const Vec2 p = grid.position(slot);
    const double r = grid.radius(slot);
    grid.for_each_near(slot, [&](std::size_t, double xj, double yj, double rj) {
      const double dx = p.x() - xj, dy = p.y() - yj;
      rr = std::min(rr, std::sqrt(dx * dx + dy * dy) - r - rj);
    });
    m.obstacles.for_each_near(p, r, [&](std::size_t, const detail::Near& nr) { ro = std::min(ro, nr.s); });
    for (std::size_t k : w.dynamic_obstacles)
      if (state.has_obstacle(k))
        ro = std::min(ro, detail::nearest(w, w.obstacles[k], state.obstacle_position[k], p, r).s);
  };
  if (n >= kParallelRobots) {
    // min is exact, so any thread count and any order of chunks give the same bits.
    std::mutex merge;
    detail::parallel_for(n, 256, [&](std::size_t begin, std::size_t end) {
      double rr = std::numeric_limits<double>::infinity(), ro = rr;
      for (std::size_t slot = begin; slot < end; ++slot) gaps(slot, rr, ro);
      std::lock_guard<std::mutex> lock(merge);
      min_rr = std::min(min_rr, rr);
      min_ro = std::min(min_ro, ro);
    });
  } else {
    for (std::size_t slot = 0; slot < n; ++slot) gaps(slot, min_rr, min_ro);
  }
  // The grids see every pair within reach; only when none was that close is a full search needed.
  Clearances c;
  c.robot_robot = min_rr <= m.reach_rr ? min_rr : min_robot_gap(w, state);
  c.robot_obstacle = min_ro <= m.reach_ro ? min_ro : min_obstacle_gap(w, state);
  return c;
}

}  // namespace formation
