// Faults, events and reconfiguration (src/control/team.cpp, src/run.cpp's events,
// src/geometry/assignment.cpp): each fault mode, each succession mode, the re-formed
// shape, the assignment against brute force, and the loader's errors.
#include <formation/controller.hpp>
#include <formation/run.hpp>
#include <formation/shape.hpp>
#include <formation/simulation.hpp>
#include <formation/world_loader.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "geometry/assignment.hpp"
#include "test_files.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

using formation::State;
using formation::Vec2;
using formation::World;
using formation::test::error_of;
using formation::test::read;
using formation::test::TempDir;
using testing::HasSubstr;

namespace {

World world(const std::string& yaml) { return formation::load_world_string(yaml, "w.yaml"); }

// Four robots in a wedge heading east under leader_follower, in the open, 30 m from the goal.
std::string wedge(const std::string& extra, const std::string& type = "leader_follower") {
  // A brisk goal law (the default goal_gain 0.05 takes minutes); behavior has its own.
  const std::string gain = type == "behavior" ? "" : ", goal_gain: 0.5";
  return "time: {dt: 0.01, duration: 40}\n"
         "controller: {type: " + type + gain + "}\n"
         "goal: {position: [30, 0], tolerance: 0.5}\n"
         "robots:\n"
         "  - {name: lead, position: [0, 0], leader: true}\n"
         "  - {name: a, position: [-2, 2]}\n"
         "  - {name: b, position: [-2, -2]}\n"
         "  - {name: c, position: [-4, 4]}\n"
         "formation: {shape: wedge, spacing: 2}\n" + extra;
}

// Runs and keeps every state, with the team as it was.
struct Trace {
  std::vector<State> states;
  std::vector<std::vector<Vec2>> commands;
  std::vector<formation::Team> teams;
  formation::Summary summary;
};
Trace trace(const World& w, const std::string& out = "") {
  Trace t;
  formation::FunctionRecorder rec([&](const formation::StepView& v) {
    t.states.push_back(v.state);
    t.commands.push_back(v.commands);
    t.teams.push_back(v.team);
  });
  formation::RunOptions o;
  o.recorders = {&rec};
  o.out_dir = out;
  t.summary = formation::run_world(w, o);
  return t;
}

double cost_of(const std::vector<double>& c, std::size_t n, const std::vector<std::size_t>& to) {
  double s = 0;
  for (std::size_t a = 0; a < n; ++a) s += c[a * n + to[a]];
  return s;
}

}  // namespace

TEST(Assignment, MatchesBruteForceUpToEight) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 10);
  for (std::size_t n = 1; n <= 8; ++n)
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> c(n * n);
      for (double& x : c) x = u(rng);
      std::vector<std::size_t> perm(n);
      std::iota(perm.begin(), perm.end(), 0);
      double best = 1e300;
      do best = std::min(best, cost_of(c, n, perm));
      while (std::next_permutation(perm.begin(), perm.end()));
      const auto to = formation::detail::min_cost_assignment(c, n);
      std::vector<std::size_t> sorted = to;
      std::sort(sorted.begin(), sorted.end());
      for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(sorted[k], k) << "not a permutation, n=" << n;
      EXPECT_NEAR(cost_of(c, n, to), best, 1e-9) << "n=" << n << " trial " << trial;
    }
}

TEST(Assignment, GreedyIsNotOptimalWhereTheExactMethodIs) {
  // Agent 0 takes target 0 (cost 1) and leaves agent 1 with 100; the best is 2 + 2.
  const std::vector<double> c = {1, 2, 2, 100};
  EXPECT_EQ(cost_of(c, 2, formation::detail::greedy_assignment(c, 2)), 101);
  EXPECT_EQ(cost_of(c, 2, formation::detail::min_cost_assignment(c, 2)), 4);
}

TEST(Faults, StoppedRobotBrakesAndStaysABody) {
  const World w = world(wedge("events: [{at: 10, fail: a, mode: stop}]\n"));
  const Trace t = trace(w);
  const std::size_t a = 1, at = 1000;
  EXPECT_GT(t.states[at].velocity[a].norm(), 0.1);  // moving when it failed
  // It decelerates at max_accel (2 m/s^2) and then stays still.
  const double v0 = t.states[at].velocity[a].norm();
  const std::size_t stop = at + static_cast<std::size_t>(std::ceil(v0 / 2.0 / 0.01)) + 2;
  EXPECT_LT(t.states[stop].velocity[a].norm(), 1e-4);
  EXPECT_LT((t.states.back().position[a] - t.states[stop].position[a]).norm(), 1e-3);
  EXPECT_TRUE(t.states.back().is_present(a));
  EXPECT_FALSE(t.teams.back().member[a]);
  EXPECT_EQ(t.teams.back().count, 3u);
}

