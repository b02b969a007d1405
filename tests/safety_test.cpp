// Safety filters (docs/safety.md): the two linear programs and ORCA's lines on cases
// computed by hand from the geometry, the barrier row against a numerical derivative of
// h, the filtered command against a brute-force grid over the disc, and collision-free
// encounters under each filter with the unfiltered law colliding as the negative control.
#include <formation/plugin.hpp>
#include <formation/run.hpp>
#include <formation/safety.hpp>
#include <formation/world_loader.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "geometry/neighbor_grid.hpp"
#include "parallel.hpp"
#include "safety/lp.hpp"
#include "safety/rows.hpp"
#include "test_files.hpp"

#include <cmath>
#include <fstream>
#include <random>

using formation::State;
using formation::Vec2;
using formation::World;
using formation::test::error_of;
using testing::HasSubstr;
namespace sf = formation::detail::safety;

namespace {

void expect_vec(const Vec2& got, const Vec2& want, double tol = 1e-12) {
  EXPECT_NEAR(got.x(), want.x(), tol);
  EXPECT_NEAR(got.y(), want.y(), tol);
}

}  // namespace

TEST(SafetyLp, TheTwoProgramsOnHandCases) {
  Vec2 r;
  // No line: the target, or its radial projection on the disc.
  EXPECT_TRUE(sf::solve({}, 0, 3, Vec2(1, 2), r));
  expect_vec(r, Vec2(1, 2));
  EXPECT_TRUE(sf::solve({}, 0, 2, Vec2(5, 0), r));
  expect_vec(r, Vec2(2, 0));
  // x <= 1: the target (2, 0) moves to (1, 0); x <= 1 and y <= 1 take (2, 2) to the corner.
  EXPECT_TRUE(sf::solve({sf::half_plane(Vec2(1, 0), 1)}, 0, 3, Vec2(2, 0), r));
  expect_vec(r, Vec2(1, 0));
  EXPECT_TRUE(sf::solve({sf::half_plane(Vec2(1, 0), 1), sf::half_plane(Vec2(0, 1), 1)}, 0, 3, Vec2(2, 2), r));
  expect_vec(r, Vec2(1, 1));
  // The line and the disc: x >= 1 within |u| <= 2, target (0, 3): the nearest point on
  // the arc is where the line meets the circle, (1, sqrt(3)).
  EXPECT_TRUE(sf::solve({sf::half_plane(Vec2(-1, 0), -1)}, 0, 2, Vec2(0, 3), r));
  expect_vec(r, Vec2(1, std::sqrt(3.0)), 1e-12);
  // Infeasible: x >= 1 and x <= -1. With both soft the least largest violation is x = 0
  // (1 each); with the first, x >= 1, hard (an obstacle line) it is kept: x = 1.
  const std::vector<sf::Line> clash = {sf::half_plane(Vec2(-1, 0), -1), sf::half_plane(Vec2(1, 0), -1)};
  EXPECT_FALSE(sf::solve(clash, 0, 3, Vec2(0, 0.5), r));
  EXPECT_NEAR(r.x(), 0, 1e-12);
  EXPECT_FALSE(sf::solve(clash, 1, 3, Vec2(0, 0.5), r));
  EXPECT_NEAR(r.x(), 1, 1e-12);
  // The same two lines, compatible (x >= -1 and x >= 1): feasible, x = 1.
  EXPECT_TRUE(sf::solve({sf::half_plane(Vec2(-1, 0), 1), sf::half_plane(Vec2(-1, 0), -1)}, 0, 3, Vec2(0, 0.5), r));
  expect_vec(r, Vec2(1, 0.5));
  // A line the disc cannot reach: x >= 5 within |u| <= 2, soft: the best is (2, 0).
  EXPECT_FALSE(sf::solve({sf::half_plane(Vec2(-1, 0), -5)}, 0, 2, Vec2(0, 1), r));
  expect_vec(r, Vec2(2, 0), 1e-12);
  // The negative control of the comparison: a wrong answer is far from these.
  EXPECT_GT((Vec2(1, 1) - Vec2(1.5, 1)).norm(), 1e-3);
}

