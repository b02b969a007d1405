// Hostile and absurd inputs (issue 11): each finding a regression test, seen to fail
// before its fix.
#include "temp_name_spy.hpp"
#include <formation/run.hpp>
#include <formation/world_loader.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_files.hpp"
#include "world_spec.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <unistd.h>

using formation::LoadError;
using formation::load_world_string;
using formation::test::error_of;
using testing::HasSubstr;
using testing::Not;
namespace fs = std::filesystem;

namespace {

const std::string kGoal = "goal: {position: [10, 0]}\n";

}  // namespace

// 1. A tiny radius made the overlap hash's cell index overflow int64 (undefined
//    behaviour), and two robots at one point passed the start check.
TEST(Hardening, TinyRadiiAreRefusedNotHashedPastInt64) {
  const std::string e = error_of(kGoal + "robot_defaults: {radius: 1e-30}\n"
                                 "robots:\n  - {name: a, position: [3, 3], leader: true}\n  - {name: b, position: [3, 3]}\n");
  EXPECT_THAT(e, HasSubstr("w.yaml:2:26: error: robot_defaults.radius must be from 0.001 to 10000 m"));
}

// 2. Generated positions skipped the +-1e5 coordinate limit.
TEST(Hardening, GeneratedBodiesObeyTheCoordinateLimit) {
  EXPECT_THAT(error_of(kGoal + "robots:\n  - {name: a, position: [0, 0], leader: true}\n"
                               "  - {generate: grid, origin: [1, 1], rows: 2, cols: 2, spacing: 1e30}\n"),
              HasSubstr("w.yaml:4:5: error: robots[1] places a body at (1e+30, 1), beyond +-1e5 m"));
  EXPECT_THAT(error_of(kGoal + "robots:\n  - {name: a, position: [0, 0], leader: true}\n"
                               "  - {generate: ring, center: [0, 50], ring_radius: 1e53, count: 3}\n"),
              HasSubstr("beyond +-1e5 m"));
}

// 5. Tiny files that ask for unbounded work.
TEST(Hardening, LimitsOnWorkAreCheckedBeforeTheWork) {
  // Each message comes from a check made before the work: the count of bodies is read
  // from the counts, not from generating them (that took 13 s and 10 GB before).
  EXPECT_THAT(error_of(kGoal + "robots:\n  - {name: a, position: [0, 0], leader: true}\n"
                               "  - {generate: random, region: {min: [2, 2], max: [4, 4]}, count: 50, max_attempts: 1e15}\n"),
              HasSubstr("max_attempts must be a whole number"));
  EXPECT_THAT(error_of(kGoal + "robots:\n  - {name: a, position: [0, 0], leader: true}\n"
                               "  - {generate: random, region: {min: [2, 2], max: [4, 4]}, count: 50, max_attempts: 100000000}\n"),
              HasSubstr("max_attempts must be from 1 to 1000000"));
  // Eight aliases of one large generator: refused at once, before generating anything.
  std::string aliases = kGoal + "robots:\n  - {name: a, position: [0, 0], leader: true}\n"
                                "  - &big {generate: grid, name: g, origin: [-900, -900], rows: 1000, cols: 900, spacing: 2}\n";
  for (int k = 0; k < 7; ++k) aliases += "  - *big\n";
  EXPECT_THAT(error_of(aliases), HasSubstr("bodies in all; at most 1000000 are allowed"));
  EXPECT_THAT(error_of("time: {dt: 0.001, duration: 100000}\n" + kGoal +
                       "robots:\n  - {name: a, position: [0, 0], leader: true}\n"
                       "  - {generate: grid, origin: [-100, -100], rows: 40, cols: 40, spacing: 2}\n"),
              HasSubstr("steps x robots = 1.601e+11; at most 1e+11 are allowed"));
}

TEST(Hardening, AnEndlessFileIsCutOff) {
  try {
    formation::load_world_file("/dev/zero");
    FAIL() << "no error";
  } catch (const LoadError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/dev/zero:1:1: error: the world file is larger than 64 MiB"));
  }
}

// 6. summary.json was quadratic in the robot count (its speed is measured by
// BM_SummaryJson in bench/formation_bench.cpp); here: every robot, in world order.
TEST(Hardening, ManyRobotsAllGetTheirPathLengthInOrder) {
  const formation::World w = load_world_string(
      "time: {dt: 0.01, duration: 0.01}\ngoal: {position: [1000, 0]}\nrobots:\n"
      "  - {name: a, position: [-10, 0], leader: true}\n"
      "  - {generate: grid, origin: [0, 0], rows: 300, cols: 300, spacing: 1.5}\n");
  formation::Summary s = formation::run_world(w);
  const std::string json = formation::summary_json(s);
  const auto first = json.find("\"robot0\": "), last = json.find("\"robot89999\": ");
  ASSERT_NE(first, std::string::npos);
  ASSERT_NE(last, std::string::npos);
  EXPECT_LT(first, last);
  EXPECT_LT(json.find("\"a\": "), first);  // the leader, first in the world file
}