TEST(Faults, DriftingRobotKeepsItsVelocity) {
  const World w = world(wedge("events: [{at: 10, fail: c, mode: drift}]\n"));
  const Trace t = trace(w);
  const Vec2 v = t.states[1000].velocity[3];
  EXPECT_GT(v.norm(), 0.1);
  for (std::size_t k : {1001u, 1500u, 2500u}) EXPECT_LT((t.states[k].velocity[3] - v).norm(), 1e-5) << k;
}

TEST(Faults, RemovedRobotLeavesTheWorld) {
  // b drives into a at 2 m/s along x; a removed first is never touched.
  const std::string base =
      "time: {dt: 0.01, duration: 4}\ncontroller: {type: apf, alpha: 0, beta: 0, damping: 0}\n"
      "goal: {position: [40, 20]}\nrobots:\n  - {name: lead, position: [0, 20], leader: true}\n"
      "  - {name: a, position: [5, 0]}\n  - {name: b, position: [0, 0], velocity: [2, 0]}\n";
  const Trace hit = trace(world(base));
  EXPECT_EQ(hit.summary.contacts_robot_robot, 1);  // the negative control: it collides
  const Trace gone = trace(world(base + "events: [{at: 0.5, fail: a, mode: remove}]\n"));
  EXPECT_EQ(gone.summary.contacts_robot_robot, 0);
  const State& last = gone.states.back();
  EXPECT_FALSE(last.is_present(1));
  EXPECT_EQ(last.position[1], gone.states[50].position[1]);
  EXPECT_EQ(last.velocity[1], Vec2::Zero());
  EXPECT_GT(last.position[2].x(), 7.0);  // b passed where a was
}

TEST(Faults, PushChangesVelocityByImpulseOverMass) {
  const World w = world(wedge("events: [{at: 5, push: {robot: b, impulse: [0, 3]}}]\nrobot_defaults: {mass: 1.5}\n"));
  const Trace t = trace(w);
  // The push lands before step 500, so state 500 shows it: 3 N s / 1.5 kg = 2 m/s in y,
  // beside what one step of control changes (at most max_accel * dt = 0.02 m/s).
  const Vec2 dv = t.states[500].velocity[2] - t.states[499].velocity[2];
  EXPECT_GT(dv.y(), 2.0 - 0.03);
  EXPECT_LT(dv.y(), 2.0 + 0.03);
}

TEST(Faults, GoalEventMovesTheGoal) {
  const Trace t = trace(world(wedge("events: [{at: 1, goal: [0, 25]}]\n")));
  EXPECT_TRUE(t.summary.reached_goal);
  EXPECT_LT((t.states.back().position[0] - Vec2(0, 25)).norm(), 0.5);
  // Without the event it goes to (30, 0): the check can fail.
  EXPECT_GT((trace(world(wedge(""))).states.back().position[0] - Vec2(0, 25)).norm(), 20);
}

TEST(Faults, SurvivorsReformTheGeneratedShapeForTheirCount) {
  const World w = world(wedge("events: [{at: 20, fail: a, mode: remove}]\n"));
  const Trace t = trace(w);
  const formation::Team& team = t.teams.back();
  std::vector<Vec2> got;
  for (std::size_t i : team.members()) got.push_back(team.slots[i]);
  const std::vector<Vec2> want = formation::generated_slots("wedge", 3, 2.0);
  EXPECT_EQ(team.slots[0], Vec2::Zero());  // the leader keeps the origin
  for (const Vec2& d : want) EXPECT_TRUE(std::find(got.begin(), got.end(), d) != got.end()) << d.transpose();
  // The wedge of three is formed again at the end, measured over the survivors.
  ASSERT_TRUE(t.summary.formation);
  EXPECT_LT(t.summary.formation->shape_error_final, 0.05);
  ASSERT_EQ(t.summary.events.size(), 1u);
  ASSERT_TRUE(t.summary.events[0].recovered_at);
  EXPECT_GE(*t.summary.events[0].recovered_at, 20.0);
}

