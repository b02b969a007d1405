// Stall detection and escape (src/stall.cpp), through whole runs, and the escapes'
// geometry (src/escape.cpp) on its own.
#include <formation/run.hpp>
#include <formation/world_loader.hpp>

#include <formation/controller.hpp>

#include <gtest/gtest.h>

#include "control/terms.hpp"
#include "escape.hpp"
#include "stall.hpp"
#include "test_files.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {

formation::Summary run(const std::string& yaml) { return formation::run_world(formation::load_world_string(yaml)); }

formation::Summary shipped(const std::string& name) {
  return formation::run_world(formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/" + name + ".yaml"));
}

}  // namespace

TEST(Stall, ALeaderThatCannotMoveStallsAfterExactlyTheStallTime) {
  // No goal pull: the leader sits still 10 m from the goal from step 0.
  const auto s = run("time: {dt: 0.01, duration: 10}\ngoal: {position: [10, 0]}\ncontroller: {goal_gain: 0}\n"
                     "robots:\n  - {position: [0, 0], leader: true}\nstall: {speed: 0.02, time: 2.5}\n");
  ASSERT_TRUE(s.stall);
  EXPECT_DOUBLE_EQ(s.stall->at, 2.5);
  EXPECT_EQ(s.stall->position, formation::Vec2(0, 0));
  EXPECT_EQ(s.stall->stalls, 4);  // at 2.5, 5, 7.5 and 10 s
  EXPECT_EQ(s.stall->escapes, 0);
}

TEST(Stall, AMovingLeaderAndOneAtTheGoalDoNotStall) {
  EXPECT_FALSE(run("time: {dt: 0.01, duration: 20}\ngoal: {position: [30, 0]}\ncontroller: {goal_gain: 0.05}\n"
                   "robots:\n  - {position: [0, 0], leader: true}\n")
                   .stall);
  // Resting within the goal tolerance is not a stall.
  EXPECT_FALSE(run("time: {dt: 0.01, duration: 20}\ngoal: {position: [0.3, 0], tolerance: 0.5}\ncontroller: {goal_gain: 0}\n"
                   "robots:\n  - {position: [0, 0], leader: true}\n")
                   .stall);
}

TEST(Stall, TheTrapHoldsWithoutAnEscape) {
  const auto s = shipped("strategies/trap");
  ASSERT_TRUE(s.stall);
  EXPECT_FALSE(s.reached_goal);
  EXPECT_GT(s.final_goal_distance, 15);
  EXPECT_GT(s.stall->stalls, 10);  // it stays stalled to the end
}

TEST(Stall, EachEscapeLeavesTheTrapForTheGoal) {
  for (const char* name : {"strategies/trap_random_walk", "strategies/trap_virtual_obstacle"}) {
    const auto s = shipped(name);
    ASSERT_TRUE(s.stall) << name;
    EXPECT_GT(s.stall->escapes, 0) << name;
    EXPECT_TRUE(s.reached_goal) << name;
    EXPECT_EQ(s.contacts_robot_robot + s.contacts_robot_obstacle, 0) << name;
    // The whole formation came along, not only the leader.
    EXPECT_LT(*s.max_follower_distance, 4) << name;
  }
}

TEST(Stall, RandomWalksComeFromTheSeed) {
  // Another seed draws other detours: the same world, seeds 1 and 2, leave the trap at other times.
  std::string yaml = formation::test::read(std::string(FORMATION_WORLDS_DIR) + "/strategies/trap_random_walk.yaml");
  const auto a = formation::run_world(formation::load_world_string(yaml));
  const auto again = formation::run_world(formation::load_world_string(yaml));
  yaml.replace(yaml.find("seed: 1"), 7, "seed: 2");
  const auto b = formation::run_world(formation::load_world_string(yaml));
  EXPECT_EQ(*a.time_to_goal, *again.time_to_goal);
  EXPECT_NE(*a.time_to_goal, *b.time_to_goal);
}

// ---- The escapes' geometry (src/escape.cpp) and the virtual discs' guarantees ----

namespace {

using formation::Vec2;
using formation::detail::Disc;

// A U of discs of radius r on an arc of radius R about c, opening toward -x (the goal
// lies toward +x), spanning +-105 degrees.
std::vector<Disc> u_trap(const Vec2& c, double R, double r, int n) {
  std::vector<Disc> d;
  for (int k = 0; k < n; ++k) {
    const double a = (-105.0 + 210.0 * k / (n - 1)) * 3.14159265358979323846 / 180.0;
    d.push_back({c + R * Vec2(std::cos(a), std::sin(a)), r});
  }
  return d;
}

}  // namespace

