#include <formation/controller.hpp>

#include "neighbor_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace formation {
namespace {

// Robot count from which the controller splits its loop over threads (OpenMP).
constexpr std::int64_t kParallelRobots = 2048;

// Unit vector from q toward p and the centre distance; a fixed direction when they coincide.
inline double away(const Vec2& p, const Vec2& q, bool tie_positive, Vec2& n) {
  const double dx = p.x() - q.x(), dy = p.y() - q.y();
  const double d = std::sqrt(dx * dx + dy * dy);
  if (d > 0) {
    n = Vec2(dx / d, dy / d);
  } else {
    n = Vec2(tie_positive ? 1.0 : -1.0, 0.0);
  }
  return d;
}

// beta (1/s - 1/rho0) / s^2, the magnitude of eq 0.11 and 0.14 (without rho_g^sigma).
inline double barrier(double beta, double s, double rho0) {
  const double se = std::max(s, kClearanceEpsilon);
  return beta * (1.0 / se - 1.0 / rho0) / (se * se);
}

inline double barrier_potential(double beta, double s, double rho0) {
  if (s > rho0) return 0.0;
  const double se = std::max(s, kClearanceEpsilon);
  const double w = 1.0 / se - 1.0 / rho0;
  return 0.5 * beta * w * w;
}

// Obstacle term given the clearance s, the direction n away from the obstacle,
// and the robot's offset to the goal.
inline Vec2 obstacle_term(const ControllerParams& c, double s, const Vec2& n, const Vec2& to_goal) {
  const double rho_g = to_goal.norm();
  Vec2 a = barrier(c.obstacle_repulsion, s, c.obstacle_range) * std::pow(rho_g, c.sigma) * n;
  if (c.obstacle_force == ObstacleForce::Gradient && rho_g > kClearanceEpsilon) {
    const double se = std::max(s, kClearanceEpsilon);
    const double w = 1.0 / se - 1.0 / c.obstacle_range;
    a += 0.5 * c.sigma * c.obstacle_repulsion * w * w * std::pow(rho_g, c.sigma - 1.0) * (to_goal / rho_g);
  }
  return a;
}

}  // namespace

namespace apf {

Vec2 robot_attraction(const ControllerParams& c, const Vec2& p_i, const Vec2& p_j) {
  return c.robot_attraction * (p_j - p_i);
}

double robot_attraction_potential(const ControllerParams& c, const Vec2& p_i, const Vec2& p_j) {
  return 0.5 * c.robot_attraction * (p_i - p_j).squaredNorm();
}

Vec2 robot_repulsion(const ControllerParams& c, const Vec2& p_i, double r_i, std::size_t i,
                     const Vec2& p_j, double r_j, std::size_t j) {
  Vec2 n;
  const double s = away(p_i, p_j, i < j, n) - r_i - r_j;
  if (s > c.robot_range) return Vec2::Zero();
  return barrier(c.robot_repulsion, s, c.robot_range) * n;
}

double robot_repulsion_potential(const ControllerParams& c, const Vec2& p_i, double r_i,
                                 const Vec2& p_j, double r_j) {
  return barrier_potential(c.robot_repulsion, (p_i - p_j).norm() - r_i - r_j, c.robot_range);
}

Vec2 obstacle_repulsion(const ControllerParams& c, const Vec2& p_i, double r_i,
                        const Obstacle& o, const Vec2& goal) {
  Vec2 n;
  const double s = away(p_i, o.position, true, n) - r_i - o.radius;
  if (s > c.obstacle_range) return Vec2::Zero();
  return obstacle_term(c, s, n, goal - p_i);
}

double obstacle_potential(const ControllerParams& c, const Vec2& p_i, double r_i,
                          const Obstacle& o, const Vec2& goal) {
  const double s = (p_i - o.position).norm() - r_i - o.radius;
  return barrier_potential(c.obstacle_repulsion, s, c.obstacle_range) *
         std::pow((goal - p_i).norm(), c.sigma);
}

Vec2 goal_attraction(const ControllerParams& c, const Vec2& p_leader, const Vec2& goal) {
  return c.goal_gain * (goal - p_leader);
}

double goal_potential(const ControllerParams& c, const Vec2& p_leader, const Vec2& goal) {
  return 0.5 * c.goal_gain * (p_leader - goal).squaredNorm();
}

Vec2 limit(const ControllerParams& c, const Vec2& a_in, const Vec2& v, double h) {
  Vec2 a = a_in;
  const double na = a.norm();
  if (na > c.max_accel) a *= c.max_accel / na;
  const Vec2 w = v + h * a;
  const double nw = w.norm();
  if (nw > c.max_speed) a = (w * (c.max_speed / nw) - v) / h;
  return a;
}

}  // namespace apf