TEST(Faults, OffsetsLoseTheFailedRobotsSlotAndKeepTheOthers) {
  std::string y = wedge("events: [{at: 5, fail: b, mode: remove}]\n");
  y.replace(y.find("formation: {shape: wedge, spacing: 2}"), std::string("formation: {shape: wedge, spacing: 2}").size(),
            "formation: {shape: offsets, offsets: {a: [-2, 2], b: [-2, -2], c: [-4, 4]}}");
  const Trace t = trace(world(y));
  const formation::Team& team = t.teams.back();
  std::vector<Vec2> got;
  for (std::size_t i : team.members()) got.push_back(team.slots[i]);
  std::sort(got.begin(), got.end(), [](const Vec2& p, const Vec2& q) { return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y()); });
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0], Vec2(-4, 4));
  EXPECT_EQ(got[1], Vec2(-2, 2));
  EXPECT_EQ(got[2], Vec2(0, 0));
}

TEST(Faults, ReassignmentPicksTheNearestArrangement) {
  // Five robots in a wedge, each follower standing on a slot other than its world-order
  // one; b fails at once. The three survivors get the slots (-2, 2), (-2, -2), (-4, 4):
  // - in world order a, c, d would take them in turn: a (-2, 2), c (-2, -2), d (-4, 4);
  // - keeping slots, c would keep (-4, 4) and d take what is left, (-2, -2);
  // - the optimal assignment puts each where it stands: a (-4, 4), c (-2, 2), d (-2, -2).
  const std::string y =
      "time: {dt: 0.01, duration: 2}\n"
      "controller: {type: leader_follower, goal_gain: 0.5}\n"
      "goal: {position: [30, 0], tolerance: 0.5}\n"
      "robots:\n"
      "  - {name: lead, position: [0, 0], leader: true}\n"
      "  - {name: a, position: [-4, 4]}\n"
      "  - {name: b, position: [-8, 0]}\n"
      "  - {name: c, position: [-2, 2]}\n"
      "  - {name: d, position: [-2, -2]}\n"
      "formation: {shape: wedge, spacing: 2}\n"
      "events: [{at: 0.2, fail: b, mode: remove}]\n";
  const World w = world(y);
  ASSERT_EQ(w.formation->slots[1], Vec2(-2, 2));  // world order gave a the first slot
  ASSERT_EQ(w.formation->slots[3], Vec2(-4, 4));
  const Trace t = trace(w);
  std::size_t k = 0;
  while (k < t.teams.size() && t.teams[k].member[2]) ++k;
  ASSERT_LT(k, t.teams.size()) << "b never failed";
  const formation::Team& team = t.teams[k];
  EXPECT_EQ(team.slots[1], Vec2(-4, 4));
  EXPECT_EQ(team.slots[3], Vec2(-2, 2));
  EXPECT_EQ(team.slots[4], Vec2(-2, -2));
  // Brute force over the 3! arrangements, from where the survivors stood at the fault
  // (about the leader, heading east): the chosen one costs least, and by a wide margin.
  const State& s = t.states[k];
  const std::vector<std::size_t> who = {1, 3, 4};
  const std::vector<Vec2> slot = {Vec2(-2, 2), Vec2(-2, -2), Vec2(-4, 4)};
  std::vector<std::size_t> perm = {0, 1, 2};
  double chosen = -1, best_other = 1e300;
  do {
    double c = 0;
    bool same = true;
    for (std::size_t a = 0; a < 3; ++a) {
      c += (s.position[who[a]] - s.position[0] - slot[perm[a]]).squaredNorm();
      same = same && team.slots[who[a]] == slot[perm[a]];
    }
    if (same) chosen = c;
    else best_other = std::min(best_other, c);
  } while (std::next_permutation(perm.begin(), perm.end()));
  ASSERT_GE(chosen, 0) << "the survivors' slots are not an arrangement of the wedge of four";
  EXPECT_LT(chosen + 4.0, best_other);
}

TEST(Faults, SuccessionNextInOrderTakesTheNextRobot) {
  const Trace t = trace(world(wedge("events: [{at: 5, fail: lead, mode: stop}]\n")));
  EXPECT_EQ(t.teams.back().leader, 1u);
  EXPECT_FALSE(t.teams.back().virtual_leader);
  EXPECT_EQ(t.teams.back().slots[1], Vec2::Zero());
  EXPECT_TRUE(t.summary.reached_goal);  // the new leader goes on to the goal
}

