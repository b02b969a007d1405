#include <formation/controller.hpp>
#include <formation/world_loader.hpp>

#include <gtest/gtest.h>
#include "parallel.hpp"

#include <cmath>
#include <functional>
#include <random>

using formation::ControllerParams;
using formation::Obstacle;
using formation::ObstacleForce;
using formation::Vec2;
namespace apf = formation::apf;

namespace {

// -grad f at p by central differences.
Vec2 negative_gradient(const std::function<double(const Vec2&)>& f, const Vec2& p) {
  const double h = 1e-6;
  return -Vec2((f(p + Vec2(h, 0)) - f(p - Vec2(h, 0))) / (2 * h), (f(p + Vec2(0, h)) - f(p - Vec2(0, h))) / (2 * h));
}

ControllerParams gains() {
  ControllerParams c;
  c.robot_attraction = 0.3;
  c.robot_repulsion = 1.7;
  c.robot_range = 2.5;
  c.obstacle_repulsion = 0.8;
  c.obstacle_range = 3.0;
  c.goal_gain = 0.45;
  c.sigma = 1.5;
  return c;
}

void expect_near(const Vec2& a, const Vec2& b, double rel) {
  const double scale = std::max(1.0, b.norm());
  EXPECT_NEAR(a.x(), b.x(), rel * scale) << "got (" << a.transpose() << ") want (" << b.transpose() << ")";
  EXPECT_NEAR(a.y(), b.y(), rel * scale) << "got (" << a.transpose() << ") want (" << b.transpose() << ")";
}

}  // namespace

TEST(Controller, RobotAttractionIsNegativeGradientOfEq07) {
  const ControllerParams c = gains();
  const Vec2 pj(3.0, -1.0);
  for (const Vec2& p : {Vec2(0, 0), Vec2(10, 4), Vec2(-2.5, 7)}) {
    const Vec2 fd = negative_gradient([&](const Vec2& x) { return apf::robot_attraction_potential(c, x, pj); }, p);
    expect_near(apf::robot_attraction(c, p, pj), fd, 1e-6);
  }
}

TEST(Controller, RobotRepulsionIsNegativeGradientOfEq10) {
  const ControllerParams c = gains();
  const Vec2 pj(1.0, 2.0);
  // Clearances 0.2 .. 2.3 m, all inside robot_range, in several directions.
  for (double s : {0.2, 0.7, 1.4, 2.3})
    for (double angle : {0.0, 1.0, 2.5, 4.0}) {
      const Vec2 p = pj + (s + 0.5 + 0.4) * Vec2(std::cos(angle), std::sin(angle));
      const Vec2 fd = negative_gradient(
          [&](const Vec2& x) { return apf::robot_repulsion_potential(c, x, 0.5, pj, 0.4); }, p);
      const Vec2 f = apf::robot_repulsion(c, p, 0.5, 0, pj, 0.4, 1);
      expect_near(f, fd, 1e-5);
      EXPECT_GT(f.dot(p - pj), 0) << "repulsion points away";
    }
  // Beyond the range there is no force and no potential.
  const Vec2 far = pj + Vec2(0.5 + 0.4 + 2.6, 0);
  EXPECT_EQ(apf::robot_repulsion(c, far, 0.5, 0, pj, 0.4, 1), Vec2::Zero());
  EXPECT_EQ(apf::robot_repulsion_potential(c, far, 0.5, pj, 0.4), 0.0);
}

TEST(Controller, ObstacleRepulsionGradientModeIsNegativeGradientOfEq13) {
  ControllerParams c = gains();
  c.obstacle_force = ObstacleForce::Gradient;
  const Obstacle o{"o", Vec2(5, 5), 1.5};
  const Vec2 goal(20, 3);
  for (double s : {0.3, 1.0, 2.2})
    for (double angle : {0.3, 1.7, 3.5, 5.0}) {
      const Vec2 p = o.position + (s + 1.5 + 0.5) * Vec2(std::cos(angle), std::sin(angle));
      const Vec2 fd = negative_gradient([&](const Vec2& x) { return apf::obstacle_potential(c, x, 0.5, o, goal); }, p);
      expect_near(apf::obstacle_repulsion(c, p, 0.5, o, goal), fd, 1e-5);
    }
}

