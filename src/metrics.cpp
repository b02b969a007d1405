#include "metrics.hpp"

#include <formation/shape.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace formation::detail {

double tracking_error(const State& s, const Reference& ref, const Team& team) {
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < ref.slots.size(); ++i)
    if (team.member[i]) {
      sum += (ref.slots[i] - s.position[i]).squaredNorm();
      ++count;
    }
  return std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, count)));
}

double member_shape_error(const State& s, const Team& team) {
  if (!team.faulted) return shape_error(s.position, team.slots);
  std::vector<Vec2> p, d;
  for (std::size_t i = 0; i < team.member.size(); ++i)
    if (team.member[i]) {
      p.push_back(s.position[i]);
      d.push_back(team.slots[i]);
    }
  return shape_error(p, d);
}

Metrics::Metrics(const World& w)
    : w_(w),
      path_(w.robots.size(), 0.0),
      min_rr_(std::numeric_limits<double>::infinity()),
      min_ro_(std::numeric_limits<double>::infinity()) {}

Vec2 Metrics::leader_position(const State& s, const Team& team) {
  return team.virtual_leader ? team.virtual_position : s.position[team.leader];
}

bool Metrics::leader_at_goal(const State& s, const Team& team, const Vec2& goal) const {
  return (leader_position(s, team) - goal).norm() <= w_.goal.tolerance;
}

void Metrics::event(const EventRecord& e) {
  EventSummary x;
  x.at = e.t;
  x.event = e.event;
  x.subject = e.subject;
  x.detail = e.detail;
  pending_.push_back(events_.size());
  events_.push_back(x);
}

std::vector<std::size_t> Metrics::take_recovered() {
  std::vector<std::size_t> out;
  out.swap(recovered_now_);
  return out;
}

