#pragma once
// docs/model.md's single terms as inline helpers, shared by every strategy's avoidance.

#include <formation/clearance.hpp>
#include <formation/world.hpp>

#include <algorithm>
#include <cmath>

namespace formation::detail {

// Unit vector from q toward p and the centre distance; a fixed direction when they coincide.
inline double away(const Vec2& p, const Vec2& q, bool tie_positive, Vec2& n) {
  const double dx = p.x() - q.x(), dy = p.y() - q.y();
  const double d = std::sqrt(dx * dx + dy * dy);
  if (d > 0) {
    n = Vec2(dx / d, dy / d);
  } else {
    n = Vec2(tie_positive ? 1.0 : -1.0, 0.0);
  }
  return d;
}

// barrier, barrier_potential, attraction_potential, goal_factor and obstacle_potential:
// one definition, shared with the renderer's heat-map shader.
namespace shared {
using real = double;
using std::max;
using std::pow;
inline constexpr real CLEARANCE_EPSILON = kClearanceEpsilon;
#define FORMATION_FN inline
#include "potential_terms.glsl"
#undef FORMATION_FN
}  // namespace shared
using shared::barrier;
using shared::barrier_potential;

// Obstacle term given the clearance s, the direction n away from the obstacle,
// and the robot's offset to the goal.
inline Vec2 obstacle_term(const ControllerParams& c, double s, const Vec2& n, const Vec2& to_goal) {
  const double rho_g = to_goal.norm();
  Vec2 a = barrier(c.obstacle_repulsion, s, c.obstacle_range) * std::pow(rho_g, c.sigma) * n;
  if (c.obstacle_force == ObstacleForce::Gradient && rho_g > kClearanceEpsilon) {
    const double se = std::max(s, kClearanceEpsilon);
    const double w = 1.0 / se - 1.0 / c.obstacle_range;
    a += 0.5 * c.sigma * c.obstacle_repulsion * w * w * std::pow(rho_g, c.sigma - 1.0) * (to_goal / rho_g);
  }
  return a;
}

// The real obstacles within range of one robot: the direction away from each (a unit
// vector) and how hard its own barrier pushes that way (m/s^2), for keep_off_real.
// Holds a fixed number; past it, `full` is set.
struct RealNear {
  static constexpr std::size_t kMost = 16;
  Vec2 away[kMost];
  double push[kMost];
  std::size_t count = 0;
  bool full = false;
  void add(const Vec2& n, const Vec2& term) {
    if (count == kMost) {
      full = true;
      return;
    }
    away[count] = n;
    push[count++] = std::max(0.0, term.dot(n));
  }
};

// The escape's virtual discs' push f, kept from overpowering a real obstacle's barrier:
// toward each real obstacle within range, f may push at most as hard as that obstacle's
// own barrier pushes away. The part beyond is cut, obstacle by obstacle; then, if cuts
// for one undid another's (two obstacles at an angle), f is scaled down until every
// bound holds. Continuous in f and in the barriers, so it does not chatter; and as a
// barrier grows without bound near contact, the virtual discs can never press a robot
// into a real obstacle. With more obstacles near than RealNear holds, f is dropped.
inline Vec2 keep_off_real(Vec2 f, const RealNear& near) {
  if (near.count == 0) return f;
  if (near.full) return Vec2::Zero();
  for (std::size_t k = 0; k < near.count; ++k) {
    const double toward = -f.dot(near.away[k]);
    if (toward > near.push[k]) f += (toward - near.push[k]) * near.away[k];
  }
  double t = 1.0;
  for (std::size_t k = 0; k < near.count; ++k) {
    const double toward = -f.dot(near.away[k]);
    if (toward > near.push[k]) t = std::min(t, near.push[k] / toward);
  }
  return t * f;
}

}  // namespace formation::detail
