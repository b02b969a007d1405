#include <formation/controller.hpp>
#include <formation/simulation.hpp>
#include <formation/world_loader.hpp>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>

using formation::Contact;
using formation::ContactKind;
using formation::Simulation;
using formation::Vec2;

namespace {

formation::World world(const std::string& yaml) { return formation::load_world_string(yaml, "test.yaml"); }

// Runs a world for `steps` steps with the real controller; returns every state.
std::vector<formation::State> run(Simulation& sim, std::int64_t steps) {
  const auto controller = formation::make_controller(sim.world());
  std::vector<formation::State> states{sim.state()};
  std::vector<Vec2> u;
  for (std::int64_t k = 0; k < steps; ++k) {
    controller->compute(sim.state(), u);
    sim.step(u);
    states.push_back(sim.state());
  }
  return states;
}

double gap(const formation::World& w, const formation::State& s, std::size_t i, std::size_t j) {
  return (s.position[i] - s.position[j]).norm() - w.robots[i].radius - w.robots[j].radius;
}

}  // namespace

TEST(Simulation, BodiesStartWhereTheWorldSays) {
  const formation::World w = world("goal: {position: [9, 9]}\nrobots:\n  - {position: [1.5, 2], velocity: [0.25, -1], leader: true}\n");
  Simulation sim(w);
  EXPECT_EQ(sim.state().position[0], Vec2(1.5, 2));
  EXPECT_EQ(sim.state().velocity[0], Vec2(0.25, -1));
  EXPECT_EQ(sim.state().step, 0);
}

TEST(Simulation, LeaderAloneFollowsClosedFormSemiImplicitEuler) {
  // One robot, goal attraction and damping, no limits reached: per axis the state
  // (e = p - p_g, v) obeys x_{k+1} = A x_k with the semi-implicit Euler matrix A.
  const double alpha = 0.2, kd = 0.4, h = 0.01;
  const formation::World w = world(
      "goal: {position: [40, -10]}\ntime: {dt: 0.01, duration: 20}\n"
      "controller: {goal_gain: 0.2, damping: 0.4, max_accel: 1000, max_speed: 40}\n"
      "robot_defaults: {radius: 1, mass: 2.5}\n"
      "robots:\n  - {position: [0, 5], velocity: [-1, 2], leader: true}\n");
  Simulation sim(w);
  const std::vector<formation::State> states = run(sim, w.time.steps);

  Eigen::Matrix2d A;
  A << 1 - h * h * alpha, h * (1 - h * kd), -h * alpha, 1 - h * kd;
  const Vec2 goal(40, -10);
  double worst = 0;
  for (std::int64_t k : {1, 10, 100, 500, 1000, 2000}) {
    Eigen::Matrix2d Ak = Eigen::Matrix2d::Identity();
    for (std::int64_t i = 0; i < k; ++i) Ak = A * Ak;
    for (int axis = 0; axis < 2; ++axis) {
      const Eigen::Vector2d x0(states[0].position[0][axis] - goal[axis], states[0].velocity[0][axis]);
      const Eigen::Vector2d xk = Ak * x0;
      const double p = states[k].position[0][axis], v = states[k].velocity[0][axis];
      // Single precision: a few float ulps of the position scale (40 m) per step, accumulated.
      EXPECT_NEAR(p, xk[0] + goal[axis], 2e-4) << "step " << k << " axis " << axis;
      EXPECT_NEAR(v, xk[1], 2e-5) << "step " << k << " axis " << axis;
      worst = std::max(worst, std::abs(p - xk[0] - goal[axis]));
    }
  }
  // It really moved: most of the way to the goal, so the comparison is not trivial.
  EXPECT_LT((states.back().position[0] - goal).norm(), 5.0);
  RecordProperty("worst_position_error_m", std::to_string(worst));
}

TEST(Simulation, EveryStepOfThePaperRunIsSemiImplicitEuler) {
  // Box2D's step without contacts is v += h u, then p += h v: check each step of the
  // paper world, which saturates, speed-limits and passes obstacles without contact.
  const formation::World w = formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/paper.yaml");
  Simulation sim(w);
  const auto controller = formation::make_controller(w);
  std::vector<Vec2> u;
  const double h = w.time.dt;
  double worst = 0;
  for (std::int64_t k = 0; k < w.time.steps; ++k) {
    const formation::State before = sim.state();
    controller->compute(before, u);
    sim.step(u);
    for (std::size_t i = 0; i < w.robots.size(); ++i) {
      const Vec2 v = before.velocity[i] + h * u[i];
      const Vec2 p = before.position[i] + h * v;
      worst = std::max(worst, (sim.state().position[i] - p).norm());
      ASSERT_NEAR((sim.state().velocity[i] - v).norm(), 0, 1e-6) << "step " << k;
    }
  }
  ASSERT_TRUE(sim.contacts().empty());
  // Float rounding of a ~70 m coordinate is 4e-6 m: allow a few ulps, no more.
  EXPECT_LT(worst, 2e-5);
}