TEST(SafetyLp, NearestFeasiblePointAgainstABruteForceGrid) {
  // Random half-planes: when the grid finds feasible points, the solver's point is
  // feasible (to 1e-9) and no farther from the target than the nearest of them.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2, 2), a(0, 6.283185307179586);
  int compared = 0;
  for (int t = 0; t < 300; ++t) {
    std::vector<sf::Line> lines;
    const int n = 1 + t % 5;
    for (int k = 0; k < n; ++k) lines.push_back(sf::half_plane(Vec2(std::cos(a(rng)), std::sin(a(rng))), u(rng)));
    const Vec2 target(u(rng), u(rng));
    const double radius = 1.5;
    Vec2 got;
    const bool ok = sf::solve(lines, 0, radius, target, got);
    double best = INFINITY;
    for (double x = -radius; x <= radius; x += 0.01)
      for (double y = -radius; y <= radius; y += 0.01) {
        const Vec2 q(x, y);
        if (q.norm() > radius) continue;
        bool in = true;
        for (const sf::Line& l : lines) in = in && sf::violation(l, q) <= 0;
        if (in) best = std::min(best, (q - target).norm());
      }
    if (std::isfinite(best)) {
      ASSERT_TRUE(ok) << "case " << t << ": the grid found a feasible point";
      for (const sf::Line& l : lines) EXPECT_LE(sf::violation(l, got), 1e-9);
      EXPECT_LE(got.norm(), radius + 1e-12);
      EXPECT_LE((got - target).norm(), best + 1e-9) << "case " << t;
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
}

TEST(SafetyOrca, AgentLinesOnHandCases) {
  // Robot at the origin, the other at (5, 0), combined radius 2, tau 2 s (1/tau = 0.5).
  const Vec2 rel(5, 0);
  // The left leg: tangent from the origin to the circle of radius 2 about (5, 0), at
  // asin(2/5) above the axis; the relative velocity (3, 1) lies past it.
  {
    const Vec2 rv(3, 1), v(3, 1);
    const sf::Line l = sf::velocity_obstacle_line(v, rel, rv, 2, 0.5, 0.1, 0.5);
    const Vec2 leg(std::sqrt(21.0) / 5, 2.0 / 5);
    expect_vec(l.direction, leg);
    const Vec2 u = rv.dot(leg) * leg - rv;  // onto the leg
    expect_vec(l.point, v + 0.5 * u);
  }
  // The right leg: the mirror case.
  {
    const Vec2 rv(3, -1), v(3, -1);
    const sf::Line l = sf::velocity_obstacle_line(v, rel, rv, 2, 0.5, 0.1, 0.5);
    const Vec2 leg(std::sqrt(21.0) / 5, -2.0 / 5);
    expect_vec(l.direction, Vec2(-leg));
    expect_vec(l.point, v + 0.5 * Vec2(rv.dot(leg) * leg - rv));
  }
  // The cutoff circle (centre rel/tau = (2.5, 0), radius 2/tau = 1): rv = (1, 0.5) lies
  // beside it, nearest the circle: u points from rv toward the circle's rim.
  {
    const Vec2 rv(1, 0.5), v(0, 0);
    const sf::Line l = sf::velocity_obstacle_line(v, rel, rv, 2, 0.5, 0.1, 0.5);
    const Vec2 w = rv - Vec2(2.5, 0);
    const Vec2 unit = w / w.norm();
    expect_vec(l.direction, Vec2(unit.y(), -unit.x()));
    expect_vec(l.point, v + 0.5 * ((1.0 - w.norm()) * unit));
  }
  // Overlapping (distance 1 < 2): the cutoff of one step, h = 0.1: centre rel/h = (10, 0),
  // radius 20; rv = 0 lies inside it, pushed out along -x by 20 - 10 = 10.
  {
    const sf::Line l = sf::velocity_obstacle_line(Vec2(0, 0), Vec2(1, 0), Vec2(0, 0), 2, 0.5, 0.1, 0.5);
    expect_vec(l.direction, Vec2(0, 1));
    expect_vec(l.point, Vec2(-5, 0));
  }
  // Full responsibility (a disc obstacle): twice the step of the same case.
  {
    const sf::Line l = sf::velocity_obstacle_line(Vec2(0, 0), Vec2(1, 0), Vec2(0, 0), 2, 0.5, 0.1, 1.0);
    expect_vec(l.point, Vec2(-10, 0));
  }
}

TEST(SafetyOrca, ObstacleLinesOnHandCases) {
  // The square [-1, 1]^2, counter-clockwise: every vertex convex.
  std::vector<sf::Vertex> square;
  sf::add_polygon({Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)}, square);
  for (const sf::Vertex& v : square) EXPECT_TRUE(v.convex);
  // An L: its inner corner (1, 1) is concave.
  std::vector<sf::Vertex> ell;
  sf::add_polygon({Vec2(0, 0), Vec2(2, 0), Vec2(2, 1), Vec2(1, 1), Vec2(1, 2), Vec2(0, 2)}, ell);
  EXPECT_FALSE(ell[3].convex);
  EXPECT_TRUE(ell[2].convex);
  // A robot of radius 0.5 at (0, -3) moving up at 1 m/s toward the bottom edge (vertex 0
  // to 1), tau 1 s: the cutoff line of the edge, parallel to it (direction -x) and
  // (3 - 1 - 0.5) / tau = 1.5 m/s below the robot's velocity space origin... at y = -1.5.
  {
    std::vector<sf::Line> lines;
    sf::obstacle_line(square, 0, Vec2(0, -3), Vec2(0, 1), 0.5, 1.0, lines);
    ASSERT_EQ(lines.size(), 1u);
    expect_vec(lines[0].direction, Vec2(-1, 0));
    EXPECT_NEAR(lines[0].point.y(), (-1.0 - -3.0) - 0.5, 1e-12);  // (edge - robot) / tau - radius / tau
    // A velocity of 2 up would reach the edge within tau: outside the line.
    EXPECT_GT(sf::violation(lines[0], Vec2(0, 2)), 0);
    EXPECT_LT(sf::violation(lines[0], Vec2(0, 1)), 0);
  }
  // Overlapping the convex vertex (1, -1) from below right: the bottom edge leaves it to
  // its neighbour (RVO2: "taken care of by neighboring obstacle"), and the right edge,
  // whose left vertex it is, makes a line through the origin perpendicular to the
  // direction to the vertex.
  {
    std::vector<sf::Line> lines;
    const Vec2 p(1.3, -1.3);
    sf::obstacle_line(square, 0, p, Vec2(0, 0), 0.5, 1.0, lines);
    EXPECT_TRUE(lines.empty());
    sf::obstacle_line(square, 1, p, Vec2(0, 0), 0.5, 1.0, lines);
    ASSERT_EQ(lines.size(), 1u);
    expect_vec(lines[0].point, Vec2(0, 0));
    const Vec2 rel = Vec2(1, -1) - p;
    expect_vec(lines[0].direction, Vec2(Vec2(-rel.y(), rel.x()).normalized()));
  }
  // Overlapping the concave corner (1, 1) of the L, before the start of the edge up from
  // it (s < 0): RVO2 adds no line for a non-convex vertex; the same place against the
  // convex vertex (2, 1) of edge 2 does get one (the negative control).
  {
    std::vector<sf::Line> lines;
    sf::obstacle_line(ell, 3, Vec2(1.1, 0.9), Vec2(0, 0), 0.5, 1.0, lines);
    EXPECT_TRUE(lines.empty());
    sf::obstacle_line(ell, 2, Vec2(2.1, 1.1), Vec2(0, 0), 0.5, 1.0, lines);
    EXPECT_EQ(lines.size(), 1u);
  }
  // Already covered: the same edge twice adds one line.
  {
    std::vector<sf::Line> lines;
    sf::obstacle_line(square, 0, Vec2(0, -3), Vec2(0, 1), 0.5, 1.0, lines);
    sf::obstacle_line(square, 0, Vec2(0, -3), Vec2(0, 1), 0.5, 1.0, lines);
    EXPECT_EQ(lines.size(), 1u);
  }
}

TEST(SafetyCbf, TheRowIsTheDerivativeOfH) {
  // Two robots under constant accelerations; along the trajectory, h(t) by its
  // definition and its derivative by central differences. The row states
  // -n . (u_i - u_j) <= b with h_dot = n . (u_i - u_j) + b - gamma h^3, so
  // h_dot + gamma h^3 - n . du must equal b (the two halves of the row summed).
  const double alpha = 2, gamma = 0.7, Ds = 1.1, A = 2 * alpha;
  Vec2 pi(0, 0), vi(1.0, 0.3), pj(6, 0.5), vj(-0.8, 0.1);
  const Vec2 ui(0.2, -0.1), uj(-0.3, 0.25);
  auto at = [&](double t, Vec2& p_i, Vec2& v_i, Vec2& p_j, Vec2& v_j) {
    p_i = pi + vi * t + 0.5 * ui * t * t;
    v_i = vi + ui * t;
    p_j = pj + vj * t + 0.5 * uj * t * t;
    v_j = vj + uj * t;
  };
  auto h_of = [&](double t) {
    Vec2 a, b, c, d;
    at(t, a, b, c, d);
    const Vec2 dp = a - c;
    const double D = dp.norm();
    return std::sqrt(2 * A * (D - Ds)) + (dp / D).dot(b - d);
  };
  double worst = 0, worst_line = 0;
  for (double t = 0; t < 2.0; t += 0.25) {
    Vec2 a, b, c, d;
    at(t, a, b, c, d);
    const Vec2 dp = a - c;
    const double D = dp.norm();
    const Vec2 n = dp / D;
    const sf::BarrierRow half = sf::barrier_row(n, D, Ds, Vec2(b - d), A, 0.5, true, gamma, alpha);
    const double eps = 1e-5;
    const double hdot = (h_of(t + eps) - h_of(t - eps)) / (2 * eps);
    EXPECT_NEAR(half.h, h_of(t), 1e-12);
    const double b_full = 2 * half.bound;
    worst = std::max(worst, std::abs(hdot + gamma * half.h * half.h * half.h - n.dot(ui - uj) - b_full));
    // The negative control: without the curvature term (a line's row) the derivative is off.
    const sf::BarrierRow flat = sf::barrier_row(n, D, Ds, Vec2(b - d), A, 0.5, false, gamma, alpha);
    worst_line = std::max(worst_line, std::abs(hdot + gamma * flat.h * flat.h * flat.h - n.dot(ui - uj) - 2 * flat.bound));
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(worst_line, 1e-3);
  // Inside Ds: push apart at full braking.
  const sf::BarrierRow in = sf::barrier_row(Vec2(1, 0), 1.0, 1.1, Vec2(0, 0), A, 0.5, true, gamma, alpha);
  EXPECT_TRUE(std::isnan(in.h));
  EXPECT_EQ(in.bound, -alpha);
}

namespace {

World crowd(const std::string& safety, std::uint64_t seed, int n) {
  // n robots on random spots of a 6 m square, apf without repulsion toward a goal beyond.
  std::mt19937 rng(static_cast<std::uint32_t>(seed));
  std::uniform_real_distribution<double> u(0, 6), vel(-1, 1);
  std::string robots = "robots:\n";
  std::vector<Vec2> placed;
  while (static_cast<int>(placed.size()) < n) {
    const Vec2 p(u(rng), u(rng));
    bool ok = true;
    for (const Vec2& q : placed) ok = ok && (p - q).norm() > 1.4;
    if (!ok) continue;
    placed.push_back(p);
    const std::size_t k = placed.size() - 1;
    robots += "  - {name: r" + std::to_string(k) + ", position: [" + std::to_string(p.x()) + ", " + std::to_string(p.y()) +
              "], velocity: [" + std::to_string(vel(rng)) + ", " + std::to_string(vel(rng)) + "]" +
              (k == 0 ? ", leader: true" : "") + "}\n";
  }
  return formation::load_world_string("time: {dt: 0.02, duration: 1}\ngoal: {position: [20, 3]}\n"
                                      "controller: {type: apf, beta: 0, alpha: 0.2, max_accel: 2, max_speed: 1.5}\n"
                                      "robot_defaults: {radius: 0.4}\n" + robots +
                                          "obstacles:\n  - {name: post, position: [3, 8], radius: 1}\n"
                                          "  - {name: crate, position: [8, 3], box: [1.5, 3]}\n" + safety,
                                      "crowd.yaml");
}

}  // namespace

TEST(SafetyCbf, FilteredCommandIsTheNearestThatMeetsEveryRow) {
  // Random states (positions, velocities): the filter's command meets every row (by
  // barrier_row, recomputed here for every pair within range) and lies within |u| <=
  // alpha; and no point of a brute-force grid over the disc that meets every row is
  // nearer u_hat.
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const World w = crowd("safety: {type: cbf, gain: 1, margin: 0.05, range: 2}\n", seed, 6);
    const State s = State::initial(w);
    std::mt19937 rng(static_cast<std::uint32_t>(seed));
    std::uniform_real_distribution<double> uu(-2, 2);
    std::vector<Vec2> u_hat(w.robots.size());
    for (Vec2& x : u_hat) x = Vec2(uu(rng), uu(rng));
    for (Vec2& x : u_hat)
      if (x.norm() > 2) x *= 2 / x.norm();
    std::vector<Vec2> u = u_hat;
    formation::SafetyFilter filter(w);
    ASSERT_TRUE(filter.active());
    const formation::SafetyStep step = filter.filter(s, u);
    const double alpha = w.controller.max_accel;
    for (std::size_t i = 0; i < w.robots.size(); ++i) {
      std::vector<sf::Line> lines;
      for (std::size_t j = 0; j < w.robots.size(); ++j) {
        if (j == i) continue;
        const Vec2 dp = s.position[i] - s.position[j];
        const double D = dp.norm();
        if (D - 0.8 > 2) continue;
        const sf::BarrierRow r =
            sf::barrier_row(dp / D, D, 0.85, Vec2(s.velocity[i] - s.velocity[j]), 2 * alpha, 0.5, true, 1.0, alpha);
        lines.push_back(sf::half_plane(Vec2(-r.n), r.bound));
      }
      EXPECT_LE(u[i].norm(), alpha + 1e-12);
      if (step.infeasible > 0) continue;  // only rows the robots can all meet are compared
      for (const sf::Line& l : lines) EXPECT_LE(sf::violation(l, u[i]), 1e-9) << "seed " << seed << " robot " << i;
      double best = INFINITY;
      for (double x = -alpha; x <= alpha; x += 0.02)
        for (double y = -alpha; y <= alpha; y += 0.02) {
          const Vec2 q(x, y);
          if (q.norm() > alpha) continue;
          bool in = true;
          for (const sf::Line& l : lines) in = in && sf::violation(l, q) <= 0;
          if (in) best = std::min(best, (q - u_hat[i]).norm());
        }
      if (!std::isfinite(best)) continue;
      EXPECT_LE((u[i] - u_hat[i]).norm(), best + 1e-9) << "seed " << seed << " robot " << i;
      ++compared;
    }
  }
  EXPECT_GT(compared, 30);
}

namespace {

// Crossing traffic in a test: each robot drives for the point opposite its start about
// the centre of its group, nobody avoiding anybody.
class Crossing final : public formation::CustomController {
 public:
  explicit Crossing(const World& w) {
    Vec2 c = Vec2::Zero();
    for (const formation::Robot& r : w.robots) c += r.position;
    c /= static_cast<double>(w.robots.size());
    for (const formation::Robot& r : w.robots) target_.push_back(2 * c - r.position);
  }
  void compute(const formation::ControlView& view, std::vector<Vec2>& u) override {
    for (std::size_t i = 0; i < u.size(); ++i)
      u[i] = 0.8 * (target_[i] - view.state().position[i]) - 1.0 * view.state().velocity[i];
  }

 private:
  std::vector<Vec2> target_;
};

// An encounter: 3 to 6 robots spaced on a ring of 4 to 7 m (each angle jittered) driving
// for the opposite side, past a post at the centre.
World encounter(std::uint64_t seed, const std::string& type) {
  std::mt19937 rng(static_cast<std::uint32_t>(seed * 7919));
  const int n = 3 + static_cast<int>(seed % 4);
  std::uniform_real_distribution<double> jitter(-0.25, 0.25), ring(4, 7);
  const double R = ring(rng);
  std::string robots = "robots:\n";
  for (int k = 0; k < n; ++k) {
    const double a = 6.283185307179586 * k / n + jitter(rng);
    robots += "  - {name: r" + std::to_string(k) + ", position: [" + std::to_string(R * std::cos(a)) + ", " +
              std::to_string(R * std::sin(a)) + "]" + (k == 0 ? ", leader: true" : "") + "}\n";
  }
  const std::string post = seed % 2 ? "obstacles:\n  - {name: post, position: [0.3, -0.2], radius: 0.6}\n"
                                    : "obstacles:\n  - {name: block, position: [-0.2, 0.3], box: [1.2, 0.8], angle: 30}\n";
  return formation::load_world_string("time: {dt: 0.02, duration: 30}\ngoal: {position: [50, 50]}\n"
                                      "controller: {type: apf, max_accel: 3, max_speed: 0.8}\n"
                                      "robot_defaults: {radius: 0.35}\n" + robots + post +
                                          "safety: {type: " + type + "}\n",
                                      "encounter.yaml");
}

}  // namespace

TEST(Safety, FiftyRandomEncountersAreCollisionFreeUnderEachFilter) {
  int collided_unfiltered = 0;
  for (const char* type : {"none", "cbf", "orca"}) {
    int with_contact = 0;
    for (std::uint64_t seed = 0; seed < 50; ++seed) {
      const World w = encounter(seed, type);
      formation::RunOptions o;
      o.controller = [](const World& cw) {
        return formation::make_custom_controller(cw, std::make_unique<Crossing>(cw), "crossing");
      };
      const formation::Summary s = formation::run_world(w, o);
      if (s.contacts_robot_robot + s.contacts_robot_obstacle > 0) ++with_contact;
    }
    if (std::string(type) == "none") collided_unfiltered = with_contact;
    else EXPECT_EQ(with_contact, 0) << type << ": encounters with a contact";
  }
  // The negative control: the bare law collides in most of them.
  EXPECT_GE(collided_unfiltered, 40);
}

TEST(Safety, LoaderChecksTheSafetyBlock) {
  const std::string head = "goal: {position: [10, 0]}\nrobots:\n  - {name: a, position: [0, 0], leader: true}\n";
  EXPECT_THAT(error_of(head + "safety: {type: rvo}\n"), HasSubstr("w.yaml:4:16: error: safety.type must be none, cbf or orca"));
  EXPECT_THAT(error_of(head + "safety: {type: orca, gain: 2}\n"), HasSubstr("safety.gain is for type cbf, not orca"));
  EXPECT_THAT(error_of(head + "safety: {type: cbf, time_horizon: 2}\n"), HasSubstr("safety.time_horizon is for type orca"));
  EXPECT_THAT(error_of(head + "safety: {type: cbf, gain: 0}\n"), HasSubstr("safety.gain must be > 0"));
  EXPECT_THAT(error_of(head + "safety: {type: orca, max_neighbors: -1}\n"), HasSubstr("safety.max_neighbors must be from 0"));
  EXPECT_THAT(error_of(head + "expect: {safety_infeasible_below: 3}\n"), HasSubstr("needs a safety filter"));
  EXPECT_THAT(error_of(head + "safety: {typo: cbf}\n"), HasSubstr("unknown key 'typo' in safety"));
}

TEST(Safety, TheFilterDoesNotDependOnTheThreadCount) {
  // 3,000 robots (the filter splits its loop from 2,048): the same commands on one thread and two.
  std::string robots = "robots:\n  - {generate: grid, name: r, origin: [0, 0], rows: 50, cols: 60, spacing: 1.1}\n";
  const World w = formation::load_world_string(
      "time: {dt: 0.02, duration: 1}\ngoal: {position: [100, 30]}\ncontroller: {type: apf, beta: 0}\n"
      "robot_defaults: {radius: 0.4}\nrobots:\n  - {name: lead, position: [-3, 0], leader: true}\n"
      "  - {generate: grid, name: r, origin: [0, 0], rows: 50, cols: 60, spacing: 1.1}\nsafety: {type: orca}\n",
      "grid.yaml");
  const State s = State::initial(w);
  std::vector<Vec2> u_hat(w.robots.size());
  // Preferred velocities of about 1 m/s (v = 0, h = 0.02), each its own way: many meet a neighbour's cone.
  for (std::size_t i = 0; i < u_hat.size(); ++i) u_hat[i] = 50.0 * Vec2(std::sin(i * 0.7), std::cos(i * 1.3));
  auto run = [&](int threads) {
    const int before = formation::detail::threads();
    formation::detail::set_threads(threads);
    formation::SafetyFilter f(w);
    std::vector<Vec2> u = u_hat;
    f.filter(s, u);
    formation::detail::set_threads(before);
    return u;
  };
  const auto one = run(1), two = run(2);
  std::size_t changed = 0;
  for (std::size_t i = 0; i < one.size(); ++i) {
    ASSERT_EQ(one[i], two[i]) << i;
    changed += one[i] != u_hat[i];
  }
  EXPECT_GT(changed, 100u);
}

TEST(Safety, EveryShapeHoldsUnderEachFilter) {
  // The leader driven straight at a wall, a box's corner, a polygon, a map cell and a
  // disc, with no repulsion: it touches each bare (the negative control), and under cbf
  // or orca touches none.
  const formation::test::TempDir tmp;
  std::string cells(25, '\xff');
  cells[12] = '\0';
  std::ofstream(tmp.path() / "m.pgm", std::ios::binary) << "P5\n5 5\n255\n" << cells;
  const std::vector<std::pair<std::string, Vec2>> scenes = {
      {"obstacles:\n  - {name: w, wall: [[3, -5], [3, 5]], thickness: 0.1}\n", Vec2(6, 0)},
      {"obstacles:\n  - {name: b, position: [4, 4], box: [2, 2], angle: 45}\n", Vec2(8, 8)},
      {"obstacles:\n  - {name: p, polygon: [[3, -2], [5, -1], [3.5, 0.5], [5, 2], [3, 2.5]]}\n", Vec2(8, 0.2)},
      {"map: {image: m.pgm, resolution: 1, origin: [0.5, 0.5, 0]}\n", Vec2(5, 5)},
      {"obstacles:\n  - {name: d, position: [3, 0.1], radius: 1}\n", Vec2(6, 0)},
  };
  for (const auto& [shape, goal] : scenes)
    for (const char* type : {"none", "cbf", "orca"}) {
      const World w = formation::load_world_string(
          "time: {dt: 0.01, duration: 15}\ngoal: {position: [" + std::to_string(goal.x()) + ", " +
              std::to_string(goal.y()) + "]}\ncontroller: {type: apf, obstacle_repulsion: 0, max_speed: 1}\n"
              "robot_defaults: {radius: 0.2}\nrobots:\n  - {name: a, position: [0, 0], leader: true}\n" + shape +
              "safety: {type: " + type + "}\n",
          (tmp.path() / "w.yaml").string());
      const formation::Summary s = formation::run_world(w, {});
      if (std::string(type) == "none") EXPECT_GE(s.contacts_robot_obstacle, 1) << shape;
      else EXPECT_EQ(s.contacts_robot_obstacle, 0) << type << " " << shape;
    }
}

// The filters' neighbour search (PointGrid::for_each_slot_within): rows of cells walked
// outward, each row the run the reach crosses, the reach shrinking in a k-nearest search.
// Against brute force on random and lattice scenes (a lattice puts points on cell edges
// and gives exact ties in distance): every point within a fixed reach is visited, and the
// k nearest (by squared distance, ties by index) are exactly brute force's. The control
// looks half as far and must miss.
TEST(SafetyNeighbours, TheRowWalkFindsWhatBruteForceFinds) {
  using formation::detail::PointGrid;
  std::mt19937 rng(5);
  struct Found {
    double d2;
    std::size_t j;
    bool operator==(const Found& o) const { return d2 == o.d2 && j == o.j; }
  };
  auto nearest = [](const PointGrid& g, std::size_t i, const std::vector<Vec2>& pts, double nd2, std::size_t most,
                    double look) {
    std::vector<Found> kept;
    g.for_each_slot_within(g.slot_of(i), [&] { return (kept.size() < most ? nd2 : kept.back().d2) * look; },
                           [&](std::size_t s) {
                             const std::size_t j = g.id(s);
                             const Found f{(pts[j] - pts[i]).squaredNorm(), j};
                             if (!(f.d2 < nd2)) return;
                             auto before = [](const Found& a, const Found& b) { return a.d2 < b.d2 || (a.d2 == b.d2 && a.j < b.j); };
                             if (kept.size() == most) {
                               if (!before(f, kept.back())) return;
                               kept.pop_back();
                             }
                             kept.insert(std::upper_bound(kept.begin(), kept.end(), f, before), f);
                           });
    return kept;
  };
  auto brute = [](std::size_t i, const std::vector<Vec2>& pts, double nd2, std::size_t most) {
    std::vector<Found> all;
    for (std::size_t j = 0; j < pts.size(); ++j) {
      const double d2 = (pts[j] - pts[i]).squaredNorm();
      if (j != i && d2 < nd2) all.push_back({d2, j});
    }
    std::sort(all.begin(), all.end(), [](const Found& a, const Found& b) { return a.d2 < b.d2 || (a.d2 == b.d2 && a.j < b.j); });
    if (all.size() > most) all.resize(most);
    return all;
  };
  int scenes = 0, mismatched_control = 0;
  for (int scene = 0; scene < 12; ++scene) {
    std::vector<Vec2> pts;
    const double cell = 0.5 + scene * 0.25;
    if (scene % 2 == 0) {
      std::uniform_real_distribution<double> u(-10, 10);
      for (int k = 0; k < 400; ++k) pts.emplace_back(u(rng), u(rng));
    } else {
      for (int k = 0; k < 400; ++k) pts.emplace_back(cell * (k % 20), cell * (k / 20));  // on cell edges, ties
    }
    std::vector<double> radius(pts.size(), 0.1);
    PointGrid g;
    g.build(pts, radius, cell);
    const std::size_t most = 3 + scene % 8;
    std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      // The reach puts a point exactly on its edge: a whole number of lattice cells, or
      // the distance to another random point.
      double reach2 = std::pow(cell * (1 + scene % 3), 2);
      if (scene % 2 == 0) {
        std::vector<std::size_t> close;
        for (std::size_t j = 0; j < pts.size(); ++j)
          if (j != i && (pts[j] - pts[i]).squaredNorm() <= std::pow(3 * cell, 2)) close.push_back(j);
        if (!close.empty()) reach2 = (pts[close[pick(rng) % close.size()]] - pts[i]).squaredNorm();
      }
      std::vector<char> seen(pts.size(), 0);
      g.for_each_slot_within(g.slot_of(i), [&] { return reach2; }, [&](std::size_t s) { seen[g.id(s)] = 1; });
      for (std::size_t j = 0; j < pts.size(); ++j) {
        if (j != i && (pts[j] - pts[i]).squaredNorm() <= reach2) {
          ASSERT_TRUE(seen[j]) << "scene " << scene << ": " << i << " misses " << j;
        }
      }
      ASSERT_EQ(nearest(g, i, pts, reach2, most, 1.0), brute(i, pts, reach2, most)) << "scene " << scene << ", point " << i;
      if (!(nearest(g, i, pts, reach2, most, 0.25) == brute(i, pts, reach2, most))) ++mismatched_control;
    }
    ++scenes;
  }
  EXPECT_EQ(scenes, 12);
  EXPECT_GT(mismatched_control, 1000) << "looking half as far should miss neighbours";
}

