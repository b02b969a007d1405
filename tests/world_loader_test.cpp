#include <formation/world_loader.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_files.hpp"

#include <cmath>
#include <string>

using formation::LoadError;
using formation::load_world_string;
using formation::test::error_of;
using testing::HasSubstr;
using testing::Not;

namespace {

// A valid minimal world; tests append or replace lines.
const std::string kMinimal =
    "goal: {position: [10, 0]}\n"
    "robots:\n"
    "  - {name: leader, position: [0, 0], leader: true}\n"
    "  - {name: f1, position: [0, 3]}\n";

}  // namespace

TEST(WorldLoader, MinimalWorldGetsDefaults) {
  const formation::World w = load_world_string(kMinimal, "dir/minimal.yaml");
  EXPECT_EQ(w.name, "minimal");
  EXPECT_EQ(w.robots.size(), 2u);
  EXPECT_EQ(w.leader, 0u);
  EXPECT_DOUBLE_EQ(w.time.dt, 0.01);
  EXPECT_EQ(w.time.steps, 6000);
  EXPECT_DOUBLE_EQ(w.robots[1].radius, 0.5);
  EXPECT_DOUBLE_EQ(w.robots[1].mass, 1.0);
  EXPECT_DOUBLE_EQ(w.goal.tolerance, 0.5);
  EXPECT_EQ(w.record_every, 1);
  EXPECT_FALSE(w.expect.collision_free.has_value());
}

TEST(WorldLoader, SpecificGainsDefaultToBaseGains) {
  const formation::World w = load_world_string(
      kMinimal + "controller: {alpha: 0.3, beta: 2, rho0: 4, robot_range: 1.5, goal_gain: 0.7}\n");
  EXPECT_DOUBLE_EQ(w.controller.goal_gain, 0.7);
  EXPECT_DOUBLE_EQ(w.controller.robot_attraction, 0.3);
  EXPECT_DOUBLE_EQ(w.controller.robot_repulsion, 2);
  EXPECT_DOUBLE_EQ(w.controller.obstacle_repulsion, 2);
  EXPECT_DOUBLE_EQ(w.controller.robot_range, 1.5);
  EXPECT_DOUBLE_EQ(w.controller.obstacle_range, 4);
  EXPECT_EQ(w.controller.obstacle_force, formation::ObstacleForce::Paper);
}

TEST(WorldLoader, StepsAreRoundedDurationOverDt) {
  const formation::World w = load_world_string(kMinimal + "time: {dt: 0.03, duration: 1}\n");
  EXPECT_EQ(w.time.steps, 33);
}

TEST(WorldLoader, UnknownKeyNamesKeyAndLine) {
  const std::string e = error_of(kMinimal + "controller:\n  alpha: 1\n  betta: 2\n");
  EXPECT_THAT(e, HasSubstr("w.yaml:7:3: error:"));
  EXPECT_THAT(e, HasSubstr("unknown key 'betta' in controller"));
}

TEST(WorldLoader, UnknownTopLevelKey) {
  EXPECT_THAT(error_of("colour: red\n" + kMinimal), HasSubstr("w.yaml:1:1: error: unknown key 'colour'"));
}

TEST(WorldLoader, UnknownRobotKey) {
  const std::string e = error_of(kMinimal + "  - {name: f2, position: [3, 3], colour: red}\n");
  EXPECT_THAT(e, HasSubstr("w.yaml:5:34: error: unknown key 'colour' in robots[2]"));
}

TEST(WorldLoader, WrongType) {
  const std::string e = error_of(kMinimal + "time: {dt: fast}\n");
  EXPECT_THAT(e, HasSubstr("w.yaml:5:12: error: time.dt must be a number, got 'fast'"));
  EXPECT_THAT(error_of(kMinimal + "time: {stop_at_goal: 3}\n"), HasSubstr("time.stop_at_goal must be true or false"));
  EXPECT_THAT(error_of(kMinimal + "record: {every: 2.5}\n"), HasSubstr("record.every must be a whole number"));
  EXPECT_THAT(error_of("goal: {position: [1, 2, 3]}\nrobots: []\n"), HasSubstr("goal.position must be a pair [x, y]"));
}

