#pragma once
// MODEL.md's single terms as inline helpers, shared by every strategy's avoidance.

#include <formation/geometry.hpp>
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

// beta (1/s - 1/rho0) / s^2, the magnitude of eq 0.11 and 0.14 (without rho_g^sigma).
inline double barrier(double beta, double s, double rho0) {
  const double se = std::max(s, kClearanceEpsilon);
  return beta * (1.0 / se - 1.0 / rho0) / (se * se);
}

inline double barrier_potential(double beta, double s, double rho0) {
  if (s > rho0) return 0.0;
  const double se = std::max(s, kClearanceEpsilon);
  const double w = 1.0 / se - 1.0 / rho0;
  return 0.5 * beta * w * w;
}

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

}  // namespace formation::detail
