// The parts every strategy shares: the controller base, faults, succession and the
// re-formed shape (docs/faults.md).
#include <formation/controller.hpp>

#include "../geometry/assignment.hpp"
#include "../plan/path.hpp"
#include "network.hpp"
#include "sensing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace formation {

std::vector<std::size_t> Team::members() const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < member.size(); ++i)
    if (member[i]) out.push_back(i);
  return out;
}

Team Team::whole(std::size_t robots, std::size_t leader) {
  Team t;
  t.member.assign(robots, 1);
  t.mode.assign(robots, FailMode::Stop);
  t.count = robots;
  t.leader = leader;
  return t;
}

Controller::Controller(const World& world)
    : world_(world), name_(controller_name(world.controller)), sensing_(std::make_unique<detail::Sensing>(world)), goal_(world.goal.position),
      target_(world.goal.position) {
  const std::size_t n = world.robots.size();
  team_ = Team::whole(n, world.leader);
  team_.slots = world.formation ? world.formation->slots : std::vector<Vec2>(n, Vec2::Zero());
  // A plan always gives a path, if only start -> goal when the line between is clear.
  if (!world.goal.waypoints.empty() || world.plan) path_ = std::make_unique<detail::PathFollower>();
}

Controller::~Controller() = default;

void Controller::set_goal(const Vec2& goal) {
  // An escape's aim is a goal away from the target; back on the target, the escape is over.
  if (goal_ != target_ && goal == target_) resume_ = true;
  goal_ = goal;
}

void Controller::move_goal(const Vec2& goal) {
  goal_ = goal;
  target_ = goal;
  if (path_ && path_->started()) path_->reset(path_at_, path_->ahead(), goal);
}

void Controller::set_path(const Vec2& start, const std::vector<Vec2>& waypoints) {
  if (!path_) path_ = std::make_unique<detail::PathFollower>();
  path_->reset(start, waypoints, target_);
  path_at_ = start;
}

const std::vector<Vec2>& Controller::path() const {
  static const std::vector<Vec2> none;
  return path_ ? path_->vertices() : none;
}

void Controller::follow_path(const State& s) {
  carrot_.reset();
  if (!path_) return;
  const Vec2 p = path_point(s);
  if (!path_->started()) path_->reset(p, world_.goal.waypoints, target_);
  path_at_ = p;
  if (goal_ != target_) return;  // an escape steers
  if (resume_) {
    path_->resume(p);
    resume_ = false;
  } else {
    path_->advance(p, world_.goal.lookahead + world_.controller.max_speed * world_.time.dt);
  }
  // On the last lookahead the carrot is the goal, and the term is the plain one.
  const double ahead = path_->progress() + world_.goal.lookahead;
  if (ahead < path_->total()) carrot_ = path_->at(ahead);
}

Vec2 Controller::goal_vector(const Vec2& p) const {
  if (!carrot_) return goal_ - p;
  const Vec2 d = *carrot_ - p;
  const double n = d.norm();
  if (!(n > 0)) return goal_ - p;
  return ((path_->total() - path_->progress()) / n) * d;  // R, the path length left
}

void Controller::set_sensing(std::size_t i, const SensingSpec& spec) { sensing_->set(i, spec); }

void Controller::set_link(std::size_t a, std::size_t b, bool up) {
  if (!network_) network_ = std::make_unique<detail::Network>(world_, listens() == Listens::Leader);
  network_->set_link(a, b, up);
  const std::pair<std::size_t, std::size_t> key(std::min(a, b), std::max(a, b));
  auto& cut = team_.cut_links;
  const auto it = std::lower_bound(cut.begin(), cut.end(), key);
  if (up && it != cut.end() && *it == key) cut.erase(it);
  if (!up && (it == cut.end() || *it != key)) cut.insert(it, key);
}

NetworkStats Controller::network_stats(const State& state) const {
  if (!network_) return detail::Network(world_, false).stats(state, team_);
  return network_->stats(state, team_);
}

Vec2 Controller::virtual_leader_command(const Vec2& p, const Vec2& v) const {
  const ControllerParams& c = world_.controller;
  return c.goal_gain * goal_vector(p) - c.damping * v;
}