TEST(Escape, TheTrapIsTheConnectedWallAroundTheStall) {
  std::vector<Disc> obstacles = u_trap(Vec2(0, 0), 5, 1, 17);
  obstacles.push_back({Vec2(30, 0), 1});   // far away: not part of it
  obstacles.push_back({Vec2(0, 9), 1});    // 2 m beyond the wall's top: a gap of 2 m is too narrow, so it is
  const auto t = formation::detail::find_trap(obstacles, Vec2(2.5, 0), 2.5, 4.0, 30);
  EXPECT_EQ(t.members.size(), 18u);
  EXPECT_EQ(std::count(t.members.begin(), t.members.end(), 17u), 0);
  // Nothing within reach of the stall: no trap.
  EXPECT_TRUE(formation::detail::find_trap(obstacles, Vec2(-20, 0), 2.5, 4.0, 30).members.empty());
}

TEST(Escape, TheWayOutIsTheMouthAndTheDetourEndsInSightOfTheGoal) {
  const std::vector<Disc> obstacles = u_trap(Vec2(0, 0), 5, 1, 17);
  const auto t = formation::detail::find_trap(obstacles, Vec2(2.5, 0), 2.5, 4.0, 30);
  const auto out = formation::detail::exit_direction(obstacles, t, Vec2(2.5, 0), 3.0, 0.75);
  ASSERT_TRUE(out);
  EXPECT_LT(out->x(), -0.99) << out->transpose();  // straight out of the mouth, toward -x
  const Vec2 goal(15, 0);
  for (int side : {1, -1}) {
    const auto plan = formation::detail::plan_detour(obstacles, t, Vec2(2.5, 0), goal, 3.0, 0.75, 4.0, side,
                                                     std::nullopt, 1.0);
    ASSERT_GE(plan.size(), 3u);
    // Every leg keeps 0.75 m from every wall disc, and the last waypoint sees the goal.
    Vec2 from(2.5, 0);
    for (const Vec2& p : plan) {
      for (const Disc& d : obstacles) EXPECT_GE(formation::detail::clearance(from, p, d), 0.75) << p.transpose();
      from = p;
    }
    EXPECT_TRUE(formation::detail::segment_clear(obstacles, t, plan.back(), goal, 3.0));
    // Counter-clockwise (+1) from the mouth, on the -x side, runs round through -y.
    EXPECT_LT(side * plan.back().y(), 0) << "went round the wrong side";
  }
  // The control: from the stall itself the goal cannot be seen, so a detour is needed.
  EXPECT_FALSE(formation::detail::segment_clear(obstacles, t, Vec2(2.5, 0), goal, 3.0));
  // A ring with no gap: no way out.
  const std::vector<Disc> ring = [] {
    std::vector<Disc> d;
    for (int k = 0; k < 24; ++k) d.push_back({5 * Vec2(std::cos(k * 0.2618), std::sin(k * 0.2618)), 1});
    return d;
  }();
  const auto closed = formation::detail::find_trap(ring, Vec2(2.5, 0), 2.5, 4.0, 30);
  EXPECT_FALSE(formation::detail::exit_direction(ring, closed, Vec2(2.5, 0), 3.0, 0.75));
}

TEST(Escape, AVirtualPushNeverOverpowersARealBarrier) {
  // A robot 0.3 m from a real obstacle on its +x side (away from it: -x), whose barrier
  // pushes 2 m/s^2 away; a virtual push of 10 m/s^2 straight at it.
  formation::detail::RealNear near;
  near.add(Vec2(-1, 0), Vec2(-2, 0));
  const Vec2 f = formation::detail::keep_off_real(Vec2(10, 3), near);
  EXPECT_NEAR(f.x(), 2.0, 1e-12);  // at most the barrier's own push toward it, so the sum is not into it
  EXPECT_NEAR(f.y(), 3.0, 1e-12);  // the part along the obstacle is kept
  EXPECT_EQ(formation::detail::keep_off_real(Vec2(-5, 1), near), Vec2(-5, 1));  // away from it: untouched
  // Two obstacles at right angles, both pushed at: every bound holds at the end.
  near.add(Vec2(0, -1), Vec2(0, -0.5));
  const Vec2 g = formation::detail::keep_off_real(Vec2(8, 8), near);
  EXPECT_LE(g.x(), 2.0 + 1e-12);
  EXPECT_LE(g.y(), 0.5 + 1e-12);
}

