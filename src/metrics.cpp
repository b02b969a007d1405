#include "metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace formation::detail {

Metrics::Metrics(const World& w)
    : w_(w),
      path_(w.robots.size(), 0.0),
      min_rr_(std::numeric_limits<double>::infinity()),
      min_ro_(std::numeric_limits<double>::infinity()) {}

bool Metrics::leader_at_goal(const State& s) const {
  return (s.position[w_.leader] - w_.goal.position).norm() <= w_.goal.tolerance;
}

void Metrics::observe(const State& s, const Clearances& c) {
  if (!previous_.empty())  // the first state has no segment behind it
    for (std::size_t i = 0; i < path_.size(); ++i) path_[i] += (s.position[i] - previous_[i]).norm();
  previous_ = s.position;
  min_rr_ = std::min(min_rr_, c.robot_robot);
  min_ro_ = std::min(min_ro_, c.robot_obstacle);
  if (!time_to_goal_ && leader_at_goal(s)) time_to_goal_ = s.time;
}

void Metrics::applied(const std::vector<Vec2>& u) {
  double sum = 0;
  for (const Vec2& a : u) sum += a.squaredNorm();
  effort_ += sum * w_.time.dt;
}

Summary Metrics::finish(const State& last, const std::vector<Contact>& contacts) const {
  Summary s;
  s.world = w_.name;
  s.steps = last.step;
  s.sim_time = last.time;
  s.dt = w_.time.dt;
  s.reached_goal = time_to_goal_.has_value();
  s.time_to_goal = time_to_goal_;
  s.final_goal_distance = (last.position[w_.leader] - w_.goal.position).norm();
  for (const Contact& c : contacts) (c.kind == ContactKind::RobotRobot ? s.contacts_robot_robot : s.contacts_robot_obstacle)++;
  if (w_.robots.size() >= 2) s.min_clearance_robot_robot = min_rr_;
  if (!w_.obstacles.empty()) s.min_clearance_robot_obstacle = min_ro_;
  for (std::size_t i = 0; i < w_.robots.size(); ++i) s.path_length.emplace_back(w_.robots[i].name, path_[i]);
  if (w_.robots.size() >= 2) {
    double m = 0;
    for (std::size_t i = 0; i < w_.robots.size(); ++i)
      if (i != w_.leader) m = std::max(m, (last.position[i] - last.position[w_.leader]).norm());
    s.max_follower_distance = m;
  }
  s.control_effort = effort_;
  return s;
}

void evaluate_expectations(const World& w, const std::vector<Contact>& contacts, Summary& s) {
  s.expect_failures.clear();
  auto fmt = [](double v) {
    std::ostringstream o;
    o.precision(6);
    o << v;
    return o.str();
  };
  if (w.expect.collision_free) {
    const std::int64_t n = s.contacts_robot_robot + s.contacts_robot_obstacle;
    if (*w.expect.collision_free && n > 0) {
      const Contact& c = contacts.front();
      s.expect_failures.push_back("expected collision_free, but " + std::to_string(n) +
                                  " contact(s) began; the first: '" + w.robots[c.a].name + "' and '" + name_of_b(w, c) +
                                  "' at t=" + fmt(static_cast<double>(c.step) * w.time.dt) + " s");
    } else if (!*w.expect.collision_free && n == 0) {
      s.expect_failures.push_back("expected a collision (collision_free: false), but no contact began");
    }
  }
  if (w.expect.reach_goal_within) {
    const double limit = *w.expect.reach_goal_within;
    if (!s.time_to_goal)
      s.expect_failures.push_back("expected the leader within " + fmt(w.goal.tolerance) + " m of the goal by t=" +
                                  fmt(limit) + " s, but it never got there (" + fmt(s.final_goal_distance) +
                                  " m away at the end)");
    else if (*s.time_to_goal > limit)
      s.expect_failures.push_back("expected the leader at the goal by t=" + fmt(limit) + " s, but it arrived at t=" +
                                  fmt(*s.time_to_goal) + " s");
  }
  s.expect_passed = s.expect_failures.empty();
}

}  // namespace formation::detail