// |u| <= max_accel holds with no row too: a lone robot whose law (a plug-in, Python) asks
// for three times max_accel gets the nearest point of the disc, as with rows; within it,
// and an ulp over (a saturated law's rounding), u_hat is kept bit for bit.
TEST(SafetyCbf, ALoneRobotsCommandIsCutToTheDisc) {
  const World w = formation::load_world_string(
      "time: {dt: 0.02, duration: 1}\ngoal: {position: [50, 0]}\ncontroller: {type: apf, max_accel: 2}\n"
      "safety: {type: cbf}\nrobots:\n  - {name: a, position: [0, 0], leader: true}\n  - {name: b, position: [30, 0]}\n",
      "lone.yaml");
  const State s = State::initial(w);
  formation::SafetyFilter filter(w);
  std::vector<Vec2> u = {Vec2(6, -0.5), Vec2(1.2, 1.6)};
  const std::vector<Vec2> u_hat = u;
  const formation::SafetyStep step = filter.filter(s, u);
  EXPECT_NEAR(u[0].norm(), 2.0, 1e-12);
  EXPECT_NEAR(u[0].normalized().dot(u_hat[0].normalized()), 1.0, 1e-12);
  EXPECT_EQ(u[1], u_hat[1]);
  EXPECT_EQ(step.interventions, 1);
  std::vector<Vec2> ulp = {Vec2(std::nextafter(2.0, 3.0), 0), Vec2(0, 0)};
  filter.filter(s, ulp);
  EXPECT_EQ(ulp[0], Vec2(std::nextafter(2.0, 3.0), 0));
}