TEST(Controller, ObstacleRepulsionPaperModeIsEq14) {
  // Eq 0.14 is the gradient of eq 0.13 with rho_g held fixed: differentiate the barrier
  // only, then scale by rho_g^sigma at the robot.
  const ControllerParams c = gains();
  ASSERT_EQ(c.obstacle_force, ObstacleForce::Paper);
  const Obstacle o{"o", Vec2(5, 5), 1.5};
  const Vec2 goal(20, 3);
  for (double s : {0.3, 1.0, 2.2})
    for (double angle : {0.3, 1.7, 3.5}) {
      const Vec2 p = o.position + (s + 1.5 + 0.5) * Vec2(std::cos(angle), std::sin(angle));
      const double rho_g_sigma = std::pow((goal - p).norm(), c.sigma);
      const Vec2 fd = negative_gradient(
          [&](const Vec2& x) { return apf::obstacle_potential(c, x, 0.5, o, goal) / std::pow((goal - x).norm(), c.sigma); },
          p);
      const Vec2 f = apf::obstacle_repulsion(c, p, 0.5, o, goal);
      expect_near(f, rho_g_sigma * fd, 1e-5);
      // Paper mode is radial: exactly away from the obstacle's centre.
      EXPECT_NEAR(f.normalized().dot((p - o.position).normalized()), 1.0, 1e-12);
      // The two modes differ by the pull toward the goal that eq 0.14 drops.
      ControllerParams g = c;
      g.obstacle_force = ObstacleForce::Gradient;
      EXPECT_GT((apf::obstacle_repulsion(g, p, 0.5, o, goal) - f).dot(goal - p), 0);
    }
}

TEST(Controller, GoalAttractionIsNegativeGradientOfEq15) {
  const ControllerParams c = gains();
  const Vec2 goal(70, 25), p(25, 20);
  const Vec2 fd = negative_gradient([&](const Vec2& x) { return apf::goal_potential(c, x, goal); }, p);
  expect_near(apf::goal_attraction(c, p, goal), fd, 1e-6);
}

TEST(Controller, SaturationCapsTheCommand) {
  ControllerParams c;
  c.max_accel = 2.0;
  c.max_speed = 100.0;
  const Vec2 u = apf::saturate(c, Vec2(30, 40), Vec2::Zero(), 0.01);
  EXPECT_NEAR(u.norm(), 2.0, 1e-12);
  EXPECT_NEAR(u.x() / u.y(), 0.75, 1e-12);
  EXPECT_EQ(apf::saturate(c, Vec2(0.3, -0.4), Vec2::Zero(), 0.01), Vec2(0.3, -0.4));
}

TEST(Controller, SpeedLimitLandsOnMaxSpeed) {
  ControllerParams c;
  c.max_accel = 5.0;
  c.max_speed = 2.0;
  const double h = 0.1;
  const Vec2 v(1.9, 0.3);
  const Vec2 u = apf::saturate(c, Vec2(3, 1), v, h);
  EXPECT_NEAR((v + h * u).norm(), 2.0, 1e-12);
  // Under the limit the command passes unchanged.
  EXPECT_EQ(apf::saturate(c, Vec2(0.1, 0), Vec2(0.5, 0), h), Vec2(0.1, 0));
}

TEST(Controller, ContactAndCoincidentCentresStayFinite) {
  const ControllerParams c = gains();
  const Vec2 p(1, 1);
  const Vec2 a = apf::robot_repulsion(c, p, 0.5, 0, p, 0.5, 1);
  const Vec2 b = apf::robot_repulsion(c, p, 0.5, 1, p, 0.5, 0);
  ASSERT_TRUE(std::isfinite(a.x()) && std::isfinite(a.y()));
  EXPECT_GT(a.x(), 0);
  EXPECT_EQ(a, -b) << "a deterministic, opposite push for the pair";
  const Vec2 overlap = apf::robot_repulsion(c, p, 0.5, 0, p + Vec2(0.3, 0), 0.5, 1);
  EXPECT_TRUE(std::isfinite(overlap.x()));
  EXPECT_LT(overlap.x(), 0);
  const Obstacle o{"o", p, 1.0};
  const Vec2 inside = apf::obstacle_repulsion(c, p, 0.5, o, Vec2(10, 10));
  EXPECT_TRUE(std::isfinite(inside.x()) && std::isfinite(inside.y()));
}