void Controller::compute(const State& state, std::vector<Vec2>& u) {
  const ControllerParams& c = world_.controller;
  const double h = world_.time.dt;
  if (!network_) network_ = std::make_unique<detail::Network>(world_, listens() == Listens::Leader);
  listening_ = network_->modelled() && listens() != Listens::Nothing;
  // The leader broadcasts the heading of the last reference (before the first: the goal's direction).
  if (listening_) network_->exchange(state, team_, reference_.slots.empty() ? first_heading(state) : reference_.theta);
  sensing_->update(state);
  follow_path(state);
  commands(state, u);
  if (team_.faulted)
    for (std::size_t i = 0; i < u.size(); ++i) {
      if (member(i)) continue;
      const Vec2& v = state.velocity[i];
      u[i] = team_.mode[i] == FailMode::Stop && state.is_present(i) ? apf::saturate(c, -v / h, v, h) : Vec2::Zero();
    }
  if (team_.virtual_leader) {
    // Semi-implicit Euler, as Box2D moves a robot under the same law.
    Vec2& p = team_.virtual_position;
    Vec2& v = team_.virtual_velocity;
    v += h * apf::saturate(c, virtual_leader_command(p, v), v, h);
    p += h * v;
  }
}

double Controller::first_heading(const State& s) const {
  if (!world_.formation) return 0;
  HeadingFilter f(*world_.formation);
  f.reset(leader_position(s), goal_);
  return f.theta();
}

std::size_t Controller::fail(std::size_t i, FailMode mode, const State& s) {
  Team& t = team_;
  if (i >= t.member.size() || !t.member[i]) return SIZE_MAX;
  const bool leader_failed = t.leads(i);
  t.member[i] = 0;
  t.mode[i] = mode;
  t.count -= 1;
  t.faulted = true;
  std::size_t successor = SIZE_MAX;
  const std::size_t n = t.member.size();
  if (leader_failed && t.count > 0) {
    switch (world_.succession) {
      case Succession::NextInOrder:
        for (std::size_t k = 1; k < n && successor == SIZE_MAX; ++k)
          if (t.member[(i + k) % n]) successor = (i + k) % n;
        break;
      case Succession::NearestToGoal: {
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t j = 0; j < n; ++j)
          if (t.member[j] && (s.position[j] - goal_).squaredNorm() < best) {
            best = (s.position[j] - goal_).squaredNorm();
            successor = j;
          }
        break;
      }
      case Succession::Virtual:
        t.virtual_leader = true;
        t.virtual_position = s.position[i];
        t.virtual_velocity = s.velocity[i];
        reference_.virtual_body = true;
        break;
    }
    if (successor != SIZE_MAX) t.leader = successor;
  }
  reform(s);
  return successor;
}

void Controller::reform(const State& s) {
  Team& t = team_;
  const std::size_t n = t.member.size();
  if (!world_.formation) return;
  const FormationSpec& f = *world_.formation;
  // The followers (members that do not lead) and the slot set: the leader's (0, 0) first.
  std::vector<std::size_t> followers;
  for (std::size_t j = 0; j < n; ++j)
    if (t.member[j] && !t.leads(j)) followers.push_back(j);
  const bool led = t.virtual_leader || (t.count > 0 && t.member[t.leader]);
  std::vector<Vec2> d;
  if (f.shape == "offsets") {
    d.push_back(Vec2::Zero());
    for (std::size_t j : followers) d.push_back(t.slots[j]);
  } else {
    d = generated_slots(f.shape, followers.size() + 1, f.spacing);
  }
  for (std::size_t j = 0; j < n; ++j)
    if (!t.member[j]) t.slots[j] = Vec2::Zero();
  if (led && !t.virtual_leader) t.slots[t.leader] = Vec2::Zero();
  // Cost of follower a on slot k + 1: the squared distance to where that slot lies now,
  // placed as the last reference placed the slots (about the reference body, or about
  // the members' centroid for behavior's unit_center).
  const bool centered = world_.controller.type == ControllerType::Behavior &&
                        world_.controller.strategy.reference == BehaviorReference::UnitCenter;
  Vec2 anchor = reference_.slots.empty() ? leader_position(s) : reference_.position;
  Vec2 dbar = Vec2::Zero();
  if (centered && t.count > 0) {
    anchor = Vec2::Zero();
    for (std::size_t j = 0; j < n; ++j)
      if (t.member[j]) anchor += s.position[j];
    anchor /= static_cast<double>(t.count);
    for (const Vec2& dk : d) dbar += dk;
    dbar /= static_cast<double>(d.size());
  }
  const std::size_t m = followers.size();
  std::vector<double> cost(m * m);
  for (std::size_t a = 0; a < m; ++a)
    for (std::size_t k = 0; k < m; ++k)
      cost[a * m + k] = (s.position[followers[a]] - anchor - rotate(reference_.theta, d[k + 1] - dbar)).squaredNorm();
  const std::vector<std::size_t> to =
      m <= kExactAssignment ? detail::min_cost_assignment(cost, m) : detail::greedy_assignment(cost, m);
  for (std::size_t a = 0; a < m; ++a) t.slots[followers[a]] = d[to[a] + 1];
}

}  // namespace formation