// A law saturated to max_accel can land an ulp outside |u| <= max_accel. With a row it
// meets, that command is kept and is no intervention (projecting it moved it by 1e-16
// and counted a quarter of the paper world's interventions under cbf as corrections).
// The control: the same robot closing on its neighbour at 2.5 m/s, accelerating toward
// it, is cut and counted.
TEST(SafetyCbf, ASaturatedCommandAnUlpOverIsNoIntervention) {
  auto pair = [](const char* velocity) {
    return formation::load_world_string(
        std::string("time: {dt: 0.02, duration: 1}\ngoal: {position: [50, 0]}\n"
                    "controller: {type: apf, max_accel: 2, max_speed: 3}\nsafety: {type: cbf}\nrobots:\n"
                    "  - {name: a, position: [0, 0], leader: true, velocity: ") +
            velocity + "}\n  - {name: b, position: [2.5, 0]}\n",
        "pair.yaml");
  };
  const World rest = pair("[0, 0]"), closing = pair("[2.5, 0]");
  const Vec2 away(-std::nextafter(2.0, 3.0), 0), toward(2.0, 0);
  ASSERT_GT(away.norm(), 2.0);
  std::vector<Vec2> u = {away, Vec2(0, 0)};
  formation::SafetyFilter at_rest(rest);
  EXPECT_EQ(at_rest.filter(State::initial(rest), u).interventions, 0);
  EXPECT_EQ(u[0], away);
  std::vector<Vec2> v = {toward, Vec2(0, 0)};
  formation::SafetyFilter approaching(closing);
  EXPECT_GE(approaching.filter(State::initial(closing), v).interventions, 1);
  EXPECT_LT(v[0].x(), toward.x());
}

