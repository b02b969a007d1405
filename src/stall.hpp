#pragma once
// Stall detection (docs/strategies.md "Metrics") and the two escapes (world key `stall`;
// docs/escapes.md says what each does and cannot do).

#include <formation/controller.hpp>
#include <formation/recorder.hpp>
#include <formation/run.hpp>
#include <formation/shape.hpp>

#include "escape.hpp"
#include "random.hpp"

#include <optional>
#include <utility>
#include <vector>

namespace formation::detail {

class StallMonitor {
 public:
  StallMonitor(const World& w, Controller& c) : w_(w), c_(c), rng_(w.seed, Stream::Escape), goal_(w.goal.position) {}

  // The goal moved (an event): escapes end there from now on.
  void set_goal(const Vec2& g) { goal_ = g; }

  // After the controller computed state s: detects a stall of the reference body (a
  // "stall" event into `records`) and, if an escape is set, starts one, which acts from
  // the next step on.
  void observe(const State& s, const Reference& ref, std::vector<EventRecord>& records);
  const std::optional<StallReport>& report() const { return report_; }
  // After the controller computed state s (as the law sees it: control points for heading
  // models), whose shape error is `shape_error` (the metrics' E): each member but the
  // reference body that is slower than stall.speed for stall.time, away from its slot,
  // while E exceeds the formed tolerance stalls (once per episode), a "stall" event into
  // `records`.
  void watch_members(const State& s, const Reference& ref, const Team& team, double shape_error,
                     std::vector<EventRecord>& records);
  const std::vector<RobotStall>& robot_stalls() const { return robot_stalls_; }

 private:
  // own: the stall is within reach of the escape's own discs (the same trap still).
  void escape(const State& s, const Reference& ref, bool own);
  void walk(const State& s, const Reference& ref);
  void end_walk();
  void place_disc(const State& s, const Reference& ref, bool own);
  // The trap the reference body stalled in, into trap_ and trap_discs_.
  void find(const State& s, const Reference& ref);
  // Whether a body at p (radius r) is within reach of one of the escape's virtual discs.
  bool within_own_discs(const Vec2& p, double r) const;
  // Whether a member other than the reference body is within reach of one of them.
  bool member_held_by_own_discs(const State& s) const;
  // Robot i is a member other than the reference body, in the world: a follower.
  bool follower(const State& s, std::size_t i) const;
  // A "stall" event of robot `who` at `at` in state s.
  static void record_stall(const State& s, const std::string& who, const Vec2& at, std::vector<EventRecord>& records);
  // Whether a member other than the reference body (at `from`) is held: `inside` the
  // trap's circle, or else farther from `from` than a few metres with the trap between it
  // and `at`.
  bool member_held(const State& s, const Vec2& from, const Vec2& at, bool inside) const;
  // The obstacles where they are in s (absent ones far away), as discs.
  std::vector<Disc> discs(const State& s) const;

  const World& w_;
  Controller& c_;
  Rng rng_;
  Vec2 goal_;
  std::optional<double> slow_since_;
  // Per robot: since when it has been slow with the shape unformed, and whether this
  // episode's stall has been reported.
  std::vector<std::optional<double>> member_slow_since_;
  std::vector<char> member_stalled_;
  std::vector<RobotStall> robot_stalls_;
  std::optional<StallReport> report_;
  std::int64_t stalls_ = 0, escapes_ = 0;
  bool reached_ = false;
  // random_walk: the detour's waypoints and the one steered to.
  std::vector<Vec2> plan_;
  std::size_t leg_ = 0;
  std::size_t exit_end_ = 0;  // the last waypoint of the way out
  double best_gap_ = 0;  // the nearest it has come to that waypoint, m
  std::optional<double> leg_until_;  // when the detour gives up, unless it gets nearer first
  std::optional<double> waiting_since_;  // holding at a waypoint for members in the trap, since
  std::optional<double> blocked_since_;  // round the trap: since when the trap hides a member
  bool holding_ = false;     // held this step for a member (no stall)
  bool going_back_ = false;  // walking back a waypoint for a member the trap hides
  std::size_t backs_ = 0;    // waypoints walked back in this detour
  double held_for_ = 0;      // how long it has held round the trap in this detour, s
  Trap trap_;
  std::vector<Disc> trap_discs_;
  // virtual_obstacle: the reference body's goal distance at the episode's first stall;
  // whether one disc fills the trap, pushing what is inside it out along expel_, its
  // centre offset_ (m) along right_ from the trap's.
  std::optional<double> episode_goal_distance_;
  bool filling_ = false;
  std::optional<double> discs_due_;  // since when the discs would go but for a held member
  Vec2 expel_ = Vec2::Zero(), right_ = Vec2::Zero(), goal_side_ = Vec2::Zero();
  double offset_ = 0;
};

}  // namespace formation::detail
