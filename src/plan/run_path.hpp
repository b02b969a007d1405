#pragma once
// The path as a module of the run (docs/paths.md): replans every plan.replan seconds and
// after a goal event, keeps every path the run followed for path.csv, and fills the
// summary's plan block.

#include <formation/controller.hpp>
#include <formation/recorder.hpp>
#include <formation/run.hpp>

#include <string>
#include <vector>

namespace formation::detail {

class PathModule {
 public:
  /// `world` as loaded (its obstacles are planned around), `controller` the run's law.
  PathModule(const World& world, Controller& controller);
  bool active() const { return active_; }

  /// Before the law's step from `s` (the simulation's state; `seen` as the law sees it):
  /// every plan.replan seconds, plans again from the leader.
  void pre_step(const State& s, const State& seen, std::vector<EventRecord>& records);
  /// A goal event moved the goal (the controller already kept the waypoints ahead): with
  /// a plan, plans again from the leader to it.
  void goal_moved(const State& s, const State& seen, std::vector<EventRecord>& records);
  /// After the law's step: keeps the path it followed, when it is new.
  void post_law();

  /// A recorded state (`recorded` true): keeps its carrot for carrot.csv. Called from
  /// the run's observer, which may be a worker thread; it reads only what post_law()
  /// wrote before the observer started.
  void observe(const StepView& v);

  void finish(Summary& summary) const;
  /// path.csv: `i,x,y`, or `plan,i,x,y` when the run can change the path.
  std::string csv() const;
  /// carrot.csv: `step,t,plan,x,y`, a row per recorded state with a carrot (none on the
  /// path's last lookahead, nor while an escape steers); plan is path.csv's path.
  std::string carrot_csv() const;

 private:
  void replan(const State& s, const State& seen, std::vector<EventRecord>& records, const char* why);

  const World& w_;
  Controller& c_;
  bool active_ = false;
  bool changes_ = false;            // replans, or goal events: path.csv names each path
  std::int64_t every_ = 0;          // steps between replans; 0 never
  std::vector<std::vector<Vec2>> paths_;
  std::string carrots_;             // carrot.csv's rows
  std::int64_t replans_ = 0, failed_ = 0;
  double seconds_ = 0;
};

}  // namespace formation::detail