TEST(WorldLoader, NonFiniteNumbers) {
  EXPECT_THAT(error_of(kMinimal + "controller: {alpha: .inf}\n"),
              HasSubstr("w.yaml:5:21: error: controller.alpha must be a finite number, got '.inf'"));
  EXPECT_THAT(error_of(kMinimal + "controller: {beta: .nan}\n"), HasSubstr("controller.beta must be a finite number"));
  EXPECT_THAT(error_of(kMinimal + "controller: {beta: 1e999}\n"), HasSubstr("controller.beta must be a finite number"));
}

TEST(WorldLoader, OutOfRangeNumbers) {
  EXPECT_THAT(error_of(kMinimal + "time: {dt: 0}\n"), HasSubstr("w.yaml:5:12: error: time.dt must be > 0 s"));
  EXPECT_THAT(error_of(kMinimal + "time: {dt: -0.1}\n"), HasSubstr("time.dt must be > 0"));
  EXPECT_THAT(error_of(kMinimal + "time: {dt: 1e-300, duration: 1e-300}\n"), HasSubstr("time.dt must be at least 1e-6 s"));
  EXPECT_THAT(error_of(kMinimal + "  - {name: f2, position: [5, 5], radius: 0}\n"),
              HasSubstr("w.yaml:5:42: error: robots[2].radius must be > 0 m, got 0"));
  EXPECT_THAT(error_of(kMinimal + "  - {name: f2, position: [5, 5], radius: -1}\n"),
              HasSubstr("robots[2].radius must be > 0"));
  EXPECT_THAT(error_of(kMinimal + "  - {name: f2, position: [5, 5], mass: 0}\n"), HasSubstr("robots[2].mass must be > 0"));
  EXPECT_THAT(error_of(kMinimal + "controller: {damping: -1}\n"), HasSubstr("controller.damping must be >= 0"));
  EXPECT_THAT(error_of(kMinimal + "controller: {rho0: 0}\n"), HasSubstr("controller.rho0 must be > 0"));
  EXPECT_THAT(error_of(kMinimal + "record: {every: 0}\n"), HasSubstr("record.every must be >= 1"));
  EXPECT_THAT(error_of(kMinimal + "obstacles:\n  - {position: [5, 5], radius: 0}\n"),
              HasSubstr("obstacles[0].radius must be > 0"));
}

TEST(WorldLoader, MissingRequiredKeys) {
  EXPECT_THAT(error_of("robots:\n  - {position: [0, 0], leader: true}\n"),
              HasSubstr("w.yaml:1:1: error: missing required key 'goal'"));
  EXPECT_THAT(error_of("goal: {position: [1, 1]}\n"), HasSubstr("missing required key 'robots'"));
  EXPECT_THAT(error_of("goal: {tolerance: 1}\nrobots: []\n"), HasSubstr("w.yaml:1:7: error: goal needs 'position"));
  EXPECT_THAT(error_of(kMinimal + "  - {name: f2}\n"), HasSubstr("w.yaml:5:5: error: robots[2] needs 'position"));
  EXPECT_THAT(error_of(kMinimal + "obstacles:\n  - {position: [5, 5]}\n"), HasSubstr("obstacles[0] needs a shape: 'radius' (a disc)"));
}

TEST(WorldLoader, LeaderCount) {
  EXPECT_THAT(error_of("goal: {position: [10, 0]}\nrobots:\n  - {position: [0, 0]}\n"),
              HasSubstr("w.yaml:3:3: error: no robot is the leader"));
  const std::string e = error_of(kMinimal + "  - {name: f2, position: [5, 5], leader: true}\n");
  EXPECT_THAT(e, HasSubstr("w.yaml:5:"));
  EXPECT_THAT(e, HasSubstr("a second leader 'f2'"));
  EXPECT_THAT(e, HasSubstr("the first is on line 3"));
}