double potential(const World& world, const State& state, std::size_t i, const Vec2& at) {
  const ControllerParams& c = world.controller;
  const double r_i = world.robots[i].radius;
  double u = 0;
  for (std::size_t j = 0; j < world.robots.size(); ++j) {
    if (j == i) continue;
    u += apf::robot_attraction_potential(c, at, state.position[j]);
    u += apf::robot_repulsion_potential(c, at, r_i, state.position[j], world.robots[j].radius);
  }
  for (const Obstacle& o : world.obstacles) u += apf::obstacle_potential(c, at, r_i, o, world.goal.position);
  if (i == world.leader) u += apf::goal_potential(c, at, world.goal.position);
  return u;
}

namespace {

// a_att of every robot from the sum identity sum_j (p_j - p_i) = S - n p_i.
inline Vec2 attraction_sum(const ControllerParams& c, const Vec2& sum, std::size_t n, const Vec2& p) {
  return c.robot_attraction * (sum - static_cast<double>(n) * p);
}

// Steps 1-3 of the discrete step for robot i at p with velocity v, given the sum of its
// robot and obstacle terms.
inline Vec2 finish(const World& w, std::size_t i, const Vec2& p, const Vec2& v, Vec2 a) {
  const ControllerParams& c = w.controller;
  if (i == w.leader) a += apf::goal_attraction(c, p, w.goal.position);
  a -= c.damping * v;
  return apf::limit(c, a, v, w.time.dt);
}

Vec2 position_sum(const State& s) {
  Vec2 sum = Vec2::Zero();
  for (const Vec2& p : s.position) sum += p;
  return sum;
}

double min_robot_gap(const World& world, const State& state) {
  double m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < world.robots.size(); ++i)
    for (std::size_t j = i + 1; j < world.robots.size(); ++j)
      m = std::min(m, (state.position[i] - state.position[j]).norm() - world.robots[i].radius -
                          world.robots[j].radius);
  return m;
}

double min_obstacle_gap(const World& world, const State& state) {
  double m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < world.robots.size(); ++i)
    for (const Obstacle& o : world.obstacles)
      m = std::min(m, (state.position[i] - o.position).norm() - world.robots[i].radius - o.radius);
  return m;
}

}  // namespace

Clearances clearances_naive(const World& world, const State& state) {
  return Clearances{min_robot_gap(world, state), min_obstacle_gap(world, state)};
}

void compute_controls_naive(const World& world, const State& state, std::vector<Vec2>& u,
                            Clearances* clearances) {
  const ControllerParams& c = world.controller;
  const std::size_t n = world.robots.size();
  u.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& p = state.position[i];
    const double r = world.robots[i].radius;
    Vec2 a = Vec2::Zero();
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      a += apf::robot_attraction(c, p, state.position[j]);
      a += apf::robot_repulsion(c, p, r, i, state.position[j], world.robots[j].radius, j);
    }
    for (const Obstacle& o : world.obstacles) a += apf::obstacle_repulsion(c, p, r, o, world.goal.position);
    u[i] = finish(world, i, p, state.velocity[i], a);
  }
  if (clearances) *clearances = clearances_naive(world, state);
}