// ORCA's reciprocity, by the filter itself (the share is not an argument here): two
// robots nearly head-on, one step. By hand from the geometry (docs/safety.md, RVO2's
// agent line): the relative velocity's nearest way out of the velocity obstacle is the
// right leg, the tangent from the origin to the disc of radius r about the relative
// position, and u is the step from the relative velocity to that leg. Each robot takes
// exactly half of it: v_a' = v_a + u / 2 and v_b' = v_b - u / 2, so the pair's relative
// velocity lands on the leg and their summed momentum is kept. The control: a share of
// 0.6 moves each by 0.06 |u| = 0.05 m/s more, far outside the tolerance.
TEST(SafetyOrca, TwoRobotsHeadOnEachTakeExactlyHalfTheCorrection) {
  const World w = formation::load_world_string(
      "time: {dt: 0.02, duration: 1}\ngoal: {position: [50, 0]}\n"
      "controller: {type: apf, max_accel: 100, max_speed: 3}\n"
      "safety: {type: orca, margin: 0, time_horizon: 2, neighbor_dist: 10}\nrobot_defaults: {radius: 0.4}\n"
      "robots:\n  - {name: a, position: [-1, -0.0625], velocity: [1, 0], leader: true}\n"
      "  - {name: b, position: [1, 0.0625], velocity: [-1, 0]}\n",
      "head_on.yaml");
  const State s = State::initial(w);
  const double h = 0.02, r = 0.8, inv_tau = 0.5;
  const Vec2 rel = s.position[1] - s.position[0], rel_v = s.velocity[0] - s.velocity[1];
  // Beyond the cutoff circle (w . rel > 0) and right of the centre line (det(rel, w) < 0):
  // the right leg, rel turned clockwise by asin(r / |rel|).
  const Vec2 wv = rel_v - inv_tau * rel;
  ASSERT_GT(wv.dot(rel), 0);
  ASSERT_LT(rel.x() * wv.y() - rel.y() * wv.x(), 0);
  const double turn = -std::asin(r / rel.norm());
  const Vec2 unit = rel.normalized();
  const Vec2 leg(std::cos(turn) * unit.x() - std::sin(turn) * unit.y(), std::sin(turn) * unit.x() + std::cos(turn) * unit.y());
  const Vec2 u = rel_v.dot(leg) * leg - rel_v;
  ASSERT_GT(u.norm(), 0.5);  // a real correction
  std::vector<Vec2> cmd = {Vec2(0, 0), Vec2(0, 0)};  // the law asks to hold the velocities
  formation::SafetyFilter filter(w);
  filter.filter(s, cmd);
  const Vec2 va = s.velocity[0] + h * cmd[0], vb = s.velocity[1] + h * cmd[1];
  expect_vec(va, Vec2(s.velocity[0] + 0.5 * u), 1e-12);
  expect_vec(vb, Vec2(s.velocity[1] - 0.5 * u), 1e-12);
  // The relative velocity on the leg, and a turn to the right for a (it passes below b).
  EXPECT_NEAR((va - vb).x() * leg.y() - (va - vb).y() * leg.x(), 0, 1e-12);
  EXPECT_LT(va.y(), 0);
  EXPECT_GT((0.6 - 0.5) * u.norm(), 0.05);
}