TEST(Faults, SuccessionNearestToGoalTakesTheNearest) {
  // c starts in front, nearest the goal, but is last in world order.
  std::string y = wedge("leadership: {succession: nearest_to_goal}\nevents: [{at: 0.5, fail: lead, mode: remove}]\n");
  y.replace(y.find("[-4, 4]"), 7, "[6, 4]");
  const Trace t = trace(world(y));
  EXPECT_EQ(t.teams.back().leader, 3u);
  std::string n = y;
  n.replace(n.find("nearest_to_goal"), 15, "next_in_order");
  EXPECT_EQ(trace(world(n)).teams.back().leader, 1u);
}

TEST(Faults, SuccessionVirtualFollowsAVirtualLeaderToTheGoal) {
  const Trace t = trace(world(wedge("leadership: {succession: virtual}\nevents: [{at: 5, fail: lead, mode: stop}]\n")));
  const formation::Team& team = t.teams.back();
  EXPECT_TRUE(team.virtual_leader);
  EXPECT_LT((team.virtual_position - Vec2(30, 0)).norm(), 0.5);
  EXPECT_TRUE(t.summary.reached_goal);
  // The three followers hold the wedge behind it: slots (0, 0) is the virtual leader's.
  for (std::size_t i : team.members()) EXPECT_NE(team.slots[i], Vec2::Zero());
  EXPECT_LT(t.summary.formation->shape_error_final, 0.05);
}

TEST(Faults, EveryStrategyReformsAfterAFollowerFails) {
  for (const char* type : {"apf", "leader_follower", "virtual_structure", "consensus", "distance", "behavior"}) {
    const World w = world(wedge("events: [{at: 5, fail: a, mode: remove}]\n", type));
    const Trace t = trace(w);
    EXPECT_EQ(t.summary.contacts_robot_robot, 0) << type;
    if (std::string(type) == "apf") continue;  // apf keeps no shape
    EXPECT_LT(t.summary.formation->shape_error_final, 0.25) << type;
  }
}

TEST(Faults, EventsCsvAndSummaryRecordWhatHappened) {
  TempDir tmp;
  const World w = world(wedge("events:\n  - {at: 5, fail: lead, mode: stop}\n  - {at: 6, push: {robot: b, impulse: [0, 1]}}\n"));
  const Trace t = trace(w, (tmp / "o").string());
  const std::string csv = read(tmp / "o" / "events.csv");
  EXPECT_THAT(csv, testing::StartsWith("step,t,event,subject,detail\n500,5,fail,lead,mode=stop\n"
                                       "500,5,leader,a,succession=next_in_order\n"));
  EXPECT_THAT(csv, HasSubstr("600,6,push,b,impulse_x=0 impulse_y=1\n"));
  EXPECT_THAT(csv, HasSubstr(",recovered,lead,fail after="));
  const std::string json = read(tmp / "o" / "summary.json");
  EXPECT_THAT(json, HasSubstr("\"recovered_at\""));
  EXPECT_THAT(json, HasSubstr("\"worst_shape_error\""));
  EXPECT_THAT(read(tmp / "o" / "world.json"), HasSubstr("\"succession\": \"next_in_order\""));
}

TEST(Faults, RecoveredWithinFailsWhenRecoveryIsSlower) {
  const std::string y = wedge("events: [{at: 5, fail: lead, mode: stop}]\nexpect: {recovered_within: 0.01}\n");
  const formation::Summary s = formation::run_world(world(y));
  EXPECT_FALSE(s.expect_passed);
  ASSERT_EQ(s.expect_failures.size(), 1u);
  EXPECT_THAT(s.expect_failures[0], HasSubstr("after 'lead' failed at t=5 s"));
  std::string ok = y;
  ok.replace(ok.find("recovered_within: 0.01"), 22, "recovered_within: 25");
  EXPECT_TRUE(formation::run_world(world(ok)).expect_passed);
}