TEST(WorldLoader, DuplicateNames) {
  const std::string e = error_of(kMinimal + "  - {name: f1, position: [5, 5]}\n");
  EXPECT_THAT(e, HasSubstr("w.yaml:5:12: error: duplicate name 'f1' (first used on line 4)"));
  EXPECT_THAT(error_of(kMinimal + "obstacles:\n  - {name: f1, position: [5, 5], radius: 1}\n"),
              HasSubstr("duplicate name 'f1'"));
}

TEST(WorldLoader, DuplicateKeys) {
  EXPECT_THAT(error_of(kMinimal + "time: {dt: 0.01, dt: 0.02}\n"), HasSubstr("key 'dt' appears twice in time"));
}

TEST(WorldLoader, OverlapsAtStart) {
  const std::string e = error_of(kMinimal + "  - {name: f2, position: [0.5, 0.2]}\n");
  EXPECT_THAT(e, HasSubstr("w.yaml:5:"));
  EXPECT_THAT(e, HasSubstr("robot 'f2' at (0.5, 0.2) overlaps robot 'leader'"));
  const std::string o = error_of(kMinimal + "obstacles:\n  - {name: rock, position: [0, 4], radius: 0.6}\n");
  EXPECT_THAT(o, HasSubstr("w.yaml:4:"));
  EXPECT_THAT(o, HasSubstr("robot 'f1' at (0, 3) overlaps obstacle 'rock'"));
}

TEST(WorldLoader, GoalInsideObstacle) {
  const std::string e = error_of(kMinimal + "obstacles:\n  - {name: rock, position: [10, 1], radius: 1.2}\n");
  EXPECT_THAT(e, HasSubstr("w.yaml:1:18: error: goal (10, 0) lies inside obstacle 'rock'"));
}

TEST(WorldLoader, StepTooLongForContactDetection) {
  EXPECT_THAT(error_of(kMinimal + "time: {dt: 0.5}\ncontroller: {max_speed: 2}\n"),
              HasSubstr("time.dt * controller.max_speed = 1 m per step must be below the smallest robot radius"));
}

TEST(WorldLoader, ArenaChecks) {
  EXPECT_EQ(error_of(kMinimal + "arena: {min: [0, 0], max: [-1, 5]}\n"),
            "w.yaml:5:27: error: arena.max (-1, 5) must be above and right of arena.min (0, 0)");
  // The leader at (0, 0) lies below an arena from y = 1: the error is at the robot's position.
  EXPECT_EQ(error_of(kMinimal + "arena: {min: [0, 1], max: [20, 5]}\n"),
            "w.yaml:3:30: error: robot 'leader' at (0, 0) starts outside the arena");
  EXPECT_EQ(error_of("goal: {position: [30, 3]}\nrobots:\n  - {name: a, position: [2, 3], leader: true}\n"
                     "arena: {min: [0, 1], max: [20, 5]}\n"),
            "w.yaml:1:18: error: goal (30, 3) is outside the arena");
  EXPECT_EQ(error_of("goal: {position: [10, 3]}\nrobots:\n  - {name: a, position: [2, 3], leader: true}\n"
                     "arena: {min: [0, 1], max: [20, 5]}\n"),
            "(no error)");
}

TEST(WorldLoader, NotYamlEmptyOrWrongShape) {
  EXPECT_THAT(error_of(""), HasSubstr("w.yaml:1:1: error: the world file is empty"));
  EXPECT_THAT(error_of("# only a comment\n"), HasSubstr("the world file is empty"));
  EXPECT_THAT(error_of("goal: {position: [1, 2]\nrobots: [\n"), HasSubstr("w.yaml:"));
  EXPECT_THAT(error_of("goal: {position: [1, 2]\nrobots: [\n"), HasSubstr("error: not valid YAML"));
  EXPECT_THAT(error_of("just some text"), HasSubstr("the top level must be a mapping"));
  EXPECT_THAT(error_of("- a\n- b\n"), HasSubstr("the top level must be a mapping"));
  EXPECT_THAT(error_of("\x01\x02\xff binary"), HasSubstr("w.yaml:1:"));
}