// cbf's row against a straight wall (docs/safety.md): on a segment's interior the row
// has no curvature term, b = gamma h^3 + A (n . dv) / sqrt(2 A (D - Ds)), with h =
// sqrt(2 A (D - Ds)) + n . dv, written out here from the formula (not through
// barrier_row). A robot 1 m above a wall, sliding along it at 1 m/s and closing at
// 0.3 m/s, whose law drives it into the wall at 2 m/s^2: the filter lets it brake only
// to u_y = -b. The control: with the curvature term (|dv|^2 - (n . dv)^2) / D = 1 m/s^2
// added, the law's own command would pass unchanged, 0.56 m/s^2 from this one.
TEST(SafetyCbf, AStraightWallsRowHasNoCurvatureTerm) {
  const World w = formation::load_world_string(
      "time: {dt: 0.02, duration: 1}\ngoal: {position: [50, 5]}\ncontroller: {type: apf, max_accel: 2}\n"
      "safety: {type: cbf, gain: 0.8, margin: 0.05, range: 2}\nrobot_defaults: {radius: 0.2}\n"
      "robots:\n  - {name: a, position: [0, 1], velocity: [1, -0.3], leader: true}\n"
      "obstacles:\n  - {name: floor, wall: [[-10, 0], [10, 0]], thickness: 0.2}\n",
      "wall.yaml");
  const State s = State::initial(w);
  const double A = 2, gamma = 0.8, D = s.position[0].y(), Ds = 0.2 + 0.1 + 0.05;
  const Vec2 n(0, 1), dv = s.velocity[0];
  const double root = std::sqrt(2 * A * (D - Ds)), along = n.dot(dv);
  const double hb = root + along;
  const double b = gamma * hb * hb * hb + A * along / root;
  const double curvature = (dv.squaredNorm() - along * along) / D;
  ASSERT_GT(b, 0);
  ASSERT_LT(b, 2 - 0.1);               // the row binds the law's -2
  ASSERT_GT(b + curvature, 2 + 0.1);   // and with the curvature term it would not
  std::vector<Vec2> u = {Vec2(0, -2)};
  formation::SafetyFilter filter(w);
  const formation::SafetyStep step = filter.filter(s, u);
  EXPECT_EQ(step.interventions, 1);
  expect_vec(u[0], Vec2(0, -b), 1e-12);
}