TEST(Faults, LoaderErrorsPointAtTheEvent) {
  EXPECT_THAT(error_of(wedge("events: [{at: 5, fail: nobody}]\n")), HasSubstr("w.yaml:10:"));
  EXPECT_THAT(error_of(wedge("events: [{at: 5, fail: nobody}]\n")), HasSubstr("no robot is named 'nobody'"));
  EXPECT_THAT(error_of(wedge("events: [{at: 41, fail: a}]\n")), HasSubstr("after the end of the run"));
  EXPECT_THAT(error_of(wedge("events: [{at: -1, fail: a}]\n")), HasSubstr("must be >= 0"));
  EXPECT_THAT(error_of(wedge("events:\n  - {at: 5, fail: a}\n  - {at: 3, fail: a}\n")),
              HasSubstr("w.yaml:11:19: error: events: robot 'a' has already failed (at 3 s, line 12)"));
  EXPECT_THAT(error_of(wedge("events:\n  - {at: 5, fail: a, mode: remove}\n  - {at: 6, push: {robot: a, impulse: [1, 0]}}\n")),
              HasSubstr("has already failed (at 5 s, line 11) and left the world"));
  EXPECT_EQ(error_of(wedge("events:\n  - {at: 5, fail: a}\n  - {at: 6, push: {robot: a, impulse: [1, 0]}}\n")),
            "(no error)");  // a stopped robot is still a body
  EXPECT_THAT(error_of(wedge("events: [{at: 5, fail: a, mode: explode}]\n")), HasSubstr("mode must be stop, drift or remove"));
  EXPECT_THAT(error_of(wedge("events: [{at: 5, goal: [1, 1], mode: stop}]\n")), HasSubstr("mode is only for 'fail' events"));
  EXPECT_THAT(error_of(wedge("events: [{fail: a}]\n")), HasSubstr("needs 'at: SECONDS'"));
  EXPECT_THAT(error_of(wedge("events: [{at: 1}]\n")), HasSubstr("needs one event: fail, goal, push, link_down, link_up, sensor, add_obstacle or remove_obstacle"));
  EXPECT_THAT(error_of(wedge("events: [{at: 1, fail: a, goal: [1, 1]}]\n")), HasSubstr("gives two events"));
  EXPECT_THAT(error_of(wedge("leadership: {succession: vote}\n")), HasSubstr("next_in_order, nearest_to_goal or virtual"));
  EXPECT_THAT(error_of(wedge("events: [{at: 1, push: {robot: a}}]\n")), HasSubstr("needs 'impulse: [x, y]'"));
}

TEST(Obstacles, AMovingObstacleIsAvoidedAndWithoutRepulsionHit) {
  const World w = formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/faults/moving_obstacle.yaml");
  ASSERT_EQ(w.dynamic_obstacles.size(), 1u);
  const Trace t = trace(w);
  EXPECT_EQ(t.summary.contacts_robot_obstacle, 0);
  // It moved at its velocity, 0.8 m/s north, whatever it met.
  EXPECT_NEAR(t.states[1000].obstacle_position[0].y(), -8 + 0.8 * 10, 1e-3);
  World blind = w;
  blind.controller.obstacle_repulsion = 0;
  const formation::Summary s = formation::run_world(blind);
  EXPECT_GT(s.contacts_robot_obstacle, 0);  // the negative control: a moving body does collide
}

TEST(Obstacles, AddedAndRemovedObstaclesComeAndGo) {
  // A rock appears on the leader's way at 1 s and is removed at 3 s: it repels only between.
  const std::string base =
      "time: {dt: 0.01, duration: 5}\ncontroller: {type: apf, goal_gain: 0.5}\ngoal: {position: [30, 0]}\n"
      "robots:\n  - {name: L, position: [0, 0], leader: true}\n";
  const Trace none = trace(world(base));
  const Trace come = trace(world(base + "events:\n  - {at: 1, add_obstacle: {name: box, position: [6, 0.2], radius: 1}}\n"
                                        "  - {at: 3, remove_obstacle: box}\n"));
  EXPECT_EQ(come.states[99].position[0], none.states[99].position[0]);  // before it appears: the same
  EXPECT_NE(come.states[250].position[0], none.states[250].position[0]);
  EXPECT_EQ(come.states[100].obstacle_present[0], 1);
  EXPECT_EQ(come.states[300].obstacle_present[0], 0);
  EXPECT_EQ(come.states[50].obstacle_present[0], 0);
  ASSERT_EQ(come.summary.events.size(), 2u);
  EXPECT_EQ(come.summary.events[0].event, "add_obstacle");
  // The law without the rock, asked about each state the run passed through: it gives the
  // run's own command before the rock comes and after it goes, and another while it is
  // there (the rock's repulsion). Removed, the rock repels no more.
  const World bare = world(base);
  const auto law = formation::make_controller(bare);
  std::vector<Vec2> u;
  int differs_while_there = 0;
  for (std::size_t k = 0; k < come.states.size(); ++k) {
    State s = come.states[k];
    s.obstacle_position.clear();
    s.obstacle_present.clear();
    law->compute(s, u);
    if (k < 100 || k >= 301) EXPECT_EQ(u[0], come.commands[k][0]) << "state " << k;
    else differs_while_there += u[0] != come.commands[k][0];
  }
  EXPECT_GT(differs_while_there, 100);
  // The control: a rock that stayed would still repel in those later states.
  const World kept = world(base + "obstacles:\n  - {name: box, position: [6, 0.2], radius: 1}\n");
  const auto with_rock = formation::make_controller(kept);
  int would_differ_after = 0;
  for (std::size_t k = 301; k < come.states.size(); ++k) {
    State s = come.states[k];
    s.obstacle_position.assign(1, Vec2(6, 0.2));
    s.obstacle_present.assign(1, 1);
    with_rock->compute(s, u);
    would_differ_after += u[0] != come.commands[k][0];
  }
  EXPECT_GT(would_differ_after, 50);
}