TEST(WorldLoader, UnreadableFile) {
  try {
    formation::load_world_file("/nonexistent/world.yaml");
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/world.yaml:1:1: error: cannot read the world file"));
  }
  EXPECT_THROW(formation::load_world_file("/tmp"), LoadError);
}

TEST(WorldLoader, GridGenerator) {
  const formation::World w = load_world_string(
      kMinimal + "  - {generate: grid, name: g, origin: [10, 10], rows: 3, cols: 4, spacing: [2, 3]}\n");
  ASSERT_EQ(w.robots.size(), 14u);
  EXPECT_EQ(w.robots[2].name, "g0");
  EXPECT_EQ(w.robots[13].name, "g11");
  EXPECT_DOUBLE_EQ(w.robots[13].position.x(), 16);
  EXPECT_DOUBLE_EQ(w.robots[13].position.y(), 16);
}

TEST(WorldLoader, RingGenerator) {
  const formation::World w = load_world_string(
      kMinimal + "obstacles:\n  - {generate: ring, center: [30, 0], ring_radius: 5, count: 6, radius: 1}\n");
  ASSERT_EQ(w.obstacles.size(), 6u);
  for (const auto& o : w.obstacles) EXPECT_NEAR((o.position - formation::Vec2(30, 0)).norm(), 5, 1e-12);
  EXPECT_EQ(w.obstacles[5].name, "obstacle5");
}

TEST(WorldLoader, RandomGeneratorIsSeededAndSeparated) {
  const std::string yaml = "seed: 42\n" + kMinimal +
                           "  - {generate: random, region: {min: [20, 20], max: [40, 40]}, count: 50, "
                           "min_separation: 0.5}\n"
                           "obstacles:\n  - {generate: random, name: rock, region: {min: [20, 20], max: [40, 40]},"
                           " count: 10, radius: 1, min_separation: 0.5}\n";
  const formation::World a = load_world_string(yaml), b = load_world_string(yaml);
  ASSERT_EQ(a.robots.size(), 52u);
  for (std::size_t i = 0; i < a.robots.size(); ++i) EXPECT_EQ(a.robots[i].position, b.robots[i].position);
  for (std::size_t i = 2; i < a.robots.size(); ++i) {
    for (std::size_t j = i + 1; j < a.robots.size(); ++j)
      EXPECT_GE((a.robots[i].position - a.robots[j].position).norm() - 1.0, 0.5);
    for (const auto& o : a.obstacles) EXPECT_GE((a.robots[i].position - o.position).norm() - 1.5, 0.5);
    EXPECT_GE(a.robots[i].position.x(), 20.5);
    EXPECT_LE(a.robots[i].position.y(), 39.5);
  }
  const formation::World c = load_world_string("seed: 43\n" + yaml.substr(9));
  EXPECT_NE(a.robots[2].position, c.robots[2].position);
}

TEST(WorldLoader, GeneratorThatCannotPlace) {
  const std::string e = error_of(kMinimal + "  - {generate: random, region: {min: [20, 20], max: [23, 23]}, "
                                            "count: 40, min_separation: 0.5, max_attempts: 50}\n");
  EXPECT_THAT(e, HasSubstr("w.yaml:5:5: error: could not place robot"));
  EXPECT_THAT(e, HasSubstr("of 40 in robots[2].region"));
}

TEST(WorldLoader, GeneratorErrors) {
  EXPECT_THAT(error_of(kMinimal + "  - {generate: spiral, count: 3}\n"),
              HasSubstr("robots[2].generate must be grid, ring or random, got 'spiral'"));
  EXPECT_THAT(error_of(kMinimal + "  - {generate: grid, origin: [5, 5], rows: 2, spacing: 2}\n"),
              HasSubstr("robots[2].cols is required"));
  EXPECT_THAT(error_of(kMinimal + "  - {generate: ring, center: [5, 5], ring_radius: 3, count: 0}\n"),
              HasSubstr("robots[2].count must be from 1"));
  // Two grids with the default name prefix collide.
  EXPECT_THAT(error_of(kMinimal + "  - {generate: grid, origin: [5, 5], rows: 1, cols: 2, spacing: 2}\n"
                                  "  - {generate: grid, origin: [5, 9], rows: 1, cols: 2, spacing: 2}\n"),
              HasSubstr("duplicate name 'robot0'"));
}