// expect.safety_infeasible_below fails a run with that many infeasible robot-steps or more
// (before, its failure was pushed before the other expectations were evaluated, which
// cleared it, so it never failed). A robot squeezed between two pillars closer than the
// margin: both rows push it apart at full braking, in opposite directions, every step.
// The control: a bound above the count passes.
TEST(Safety, AnInfeasibleBoundFailsTheRunThatCrossesIt) {
  auto run = [](const std::string& bound) {
    return formation::run_world(formation::load_world_string(
        "time: {dt: 0.02, duration: 0.4}\ngoal: {position: [0, 20]}\nsafety: {type: cbf, margin: 0.2}\n"
        "robots:\n  - {name: a, position: [0, 0], leader: true, radius: 0.2}\n"
        "obstacles:\n  - {name: west, position: [-0.8, 0], radius: 0.5}\n  - {name: east, position: [0.8, 0], radius: 0.5}\n"
        "expect: {safety_infeasible_below: " + bound + "}\n",
        "squeeze.yaml"));
  };
  const formation::Summary tight = run("1");
  ASSERT_TRUE(tight.safety);
  ASSERT_GT(tight.safety->infeasible, 0);
  EXPECT_FALSE(tight.expect_passed);
  EXPECT_THAT(tight.expect_failed, testing::ElementsAre("safety_infeasible_below"));
  ASSERT_EQ(tight.expect_failures.size(), 1u);
  EXPECT_THAT(tight.expect_failures[0], HasSubstr("infeasible robot-steps of the safety filter, but there were"));
  const formation::Summary loose = run("1000000");
  EXPECT_TRUE(loose.expect_passed) << (loose.expect_failures.empty() ? "" : loose.expect_failures[0]);
  EXPECT_TRUE(loose.expect_failed.empty());
}