TEST(Obstacles, LoaderChecksObstacleEvents) {
  const std::string base = "goal: {position: [10, 0]}\nrobots:\n  - {name: L, position: [0, 0], leader: true}\n"
                           "obstacles:\n  - {name: rock, position: [5, 5], radius: 1}\n";
  EXPECT_THAT(error_of(base + "events: [{at: 1, remove_obstacle: stone}]\n"), HasSubstr("no obstacle is named 'stone'"));
  EXPECT_THAT(error_of(base + "events: [{at: 1, remove_obstacle: rock}, {at: 2, remove_obstacle: rock}]\n"),
              HasSubstr("'rock' is not in the world then"));
  EXPECT_THAT(error_of(base + "events: [{at: 1, add_obstacle: {name: rock, position: [1, 1], radius: 1}}]\n"),
              HasSubstr("an obstacle is already named 'rock'"));
  EXPECT_THAT(error_of(base + "events: [{at: 1, add_obstacle: {name: L, position: [1, 1], radius: 1}}]\n"),
              HasSubstr("the name 'L' is a robot's"));
  EXPECT_THAT(error_of(base + "events: [{at: 1, add_obstacle: {position: [1, 1], radius: 1}}]\n"), HasSubstr("needs 'name'"));
  EXPECT_THAT(error_of(base + "events: [{at: 1, add_obstacle: {name: b, position: [1, 1]}}]\n"), HasSubstr("needs a shape: 'radius' (a disc)"));
  std::string fast = base;
  fast.replace(fast.find("radius: 1}"), 10, "radius: 1, velocity: [100, 0]}");
  EXPECT_THAT(error_of(fast), HasSubstr("obstacle 'rock' moves 1 m per step"));
}

TEST(Faults, RecoveredWithinWithoutAFaultIsRefused) {
  // Without a fail event the check had nothing to look at and passed silently.
  EXPECT_THAT(error_of(wedge("expect: {recovered_within: 10}\n")),
              HasSubstr("w.yaml:10:28: error: expect.recovered_within needs a 'fail' event"));
  EXPECT_EQ(error_of(wedge("events: [{at: 5, fail: a}]\nexpect: {recovered_within: 10}\n")), "(no error)");
}

TEST(Faults, LeaderAfterNamesWhoLeadsAtTheEnd) {
  const std::string y = wedge("events: [{at: 5, fail: lead, mode: stop}]\nexpect: {leader_after: a}\n");
  const formation::Summary s = formation::run_world(world(y));
  EXPECT_EQ(s.leader_at_end, "a");
  EXPECT_TRUE(s.expect_passed);
  std::string wrong = y;
  wrong.replace(wrong.find("leader_after: a"), 15, "leader_after: b");
  const formation::Summary f = formation::run_world(world(wrong));
  ASSERT_EQ(f.expect_failures.size(), 1u);
  EXPECT_EQ(f.expect_failures[0], "expected 'b' to lead at the end, but 'a' did");
  std::string v = y;
  v.replace(v.find("leader_after: a"), 15, "leader_after: virtual");
  v += "leadership: {succession: virtual}\n";
  EXPECT_TRUE(formation::run_world(world(v)).expect_passed);
  EXPECT_THAT(error_of(wedge("expect: {leader_after: nobody}\n")), HasSubstr("expect.leader_after names no robot: 'nobody'"));
}