TEST(Escape, VirtualDiscsKeepOffTheGoalAndGoOnceTheTrapIsLeft) {
  // The goal 2.5 m behind the U's back wall: no disc may reach within the goal tolerance.
  std::vector<formation::Obstacle> seen;
  bool cleared = false;
  formation::FunctionRecorder rec([&](const formation::StepView& v) {
    for (const formation::Obstacle& o : v.virtual_obstacles)
      if (std::find_if(seen.begin(), seen.end(), [&](const auto& x) { return x.position == o.position && x.radius == o.radius; }) == seen.end())
        seen.push_back(o);
    cleared = cleared || (!seen.empty() && v.virtual_obstacles.empty());
  });
  const formation::World w = formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/traps/u_goal_close.yaml",
                                                        {}, {{"stall.escape", "virtual_obstacle"}});
  formation::RunOptions o;
  o.recorders = {&rec};
  const formation::Summary s = formation::run_world(w, o);
  ASSERT_FALSE(seen.empty());
  for (const formation::Obstacle& d : seen)
    EXPECT_GE((d.position - w.goal.position).norm() - d.radius - w.stall.obstacle_range, w.goal.tolerance - 1e-9)
        << d.name << " reaches near the goal";
  EXPECT_TRUE(cleared) << "the discs stayed after the trap was left";
  EXPECT_TRUE(s.reached_goal);
  EXPECT_EQ(s.contacts_robot_obstacle, 0);
  // Stalls against its own disc are the same trap: one trap, one stall counted, and more escapes.
  ASSERT_TRUE(s.stall);
  EXPECT_EQ(s.stall->stalls, 1);
  EXPECT_GE(s.stall->escapes, 1);
}

namespace {

// A lone leader, far from its goal, fed to a StallMonitor state by state: at rest from
// step `from`, moving before it.
struct Feed {
  formation::World w;
  std::unique_ptr<formation::Controller> c;
  formation::detail::StallMonitor m;
  explicit Feed(const std::string& stall)
      : w(formation::load_world_string("time: {dt: 0.01, duration: 100}\ngoal: {position: [40, 0]}\n"
                                       "robots:\n  - {name: lead, position: [0, 0], leader: true, radius: 0.3}\n"
                                       "stall: " + stall + "\n")),
        c(formation::make_controller(w)),
        m(w, *c) {}
  void run(std::int64_t from, std::int64_t to) {
    formation::State s = formation::State::initial(w);
    formation::Reference ref;
    ref.position = s.position[0];
    for (std::int64_t k = 0; k <= to; ++k) {
      s.step = k;
      s.time = static_cast<double>(k) * w.time.dt;  // as Simulation keeps it
      ref.velocity = k < from ? formation::Vec2(0.5, 0) : formation::Vec2(0, 0);
      m.observe(s, ref, records);
    }
  }
  std::vector<formation::EventRecord> records;  // the stalls, as events.csv has them
};

}  // namespace

// The stall time counts from the first slow state, in steps: a leader at rest from step
// k0 stalls at exactly (k0 + 250) dt for t_stall = 2.5 s, dt = 0.01. The test takes a k0
// whose times round (k0 + 250) dt - k0 dt below 2.5 (the first is 160), where a
// comparison of the two times without the half-step slack would wait one step more.
// The control is that rounding itself, asserted for the chosen k0.
TEST(Stall, AStallThatBeginsAtARoundedStepTimeStillTakesExactlyTheStallTime) {
  const double dt = 0.01;
  std::int64_t k0 = 0;
  for (std::int64_t k = 1; k < 1000 && k0 == 0; ++k)
    if (static_cast<double>(k + 250) * dt - static_cast<double>(k) * dt < 2.5) k0 = k;
  ASSERT_GT(k0, 0);
  Feed f("{speed: 0.02, time: 2.5}");
  f.run(k0, k0 + 300);
  ASSERT_TRUE(f.m.report());
  EXPECT_EQ(f.m.report()->at, static_cast<double>(k0 + 250) * dt) << "slow from step " << k0;
  // And one that begins at step 0, where nothing rounds, at 2.5 s too.
  Feed g("{speed: 0.02, time: 2.5}");
  g.run(0, 300);
  ASSERT_TRUE(g.m.report());
  EXPECT_EQ(g.m.report()->at, 2.5);
}