TEST(Simulation, DetectsRobotRobotContact) {
  // Repulsion off: attraction pulls the two robots straight into each other.
  const formation::World w = world(
      "goal: {position: [0, 30]}\ntime: {dt: 0.01, duration: 10}\n"
      "controller: {alpha: 0.5, goal_gain: 0, beta: 0, damping: 0}\n"
      "robots:\n  - {name: a, position: [0, 0], leader: true}\n  - {name: b, position: [6, 0]}\n");
  Simulation sim(w);
  const auto states = run(sim, w.time.steps);
  ASSERT_FALSE(sim.contacts().empty());
  const Contact& c = sim.contacts().front();
  EXPECT_EQ(c.kind, ContactKind::RobotRobot);
  EXPECT_EQ(c.a, 0u);
  EXPECT_EQ(c.b, 1u);
  // It is reported at the first state whose discs touch.
  std::int64_t first = -1;
  for (std::size_t k = 0; k < states.size() && first < 0; ++k)
    if (gap(w, states[k], 0, 1) <= 0) first = static_cast<std::int64_t>(k);
  EXPECT_EQ(c.step, first);
  EXPECT_GT(c.step, 0);
}

TEST(Simulation, DetectsRobotObstacleContact) {
  const formation::World w = world(
      "goal: {position: [20, 0]}\ntime: {dt: 0.01, duration: 20}\n"
      "controller: {goal_gain: 0.5, obstacle_repulsion: 0, damping: 0.5}\n"
      "robots:\n  - {name: a, position: [0, 0], leader: true}\n"
      "obstacles:\n  - {name: wall, position: [10, 0.5], radius: 2}\n");
  Simulation sim(w);
  run(sim, w.time.steps);
  ASSERT_FALSE(sim.contacts().empty());
  EXPECT_EQ(sim.contacts().front().kind, ContactKind::RobotObstacle);
  EXPECT_EQ(sim.contacts().front().a, 0u);
  EXPECT_EQ(sim.contacts().front().b, 0u);
}

TEST(Simulation, NoContactWhenDiscsPassClose) {
  // Two robots on parallel lines 1.1 m apart (radius 0.5): 0.1 m clearance, no touch.
  const formation::World w = world(
      "goal: {position: [50, 0]}\ntime: {dt: 0.01, duration: 10}\n"
      "controller: {alpha: 0, beta: 0, damping: 0}\n"
      "robots:\n  - {name: a, position: [0, 0], velocity: [1, 0], leader: true}\n"
      "  - {name: b, position: [10, 1.1], velocity: [-1, 0]}\n");
  Simulation sim(w);
  const auto states = run(sim, w.time.steps);
  double closest = 1e9;
  for (const auto& s : states) closest = std::min(closest, gap(w, s, 0, 1));
  EXPECT_LT(closest, 0.11);
  EXPECT_TRUE(sim.contacts().empty());
}

TEST(Simulation, FinalStateIsCheckedToo) {
  const std::string yaml =
      "goal: {position: [0, 30]}\ntime: {dt: 0.01, duration: DURATION}\n"
      "controller: {alpha: 0.5, goal_gain: 0, beta: 0, damping: 0}\n"
      "robots:\n  - {name: a, position: [0, 0], leader: true}\n  - {name: b, position: [6, 0]}\n";
  auto with = [&](const std::string& d) {
    std::string y = yaml;
    y.replace(y.find("DURATION"), 8, d);
    return world(y);
  };
  const formation::World probe = with("10");
  Simulation first(probe);
  run(first, probe.time.steps);
  ASSERT_FALSE(first.contacts().empty());
  const std::int64_t k = first.contacts().front().step;
  // A run that ends exactly at the first touching state sees the contact only through
  // the final detection.
  const formation::World w = with(std::to_string(k * 0.01));
  ASSERT_EQ(w.time.steps, k);
  Simulation sim(w);
  run(sim, w.time.steps);
  EXPECT_TRUE(sim.contacts().empty());
  sim.detect_contacts();
  ASSERT_EQ(sim.contacts().size(), 1u);
  EXPECT_EQ(sim.contacts().front().step, k);
}