namespace {

// n robots (plus a leader) and m obstacles at the density of 600 robots in 40 m x 40 m.
formation::World random_world(int n, int m, std::uint64_t seed) {
  const std::string side = std::to_string(40.0 * std::sqrt(n / 600.0));
  std::string yaml = "seed: " + std::to_string(seed) +
                     "\ngoal: {position: [60, 30]}\n"
                     "controller: {alpha: 0.001, beta: 0.5, rho0: 1.5, obstacle_range: 2.0, obstacle_force: gradient,"
                     " max_accel: 1000, max_speed: 10}\n"
                     "time: {dt: 0.001}\n"
                     "robot_defaults: {radius: 0.3}\n"
                     "robots:\n  - {name: leader, position: [1, 1], leader: true}\n"
                     "  - {generate: random, region: {min: [0, 0], max: [" + side + ", " + side + "]}, count: " +
                     std::to_string(n) + "}\n";
  if (m > 0)
    yaml += "obstacles:\n  - {generate: random, region: {min: [0, 0], max: [" + side + ", " + side +
            "]}, radius: 0.8, count: " +
            std::to_string(m) + "}\n";
  return formation::load_world_string(yaml);
}

formation::State random_state(const formation::World& w, std::uint64_t seed) {
  formation::State s = formation::State::initial(w);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> d(-1, 1);
  for (auto& v : s.velocity) v = Vec2(d(rng), d(rng));
  return s;
}

}  // namespace

TEST(Controller, GridMatchesNaiveSums) {
  for (int m : {0, 30}) {
    const formation::World w = random_world(600, m, 11);
    const formation::State s = random_state(w, 5);
    std::vector<Vec2> fast, slow;
    formation::make_controller(w)->compute(s, fast);
    formation::compute_controls_naive(w, s, slow);
    const formation::Clearances cf = formation::ClearanceMeter(w).measure(s), cs = formation::clearances_naive(w, s);
    ASSERT_EQ(fast.size(), slow.size());
    double worst = 0;
    for (std::size_t i = 0; i < fast.size(); ++i) worst = std::max(worst, (fast[i] - slow[i]).norm() / (1 + slow[i].norm()));
    EXPECT_LT(worst, 1e-10);
    EXPECT_EQ(cf.robot_robot, cs.robot_robot);
    EXPECT_EQ(cf.robot_obstacle, cs.robot_obstacle);
    // The scene is dense enough that repulsion really acts.
    EXPECT_LT(cs.robot_robot, w.controller.robot_range);
  }
}

TEST(Geometry, ClearancesExactWhenNothingIsInRange) {
  // Two robots 30 m apart: no pair within range, so the grid alone cannot know the gap.
  const formation::World w = formation::load_world_string(
      "goal: {position: [50, 0]}\nrobots:\n  - {position: [0, 0], leader: true}\n  - {position: [30, 0]}\n"
      "obstacles:\n  - {position: [0, 20], radius: 2}\n");
  const formation::Clearances c = formation::ClearanceMeter(w).measure(formation::State::initial(w));
  EXPECT_DOUBLE_EQ(c.robot_robot, 29.0);
  EXPECT_DOUBLE_EQ(c.robot_obstacle, 17.5);
}

TEST(Controller, AttractionUsesEveryRobot) {
  // Three robots on a line, no repulsion: u_i = alpha_r * sum_j (p_j - p_i) (docs/model.md item 1).
  const formation::World w = formation::load_world_string(
      "goal: {position: [0, 50]}\ncontroller: {alpha: 0.1, goal_gain: 0, beta: 0, damping: 0, max_accel: 100}\n"
      "robots:\n  - {position: [0, 0], leader: true}\n  - {position: [4, 0]}\n  - {position: [10, 0]}\n");
  std::vector<Vec2> u;
  formation::make_controller(w)->compute(formation::State::initial(w), u);
  EXPECT_NEAR(u[0].x(), 0.1 * (4 + 10), 1e-12);
  EXPECT_NEAR(u[1].x(), 0.1 * (-4 + 6), 1e-12);
  EXPECT_NEAR(u[2].x(), 0.1 * (-10 - 6), 1e-12);
}

