#include <formation/controller.hpp>

#include "../geometry/capsule.hpp"
#include "terms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace formation {

using detail::away;
using detail::barrier;
using detail::barrier_potential;
using detail::obstacle_term;

namespace apf {

Vec2 robot_attraction(const ControllerParams& c, const Vec2& p_i, const Vec2& p_j) {
  return c.robot_attraction * (p_j - p_i);
}

double robot_attraction_potential(const ControllerParams& c, const Vec2& p_i, const Vec2& p_j) {
  return detail::shared::attraction_potential(c.robot_attraction, (p_i - p_j).squaredNorm());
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
                        const Obstacle& o, const Vec2& goal, const OccupancyMap* map) {
  const detail::Near nr = detail::nearest(map, o, o.position, p_i, r_i);
  if (nr.s > c.obstacle_range) return Vec2::Zero();
  return obstacle_term(c, nr.s, nr.n, goal - p_i);
}

double obstacle_potential(const ControllerParams& c, const Vec2& p_i, double r_i,
                          const Obstacle& o, const Vec2& goal, const OccupancyMap* map) {
  const double s = o.disc() ? (p_i - o.position).norm() - r_i - o.radius : detail::nearest(map, o, o.position, p_i, r_i).s;
  return detail::shared::obstacle_potential(c.obstacle_repulsion, s, c.obstacle_range, (goal - p_i).norm(), c.sigma);
}

Vec2 goal_attraction(const ControllerParams& c, const Vec2& p_leader, const Vec2& goal) {
  return c.goal_gain * (goal - p_leader);
}

double goal_potential(const ControllerParams& c, const Vec2& p_leader, const Vec2& goal) {
  return detail::shared::attraction_potential(c.goal_gain, (p_leader - goal).squaredNorm());
}

Vec2 saturate(const ControllerParams& c, const Vec2& a_in, const Vec2& v, double h) {
  Vec2 a = a_in;
  const double na = a.norm();
  if (na > c.max_accel) a *= c.max_accel / na;
  const Vec2 w = v + h * a;
  const double nw = w.norm();
  if (nw > c.max_speed) a = (w * (c.max_speed / nw) - v) / h;
  return a;
}

}  // namespace apf

namespace {

// Calls f(o) for every obstacle in the world in `state`, where it is then (a static one
// as the world has it; a dynamic one, if present, at its place in the state).
template <class F>
void for_each_obstacle_now(const World& world, const State& state, F&& f) {
  for (std::size_t k = 0; k < world.obstacles.size(); ++k) {
    if (!world.obstacles[k].dynamic) {
      f(world.obstacles[k]);
    } else if (state.has_obstacle(k)) {
      Obstacle o = world.obstacles[k];
      o.position = state.obstacle_at(world, k);
      f(o);
    }
  }
}

}  // namespace

double potential(const World& world, const State& state, std::size_t i, const Vec2& at) {
  return potential(world, state, Team::whole(world.robots.size(), world.leader), world.goal.position, i, at);
}

double potential(const World& world, const State& state, const Team& team, const Vec2& goal, std::size_t i,
                 const Vec2& at, const std::vector<Obstacle>& escapes) {
  const ControllerParams& c = world.controller;
  const double r_i = world.robots[i].radius;
  double u = 0;
  for (std::size_t j = 0; j < world.robots.size(); ++j) {
    if (j == i) continue;
    if (!team.faulted || team.member[j]) u += apf::robot_attraction_potential(c, at, state.position[j]);
    if (state.is_present(j))
      u += apf::robot_repulsion_potential(c, at, r_i, state.position[j], world.robots[j].radius);
  }
  if (team.virtual_leader) u += apf::robot_attraction_potential(c, at, team.virtual_position);
  for_each_obstacle_now(world, state, [&](const Obstacle& o) { u += apf::obstacle_potential(c, at, r_i, o, goal, detail::map_of(world)); });
  if (team.leads(i)) u += apf::goal_potential(c, at, goal);
  for (const Obstacle& o : escapes)
    u += barrier_potential(world.stall.obstacle_repulsion, (at - o.position).norm() - r_i - o.radius,
                           world.stall.obstacle_range);
  return u;
}

void compute_controls_naive(const World& world, const State& state, std::vector<Vec2>& u) {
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
    for_each_obstacle_now(world, state, [&](const Obstacle& o) { a += apf::obstacle_repulsion(c, p, r, o, world.goal.position, detail::map_of(world)); });
    if (i == world.leader) a += apf::goal_attraction(c, p, world.goal.position);
    a -= c.damping * state.velocity[i];
    u[i] = apf::saturate(c, a, state.velocity[i], world.time.dt);
  }
}

}  // namespace formation