// 7. Values accepted and then silently wrong.
TEST(Hardening, HugeGainsAndMassesAreRefusedOrHandled) {
  const std::string robots = "robots:\n  - {name: a, position: [0, 0], leader: true}\n";
  // A gain beyond 1e12 is refused (goal_gain 1e160 used to overflow |a| and command 0);
  // the largest allowed one is handled: the leader moves at max_accel.
  EXPECT_THAT(error_of("controller: {goal_gain: 1e160}\n" + kGoal + robots),
              HasSubstr("w.yaml:1:25: error: controller.goal_gain must be at most 1e+12"));
  const formation::World w = load_world_string("time: {duration: 1}\ncontroller: {goal_gain: 1e12}\n" + kGoal + robots);
  const formation::Summary s = formation::run_world(w);
  EXPECT_GT(s.path_length[0].second, 0.5);
  EXPECT_THAT(error_of(kGoal + "robots:\n  - {name: a, position: [0, 0], leader: true, mass: 1e-300}\n"),
              HasSubstr("w.yaml:3:53: error: robots[0].mass must be from 1e-06 to 1e+06 kg"));
  EXPECT_THAT(error_of(kGoal + "robots:\n  - {name: a, position: [0, 0], leader: true, mass: 1e300}\n"),
              HasSubstr("robots[0].mass must be from 1e-06 to 1e+06 kg"));
  EXPECT_THAT(error_of(kGoal + "controller: {beta: 1e300}\n" + robots), HasSubstr("controller.beta must be at most 1e+12"));
}

// 8. Messages echoed raw control characters and unbounded text.
TEST(Hardening, MessagesAreOneReadableLine) {
  const std::string e = error_of(kGoal + "robots:\n  - {name: a, position: [0, 0], leader: true}\n"
                                 "controller: {type: \"\\e]0;owned\\a\"}\n");
  EXPECT_THAT(e, HasSubstr("'\\x1b]0;owned\\x07' is unknown"));
  for (char c : e) EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20 || c == 0x7f) << "raw control character in: " << e;
  const std::string long_name(100000, 'x');
  const std::string e2 = error_of(kGoal + "robots:\n  - {name: a, position: [0, 0], leader: true}\n"
                                  "controller: {type: " + long_name + "}\n");
  EXPECT_LT(e2.size(), 600u);
  EXPECT_THAT(e2, HasSubstr("xxx..."));
}

// 10. A symlink planted at the temporary name redirected the write to its target. Every
//     output is now staged in a file mkstemp makes (O_EXCL at a fresh name), so no name
//     can be planted first; a link planted at an output's own name is replaced by the
//     rename, never written through. A writer that opened either name itself fails here.
TEST(Hardening, TemporaryFilesNeverFollowAPlantedSymlink) {
  formation::test::TempDir tmp;
  fs::create_directories(tmp / "out");
  const fs::path victim = tmp / "victim.txt";
  std::ofstream(victim) << "precious";
  const std::vector<std::string> names = {"summary.json", "world.json", "trajectory.csv", "contacts.csv",
                                          "clearances.csv"};
  for (const std::string& name : names) fs::create_symlink(victim, tmp / "out" / name);
  formation::RunOptions o;
  o.out_dir = (tmp / "out").string();
  o.force = true;
  formation::test::clear_temp_templates();
  formation::run_world(load_world_string("time: {duration: 0.1}\n" + kGoal +
                                         "robots:\n  - {name: a, position: [0, 0], leader: true}\n"),
                       o);
  const std::vector<std::string> templates = formation::test::temp_templates();
  for (const std::string& name : names) {
    const std::string expected = (tmp / "out" / ("." + name + ".partial-XXXXXX")).string();
    EXPECT_NE(std::find(templates.begin(), templates.end(), expected), templates.end())
        << name << " was not staged through mkstemp";
    EXPECT_FALSE(fs::is_symlink(tmp / "out" / name)) << name;
  }
  EXPECT_EQ(formation::test::read(victim), "precious");
  EXPECT_THAT(formation::test::read(tmp / "out" / "summary.json"), HasSubstr("\"steps\": 10"));
}

// 3. A failed commit replaced some outputs and not others.
TEST(Hardening, AFailedCommitReplacesNothing) {
  formation::test::TempDir tmp;
  formation::RunOptions o;
  o.out_dir = (tmp / "out").string();
  const formation::World w = load_world_string("time: {duration: 0.1}\n" + kGoal +
                                               "robots:\n  - {name: a, position: [0, 0], leader: true}\n");
  formation::run_world(w, o);
  const std::string before = formation::test::read(tmp / "out" / "summary.json");
  // trajectory.csv's place is taken by a folder: the commit must fail and leave the old files.
  fs::remove(tmp / "out" / "trajectory.csv");
  fs::create_directories(tmp / "out" / "trajectory.csv" / "inside");
  o.force = true;
  const formation::World w2 = load_world_string("time: {duration: 0.2}\n" + kGoal +
                                                "robots:\n  - {name: a, position: [0, 0], leader: true}\n");
  EXPECT_THROW(formation::run_world(w2, o), formation::OutputError);
  EXPECT_EQ(formation::test::read(tmp / "out" / "summary.json"), before);
  for (const auto& e : fs::directory_iterator(tmp / "out"))
    EXPECT_NE(e.path().filename().string()[0], '.') << "left behind: " << e.path();
}