// 40 robots among 10 obstacles with no damping or limits, where u_i is the negative
// gradient of the potential robot i sees.
formation::World unlimited_world() {
  formation::World w = random_world(40, 10, 3);
  w.controller.damping = 0;
  w.controller.max_accel = 1e9;
  w.controller.max_speed = 1e9;
  w.controller.obstacle_force = ObstacleForce::Gradient;
  return w;
}

TEST(Controller, PotentialIsConsistentWithTheForce) {
  const formation::World w = unlimited_world();
  formation::State s = formation::State::initial(w);
  std::vector<Vec2> u;
  formation::make_controller(w)->compute(s, u);
  for (std::size_t i : {std::size_t{0}, std::size_t{7}, std::size_t{23}}) {
    const Vec2 fd = negative_gradient([&](const Vec2& x) { return formation::potential(w, s, i, x); }, s.position[i]);
    expect_near(u[i], fd, 1e-4);
  }
}

TEST(Controller, PotentialWithEscapeDiscsIsConsistentWithTheForce) {
  // A stall's escape discs repel every robot (the avoidance's last term); potential()
  // with them is again the command's potential, and without them it is not.
  const formation::World w = unlimited_world();
  formation::State s = formation::State::initial(w);
  const auto controller = formation::make_controller(w);
  Obstacle disc;
  disc.position = s.position[7] + Vec2(0.9, -0.4);
  disc.radius = 0.3;
  controller->add_virtual_obstacle(disc);
  ASSERT_LT((s.position[7] - disc.position).norm() - w.robots[7].radius - disc.radius, w.stall.obstacle_range);
  std::vector<Vec2> u;
  controller->compute(s, u);
  const formation::Team whole = formation::Team::whole(w.robots.size(), w.leader);
  const std::vector<Obstacle> escapes{disc};
  for (std::size_t i : {std::size_t{0}, std::size_t{7}}) {
    const Vec2 fd = negative_gradient(
        [&](const Vec2& x) { return formation::potential(w, s, whole, w.goal.position, i, x, escapes); }, s.position[i]);
    expect_near(u[i], fd, 1e-4);
  }
  const Vec2 without = negative_gradient(
      [&](const Vec2& x) { return formation::potential(w, s, whole, w.goal.position, 7, x); }, s.position[7]);
  EXPECT_GT((u[7] - without).norm(), 1e-2);
}

TEST(Controller, LargeWorldsGiveTheSameBitsOnAnyThreadCount) {
  // 3000 robots: above the size where the loop is split over threads.
  const formation::World w = random_world(2999, 100, 21);
  const formation::State s = random_state(w, 9);
  std::vector<Vec2> one, two, slow;
  formation::Clearances c1, c2;
  const auto controller = formation::make_controller(w);
  formation::ClearanceMeter meter(w);
  const int before = formation::detail::threads();
  formation::detail::set_threads(1);
  controller->compute(s, one);
  c1 = meter.measure(s);
  formation::detail::set_threads(2);
  controller->compute(s, two);
  c2 = meter.measure(s);
  formation::detail::set_threads(before);
  ASSERT_EQ(one.size(), 3000u);
  for (std::size_t i = 0; i < one.size(); ++i) ASSERT_EQ(one[i], two[i]) << "robot " << i;
  EXPECT_EQ(c1.robot_robot, c2.robot_robot);
  EXPECT_EQ(c1.robot_obstacle, c2.robot_obstacle);
  formation::compute_controls_naive(w, s, slow);
  const formation::Clearances cs = formation::clearances_naive(w, s);
  for (std::size_t i = 0; i < one.size(); ++i) ASSERT_LT((one[i] - slow[i]).norm(), 1e-10 * (1 + slow[i].norm()));
  EXPECT_EQ(c1.robot_robot, cs.robot_robot);
}
