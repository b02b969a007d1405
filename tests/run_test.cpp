#include <formation/controller.hpp>
#include <formation/run.hpp>
#include <formation/simulation.hpp>
#include <formation/world_loader.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "parallel.hpp"
#include "test_files.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using formation::Vec2;
using formation::test::fnv1a;
using formation::test::read;
using formation::test::TempDir;
using testing::HasSubstr;

namespace {

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// Fields of one CSV line, with RFC 4180 quoting.
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') out.back() += line[++i];
    else if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) out.emplace_back();
    else out.back() += c;
  }
  return out;
}


formation::World shipped(const std::string& name) {
  return formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/" + name + ".yaml");
}

formation::Summary run_into(const formation::World& w, const fs::path& dir) {
  formation::RunOptions o;
  o.out_dir = dir.string();
  return formation::run_world(w, o);
}

const char* kSmall =
    "name: small\ntime: {dt: 0.01, duration: 3}\ngoal: {position: [10, 0], tolerance: 0.5}\n"
    "controller: {alpha: 0.1, beta: 0.5, rho0: 1.5, damping: 0.5}\n"
    "robots:\n  - {name: lead, position: [0, 0], leader: true}\n  - {name: 'f,1', position: [0, 2]}\n"
    "  - {name: f2, position: [-2, 0]}\n"
    "obstacles:\n  - {name: rock, position: [4, 1], radius: 0.5}\n";

}  // namespace

TEST(Run, WritesAllFilesWithTheDocumentedHeaders) {
  TempDir tmp;
  formation::World w = formation::load_world_string(std::string(kSmall) + "record: {every: 7}\n");
  const formation::Summary s = run_into(w, tmp / "out");
  for (const char* f : {"summary.json", "world.json", "trajectory.csv", "clearances.csv", "contacts.csv", "events.csv", "network.csv", "obstacles.csv"})
    EXPECT_TRUE(fs::exists(tmp / "out" / f)) << f;
  EXPECT_EQ(read(tmp / "out" / "events.csv"), "step,t,event,subject,detail\n");
  // Three robots, every pair linked (no communication block): lambda2 = n = 3.
  EXPECT_EQ(lines(read(tmp / "out" / "network.csv")).front(), "step,t,edges,components,lambda2");
  EXPECT_EQ(lines(read(tmp / "out" / "network.csv"))[1], "0,0,3,1,3");
  EXPECT_EQ(read(tmp / "out" / "obstacles.csv"), "step,t,obstacle,x,y,present\n");  // no obstacle moves
  const auto gaps = lines(read(tmp / "out" / "clearances.csv"));
  EXPECT_EQ(gaps.front(), "step,t,robot_robot,robot_obstacle");
  EXPECT_EQ(gaps.size(), 1 + 43 + 1u);
  EXPECT_THAT(gaps[1], testing::StartsWith("0,0,1,"));  // f,1 at (0, 2) is 1 m from lead
  const auto traj = lines(read(tmp / "out" / "trajectory.csv"));
  EXPECT_EQ(traj.front(), "step,t,robot,x,y,vx,vy,ux,uy");
  EXPECT_EQ(lines(read(tmp / "out" / "contacts.csv")).front(), "step,t,a,b,kind,shape");
  // States 0, 7, ..., 294 and the final 300, three robots each.
  EXPECT_EQ(traj.size(), 1 + 3 * (43 + 1));
  EXPECT_THAT(traj[1], testing::StartsWith("0,0,lead,0,0,0,0,"));
  EXPECT_THAT(traj[2], testing::StartsWith("0,0,\"f,1\",0,2,"));
  EXPECT_THAT(traj.back(), testing::StartsWith("300,3,f2,"));
  const std::string json = read(tmp / "out" / "summary.json");
  for (const char* key : {"\"world\": \"small\"", "\"steps\": 300", "\"sim_time\": 3.0", "\"dt\": 0.01",
                          "\"reached_goal\"", "\"time_to_goal\"", "\"robot_robot\"", "\"robot_obstacle\"",
                          "\"min_clearance\"", "\"path_length\"", "\"f,1\"", "\"max_follower_distance\"",
                          "\"control_effort\"", "\"wall_seconds\"", "\"steps_per_second\"", "\"passed\": true",
                          "\"failures\": []"})
    EXPECT_THAT(json, HasSubstr(key));
  EXPECT_THAT(read(tmp / "out" / "world.json"), HasSubstr("\"rock\""));
  // No temporary file is left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(tmp / "out"), fs::directory_iterator()), 8);
  EXPECT_EQ(s.steps, 300);
}

