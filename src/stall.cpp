#include "stall.hpp"

#include <formation/shape.hpp>

#include <cmath>
#include <string>

namespace formation::detail {

void StallMonitor::observe(const State& s, const Reference& ref) {
  const StallSpec& st = w_.stall;
  const double to_goal = (ref.position - goal_).norm();
  // Once the reference body has reached the goal, no escape starts: a slow approach that
  // settles just outside the tolerance is the end of the task, not a trap.
  reached_ = reached_ || to_goal <= w_.goal.tolerance;
  if (walk_until_ && (s.time >= *walk_until_ || reached_ || (ref.position - c_.goal()).norm() <= w_.goal.tolerance)) {
    c_.set_goal(goal_);  // the detour is over: back to the goal
    walk_until_.reset();
  }
  const bool slow = ref.velocity.norm() < st.speed && to_goal > w_.goal.tolerance;
  if (!slow) {
    slow_since_.reset();
    return;
  }
  if (!slow_since_) slow_since_ = s.time;
  // Half a step of slack: times are step * dt, so t - since may round below a whole t_stall.
  if (s.time - *slow_since_ + 0.5 * w_.time.dt < st.time) return;
  ++stalls_;
  if (!report_) report_ = StallReport{s.time, ref.position, 0, 0};
  slow_since_ = s.time;  // a further stall needs another t_stall from here
  if (st.escape != Escape::None && escapes_ < st.max_escapes && !reached_) escape(s, ref);
  report_->stalls = stalls_;
  report_->escapes = escapes_;
}

void StallMonitor::escape(const State& s, const Reference& ref) {
  const StallSpec& st = w_.stall;
  ++escapes_;
  if (st.escape == Escape::RandomWalk) {
    // A detour to a point walk_distance away in a direction drawn from the seed's
    // escape stream (one angle per escape), for at most walk_time.
    const double a = rng_.angle();
    c_.set_goal(ref.position + st.walk_distance * Vec2(std::cos(a), std::sin(a)));
    walk_until_ = s.time + st.walk_time;
    return;
  }
  // A virtual disc where the reference body stalled, touching the leader-sized disc there
  // on the side obstacle_angle to the right of the goal direction: it fills the trap from
  // its bottom, and its offset turns the formation always the same way around what the
  // discs build up (a symmetric trap would otherwise hold it on its axis).
  const Vec2 to_goal = goal_ - ref.position;
  const double n = to_goal.norm();
  const Vec2 dir = rotate(-st.obstacle_angle, n > 0 ? Vec2(to_goal / n) : Vec2(1, 0));
  const double r_ref = w_.robots[w_.leader].radius;
  c_.add_virtual_obstacle(Obstacle{"virtual" + std::to_string(escapes_ - 1),
                                   ref.position + (st.obstacle_radius + r_ref) * dir, st.obstacle_radius});
}

}  // namespace formation::detail
