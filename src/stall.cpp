#include "stall.hpp"

#include <formation/shape.hpp>

#include "output.hpp"

#include <algorithm>
#include <limits>
#include <cmath>
#include <string>

namespace formation::detail {

namespace {
// random_walk: a detour leg is split into pieces of at most this, m, and a waypoint
// within this of the reference body (or the goal's tolerance, if larger) counts as reached.
constexpr double kLeg = 4.0, kNear = 1.5;
constexpr double kQuarterTurn = 1.5707963267948966;  // pi / 2, rad
}  // namespace

std::vector<Disc> StallMonitor::discs(const State& s) const {
  std::vector<Disc> out;
  for (std::size_t k = 0; k < w_.obstacles.size(); ++k)
    if (s.has_obstacle(k)) {
      const Obstacle& o = w_.obstacles[k];
      const Vec2 at = s.obstacle_at(w_, k);
      if (o.disc() || o.capsules.empty()) out.push_back({at, o.radius});
      // A shape as its capsules (docs/rooms.md): the escape reasons about surfaces.
      else
        for (const Capsule& c : o.capsules) out.push_back({Vec2(at + c.a), c.radius, true, Vec2(at + c.b)});
    }
  return out;
}

bool StallMonitor::within_own_discs(const Vec2& p, double r) const {
  const std::vector<Obstacle>& own = c_.virtual_obstacles();
  return std::any_of(own.begin(), own.end(), [&](const Obstacle& o) {
    return clearance(p, Disc{o.position, o.radius}) - r <= w_.stall.obstacle_range;
  });
}

bool StallMonitor::follower(const State& s, std::size_t i) const {
  const Team& team = c_.team();
  return team.member[i] && !team.leads(i) && s.is_present(i);
}

bool StallMonitor::member_held_by_own_discs(const State& s) const {
  for (std::size_t i = 0; i < w_.robots.size(); ++i)
    if (follower(s, i) && within_own_discs(s.position[i], w_.robots[i].radius)) return true;
  return false;
}

void StallMonitor::record_stall(const State& s, const std::string& who, const Vec2& at,
                                std::vector<EventRecord>& records) {
  std::string d = "position_x=";
  append_number(d, at.x());
  d += " position_y=";
  append_number(d, at.y());
  records.push_back(EventRecord{s.step, s.time, "stall", who, d});
}

void StallMonitor::observe(const State& s, const Reference& ref, std::vector<EventRecord>& records) {
  const StallSpec& st = w_.stall;
  const double to_goal = (ref.position - goal_).norm();
  // Once the reference body has reached the goal, no escape starts: a slow approach that
  // settles just outside the tolerance is the end of the task, not a trap.
  reached_ = reached_ || to_goal <= w_.goal.tolerance;
  holding_ = false;
  if (leg_until_) walk(s, ref);
  // The virtual discs go once the reference body is out of every disc's reach and nearer
  // the goal, by a disc's radius, than where the trap held it (or at the goal).
  // So do they once it is nearer the goal than any part of the trap the disc fills.
  if (!c_.virtual_obstacles().empty() && episode_goal_distance_) {
    const bool away = !within_own_discs(ref.position, w_.robots[w_.leader].radius);
    bool past = false;
    if (filling_) {
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t k : trap_.members) nearest = std::min(nearest, clearance(goal_, trap_discs_[k]));
      past = to_goal < nearest;
    }
    // Not while a member is still held: a follower within reach of a disc (the disc that
    // fills the trap covers it) is being pushed out, and would fall back into the trap.
    // For at most 12 stall.time: a follower that rests against a disc is not held.
    const bool done = reached_ || past || (away && to_goal < *episode_goal_distance_ - st.obstacle_radius);
    if (!done) discs_due_.reset();
    else if (!discs_due_) discs_due_ = s.time;
    if (done && (!member_held_by_own_discs(s) || s.time - *discs_due_ >= 12 * st.time)) {
      c_.clear_virtual_obstacles();
      episode_goal_distance_.reset();
      filling_ = false;
      discs_due_.reset();
    }
  }
  // Holding at a waypoint for the followers is no stall.
  const bool slow = ref.velocity.norm() < st.speed && to_goal > w_.goal.tolerance && !holding_;
  if (!slow) {
    slow_since_.reset();
    return;
  }
  if (!slow_since_) slow_since_ = s.time;
  // Half a step of slack: times are step * dt, so t - since may round below a whole t_stall.
  if (s.time - *slow_since_ + 0.5 * w_.time.dt < st.time) return;
  // A stall the escape's own discs cause is the same trap still: not counted again.
  const bool own = within_own_discs(ref.position, w_.robots[w_.leader].radius);
  if (!own) {
    ++stalls_;
    const Team& team = c_.team();
    record_stall(s, ref.virtual_body || team.virtual_leader ? std::string("reference") : w_.robots[team.leader].name,
                 ref.position, records);
  }
  if (!report_) report_ = StallReport{s.time, ref.position, 0, 0};
  slow_since_ = s.time;  // a further stall needs another t_stall from here
  if (st.escape != Escape::None && escapes_ < st.max_escapes && !reached_) escape(s, ref, own);
  report_->stalls = stalls_;
  report_->escapes = escapes_;
}