TEST(WorldLoader, ShippedWorldsLoad) {
  for (const char* name : {"paper", "open_field", "obstacle_field", "collide", "crowd"}) {
    SCOPED_TRACE(name);
    const formation::World w = formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/" + name + ".yaml");
    EXPECT_FALSE(w.robots.empty());
  }
  const formation::World paper = formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/paper.yaml");
  ASSERT_EQ(paper.robots.size(), 4u);
  EXPECT_EQ(paper.robots[paper.leader].position, formation::Vec2(25, 25));
  EXPECT_EQ(paper.robots[1].position, formation::Vec2(25, 10));
  EXPECT_EQ(paper.robots[2].position, formation::Vec2(25, 30));
  EXPECT_EQ(paper.robots[3].position, formation::Vec2(10, 25));
  EXPECT_EQ(paper.goal.position, formation::Vec2(70, 25));
  EXPECT_EQ(paper.expect.collision_free, true);
}

// ---- strategies, the shape, the stall (docs/strategies.md) ----

TEST(WorldLoader, ControllerTypesAndTheirKeys) {
  EXPECT_THAT(error_of(kMinimal + "controller: {type: pid}\n"),
              HasSubstr("w.yaml:5:20: error: controller.type 'pid' is unknown (known: apf, leader_follower, "
                        "virtual_structure, consensus, distance, behavior; a plug-in's type needs --plugin LIB.so)"));
  // A key another type reads, at its own line and column, naming the type.
  const std::string lf = kMinimal + "formation: {shape: wedge}\ncontroller:\n  type: leader_follower\n";
  EXPECT_THAT(error_of(lf + "  robot_attraction: 0.1\n"),
              HasSubstr("w.yaml:8:3: error: controller.robot_attraction is not used by controller type 'leader_follower'"));
  EXPECT_THAT(error_of(lf + "  comm_range: 3\n"), HasSubstr("controller.comm_range is not used by controller type"));
  EXPECT_THAT(error_of(kMinimal + "formation: {shape: wedge}\ncontroller: {type: behavior, damping: 1}\n"),
              HasSubstr("controller.damping is not used by controller type 'behavior'"));
  EXPECT_THAT(error_of(kMinimal + "formation: {shape: wedge}\ncontroller: {type: behavior, dead_zone: 2, control_zone: 1}\n"),
              HasSubstr("w.yaml:6:58: error: controller.control_zone (1 m) must be above controller.dead_zone (2 m)"));
  EXPECT_THAT(error_of(kMinimal + "controller: {formation_gain: 1}\n"),
              HasSubstr("controller.formation_gain is not used by controller type 'apf'"));
  // Every type but apf needs a shape.
  EXPECT_THAT(error_of(kMinimal + "controller: {type: consensus}\n"),
              HasSubstr("w.yaml:5:20: error: controller type 'consensus' needs a 'formation' block"));
  const formation::World w = load_world_string(lf + "  formation_gain: 3\n  leader_feedback: 0.5\n");
  EXPECT_EQ(w.controller.type, formation::ControllerType::LeaderFollower);
  EXPECT_EQ(w.controller.strategy.formation_gain, 3);
  EXPECT_EQ(w.controller.strategy.leader_feedback, 0.5);
  EXPECT_EQ(w.controller.strategy.structure_speed, w.controller.max_speed / 2);
}