void Metrics::observe(const StepView& v) {
  const State& s = v.state;
  if (!previous_.empty())  // the first state has no segment behind it
    for (std::size_t i = 0; i < path_.size(); ++i) path_[i] += (s.position[i] - previous_[i]).norm();
  previous_ = s.position;
  min_rr_ = std::min(min_rr_, v.clearances.robot_robot);
  min_ro_ = std::min(min_ro_, v.clearances.robot_obstacle);
  if (!time_to_goal_ && leader_at_goal(s, v.team, v.goal)) time_to_goal_ = s.time;
  leader_last_ = leader_position(s, v.team);
  last_time_ = s.time;
  if (v.network) {
    const NetworkStats& n = *v.network;
    net_.lambda2_min = net_seen_ ? std::min(net_.lambda2_min, n.lambda2) : n.lambda2;
    net_.components_max = std::max(net_.components_max, n.components);
    net_seen_ = true;
    if (n.components > 1 && !apart_since_) {
      apart_since_ = s.time;
      if (!net_.first_disconnected_at) net_.first_disconnected_at = s.time;
    }
    if (n.components <= 1 && apart_since_) {
      net_.longest_disconnected = std::max(net_.longest_disconnected, s.time - *apart_since_);
      apart_since_.reset();
    }
  }
  goal_last_ = v.goal;
  if (v.last) {
    followers_last_.clear();
    for (std::size_t i = 0; i < v.team.member.size(); ++i)
      if (v.team.member[i] && !v.team.leads(i)) followers_last_.push_back(i);
  }
  if (!v.shape_error) {
    pending_.clear();
    return;
  }
  const double e = *v.shape_error, tol = w_.formation->formed_tolerance;
  std::size_t kept = 0;
  for (std::size_t k : pending_) {
    EventSummary& x = events_[k];
    x.worst_shape_error = std::max(x.worst_shape_error.value_or(0.0), e);
    if (e <= tol) {
      x.recovered_at = s.time;
      recovered_now_.push_back(k);
    } else {
      pending_[kept++] = k;
    }
  }
  pending_.resize(kept);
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
  s.controller = controller_name(w_.controller);
  s.steps = last.step;
  s.sim_time = last.time;
  s.dt = w_.time.dt;
  s.reached_goal = time_to_goal_.has_value();
  s.time_to_goal = time_to_goal_;
  s.final_goal_distance = (leader_last_ - goal_last_).norm();
  s.at_goal_at_end = s.final_goal_distance <= w_.goal.tolerance;
  for (const Contact& c : contacts) (c.kind == ContactKind::RobotRobot ? s.contacts_robot_robot : s.contacts_robot_obstacle)++;
  if (w_.robots.size() >= 2) s.min_clearance_robot_robot = min_rr_;
  if (!w_.obstacles.empty()) s.min_clearance_robot_obstacle = min_ro_;
  for (std::size_t i = 0; i < w_.robots.size(); ++i) {
    s.path_length.emplace_back(w_.robots[i].name, path_[i]);
    s.path_length_total += path_[i];
  }
  if (w_.robots.size() >= 2) {
    double m = 0;
    for (std::size_t i : followers_last_) m = std::max(m, (last.position[i] - leader_last_).norm());
    s.max_follower_distance = m;
  }
  s.control_effort = effort_;
  s.events = events_;
  s.network = net_;
  s.network.connected_at_end = !apart_since_;
  if (apart_since_) s.network.longest_disconnected = std::max(s.network.longest_disconnected, last_time_ - *apart_since_);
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
  s.expect_failed.clear();
  // One message per failure; each failing key named once, in the block's order.
  auto failed = [&s](const char* key, const std::string& message) {
    s.expect_failures.push_back(message);
    if (s.expect_failed.empty() || s.expect_failed.back() != key) s.expect_failed.push_back(key);
  };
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
      failed("collision_free", "expected collision_free, but " + std::to_string(n) +
                                  " contact(s) began; the first: '" + w.robots[c.a].name + "' and '" + name_of_b(w, c) +
                                  "' at t=" + fmt(static_cast<double>(c.step) * w.time.dt) + " s");
    } else if (!*x.collision_free && n == 0) {
      failed("collision_free", "expected a collision (collision_free: false), but no contact began");
    }
  }
  // The leader's arrival by `limit`, s, for reach_goal_within and touch_goal_within.
  auto arrived_by = [&](const char* key, double limit) {
    if (!s.time_to_goal) {
      failed(key, "expected the leader within " + fmt(w.goal.tolerance) + " m of the goal by t=" + fmt(limit) +
                      " s, but it never got there (" + fmt(s.final_goal_distance) + " m away at the end)");
      return false;
    }
    if (*s.time_to_goal > limit) {
      failed(key, "expected the leader at the goal by t=" + fmt(limit) + " s, but it arrived at t=" +
                      fmt(*s.time_to_goal) + " s");
      return false;
    }
    return true;
  };
  if (x.reach_goal_within && arrived_by("reach_goal_within", *x.reach_goal_within) && !s.at_goal_at_end)
    failed("reach_goal_within", "expected the leader at the goal by t=" + fmt(*x.reach_goal_within) +
                                    " s and there at the end, but it reached it at t=" + fmt(*s.time_to_goal) +
                                    " s and left: " + fmt(s.final_goal_distance) +
                                    " m away at the end (touch_goal_within asks only for the touch)");
  if (x.touch_goal_within) arrived_by("touch_goal_within", *x.touch_goal_within);
  if (x.formed_within) {
    const FormationSummary& f = *s.formation;
    if (!f.formed_at)
      failed("formed_within", "expected the shape formed (error <= " + fmt(w.formation->formed_tolerance) +
                                  " m) by t=" + fmt(*x.formed_within) + " s, but it never formed (error " +
                                  fmt(f.shape_error_final) + " m at the end)");
    else if (*f.formed_at > *x.formed_within)
      failed("formed_within", "expected the shape formed by t=" + fmt(*x.formed_within) + " s, but it formed at t=" +
                                  fmt(*f.formed_at) + " s");
  }
  if (x.shape_error_below) {
    const auto worst = m.recorded_max_after_formed();
    if (!worst)
      failed("shape_error_below", "expected the shape error below " + fmt(*x.shape_error_below) +
                                  " m after forming, but the shape never formed");
    else if (!(*worst < *x.shape_error_below))
      failed("shape_error_below", "expected the shape error below " + fmt(*x.shape_error_below) +
                                  " m after forming, but it reached " + fmt(*worst) + " m");
  }
  if (x.recovered_within)
    for (const EventSummary& e : s.events) {
      if (e.event != "fail") continue;
      if (!e.recovered_at)
        failed("recovered_within", "expected the shape back within " + fmt(w.formation->formed_tolerance) + " m by " +
                                    fmt(*x.recovered_within) + " s after '" + e.subject + "' failed at t=" + fmt(e.at) +
                                    " s, but it never recovered (worst error " + fmt(e.worst_shape_error.value_or(0)) + " m)");
      else if (*e.recovered_at - e.at > *x.recovered_within + 1e-9)
        failed("recovered_within", "expected the shape back within " + fmt(*x.recovered_within) + " s after '" +
                                    e.subject + "' failed at t=" + fmt(e.at) + " s, but it took " +
                                    fmt(*e.recovered_at - e.at) + " s");
    }
  if (x.connected) {
    const NetworkSummary& n = s.network;
    if (*x.connected && n.first_disconnected_at)
      failed("connected", "expected the communication graph connected, but it split into " +
                                  std::to_string(n.components_max) + " components at t=" + fmt(*n.first_disconnected_at) +
                                  " s (for " + fmt(n.longest_disconnected) + " s at the longest)");
    else if (!*x.connected && !n.first_disconnected_at)
      failed("connected", "expected the communication graph to split (connected: false), but it stayed connected");
  }
  if (x.stalled) {
    if (*x.stalled && !s.stall)
      failed("stalled", "expected a stall (stalled: true), but the reference body never stalled");
    else if (!*x.stalled && s.stall)
      failed("stalled", "expected no stall, but the reference body stalled at t=" + fmt(s.stall->at) +
                                  " s at (" + fmt(s.stall->position.x()) + ", " + fmt(s.stall->position.y()) + ")");
  }
  if (x.leader_after) {
    const std::string& who = s.leader_at_end;
    if (who != *x.leader_after)
      failed("leader_after", "expected '" + *x.leader_after + "' to lead at the end, but '" + who + "' did");
  }
  if (x.connected_at_end && *x.connected_at_end != s.network.connected_at_end)
    failed("connected_at_end", *x.connected_at_end
                                    ? "expected the communication graph connected at the end, but it was split into components"
                                    : "expected the communication graph split at the end, but it was connected");
  if (x.formed_at_end) {
    const double e = s.formation->shape_error_final;
    const bool formed = e <= w.formation->formed_tolerance;
    if (formed != *x.formed_at_end)
      failed("formed_at_end", std::string(*x.formed_at_end ? "expected the shape formed" : "expected the shape not formed") +
                                  " at the end (error <= " + fmt(w.formation->formed_tolerance) + " m), but the error was " +
                                  fmt(e) + " m");
  }
  if (x.formed_after) {
    const FormationSummary& f = *s.formation;
    if (f.formed_at && *f.formed_at < *x.formed_after)
      failed("formed_after", "expected the shape to form no earlier than t=" + fmt(*x.formed_after) +
                                  " s, but it formed at t=" + fmt(*f.formed_at) + " s");
  }
  if (x.goal_distance_below && !(s.final_goal_distance < *x.goal_distance_below))
    failed("goal_distance_below", "expected the leader to end within " + fmt(*x.goal_distance_below) +
                                " m of the goal, but it ended " + fmt(s.final_goal_distance) + " m away");
  if (x.follower_distance_below && !(s.max_follower_distance.value_or(0) < *x.follower_distance_below))
    failed("follower_distance_below", "expected every follower to end within " + fmt(*x.follower_distance_below) +
                                " m of the leader, but one ended " + fmt(s.max_follower_distance.value_or(0)) + " m away");
  if (x.contacts_at_most) {
    const std::int64_t n = s.contacts_robot_robot + s.contacts_robot_obstacle;
    if (n > *x.contacts_at_most)
      failed("contacts_at_most", "expected at most " + std::to_string(*x.contacts_at_most) + " contact(s), but " +
                                  std::to_string(n) + " began");
  }
  s.expect_passed = s.expect_failures.empty();
}

}  // namespace formation::detail
