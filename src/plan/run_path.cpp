#include "run_path.hpp"

#include "../output.hpp"
#include "planner.hpp"

#include <cmath>
#include <stdexcept>

namespace formation::detail {

PathModule::PathModule(const World& world, Controller& controller) : w_(world), c_(controller) {
  active_ = !world.goal.waypoints.empty() || world.plan.has_value();
  if (!active_) return;
  if (world.plan && world.plan->replan > 0)
    every_ = std::max<std::int64_t>(1, std::llround(world.plan->replan / world.time.dt));
  bool goal_events = false;
  for (const Event& e : world.events) goal_events = goal_events || e.kind == EventKind::Goal;
  changes_ = every_ > 0 || goal_events;
  seconds_ = world.planned.seconds;
}

void PathModule::pre_step(const State& s, const State& seen, std::vector<EventRecord>& records) {
  // Not at the last state: no step follows it.
  if (every_ > 0 && s.step > 0 && s.step < w_.time.steps && s.step % every_ == 0) replan(s, seen, records, "replan");
}

void PathModule::goal_moved(const State& s, const State& seen, std::vector<EventRecord>& records) {
  if (active_ && w_.plan) replan(s, seen, records, "goal");
}

void PathModule::replan(const State& s, const State& seen, std::vector<EventRecord>& records, const char* why) {
  const Vec2 from = c_.path_point(seen);
  PlanOutcome found;
  std::string detail = std::string("after=") + why;
  try {
    found = plan_path(w_, *w_.plan, &s, from, c_.target());
  } catch (const std::length_error& e) {
    found.why = e.what();
  }
  seconds_ += found.result.seconds;
  ++replans_;
  EventRecord r{s.step, s.time, "plan", "", detail};
  if (found.found) {
    c_.set_path(from, found.waypoints);
    r.detail += " length=";
    append_number(r.detail, found.result.length);
    r.detail += " waypoints=" + std::to_string(found.waypoints.size());
  } else {
    ++failed_;
    // A warning: no path now, so the path before is kept.
    r.detail += " warning=no_path kept=previous";
    if (found.result.clearance > 0) {
      r.detail += " clearance=";
      append_number(r.detail, found.result.clearance);
    }
  }
  records.push_back(r);
}

void PathModule::post_law() {
  if (!active_) return;
  const std::vector<Vec2>& p = c_.path();
  if (!p.empty() && (paths_.empty() || paths_.back() != p)) paths_.push_back(p);
}

void PathModule::observe(const StepView& v) {
  if (!active_ || !v.recorded || !v.carrot || paths_.empty()) return;
  carrots_ += std::to_string(v.state.step) + ",";
  append_number(carrots_, v.state.time);
  carrots_ += "," + std::to_string(paths_.size() - 1) + ",";
  append_number(carrots_, v.carrot->x());
  carrots_ += ",";
  append_number(carrots_, v.carrot->y());
  carrots_ += "\n";
}

std::string PathModule::carrot_csv() const { return "step,t,plan,x,y\n" + carrots_; }

void PathModule::finish(Summary& summary) const {
  if (!active_) return;
  PathSummary p;
  p.type = w_.plan ? plan_type_name(w_.plan->type) : "waypoints";
  p.waypoints = static_cast<std::int64_t>(w_.goal.waypoints.size());
  p.length = paths_.empty() ? path_length(w_.robots[w_.leader].position, w_.goal.waypoints, w_.goal.position)
                            : path_length(paths_.front().front(),
                                          std::vector<Vec2>(paths_.front().begin() + 1, paths_.front().end() - 1),
                                          paths_.front().back());
  if (w_.plan) {
    p.clearance = w_.planned.clearance;
    p.narrowed = w_.planned.narrowed;
    p.cells = static_cast<std::int64_t>(w_.planned.cells);
  }
  p.replans = replans_;
  p.replans_failed = failed_;
  p.seconds = seconds_;
  summary.plan = p;
}

std::string PathModule::csv() const {
  std::string out = changes_ ? "plan,i,x,y\n" : "i,x,y\n";
  for (std::size_t k = 0; k < paths_.size(); ++k)
    for (std::size_t i = 0; i < paths_[k].size(); ++i) {
      if (changes_) out += std::to_string(k) + ",";
      out += std::to_string(i) + ",";
      append_number(out, paths_[k][i].x());
      out += ",";
      append_number(out, paths_[k][i].y());
      out += "\n";
    }
  return out;
}

}  // namespace formation::detail