TEST(WorldLoader, EdgesAndCommRange) {
  const std::string c = kMinimal + "  - {name: f2, position: [0, -3]}\nformation: {shape: line}\ncontroller:\n  type: consensus\n";
  const formation::World w = load_world_string(c + "  edges: [[f2, leader], [f1, f2]]\n");
  ASSERT_TRUE(w.controller.strategy.edges);
  EXPECT_EQ(*w.controller.strategy.edges, (std::vector<std::pair<std::size_t, std::size_t>>{{0, 2}, {1, 2}}));
  EXPECT_THAT(error_of(c + "  edges: [[leader, nobody]]\n"), HasSubstr("w.yaml:9:11: error: controller.edges: no robot is named 'nobody'"));
  EXPECT_THAT(error_of(c + "  edges: [[f1, f1]]\n"), HasSubstr("'f1' is paired with itself"));
  EXPECT_THAT(error_of(c + "  edges: [[f1, f2], [f2, f1]]\n"), HasSubstr("the pair 'f2', 'f1' is listed twice"));
  EXPECT_THAT(error_of(c + "  comm_range: 3\n  edges: [[f1, f2]]\n"), HasSubstr("give controller.edges or controller.comm_range, not both"));
  EXPECT_THAT(error_of(c + "  edges: [f1, f2]\n"), HasSubstr("controller.edges[0] must be a pair of robot names"));
  EXPECT_THAT(error_of(c + "  comm_range: 0\n"), HasSubstr("controller.comm_range must be > 0 m"));
}

TEST(WorldLoader, FormationBlock) {
  EXPECT_THAT(error_of(kMinimal + "formation: {shape: star}\n"),
              HasSubstr("w.yaml:5:20: error: formation.shape must be column, line, wedge, circle or offsets, got 'star'"));
  EXPECT_THAT(error_of(kMinimal + "formation: {spacing: 2}\n"), HasSubstr("formation needs 'shape'"));
  EXPECT_THAT(error_of(kMinimal + "formation: {shape: wedge, spacing: -1}\n"), HasSubstr("formation.spacing must be > 0 m"));
  EXPECT_THAT(error_of(kMinimal + "formation: {shape: wedge, orientation: north}\n"),
              HasSubstr("formation.orientation must be 'heading' or a fixed angle in degrees"));
  EXPECT_THAT(error_of(kMinimal + "formation: {shape: offsets}\n"), HasSubstr("needs 'offsets: {NAME: [x, y], ...}'"));
  EXPECT_THAT(error_of(kMinimal + "formation: {shape: offsets, offsets: {ghost: [1, 1]}}\n"),
              HasSubstr("formation.offsets: no robot is named 'ghost'"));
  EXPECT_THAT(error_of(kMinimal + "formation: {shape: offsets, offsets: {leader: [1, 0], f1: [0, 1]}}\n"),
              HasSubstr("the leader 'leader' is the formation's origin"));
  EXPECT_THAT(error_of(kMinimal + "  - {name: f2, position: [0, -3]}\nformation: {shape: offsets, offsets: {f1: [0, 1]}}\n"),
              HasSubstr("formation.offsets gives no slot for robot 'f2'"));
  EXPECT_THAT(error_of(kMinimal + "formation: {shape: wedge, offsets: {f1: [0, 1]}}\n"),
              HasSubstr("formation.offsets is only for shape 'offsets'"));
  EXPECT_THAT(error_of(kMinimal + "expect: {formed_within: 10}\n"), HasSubstr("expect.formed_within needs a 'formation' block"));
  const formation::World w =
      load_world_string(kMinimal + "formation: {shape: offsets, offsets: {f1: [-1, 2]}, orientation: 90}\n");
  EXPECT_EQ(w.formation->slots[1], formation::Vec2(-1, 2));
  EXPECT_EQ(w.formation->slots[0], formation::Vec2(0, 0));
  EXPECT_NEAR(*w.formation->angle, 3.14159265358979323846 / 2, 1e-15);
}