// 5. An explicit list of 1.27M robots (57 MB) took 94 s and 8.7 GB in yaml-cpp's node
//    tree. The nodes are now counted before the tree is built, and the first node past
//    the limit is named.
namespace {

std::string robot_list(int n) {
  std::string t = kGoal + "robots:\n  - {name: r0, position: [0, 0], leader: true}\n";
  for (int i = 1; i < n; ++i)
    t += "  - {name: r" + std::to_string(i) + ", position: [" + std::to_string(2 * i) + ", 0]}\n";
  return t;
}

// The message from check_node_count, or "" when it lets the text through.
std::string count_error(const std::string& text, std::int64_t limit) {
  try {
    formation::detail::check_node_count(text, "list.yaml", {}, limit);
  } catch (const LoadError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Hardening, TooManyYamlNodesAreRefusedAtTheNodePastTheLimit) {
  // goal: map + key + map + key + seq + 2 = 7 nodes; robots: key + seq; r0: 9; others: 7.
  const std::string ten = robot_list(10);
  EXPECT_EQ(count_error(ten, 7 + 2 + 9 + 9 * 7), "");
  // One fewer: the last scalar of the last robot (its y, 0) is the one too many.
  EXPECT_THAT(count_error(ten, 7 + 2 + 9 + 9 * 7 - 1),
              HasSubstr("list.yaml:12:31: error: the world file holds more than 80 YAML nodes; write large teams as generators"));
  // Comments and long names inflate the byte scan's bound but not the count: the exact
  // count decides.
  std::string commented = ten;
  for (int k = 0; k < 200; ++k) commented += "# a b c d e f g h : - [ {\n";
  EXPECT_EQ(count_error(commented, 81), "");
  EXPECT_THAT(count_error(commented, 80), HasSubstr("more than 80 YAML nodes"));
  // Not YAML: left to the parse proper, which names the line.
  std::string broken = "robots: [a, b\n";
  for (int k = 0; k < 20; ++k) broken += "# a b c d e f g h\n";
  EXPECT_EQ(count_error(broken, 10), "");
  EXPECT_THAT(error_of("robots: [a, b\n"), HasSubstr("not valid YAML"));
}

TEST(Hardening, AWorldOfTooManyNodesIsRefusedBeforeItsTreeIsBuilt) {
  // 150,000 robots one by one: 1,050,000 nodes, past kMaxYamlNodes (1,000,000).
  EXPECT_THAT(error_of(robot_list(150000)), HasSubstr("holds more than 1000000 YAML nodes"));
  // 20,000 are fine.
  EXPECT_EQ(load_world_string(robot_list(20000), "list.yaml").robots.size(), 20000u);
}

// Audit of c6905cd, finding 8: a robot wholly inside a solid shape was accepted (the
// start check saw only the edges within the grid's reach), and step 0 threw it out
// through the shape. Now refused at the robot's line, naming the shape, at any depth. The
// control: the same robot just outside each shape is accepted.
TEST(Hardening, ARobotWhollyInsideASolidShapeIsRefusedAtAnyDepth) {
  const std::string base = "time: {dt: 0.01, duration: 2}\ngoal: {position: [100, 0], tolerance: 0.2}\n"
                           "robots:\n  - {name: leader, position: [";
  const std::vector<std::pair<std::string, std::string>> shapes = {
      {"{name: tile, polygon: [[-1, -1], [1, -1], [1, 1], [-1, 1]]}", "60"},
      {"{name: hall, position: [0, 0], box: [100, 100]}", "60"},
      {"{name: crate, position: [0, 0], box: [8, 8], angle: 30}", "60"},
  };
  for (const auto& [shape, outside] : shapes) {
    const std::string name = shape.substr(7, shape.find(',') - 7);
    EXPECT_THAT(error_of(base + "0, 0], leader: true}\nobstacles:\n  - " + shape + "\n"),
                HasSubstr("w.yaml:4:30: error: robot 'leader' at (0, 0) overlaps obstacle '" + name + "' at the start"))
        << shape;
    EXPECT_EQ(error_of(base + outside + ", 0], leader: true}\nobstacles:\n  - " + shape + "\n"), "(no error)") << shape;
  }
  // A 20 m x 20 m solid block of a map (40 x 40 cells of 0.5 m), the robot at its centre.
  formation::test::TempDir tmp;
  std::ofstream(tmp.path() / "block.pgm", std::ios::binary) << "P5\n40 40\n255\n" << std::string(1600, '\0');
  const std::string map = "map: {image: " + (tmp.path() / "block.pgm").string() + ", resolution: 0.5, origin: [-10, -10, 0]}\n";
  EXPECT_THAT(error_of(base + "0, 0], leader: true}\n" + map), HasSubstr("overlaps obstacle 'map#1' at the start"));
  EXPECT_EQ(error_of(base + "12, 0], leader: true}\n" + map), "(no error)");
}