void StallMonitor::watch_members(const State& s, const Reference& ref, const Team& team, double shape_error,
                                 std::vector<EventRecord>& records) {
  if (!w_.formation) return;
  const std::size_t n = w_.robots.size();
  if (member_slow_since_.size() != n) {
    member_slow_since_.assign(n, std::nullopt);
    member_stalled_.assign(n, 0);
  }
  const bool unformed = shape_error > w_.formation->formed_tolerance;
  const StallSpec& st = w_.stall;
  for (std::size_t i = 0; i < n; ++i) {
    // The reference body has its own test (observe); a failed robot is not watched.
    const bool reference = !ref.virtual_body && team.leads(i);
    const bool watched = team.member[i] && !reference && s.is_present(i);
    // A follower that waits at its slot for the others is not held: it must be away from
    // it too (under `distance`, which forms up to a reflection, every robot may be away
    // from its slot while unformed, and then E alone decides).
    const bool away = i >= ref.slots.size() || (s.position[i] - ref.slots[i]).norm() > w_.formation->formed_tolerance;
    if (!watched || !unformed || !away || !(s.velocity[i].norm() < st.speed)) {
      member_slow_since_[i].reset();
      member_stalled_[i] = 0;
      continue;
    }
    if (!member_slow_since_[i]) member_slow_since_[i] = s.time;
    if (member_stalled_[i] || s.time - *member_slow_since_[i] + 0.5 * w_.time.dt < st.time) continue;
    member_stalled_[i] = 1;
    robot_stalls_.push_back(RobotStall{w_.robots[i].name, s.time, s.position[i]});
    record_stall(s, w_.robots[i].name, s.position[i], records);
  }
}

void StallMonitor::escape(const State& s, const Reference& ref, bool own) {
  const StallSpec& st = w_.stall;
  ++escapes_;
  if (st.escape == Escape::VirtualObstacle) {
    place_disc(s, ref, own);
    return;
  }
  // random_walk. One draw per escape from the seed's escape stream: the side the detour
  // goes round, or, with no trap to go round, the direction of a plain detour.
  const double a = rng_.angle();
  const int side = a < 3.14159265358979323846 ? 1 : -1;
  const double r = w_.max_robot_radius();
  find(s, ref);
  const double clear = r + w_.controller.obstacle_range + 1.0;
  plan_ = plan_detour(trap_discs_, trap_, ref.position, goal_, clear, r + 0.25, kLeg, side, w_.arena, r + 0.5);
  if (plan_.empty()) {
    trap_ = Trap{};
    plan_ = {ref.position + st.walk_distance * Vec2(std::cos(a), std::sin(a))};
  }
  leg_ = 0;
  // The last waypoint of the way out of the trap (those after it go round it).
  exit_end_ = 0;
  while (exit_end_ + 1 < plan_.size() && (plan_[exit_end_] - trap_.centre).norm() < trap_.radius + clear - 1e-9) ++exit_end_;
  best_gap_ = (ref.position - plan_[0]).norm();
  leg_until_ = s.time + st.walk_time;
  walk(s, ref);
}