TEST(WorldLoader, StallBlock) {
  EXPECT_THAT(error_of(kMinimal + "stall: {escape: teleport}\n"),
              HasSubstr("stall.escape must be none, random_walk or virtual_obstacle, got 'teleport'"));
  EXPECT_THAT(error_of(kMinimal + "stall: {escape: random_walk, obstacle_radius: 1}\n"),
              HasSubstr("w.yaml:5:30: error: stall.obstacle_radius is not used by escape 'random_walk'"));
  EXPECT_THAT(error_of(kMinimal + "stall: {walk_time: 3}\n"), HasSubstr("stall.walk_time is not used by escape 'none'"));
  EXPECT_THAT(error_of(kMinimal + "stall: {speed: 0}\n"), HasSubstr("stall.speed must be > 0 m/s"));
  EXPECT_THAT(error_of(kMinimal + "stall: {escape: virtual_obstacle, obstacle_angle: 120}\n"),
              HasSubstr("stall.obstacle_angle must be from -90 to 90 degrees"));
  const formation::World w = load_world_string(kMinimal);
  EXPECT_EQ(w.stall.escape, formation::Escape::None);  // detection on, escape off by default
  EXPECT_EQ(w.stall.speed, 0.02);
  EXPECT_EQ(w.stall.time, 5.0);
}