struct Controller::Impl {
  const World& world;
  std::vector<double> radius;
  detail::PointGrid robots;
  detail::ObstacleGrid obstacles;

  explicit Impl(const World& w) : world(w) {
    for (const Robot& r : w.robots) radius.push_back(r.radius);
    obstacles.build(w.obstacles, w.controller.obstacle_range + w.max_robot_radius());
  }
};

Controller::Controller(const World& world) : impl_(std::make_unique<Impl>(world)) {}
Controller::~Controller() = default;

void Controller::compute(const State& state, std::vector<Vec2>& u, Clearances* clearances) {
  const World& w = impl_->world;
  const ControllerParams& c = w.controller;
  const std::size_t n = w.robots.size();
  u.resize(n);
  // Any pair with clearance <= robot_range is within this centre distance.
  const double reach = c.robot_range + 2.0 * w.max_robot_radius();
  impl_->robots.build(state.position, impl_->radius, reach);
  const Vec2 sum = position_sum(state);
  const Vec2& goal = w.goal.position;
  double min_rr = std::numeric_limits<double>::infinity();
  double min_ro = std::numeric_limits<double>::infinity();

  const detail::PointGrid& grid = impl_->robots;
  const detail::ObstacleGrid& obstacles = impl_->obstacles;
  // u for the robot in grid slot `slot`; lowers the two minima to its own gaps.
  auto control = [&](std::size_t slot, double& min_rr_out, double& min_ro_out) {
    const std::size_t i = grid.id(slot);
    const Vec2 p = grid.position(slot);
    const double r = grid.radius(slot);
    Vec2 a = attraction_sum(c, sum, n, p);
    grid.for_each_near(slot, [&](std::size_t j, double xj, double yj, double rj) {
      const double dx = p.x() - xj, dy = p.y() - yj;
      const double d2 = dx * dx + dy * dy;
      const double lim = c.robot_range + r + rj;
      if (d2 > lim * lim) return;
      const double d = std::sqrt(d2);
      const double s = d - r - rj;
      min_rr_out = std::min(min_rr_out, s);
      const double mag = barrier(c.robot_repulsion, s, c.robot_range);
      if (d > 0) {
        a.x() += mag * (dx / d);
        a.y() += mag * (dy / d);
      } else {
        a.x() += i < j ? mag : -mag;
      }
    });
    obstacles.for_each_near(p, [&](std::size_t k) {
      const Obstacle& o = w.obstacles[k];
      Vec2 nrm;
      const double s = away(p, o.position, true, nrm) - r - o.radius;
      if (s > c.obstacle_range) return;
      min_ro_out = std::min(min_ro_out, s);
      a += obstacle_term(c, s, nrm, goal - p);
    });
    u[i] = finish(w, i, p, state.velocity[i], a);
  };

  const auto count = static_cast<std::int64_t>(n);
  if (count >= kParallelRobots) {
    // Every u_i depends on the snapshot alone and min is exact, so any thread count
    // gives the same bits.
#pragma omp parallel for schedule(static) reduction(min : min_rr, min_ro)
    for (std::int64_t slot = 0; slot < count; ++slot) control(static_cast<std::size_t>(slot), min_rr, min_ro);
  } else {
    // Small worlds stay on one thread: starting the team would cost more than it saves.
    for (std::size_t slot = 0; slot < n; ++slot) control(slot, min_rr, min_ro);
  }

  if (clearances) {
    // The grid saw every pair within range; only when none was in range is a full
    // search needed to know the smallest gap.
    clearances->robot_robot = min_rr <= c.robot_range ? min_rr : min_robot_gap(w, state);
    clearances->robot_obstacle = min_ro <= c.obstacle_range ? min_ro : min_obstacle_gap(w, state);
  }
}

}  // namespace formation