void StallMonitor::walk(const State& s, const Reference& ref) {
  const Vec2& p = ref.position;
  // At the goal, or walk_time without getting nearer the waypoint: the detour is over (a
  // new stall starts another).
  if (reached_ || s.time >= *leg_until_) {
    end_walk();
    return;
  }
  const double gap = (p - plan_[leg_]).norm();
  if (gap < best_gap_ - 0.1) {
    best_gap_ = gap;
    leg_until_ = s.time + w_.stall.walk_time;
  }
  const double clear = w_.max_robot_radius() + w_.controller.obstacle_range + 1.0;
  const double near = std::max(kNear, w_.goal.tolerance);
  // Round the trap, the followers trail behind the reference body, each drawn straight
  // at it: once the trap stands between a member and it, it holds where it is; held for
  // walk_time, it walks back a waypoint, from where the member can see it and come
  // round, and then on again (at most four times a waypoint, and 12 walk_time in all: a
  // member that cannot come is then left behind).
  // Holding: no stall (observe), the walk not given up, the goal set to `at`.
  auto hold = [&](const Vec2& at) {
    holding_ = true;
    leg_until_ = s.time + w_.stall.walk_time;
    c_.set_goal(at);
  };
  if (leg_ > exit_end_ && held_for_ < 12 * w_.stall.walk_time && member_held(s, p, p, false)) {
    held_for_ += w_.time.dt;
    if (!blocked_since_) blocked_since_ = s.time;
    if (s.time - *blocked_since_ >= w_.stall.walk_time && backs_ < 4 * plan_.size()) {
      --leg_;
      ++backs_;
      blocked_since_ = s.time;
      going_back_ = true;
    }
    hold(going_back_ ? plan_[leg_] : p);
    return;
  }
  blocked_since_.reset();
  going_back_ = false;
  // Steer to the next point as soon as this one is reached or the next can be seen past
  // the trap; past the last, back to the goal.
  for (;;) {
    const bool last = leg_ + 1 >= plan_.size();
    const Vec2& next = last ? goal_ : plan_[leg_ + 1];
    const bool reached = (p - plan_[leg_]).norm() <= near;
    const bool sees = !trap_.members.empty() && segment_clear(trap_discs_, trap_, p, next, clear);
    if (!reached && !sees) break;
    // Not on from the end of the way out while a member is still inside the trap's
    // circle: the reference body holds at this waypoint, and the followers it attracts
    // come out of the trap to it (for up to 3 walk_time; one that cannot is then left).
    if (leg_ == exit_end_ && member_held(s, p, p, true)) {
      if (!waiting_since_) waiting_since_ = s.time;
      if (s.time - *waiting_since_ < 3 * w_.stall.walk_time) {
        hold(plan_[leg_]);
        return;
      }
    }
    waiting_since_.reset();
    if (last) {
      // Not over while the trap stands between a member and the goal: a follower that
      // trails round the trap would be drawn back into it once the reference body makes
      // for the goal. It holds at the last waypoint, in sight of the goal, until they
      // come (within the 12 walk_time of holding).
      if (held_for_ < 12 * w_.stall.walk_time && member_held(s, p, goal_, false)) {
        held_for_ += w_.time.dt;
        hold(plan_[leg_]);
        return;
      }
      end_walk();
      return;
    }
    ++leg_;
    best_gap_ = (p - plan_[leg_]).norm();
    leg_until_ = s.time + w_.stall.walk_time;
  }
  // The goal term pulls in proportion to the distance (docs/model.md), so a near waypoint
  // would pull weakly: the goal is set toward it, walk_distance away at least.
  const Vec2 to = plan_[leg_] - p;
  const double d = to.norm();
  if (d > 0) c_.set_goal(p + std::max(d, w_.stall.walk_distance) * (to / d));
}

void StallMonitor::end_walk() {
  c_.set_goal(goal_);  // the detour is over: back to the goal
  plan_.clear();
  leg_until_.reset();
  waiting_since_.reset();
  blocked_since_.reset();
  holding_ = going_back_ = false;
  backs_ = 0;
  held_for_ = 0;
}