TEST(Run, TrajectoryNumbersRoundTripToTheSimulatedState) {
  TempDir tmp;
  const formation::World w = formation::load_world_string(kSmall);
  run_into(w, tmp.path() / "o");
  const auto rows = lines(read(tmp / "o" / "trajectory.csv"));
  formation::Simulation sim(w);
  const auto controller = formation::make_controller(w);
  std::vector<Vec2> u;
  std::size_t row = 1;
  for (std::int64_t k = 0; k <= w.time.steps; ++k) {
    controller->compute(sim.state(), u);
    for (std::size_t i = 0; i < w.robots.size(); ++i, ++row) {
      const auto f = split(rows.at(row));
      ASSERT_EQ(std::stoll(f[0]), k);
      ASSERT_EQ(std::strtod(f[3].c_str(), nullptr), sim.state().position[i].x());
      ASSERT_EQ(std::strtod(f[4].c_str(), nullptr), sim.state().position[i].y());
      ASSERT_EQ(f.size(), 9u);
      ASSERT_EQ(std::strtod(f[1].c_str(), nullptr), sim.state().time);
      ASSERT_EQ(std::strtod(f[5].c_str(), nullptr), sim.state().velocity[i].x());
      ASSERT_EQ(std::strtod(f[6].c_str(), nullptr), sim.state().velocity[i].y());
      ASSERT_EQ(std::strtod(f[7].c_str(), nullptr), u[i].x());
      ASSERT_EQ(std::strtod(f[8].c_str(), nullptr), u[i].y());
    }
    if (k < w.time.steps) sim.step(u);
  }
}

// trajectory.csv's columns by their header names, for differential-drive robots that
// turn, against the states the run hands its recorders: every column holds its own
// quantity. The control is the data: in the rows compared, x differs from y, vx from vy,
// ux from uy and the left wheel from the right, so a swapped pair of columns fails.
TEST(Run, TrajectoryColumnsHoldWhatTheirNamesSay) {
  TempDir tmp;
  const formation::World w = formation::load_world_string(
      "time: {dt: 0.02, duration: 4}\ngoal: {position: [2, 3]}\nformation: {shape: wedge, spacing: 0.3}\n"
      "controller: {type: leader_follower}\nrobot_defaults: {model: {preset: gritsbot}}\n"
      "robots:\n  - {name: lead, position: [0, 0], leader: true}\n  - {name: f1, position: [-0.4, 0.3], heading: 90}\n"
      "  - {name: f2, position: [-0.3, -0.4], heading: -45}\n");
  std::vector<formation::State> states;
  std::vector<std::vector<Vec2>> commands;
  formation::FunctionRecorder rec([&](const formation::StepView& v) {
    if (!v.recorded) return;
    states.push_back(v.state);
    commands.push_back(v.commands);
  });
  formation::RunOptions o;
  o.out_dir = (tmp.path() / "o").string();
  o.recorders = {&rec};
  formation::run_world(w, o);
  const auto rows = lines(read(tmp / "o" / "trajectory.csv"));
  const auto header = split(rows.at(0));
  auto col = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t n = w.robots.size();
  ASSERT_EQ(rows.size(), 1 + states.size() * n);
  int wheels_apart = 0, axes_apart = 0;
  for (std::size_t k = 0; k < states.size(); ++k) {
    const formation::State& s = states[k];
    for (std::size_t i = 0; i < n; ++i) {
      const auto f = split(rows[1 + k * n + i]);
      auto num = [&](const std::string& name) { return std::strtod(f.at(col(name)).c_str(), nullptr); };
      ASSERT_EQ(std::stoll(f.at(col("step"))), s.step);
      ASSERT_EQ(num("t"), s.time);
      ASSERT_EQ(f.at(col("robot")), w.robots[i].name);
      EXPECT_EQ(num("x"), s.position[i].x());
      EXPECT_EQ(num("y"), s.position[i].y());
      EXPECT_EQ(num("vx"), s.velocity[i].x());
      EXPECT_EQ(num("vy"), s.velocity[i].y());
      EXPECT_EQ(num("ux"), commands[k][i].x());
      EXPECT_EQ(num("uy"), commands[k][i].y());
      EXPECT_EQ(num("theta"), std::atan2(std::sin(s.heading[i]), std::cos(s.heading[i])));
      EXPECT_EQ(num("omega"), s.angular_velocity[i]);
      EXPECT_EQ(num("wheel_left"), s.wheel_left[i]);
      EXPECT_EQ(num("wheel_right"), s.wheel_right[i]);
      wheels_apart += std::abs(s.wheel_left[i] - s.wheel_right[i]) > 1e-3;
      axes_apart += s.position[i].x() != s.position[i].y() && s.velocity[i].x() != s.velocity[i].y() &&
                    commands[k][i].x() != commands[k][i].y();
    }
  }
  EXPECT_GT(wheels_apart, 10);
  EXPECT_GT(axes_apart, 10);
}

