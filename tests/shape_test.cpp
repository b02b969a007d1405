// The shape (src/geometry/shape.cpp and the loader's slot tables): the shape error's
// closed form against a brute-force minimisation, the heading filter, and each shape.
#include <formation/shape.hpp>
#include <formation/world_loader.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using formation::Vec2;

namespace {

constexpr double kPi = 3.14159265358979323846;

// min over theta and t of the RMS distance, by a fine scan of theta then golden-section
// refinement; for each theta the best translation aligns the centroids.
double brute_force_error(const std::vector<Vec2>& p, const std::vector<Vec2>& d) {
  const std::size_t n = p.size();
  auto cost = [&](double th) {
    std::vector<Vec2> q(n);
    Vec2 t = Vec2::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      q[i] = formation::rotate(th, d[i]);
      t += (p[i] - q[i]) / static_cast<double>(n);
    }
    double s = 0;
    for (std::size_t i = 0; i < n; ++i) s += (p[i] - q[i] - t).squaredNorm();
    return s / static_cast<double>(n);
  };
  double best = 0, best_cost = cost(0);
  for (int k = 1; k < 3600; ++k) {
    const double th = 2 * kPi * k / 3600;
    if (cost(th) < best_cost) best_cost = cost(best = th);
  }
  double a = best - 2 * kPi / 3600, b = best + 2 * kPi / 3600;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 100; ++it) {
    const double c = b - g * (b - a), e = a + g * (b - a);
    if (cost(c) < cost(e)) b = e;
    else a = c;
  }
  return std::sqrt(std::max(0.0, cost((a + b) / 2)));
}

}  // namespace

TEST(Shape, ClosedFormErrorMatchesBruteForce) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-5, 5);
  for (int trial = 0; trial < 20; ++trial) {
    const std::size_t n = 2 + trial % 7;
    std::vector<Vec2> p(n), d(n);
    for (std::size_t i = 0; i < n; ++i) {
      d[i] = Vec2(u(rng), u(rng));
      p[i] = Vec2(u(rng), u(rng));
    }
    EXPECT_NEAR(formation::shape_error(p, d), brute_force_error(p, d), 1e-7) << "trial " << trial;
  }
}

TEST(Shape, ErrorIsZeroForTheShapeMovedAndTurned) {
  const std::vector<Vec2> d = {{0, 0}, {-2, 2}, {-2, -2}, {-4, 4}};
  std::vector<Vec2> p;
  for (const Vec2& x : d) p.push_back(formation::rotate(1.1, x) + Vec2(7, -3));
  EXPECT_NEAR(formation::shape_error(p, d), 0, 1e-12);
  // A mirror image is not a rotation: the error sees it.
  // The moved wedge mirrored: this wedge has no axis of symmetry (its fourth slot is on the
  // left alone), so its mirror image is no rotation of it, and the error, the brute-force
  // minimum over rotations and translations, is well above zero.
  std::vector<Vec2> mirrored;
  for (const Vec2& x : p) mirrored.emplace_back(-x.x(), x.y());
  const double e_mirror = formation::shape_error(mirrored, d);
  EXPECT_GT(e_mirror, 0.5);
  EXPECT_NEAR(e_mirror, brute_force_error(mirrored, d), 1e-7);
  EXPECT_GT(formation::shape_error({{0, 0}, {1, 0}, {0, 2}}, {{0, 0}, {1, 0}, {0, -2}}), 0.1);
  // One robot off by 1 m in a square: E^2 = (3/4)/4 (a 1 m offset, less what a best fit takes back).
  const std::vector<Vec2> square = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  std::vector<Vec2> moved = square;
  moved[0] += Vec2(1, 0);
  EXPECT_NEAR(formation::shape_error(moved, square), brute_force_error(moved, square), 1e-7);
}