// A stall in the open (no trap to fill) under virtual_obstacle: one virtual disc of
// obstacle_radius where the leader stalled, touching the leader's disc on the side
// obstacle_angle to the right of the goal direction, and not overlapping it. The control
// is the touch itself: a disc at radius * dir (or any nearer) overlaps the leader by
// r_leader = 0.3 m, a disc farther out leaves a gap; both fail the 1e-12 tolerance.
TEST(Escape, AStallInTheOpenPutsAVirtualDiscTouchingTheLeader) {
  Feed f("{speed: 0.02, time: 1, escape: virtual_obstacle, obstacle_radius: 2, obstacle_angle: 30}");
  f.run(0, 100);
  ASSERT_TRUE(f.m.report());
  const auto& discs = f.c->virtual_obstacles();
  ASSERT_EQ(discs.size(), 1u);
  const formation::Obstacle& o = discs[0];
  EXPECT_EQ(o.radius, 2.0);
  const formation::Vec2 p = f.w.robots[0].position, to = o.position - p;
  EXPECT_NEAR(to.norm(), o.radius + 0.3, 1e-12);  // touching, not overlapping
  const double angle = std::atan2(to.y(), to.x());  // the goal lies along +x
  EXPECT_NEAR(angle, -30 * 3.14159265358979323846 / 180, 1e-12);
}

// Every follower watched (docs/escapes.md "Every robot watched"): the lab's 0.8 m door
// holds the wedge's outer pair against the wall on either side, and the inner pair,
// which stands at its slots behind the leader at the goal, is not named.
TEST(Stall, FollowersTheWallHoldsAreNamedAndThoseAtTheirSlotsAreNot) {
  const auto s = shipped("lab/door_held");
  std::vector<std::string> named;
  for (const formation::RobotStall& r : s.robot_stalls) named.push_back(r.robot);
  EXPECT_EQ(named, (std::vector<std::string>{"g3", "g4"}));
  ASSERT_EQ(s.robot_stalls.size(), 2u);
  for (const formation::RobotStall& r : s.robot_stalls) {
    EXPECT_LT(r.position.x(), 3.0);  // behind the east wall
    EXPECT_GT(std::abs(r.position.y()), 0.4);  // beside the door
  }
  EXPECT_FALSE(s.stall);  // the leader reached the goal
}

// The control: the same lab with a door the wedge fits through (1.6 m): nobody is held.
TEST(Stall, AWideDoorHoldsNoFollower) {
  formation::World w = formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/lab/door_held.yaml", {},
                                                  {{"obstacles.lab.wall", "[[3, 0.8], [3, 2], [-3, 2], [-3, -2], [3, -2], [3, -0.8]]"}});
  const auto s = formation::run_world(w);
  EXPECT_TRUE(s.robot_stalls.empty()) << s.robot_stalls.front().robot;
  ASSERT_TRUE(s.formation);
  EXPECT_LT(s.formation->shape_error_final, 0.03);
}

// A follower is held only while slow for the whole stall time: a run cut just before
// g3's stall time has passed names nobody.
TEST(Stall, AFollowerIsNamedOnlyAfterTheWholeStallTime) {
  const auto whole = shipped("lab/door_held");
  ASSERT_FALSE(whole.robot_stalls.empty());
  const double at = whole.robot_stalls.front().at;
  std::ostringstream d;
  d << at - 0.02;
  formation::World w = formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/lab/door_held.yaml", {},
                                                  {{"time.duration", d.str()}});
  EXPECT_TRUE(formation::run_world(w).robot_stalls.empty());
  d.str("");
  d << at;
  w = formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/lab/door_held.yaml", {}, {{"time.duration", d.str()}});
  EXPECT_EQ(formation::run_world(w).robot_stalls.size(), 2u);
}

// The escapes take the whole team out (docs/escapes.md, random_walk's "The whole team"
// and virtual_obstacle's "Going"): on three traps that held followers back before (a weak
// attraction, a team off the trap's axis, a goal just behind the back wall), each escape
// brings every seed's team to the goal, every follower within 4 m of the leader at the
// end, without a contact; with no escape, none does. Before this, random_walk reached 0,
// 0 and 1 of the ten seeds and virtual_obstacle 0, 1 and 10.
TEST(Escape, EscapesTakeTheWholeTeamOut) {
  for (const char* name : {"weak_alpha", "off_axis", "goal_behind"})
    for (const char* escape : {"none", "random_walk", "virtual_obstacle"}) {
      int passed = 0;
      for (int seed = 0; seed < 10; ++seed) {
        const formation::World w =
            formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/traps/held/" + name + ".yaml", {},
                                       {{"stall.escape", escape}, {"seed", std::to_string(seed)}});
        const formation::Summary s = formation::run_world(w);
        passed += s.expect_passed && s.at_goal_at_end && s.max_follower_distance && *s.max_follower_distance < 4;
      }
      EXPECT_EQ(passed, std::string(escape) == "none" ? 0 : 10) << name << " under " << escape;
    }
}