TEST(Run, SummaryAgreesWithTheTrajectory) {
  TempDir tmp;
  const formation::World w = formation::load_world_string(kSmall);
  const formation::Summary s = run_into(w, tmp / "o");
  const auto rows = lines(read(tmp / "o" / "trajectory.csv"));
  const std::size_t n = w.robots.size();
  std::vector<formation::State> states;
  double effort = 0;
  for (std::size_t r = 1; r < rows.size(); r += n) {
    formation::State st;
    for (std::size_t i = 0; i < n; ++i) {
      const auto f = split(rows[r + i]);
      EXPECT_EQ(f[2], w.robots[i].name);
      st.position.emplace_back(std::stod(f[3]), std::stod(f[4]));
      if (r + n < rows.size()) effort += (std::pow(std::stod(f[7]), 2) + std::pow(std::stod(f[8]), 2)) * w.time.dt;
    }
    states.push_back(st);
  }
  double min_rr = 1e9, min_ro = 1e9, lead_path = 0;
  for (std::size_t k = 0; k < states.size(); ++k) {
    formation::State full = states[k];
    full.velocity.assign(n, Vec2::Zero());
    const formation::Clearances c = formation::clearances_naive(w, full);
    min_rr = std::min(min_rr, c.robot_robot);
    min_ro = std::min(min_ro, c.robot_obstacle);
    if (k > 0) lead_path += (states[k].position[0] - states[k - 1].position[0]).norm();
  }
  double csv_rr = 1e9, csv_ro = 1e9;
  const auto gaps = lines(read(tmp / "o" / "clearances.csv"));
  ASSERT_EQ(gaps.size(), states.size() + 1);
  for (std::size_t k = 1; k < gaps.size(); ++k) {
    const auto f = split(gaps[k]);
    csv_rr = std::min(csv_rr, std::stod(f[2]));
    csv_ro = std::min(csv_ro, std::stod(f[3]));
  }
  EXPECT_EQ(csv_rr, *s.min_clearance_robot_robot);
  EXPECT_EQ(csv_ro, *s.min_clearance_robot_obstacle);
  EXPECT_NEAR(*s.min_clearance_robot_robot, min_rr, 1e-12);
  EXPECT_NEAR(*s.min_clearance_robot_obstacle, min_ro, 1e-12);
  EXPECT_NEAR(s.path_length[0].second, lead_path, 1e-9);
  EXPECT_NEAR(s.control_effort, effort, 1e-9 * effort);
  EXPECT_GT(effort, 0);
}

