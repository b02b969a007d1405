#pragma once
// The pieces of the two filters that tests check against hand computation and numerical
// derivatives: a barrier certificate's row (cbf.cpp) and ORCA's lines (orca.cpp).

#include "lp.hpp"

#include <formation/world.hpp>

#include <limits>
#include <vector>

namespace formation::detail::safety {

// A cbf row -n . u_i <= bound for robot i against a body at distance D along n (unit,
// from the body to i), relative velocity dv = v_i - v_body, Ds the sum of radii and
// margin, A the braking of both (alpha_i + alpha_j; alpha_i for an obstacle), `share`
// robot i's part (alpha_i / A), `curved` whether the distance is to a point (a disc, an
// end point, a robot) rather than a line. h is the barrier (NaN when D <= Ds).
struct BarrierRow {
  Vec2 n;
  double bound;
  double h = std::numeric_limits<double>::quiet_NaN();
};
BarrierRow barrier_row(const Vec2& n, double D, double Ds, const Vec2& dv, double A, double share, bool curved,
                       double gamma, double alpha_i);

// ORCA's line for a body at relative position `rel` (body minus robot), relative
// velocity `rel_v` (robot minus body), combined radius r, 1/tau, the step h, and the
// robot's `share` of the change (0.5 for two robots, 1 for a disc obstacle).
Line velocity_obstacle_line(const Vec2& v, const Vec2& rel, const Vec2& rel_v, double r, double inv_tau, double h,
                            double share);

// An obstacle vertex as RVO2 keeps it: the edge from `point` to vertex `next`.
struct Vertex {
  Vec2 point;
  std::size_t next, previous;
  Vec2 direction;  // unit, toward next
  bool convex;
};
// Appends one closed counter-clockwise polygon's vertices.
void add_polygon(const std::vector<Vec2>& ccw, std::vector<Vertex>& out);
// RVO2's obstacle line for the edge starting at vertex e, for a robot at p with velocity
// v and radius `radius`, appended to `lines` unless the lines already there cover it.
void obstacle_line(const std::vector<Vertex>& vs, std::size_t e, const Vec2& p, const Vec2& v, double radius,
                   double inv_tau, std::vector<Line>& lines);

}  // namespace formation::detail::safety