// cbf's default gain scales with the robots (docs/safety.md "The gain"): 1 / sqrt(2 A
// rho^3), A = 2 max_accel, rho the smallest robot's disc. The default robots (0.5 m, 2
// m/s^2) keep 1 s/m^2; GRITSbots (control-point discs of 0.105 m) get about 10. A leader
// braking at full max_accel with a follower 0.4 m behind it (centres; 0.14 m beyond the
// safety distance), both at 0.2 m/s: with the default gain it brakes as the law asks;
// with gain 1, the barrier of robots this small lets it brake at 0.59 m/s^2 only, which
// is how a leader coasts past its goal.
TEST(SafetyCbf, TheDefaultGainLetsSmallRobotsBrake) {
  EXPECT_EQ(formation::load_world_string("goal: {position: [5, 0]}\nsafety: {type: cbf}\nrobots:\n"
                                         "  - {position: [0, 0], leader: true}\n  - {position: [-2, 0]}\n")
                .safety.gain,
            1.0);
  const World grits = formation::load_world_string(
      "goal: {position: [5, 0]}\nsafety: {type: cbf}\nrobot_defaults: {model: {preset: gritsbot}}\n"
      "robots:\n  - {position: [0, 0], leader: true}\n  - {position: [-2, 0]}\n");
  EXPECT_NEAR(grits.safety.gain, 1 / std::sqrt(2 * 4.0 * std::pow(0.105, 3)), 1e-9);
  auto braking = [](const char* gain) {
    const World w = formation::load_world_string(
        std::string("time: {dt: 0.01, duration: 1}\ngoal: {position: [5, 0]}\ncontroller: {max_accel: 2}\n"
                    "safety: {type: cbf") + gain + "}\nrobot_defaults: {radius: 0.105}\nrobots:\n"
                    "  - {name: leader, position: [0.4, 0], velocity: [0.2, 0], leader: true}\n"
                    "  - {name: f, position: [0, 0], velocity: [0.2, 0]}\n");
    formation::SafetyFilter filter(w);
    std::vector<Vec2> u = {Vec2(-2, 0), Vec2(0, 0)};
    filter.filter(State::initial(w), u);
    return -u[0].x();
  };
  EXPECT_NEAR(braking(""), 2.0, 1e-12);
  const double h = std::sqrt(2 * 4.0 * 0.14);
  EXPECT_NEAR(braking(", gain: 1"), 0.5 * h * h * h, 1e-6);  // positions held in single precision
}

// The same in a whole run (worlds/lab/cbf_brake.yaml): GRITSbots in a wedge whose diagonal
// neighbours are 2.3 cm beyond the safety distance. Under gain 1 the leader coasts out of
// the goal's tolerance (17 cm past it) before it comes back; under the default gain it
// stays within it (6 cm past, as the law alone brakes) and the filter changes nothing.
TEST(SafetyCbf, TheDefaultGainKeepsSmallRobotsAtTheirGoal) {
  auto farthest = [](const char* gain) {
    std::vector<formation::Override> o;
    if (*gain) o.push_back({"safety.gain", gain});
    const World w = formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/lab/cbf_brake.yaml", {}, o);
    double x = -1e9;
    formation::FunctionRecorder track([&](const formation::StepView& v) { x = std::max(x, v.state.position[w.leader].x()); });
    formation::RunOptions opt;
    opt.recorders.push_back(&track);
    const formation::Summary s = formation::run_world(w, opt);
    EXPECT_TRUE(s.expect_passed) << gain;
    return std::make_pair(x - w.goal.position.x(), s.safety->interventions);
  };
  const auto [past_default, changed_default] = farthest("");
  const auto [past_one, changed_one] = farthest("1");
  EXPECT_LT(past_default, 0.1);  // within the goal's tolerance
  EXPECT_EQ(changed_default, 0);
  EXPECT_GT(past_one, 0.15);     // out of it
  EXPECT_GT(changed_one, 100);
}