TEST(Run, SameWorldTwiceGivesIdenticalBytes) {
  TempDir tmp;
  const formation::World w = shipped("obstacle_field");
  run_into(w, tmp / "a");
  run_into(formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/obstacle_field.yaml"), tmp / "b");
  for (const char* f : {"trajectory.csv", "clearances.csv", "contacts.csv", "world.json"})
    EXPECT_EQ(read(tmp / "a" / f), read(tmp / "b" / f)) << f;
  // summary.json differs only in its two timing fields.
  auto untimed = [](std::string j) {
    std::string out;
    for (const auto& l : lines(j))
      if (l.find("wall_seconds") == std::string::npos && l.find("steps_per_second") == std::string::npos) out += l;
    return out;
  };
  EXPECT_EQ(untimed(read(tmp / "a" / "summary.json")), untimed(read(tmp / "b" / "summary.json")));
}

// Without a recorder of the caller's, a state is observed on a worker while Box2D takes
// the next step; with one, in line. Both must write the same bytes, on worlds whose
// observers feed back: stall escapes (virtual discs, detours), faults and their
// recoveries in events.csv, a graph that splits.
TEST(Run, ObservingBesideTheStepWritesTheBytesOfObservingInLine) {
  const int threads = formation::detail::threads();
  formation::detail::set_threads(2);
  for (const char* name : {"strategies/trap_virtual_obstacle", "strategies/trap_random_walk",
                           "faults/follower_fails_in_gap", "faults/leader_fails_virtual", "network/consensus_split"}) {
    TempDir tmp;
    const formation::World w = shipped(name);
    run_into(w, tmp / "beside");
    formation::FunctionRecorder in_line([](const formation::StepView&) {});
    formation::RunOptions o;
    o.out_dir = (tmp / "in_line").string();
    o.recorders = {&in_line};
    formation::run_world(w, o);
    for (const char* f : {"trajectory.csv", "clearances.csv", "contacts.csv", "events.csv", "formation.csv",
                          "network.csv", "obstacles.csv"})
      EXPECT_EQ(read(tmp / "beside" / f), read(tmp / "in_line" / f)) << name << ": " << f;
    auto untimed = [](std::string j) {
      std::string out;
      for (const auto& l : lines(j))
        if (l.find("wall_seconds") == std::string::npos && l.find("steps_per_second") == std::string::npos) out += l;
      return out;
    };
    EXPECT_EQ(untimed(read(tmp / "beside" / "summary.json")), untimed(read(tmp / "in_line" / "summary.json"))) << name;
  }
  formation::detail::set_threads(threads);
}

TEST(Run, PaperWorldMatchesGoldenHash) {
  // Update only on purpose (a model change), with the value this prints; see docs/outputs.md.
  TempDir tmp;
  run_into(shipped("paper"), tmp / "o");
  const std::uint64_t h = fnv1a(read(tmp / "o" / "trajectory.csv"));
  std::printf("paper trajectory.csv fnv1a: 0x%016llx\n", static_cast<unsigned long long>(h));
  EXPECT_EQ(h, 0x1530d8b5436d0993ull);
}

TEST(Run, RefusesNonEmptyOutputFolderAndKeepsIt) {
  TempDir tmp;
  fs::create_directories(tmp / "o");
  std::ofstream(tmp / "o" / "notes.txt") << "mine";
  formation::RunOptions o;
  o.out_dir = (tmp / "o").string();
  EXPECT_THROW(formation::run_world(shipped("open_field"), o), formation::OutputError);
  EXPECT_EQ(read(tmp / "o" / "notes.txt"), "mine");
  EXPECT_FALSE(fs::exists(tmp / "o" / "summary.json"));
  o.force = true;
  formation::run_world(formation::load_world_string(kSmall), o);
  EXPECT_TRUE(fs::exists(tmp / "o" / "summary.json"));
  EXPECT_EQ(read(tmp / "o" / "notes.txt"), "mine");
}

TEST(Run, NonFiniteStateIsAnErrorAndWritesNothing) {
  TempDir tmp;
  formation::World w = formation::load_world_string(kSmall);
  w.robots[1].velocity = Vec2(1e39, 0);  // beyond single precision: infinite in Box2D
  formation::RunOptions o;
  o.out_dir = (tmp / "o").string();
  try {
    formation::run_world(w, o);
    FAIL() << "no error";
  } catch (const formation::SimulationError& e) {
    EXPECT_THAT(e.what(), HasSubstr("velocity of robot 'f,1' is not finite in single precision"));
  }
  EXPECT_FALSE(fs::exists(tmp / "o"));
}

TEST(Run, ExpectationsPassAndFail) {
  const formation::Summary collide = formation::run_world(shipped("collide"));
  EXPECT_TRUE(collide.expect_passed);
  EXPECT_GT(collide.contacts_robot_robot + collide.contacts_robot_obstacle, 0);
  const formation::Summary fail =
      formation::run_world(formation::load_world_file(std::string(FORMATION_TEST_DATA_DIR) + "/expect_fail.yaml"));
  EXPECT_FALSE(fail.expect_passed);
  ASSERT_EQ(fail.expect_failures.size(), 1u);
  EXPECT_THAT(fail.expect_failures[0], HasSubstr("expected collision_free, but"));
  const formation::Summary late = formation::run_world(
      formation::load_world_string(std::string(kSmall) + "expect: {reach_goal_within: 1}\n"));
  EXPECT_FALSE(late.expect_passed);
  EXPECT_THAT(late.expect_failures.at(0), HasSubstr("by t=1 s"));
}

TEST(Run, ExpectationsOnHowTheRunEnds) {
  // Each key both ways on one small run: a bound it meets passes, one it misses fails and
  // says by how much.
  const formation::Summary base = formation::run_world(formation::load_world_string(kSmall));
  const double gd = base.final_goal_distance, fd = *base.max_follower_distance;
  const std::int64_t contacts = base.contacts_robot_robot + base.contacts_robot_obstacle;
  auto failures = [&](const std::string& expect) {
    return formation::run_world(formation::load_world_string(std::string(kSmall) + "expect: {" + expect + "}\n"))
        .expect_failures;
  };
  auto num = [](double v) { return std::to_string(v); };
  EXPECT_TRUE(failures("goal_distance_below: " + num(gd + 0.01)).empty());
  EXPECT_THAT(failures("goal_distance_below: " + num(gd - 0.01)).at(0), HasSubstr("m of the goal, but it ended"));
  EXPECT_TRUE(failures("follower_distance_below: " + num(fd + 0.01)).empty());
  EXPECT_THAT(failures("follower_distance_below: " + num(fd - 0.01)).at(0), HasSubstr("m of the leader, but one ended"));
  EXPECT_TRUE(failures("contacts_at_most: " + std::to_string(contacts + 1)).empty());
  EXPECT_TRUE(failures("connected_at_end: true").empty());
  EXPECT_THAT(failures("connected_at_end: false").at(0), HasSubstr("split at the end, but it was connected"));
  EXPECT_THAT(formation::test::error_of(std::string(kSmall) + "expect: {formed_at_end: true}\n"),
              HasSubstr("expect.formed_at_end needs a 'formation' block"));
  EXPECT_THAT(formation::test::error_of(std::string(kSmall) + "expect: {contacts_at_most: -1}\n"),
              HasSubstr("expect.contacts_at_most must be >= 0"));
  // A run with contacts: at most none fails.
  const std::string hit = "goal: {position: [20, 0]}\ntime: {dt: 0.01, duration: 20}\n"
                          "controller: {alpha: 0.5, goal_gain: 0.5, beta: 0, damping: 0.5}\n"
                          "robots:\n  - {name: a, position: [0, 0], leader: true}\n  - {name: b, position: [0, 4]}\n"
                          "obstacles:\n  - {name: wall, position: [10, 0.5], radius: 2}\n";
  const formation::Summary h = formation::run_world(formation::load_world_string(hit + "expect: {contacts_at_most: 0}\n"));
  ASSERT_FALSE(h.expect_passed);
  EXPECT_THAT(h.expect_failures[0], HasSubstr("expected at most 0 contact(s), but"));
  // formed_at_end and formed_after on a wedge that forms at some time T.
  std::string wedge = std::string(kSmall) + "formation: {shape: wedge, spacing: 2, formed_tolerance: 0.5}\n";
  wedge.replace(wedge.find("duration: 3}"), 12, "duration: 30}");
  wedge.replace(wedge.find("{alpha: 0.1, beta: 0.5, rho0: 1.5, damping: 0.5}"), 48, "{type: leader_follower, goal_gain: 0.5}");
  const formation::Summary w = formation::run_world(formation::load_world_string(wedge));
  ASSERT_TRUE(w.formation && w.formation->formed_at);
  const double T = *w.formation->formed_at;
  auto wf = [&](const std::string& expect) {
    return formation::run_world(formation::load_world_string(wedge + "expect: {" + expect + "}\n")).expect_failures;
  };
  const bool formed_end = w.formation->shape_error_final <= 0.5;
  EXPECT_EQ(wf(std::string("formed_at_end: ") + (formed_end ? "true" : "false")).size(), 0u);
  EXPECT_EQ(wf(std::string("formed_at_end: ") + (formed_end ? "false" : "true")).size(), 1u);
  EXPECT_TRUE(wf("formed_after: " + num(T - 0.05)).empty());
  EXPECT_THAT(wf("formed_after: " + num(T + 0.05)).at(0), HasSubstr("no earlier than"));
}

TEST(Run, ContactsNameBothBodiesOfEachKind) {
  // Repulsion off: the leader 'a' runs into 'wall', then 'a' and 'b' are pulled together.
  const formation::World w = formation::load_world_string(
      "goal: {position: [20, 0]}\ntime: {dt: 0.01, duration: 20}\n"
      "controller: {alpha: 0.5, goal_gain: 0.5, beta: 0, damping: 0.5}\n"
      "robots:\n  - {name: a, position: [0, 0], leader: true}\n  - {name: b, position: [0, 4]}\n"
      "obstacles:\n  - {name: wall, position: [10, 0.5], radius: 2}\n"
      "expect: {collision_free: true}\n");
  TempDir tmp;
  const formation::Summary s = run_into(w, tmp / "o");
  EXPECT_GT(s.contacts_robot_robot, 0);
  EXPECT_GT(s.contacts_robot_obstacle, 0);
  const std::string csv = read(tmp / "o" / "contacts.csv");
  EXPECT_THAT(csv, HasSubstr(",a,b,robot-robot,disc\n"));
  EXPECT_THAT(csv, HasSubstr(",a,wall,robot-obstacle,disc\n"));
  ASSERT_FALSE(s.expect_passed);
  // The time the message names is when trajectory.csv first puts a within touching
  // distance (0.5 + 2 m) of the wall's centre, to within a step: Box2D finds the contact
  // from the state a step ends in.
  double touch = -1;
  for (const std::string& l : lines(read(tmp / "o" / "trajectory.csv"))) {
    std::vector<std::string> c;
    std::stringstream in(l);
    for (std::string x; std::getline(in, x, ',');) c.push_back(x);
    if (c.size() < 5 || c[2] != "a") continue;
    if (std::hypot(std::stod(c[3]) - 10, std::stod(c[4]) - 0.5) < 2.5) {
      touch = std::stod(c[1]);
      break;
    }
  }
  ASSERT_GT(touch, 0) << "a never came within 2.5 m of the wall's centre";
  const std::string& m = s.expect_failures.at(0);
  ASSERT_THAT(m, HasSubstr("the first: 'a' and 'wall' at t="));
  const double said = std::stod(m.substr(m.find("at t=") + 5));
  EXPECT_NEAR(said, touch, 0.0100001) << m;
}

TEST(Run, StopAtGoalEndsAtTheFirstStateWithin) {
  const formation::World w = formation::load_world_string(
      "time: {dt: 0.01, duration: 100, stop_at_goal: true}\ngoal: {position: [5, 0], tolerance: 0.5}\n"
      "controller: {goal_gain: 0.5, damping: 1}\nrobots:\n  - {position: [0, 0], leader: true}\n");
  const formation::Summary s = formation::run_world(w);
  ASSERT_TRUE(s.time_to_goal);
  EXPECT_LT(s.steps, w.time.steps);
  EXPECT_DOUBLE_EQ(*s.time_to_goal, s.sim_time);
  EXPECT_LE(s.final_goal_distance, 0.5);
  EXPECT_GT(s.final_goal_distance, 0.45);
  EXPECT_FALSE(s.min_clearance_robot_robot.has_value());
  EXPECT_FALSE(s.max_follower_distance.has_value());
}

TEST(Run, CancelledRunWritesNothing) {
  TempDir tmp;
  formation::RunOptions o;
  o.out_dir = (tmp / "o").string();
  std::int64_t seen = 0;
  o.progress = [&](std::int64_t done, std::int64_t) { seen = done; };
  o.cancelled = [&] { return seen >= 50; };
  EXPECT_THROW(formation::run_world(shipped("paper"), o), formation::RunCancelled);
  EXPECT_EQ(seen, 50);
  EXPECT_FALSE(fs::exists(tmp / "o"));

  // Every folder it made for a nested --out goes too; one that was there stays.
  o.out_dir = (tmp / "a" / "b" / "c").string();
  seen = 0;
  EXPECT_THROW(formation::run_world(shipped("paper"), o), formation::RunCancelled);
  EXPECT_FALSE(fs::exists(tmp / "a"));
  EXPECT_TRUE(fs::exists(tmp.path()));
}

TEST(Run, ClearanceFieldIsEmptyWhereThereIsNoPair) {
  TempDir tmp;
  run_into(shipped("open_field"), tmp / "o");  // four robots, no obstacles
  const auto gaps = lines(read(tmp / "o" / "clearances.csv"));
  ASSERT_GT(gaps.size(), 2u);
  for (std::size_t k = 1; k < gaps.size(); ++k) {
    ASSERT_EQ(gaps[k].back(), ',') << gaps[k];
    ASSERT_NE(gaps[k][gaps[k].size() - 2], ',') << "robot-robot gap present: " << gaps[k];
  }
}

// reach_goal_within means "at the goal by then and still there at the end"; a leader that
// touches the goal and coasts on fails it, and touch_goal_within asks only for the touch.
// summary.json says which with at_goal_at_end. The control: the same leader, damped,
// stops at the goal and passes both.
TEST(Run, ReachingTheGoalMeansStayingThereAndTouchingItDoesNot) {
  auto run = [](const char* damping, const char* key) {
    return formation::run_world(formation::load_world_string(
        std::string("time: {dt: 0.01, duration: 20}\ngoal: {position: [5, 0], tolerance: 0.3}\n"
                    "controller: {goal_gain: 0.5, damping: ") + damping + ", max_speed: 3}\n"
                    "robots:\n  - {name: a, position: [0, 0], leader: true, velocity: [2, 0]}\n"
                    "expect: {" + key + ": 15}\n"));
  };
  const formation::Summary coast = run("0", "reach_goal_within"), touch = run("0", "touch_goal_within");
  ASSERT_TRUE(coast.reached_goal);
  EXPECT_FALSE(coast.at_goal_at_end);
  EXPECT_FALSE(coast.expect_passed);
  EXPECT_THAT(coast.expect_failed, testing::ElementsAre("reach_goal_within"));
  EXPECT_THAT(coast.expect_failures.at(0), HasSubstr("and left:"));
  EXPECT_TRUE(touch.expect_passed);
  const formation::Summary stop = run("2", "reach_goal_within");
  EXPECT_TRUE(stop.at_goal_at_end);
  EXPECT_TRUE(stop.expect_passed) << (stop.expect_failures.empty() ? "" : stop.expect_failures[0]);
}