namespace {

formation::World with(const std::vector<std::string>& sets, const std::string& yaml = kMinimal) {
  std::vector<formation::Override> o;
  for (const std::string& s : sets) o.push_back(formation::parse_override(s));
  return load_world_string(yaml, "w.yaml", {}, o);
}

std::string override_error(const std::vector<std::string>& sets, const std::string& yaml = kMinimal) {
  try {
    with(sets, yaml);
  } catch (const LoadError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(Overrides, SetValuesAsIfWrittenInTheFile) {
  const formation::World w = with({"controller.beta=2", "goal.position=[60, 25]", "robots.f1.mass=3", "seed=7",
                                   "robots.0.radius=0.25", "stall.escape=random_walk"});
  EXPECT_DOUBLE_EQ(w.controller.beta, 2.0);
  EXPECT_EQ(w.goal.position, formation::Vec2(60, 25));
  EXPECT_DOUBLE_EQ(w.robots[1].mass, 3.0);
  EXPECT_DOUBLE_EQ(w.robots[1].radius, 0.5);
  EXPECT_DOUBLE_EQ(w.robots[0].radius, 0.25);
  EXPECT_EQ(w.seed, 7u);
  // Later ones win, as in the order given.
  EXPECT_DOUBLE_EQ(with({"controller.beta=2", "controller.beta=5"}).controller.beta, 5.0);
  // The same world as the file with the value written in it.
  const formation::World written = load_world_string(kMinimal + "controller: {beta: 2}\n", "w.yaml");
  EXPECT_DOUBLE_EQ(with({"controller.beta=2"}).controller.beta, written.controller.beta);
}

TEST(Overrides, ErrorsNameTheArgumentAndTheColumnInIt) {
  EXPECT_EQ(override_error({"controller.beta=abc"}),
            "--set controller.beta=abc:1:17: error: controller.beta must be a number, got 'abc'");
  EXPECT_THAT(override_error({"controller.betta=2"}),
              HasSubstr("--set controller.betta=2:1:12: error: unknown key 'betta' in controller"));
  EXPECT_THAT(override_error({"robots.f1.mass=-3"}), HasSubstr("--set robots.f1.mass=-3:1:16: error: robots[1].mass must be > 0"));
  EXPECT_THAT(override_error({"robots.f9.mass=3"}), HasSubstr("--set robots.f9.mass=3:1:8: error: no entry named 'f9' in 'robots'"));
  EXPECT_THAT(override_error({"robots.5.mass=3"}), HasSubstr(":1:8: error: 'robots' has 2 entries; there is no entry 5"));
  EXPECT_THAT(override_error({"goal.position.x=3"}), HasSubstr(":1:15: error: no entry named 'x' in 'goal.position'"));
  EXPECT_THAT(override_error({"goal.position=[60, 25"}), HasSubstr("--set goal.position=[60, 25:1:"));
  EXPECT_THAT(override_error({"goal.position=[60, 25"}), HasSubstr("error: the value is not valid YAML"));
  EXPECT_THAT(override_error({"controller..beta=2"}), HasSubstr(":1:12: error: an empty name in the key"));
  EXPECT_THAT(override_error({"seed=1", "beta"}), HasSubstr("--set beta:1:1: error: expected KEY=VALUE"));
  EXPECT_THAT(override_error({"=2"}), HasSubstr("--set =2:1:1: error: expected KEY=VALUE"));
  EXPECT_THAT(override_error({"seed=1", "seed.x=2"}), HasSubstr("--set seed.x=2:1:6: error: 'seed' is a value, not a mapping"));
  EXPECT_THAT(override_error({"seed.x=2"}), HasSubstr("--set seed.x=2:1:1: error: seed must be a whole number, got a mapping"));
  // An error the second stage finds (bounds) still points at the argument.
  EXPECT_THAT(override_error({"goal.position=[1e9, 0]"}),
              HasSubstr("--set goal.position=[1e9, 0]:1:15: error: goal.position must lie within"));
  // An error in the file itself still points at the file.
  EXPECT_THAT(override_error({"seed=1"}, kMinimal + "controller: {alpah: 1}\n"), HasSubstr("w.yaml:5:14: error: unknown key 'alpah'"));
}

TEST(Overrides, AValueSharedThroughAnAliasChangesOnlyWhereSet) {
  const std::string yaml = kMinimal + "controller: {alpha: &g 3, beta: *g}\n";
  const formation::World w = with({"controller.alpha=7"}, yaml);
  EXPECT_DOUBLE_EQ(w.controller.alpha, 7.0);
  EXPECT_DOUBLE_EQ(w.controller.beta, 3.0);
}

TEST(Overrides, NullRemovesAKeySoItTakesItsDefault) {
  const std::string yaml = kMinimal + "controller: {beta: 4}\n";
  EXPECT_DOUBLE_EQ(with({}, yaml).controller.beta, 4.0);
  EXPECT_DOUBLE_EQ(with({"controller.beta=null"}, yaml).controller.beta, load_world_string(kMinimal).controller.beta);
  EXPECT_DOUBLE_EQ(with({"controller.beta=~"}, yaml).controller.beta, load_world_string(kMinimal).controller.beta);
  EXPECT_NO_THROW(with({"controller.gamma=~"}, yaml));  // removing what is not there changes nothing
  EXPECT_THAT(override_error({"robots.1=~"}), HasSubstr("a list entry cannot be removed"));
}

// Slots closer than the robots' discs allow are warned, with the closest pair and the least
// spacing; discs that just fit are not (docs/cli.md "Warnings").
TEST(WorldLoader, SlotsCloserThanTheDiscsAreWarnedAtTheFormationsLine) {
  const std::string base = "time: {dt: 0.01, duration: 1}\ngoal: {position: [5, 0]}\ncontroller: {type: leader_follower}\n"
                           "robot_defaults: {radius: 0.5}\n"
                           "robots:\n  - {name: a, position: [0, 0], leader: true}\n  - {name: b, position: [-3, 0]}\n"
                           "  - {name: c, position: [-6, 0]}\n";
  // column: b 0.9 m behind a, c 1.8 m: discs of 0.5 m need 1 m.
  formation::World w = formation::load_world_string(base + "formation: {shape: column, spacing: 0.9}\n", "w.yaml");
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_THAT(w.warnings[0], HasSubstr("w.yaml:9:12: warning: formation: the slots of 'a' and 'b' are 0.9 m apart"));
  EXPECT_THAT(w.warnings[0], HasSubstr("2 pairs of slots are that close; spacing 1 m or more"));
  EXPECT_TRUE(formation::load_world_string(base + "formation: {shape: column, spacing: 1}\n", "w.yaml").warnings.empty());
  // Offsets: only the pair that overlaps, and no spacing to suggest.
  w = formation::load_world_string(base + "formation: {shape: offsets, offsets: {b: [-2, 0], c: [-2, 0.99]}}\n", "w.yaml");
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_THAT(w.warnings[0], HasSubstr("the slots of 'b' and 'c' are 0.99 m apart"));
  EXPECT_THAT(w.warnings[0], Not(HasSubstr("pairs")));
  EXPECT_THAT(w.warnings[0], Not(HasSubstr("spacing")));
}