bool StallMonitor::member_held(const State& s, const Vec2& from, const Vec2& at, bool inside) const {
  if (trap_.members.empty()) return false;
  // A member this near the reference body goes where it goes.
  const double with = 2 * (kNear + w_.max_robot_radius());
  for (std::size_t i = 0; i < w_.robots.size(); ++i) {
    if (!follower(s, i)) continue;
    if (inside ? (s.position[i] - trap_.centre).norm() < trap_.radius
               : (s.position[i] - from).norm() > with &&
                     !segment_clear(trap_discs_, trap_, s.position[i], at, w_.robots[i].radius))
      return true;
  }
  return false;
}

void StallMonitor::find(const State& s, const Reference& ref) {
  const ControllerParams& c = w_.controller;
  const double r = w_.max_robot_radius();
  trap_discs_ = discs(s);
  // The trap: what holds the reference body (within the obstacle range and half a metre),
  // grown by every gap the formation cannot take, up to 3 walk_distance from the stall.
  trap_ = find_trap(trap_discs_, ref.position, c.obstacle_range + r + 0.5, 2 * (r + c.obstacle_range),
                    3 * w_.stall.walk_distance);
}

void StallMonitor::place_disc(const State& s, const Reference& ref, bool own) {
  const StallSpec& st = w_.stall;
  const Vec2 to_goal = goal_ - ref.position;
  const double n = to_goal.norm();
  const Vec2 g = n > 0 ? Vec2(to_goal / n) : Vec2(1, 0);
  if (!episode_goal_distance_) episode_goal_distance_ = n;
  const double shift = st.obstacle_radius * std::sin(std::abs(st.obstacle_angle));
  // A disc is kept a goal tolerance away from the goal, its reach (radius and
  // obstacle_range) included: the radius it may have at `at`.
  auto room = [&](const Vec2& at) { return (at - goal_).norm() - st.obstacle_range - w_.goal.tolerance; };
  if (own && filling_) {
    // The formation rests against the disc that fills the trap: the disc moves further to
    // the right, so that its edge turns the formation round the trap.
    offset_ += shift;
  } else {
    find(s, ref);
    const double r = w_.max_robot_radius();
    const std::optional<Vec2> out =
        exit_direction(trap_discs_, trap_, ref.position, r + w_.controller.obstacle_range + 1.0, r + 0.25);
    filling_ = out.has_value();
    if (filling_) {
      expel_ = *out;
      goal_side_ = g;
      right_ = rotate(st.obstacle_angle < 0 ? kQuarterTurn : -kQuarterTurn, g);
      offset_ = shift;
    }
  }
  if (filling_) {
    // One disc over the whole trap, its centre offset_ to the right of the trap's: a robot
    // inside it is pushed out through the trap's mouth (expel_), and outside it the
    // formation meets one convex body whose offset turns it one way round.
    // Where its reach would come near the goal, it slides away from the goal (toward the
    // mouth, the trap's back being real) until it does not, as long as it still holds the
    // reference body, which it must push out.
    const double radius = trap_.radius + offset_;
    Vec2 at = trap_.centre + offset_ * right_;
    for (int k = 0; k < 64 && room(at) < radius; ++k) at -= 0.25 * radius * goal_side_;
    if (room(at) >= radius && (ref.position - at).norm() < radius) {
      c_.clear_virtual_obstacles();
      Obstacle o{"virtual" + std::to_string(escapes_ - 1), at, radius};
      o.expel = expel_;
      c_.add_virtual_obstacle(o);
      return;
    }
    filling_ = false;  // too near the goal to fill: a small disc where it stalled instead
  }
  // No trap to fill (a stall in the open, against robots or a body alone): a virtual disc
  // where the reference body stalled, touching the leader-sized disc there on the side
  // obstacle_angle to the right of the goal direction, made smaller (to a quarter of
  // obstacle_radius) where it would reach near the goal, and left out below that.
  const Vec2 dir = rotate(-st.obstacle_angle, g);
  const double r_ref = w_.robots[w_.leader].radius;
  for (double f : {1.0, 0.75, 0.5, 0.25}) {
    const double radius = f * st.obstacle_radius;
    const Vec2 at = ref.position + (radius + r_ref) * dir;
    if (radius > room(at)) continue;
    c_.add_virtual_obstacle(Obstacle{"virtual" + std::to_string(escapes_ - 1), at, radius});
    return;
  }
}

}  // namespace formation::detail