TEST(Heading, FilterFollowsThePage) {
  formation::FormationSpec f;
  f.heading_filter = 0.5;
  f.heading_min_speed = 0.05;
  formation::HeadingFilter h(f);
  h.reset(Vec2(0, 0), Vec2(3, 4));
  EXPECT_NEAR(h.heading().x(), 0.6, 1e-15);
  EXPECT_NEAR(h.heading().y(), 0.8, 1e-15);
  // lambda = 0.1 / 0.5 = 0.2 toward (0, 1).
  h.update(Vec2(0, 2), 0.1);
  const Vec2 e = (Vec2(0.6, 0.8) + 0.2 * (Vec2(0, 1) - Vec2(0.6, 0.8))).normalized();
  EXPECT_NEAR(h.heading().x(), e.x(), 1e-15);
  EXPECT_NEAR(h.theta(), std::atan2(e.y(), e.x()), 1e-15);
  // Below v_h nothing changes.
  h.update(Vec2(0.04, 0), 0.1);
  EXPECT_NEAR(h.heading().x(), e.x(), 1e-15);
  // After many steps it points along the motion.
  for (int k = 0; k < 200; ++k) h.update(Vec2(-1, 0), 0.1);
  EXPECT_NEAR(h.theta(), kPi, 1e-9);
  // lambda = 1/2 against the current heading: the sum is the zero vector, e is kept.
  formation::HeadingFilter half(f);
  half.reset(Vec2(0, 0), Vec2(1, 0));
  half.update(Vec2(-1, 0), 0.25);
  EXPECT_EQ(half.heading(), Vec2(1, 0));
  // The zero offset to the goal starts at (1, 0); a fixed angle overrides the heading.
  formation::HeadingFilter at_goal(f);
  at_goal.reset(Vec2(2, 2), Vec2(2, 2));
  EXPECT_EQ(at_goal.heading(), Vec2(1, 0));
  f.angle = 0.3;
  EXPECT_EQ(at_goal.theta(), 0.3);
}

TEST(Shape, SlotTablesOfThePage) {
  auto slots = [](const std::string& shape, int followers) {
    std::string yaml = "goal: {position: [50, 0]}\nformation: {shape: " + shape + ", spacing: 2}\nrobots:\n"
                       "  - {name: f0, position: [-3, 30]}\n  - {name: L, position: [0, 0], leader: true}\n";
    for (int k = 1; k < followers; ++k) yaml += "  - {position: [" + std::to_string(-3 * (k + 1)) + ", 30]}\n";
    return formation::load_world_string(yaml).formation->slots;
  };
  // Followers in world order (f0 comes before the leader), the leader at the origin.
  const auto col = slots("column", 3);
  EXPECT_EQ(col[1], Vec2(0, 0));
  EXPECT_EQ(col[0], Vec2(-2, 0));
  EXPECT_EQ(col[2], Vec2(-4, 0));
  EXPECT_EQ(col[3], Vec2(-6, 0));
  const auto line = slots("line", 4);
  EXPECT_EQ(line[0], Vec2(0, 2));
  EXPECT_EQ(line[2], Vec2(0, -2));
  EXPECT_EQ(line[3], Vec2(0, 4));
  EXPECT_EQ(line[4], Vec2(0, -4));
  const auto wedge = slots("wedge", 3);
  EXPECT_EQ(wedge[0], Vec2(-2, 2));
  EXPECT_EQ(wedge[2], Vec2(-2, -2));
  EXPECT_EQ(wedge[3], Vec2(-4, 4));
  // Circle of N = 5: neighbouring slots s apart, the leader at the origin.
  const auto circle = slots("circle", 4);
  const std::vector<std::size_t> ring = {1, 0, 2, 3, 4};
  for (std::size_t k = 0; k < ring.size(); ++k)
    EXPECT_NEAR((circle[ring[k]] - circle[ring[(k + 1) % ring.size()]]).norm(), 2.0, 1e-12);
  EXPECT_EQ(circle[1], Vec2(0, 0));
}
