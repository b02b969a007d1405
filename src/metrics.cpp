#include "metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace formation::detail {

double tracking_error(const State& s, const Reference& ref) {
  double sum = 0;
  for (std::size_t i = 0; i < ref.slots.size(); ++i) sum += (ref.slots[i] - s.position[i]).squaredNorm();
  return std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, ref.slots.size())));
}

Metrics::Metrics(const World& w)
    : w_(w),
      path_(w.robots.size(), 0.0),
      min_rr_(std::numeric_limits<double>::infinity()),
      min_ro_(std::numeric_limits<double>::infinity()) {}

bool Metrics::leader_at_goal(const State& s) const {
  return (s.position[w_.leader] - w_.goal.position).norm() <= w_.goal.tolerance;
}

void Metrics::observe(const StepView& v) {
  const State& s = v.state;
  if (!previous_.empty())  // the first state has no segment behind it
    for (std::size_t i = 0; i < path_.size(); ++i) path_[i] += (s.position[i] - previous_[i]).norm();
  previous_ = s.position;
  min_rr_ = std::min(min_rr_, v.clearances.robot_robot);
  min_ro_ = std::min(min_ro_, v.clearances.robot_obstacle);
  if (!time_to_goal_ && leader_at_goal(s)) time_to_goal_ = s.time;
  if (!v.shape_error) return;
  const double e = *v.shape_error, tol = w_.formation->formed_tolerance;
  ++states_;
  error_sum_ += e;
  error_last_ = e;
  tracking_last_ = *v.tracking_error;
  if (!formed_at_ && e <= tol) formed_at_ = s.time;
  if (!formed_at_) return;
  max_after_ = std::max(max_after_.value_or(0.0), e);
  if (v.recorded) recorded_max_ = std::max(recorded_max_.value_or(0.0), e);
  if (e > tol && !above_since_) above_since_ = s.time;
  if (e <= tol && above_since_) {
    reformed_.emplace_back(*above_since_, s.time - *above_since_);
    above_since_.reset();
  }
}

void Metrics::applied(const std::vector<Vec2>& u) {
  double sum = 0;
  for (const Vec2& a : u) sum += a.squaredNorm();
  effort_ += sum * w_.time.dt;
}

Summary Metrics::finish(const State& last, const std::vector<Contact>& contacts) const {
  Summary s;
  s.world = w_.name;
  s.controller = controller_type_name(w_.controller.type);
  s.steps = last.step;
  s.sim_time = last.time;
  s.dt = w_.time.dt;
  s.reached_goal = time_to_goal_.has_value();
  s.time_to_goal = time_to_goal_;
  s.final_goal_distance = (last.position[w_.leader] - w_.goal.position).norm();
  for (const Contact& c : contacts) (c.kind == ContactKind::RobotRobot ? s.contacts_robot_robot : s.contacts_robot_obstacle)++;
  if (w_.robots.size() >= 2) s.min_clearance_robot_robot = min_rr_;
  if (!w_.obstacles.empty()) s.min_clearance_robot_obstacle = min_ro_;
  for (std::size_t i = 0; i < w_.robots.size(); ++i) {
    s.path_length.emplace_back(w_.robots[i].name, path_[i]);
    s.path_length_total += path_[i];
  }
  if (w_.robots.size() >= 2) {
    double m = 0;
    for (std::size_t i = 0; i < w_.robots.size(); ++i)
      if (i != w_.leader) m = std::max(m, (last.position[i] - last.position[w_.leader]).norm());
    s.max_follower_distance = m;
  }
  s.control_effort = effort_;
  if (w_.formation) {
    FormationSummary f;
    f.shape = w_.formation->shape;
    f.formed_at = formed_at_;
    f.shape_error_final = error_last_;
    f.shape_error_max_after_formed = max_after_;
    f.shape_error_mean = states_ > 0 ? error_sum_ / static_cast<double>(states_) : 0;
    f.tracking_error_final = tracking_last_;
    f.reformed = reformed_;
    s.formation = f;
  }
  return s;
}

void evaluate_expectations(const World& w, const std::vector<Contact>& contacts, const Metrics& m, Summary& s) {
  s.expect_failures.clear();
  auto fmt = [](double v) {
    std::ostringstream o;
    o.precision(6);
    o << v;
    return o.str();
  };
  const Expect& x = w.expect;
  if (x.collision_free) {
    const std::int64_t n = s.contacts_robot_robot + s.contacts_robot_obstacle;
    if (*x.collision_free && n > 0) {
      const Contact& c = contacts.front();
      s.expect_failures.push_back("expected collision_free, but " + std::to_string(n) +
                                  " contact(s) began; the first: '" + w.robots[c.a].name + "' and '" + name_of_b(w, c) +
                                  "' at t=" + fmt(static_cast<double>(c.step) * w.time.dt) + " s");
    } else if (!*x.collision_free && n == 0) {
      s.expect_failures.push_back("expected a collision (collision_free: false), but no contact began");
    }
  }
  if (x.reach_goal_within) {
    const double limit = *x.reach_goal_within;
    if (!s.time_to_goal)
      s.expect_failures.push_back("expected the leader within " + fmt(w.goal.tolerance) + " m of the goal by t=" +
                                  fmt(limit) + " s, but it never got there (" + fmt(s.final_goal_distance) +
                                  " m away at the end)");
    else if (*s.time_to_goal > limit)
      s.expect_failures.push_back("expected the leader at the goal by t=" + fmt(limit) + " s, but it arrived at t=" +
                                  fmt(*s.time_to_goal) + " s");
  }
  if (x.formed_within) {
    const FormationSummary& f = *s.formation;
    if (!f.formed_at)
      s.expect_failures.push_back("expected the shape formed (error <= " + fmt(w.formation->formed_tolerance) +
                                  " m) by t=" + fmt(*x.formed_within) + " s, but it never formed (error " +
                                  fmt(f.shape_error_final) + " m at the end)");
    else if (*f.formed_at > *x.formed_within)
      s.expect_failures.push_back("expected the shape formed by t=" + fmt(*x.formed_within) + " s, but it formed at t=" +
                                  fmt(*f.formed_at) + " s");
  }
  if (x.shape_error_below) {
    const auto worst = m.recorded_max_after_formed();
    if (!worst)
      s.expect_failures.push_back("expected the shape error below " + fmt(*x.shape_error_below) +
                                  " m after forming, but the shape never formed");
    else if (!(*worst < *x.shape_error_below))
      s.expect_failures.push_back("expected the shape error below " + fmt(*x.shape_error_below) +
                                  " m after forming, but it reached " + fmt(*worst) + " m");
  }
  if (x.stalled) {
    if (*x.stalled && !s.stall)
      s.expect_failures.push_back("expected a stall (stalled: true), but the reference body never stalled");
    else if (!*x.stalled && s.stall)
      s.expect_failures.push_back("expected no stall, but the reference body stalled at t=" + fmt(s.stall->at) +
                                  " s at (" + fmt(s.stall->position.x()) + ", " + fmt(s.stall->position.y()) + ")");
  }
  s.expect_passed = s.expect_failures.empty();
}

}  // namespace formation::detail
