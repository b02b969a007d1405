#pragma once
/// @file shape.hpp
/// The desired shape's geometry (docs/strategies.md "The shape" and "Metrics"): a
/// strategy's reference and slots, rotating slots into the world, the heading filter,
/// and the shape error. The team itself (members, leader, slots) is in team.hpp.

#include <formation/team.hpp>
#include <formation/world.hpp>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace formation {

/// The formation's reference at one step: where the strategy puts its reference body
/// and each robot's slot (docs/strategies.md "Orientation").
struct Reference {
  Vec2 position = Vec2::Zero();  ///< p_ref: the leader, the virtual body or the centroid, m
  Vec2 velocity = Vec2::Zero();  ///< v_ref, m/s
  double theta = 0;              ///< formation angle, rad (0 without a shape)
  std::vector<Vec2> slots;       ///< r_i for every robot, m; empty without a shape
  bool virtual_body = false;     ///< position is a virtual body (virtual_structure, a virtual leader), not a robot
};

/// The slots of a generated shape ("column", "line", "wedge" or "circle") for n robots
/// with spacing s, m (docs/strategies.md "The shape"): element 0 is the leader's (0, 0),
/// element k the k-th follower's.
std::vector<Vec2> generated_slots(const std::string& shape, std::size_t n, double spacing);

/// R(theta) d: `d` rotated by `theta` radians (counter-clockwise).
Vec2 rotate(double theta, const Vec2& d);

/// The shape error E, m: the RMS distance between the points `p` and the slots `d`
/// placed as well as a rotation and a translation can place them, in closed form
/// (docs/strategies.md "Metrics"). `p` and `d` have the same size; 0 for fewer than two points.
double shape_error(const std::vector<Vec2>& p, const std::vector<Vec2>& d);

/// The formation's unit heading e and angle theta (docs/strategies.md "Orientation").
class HeadingFilter {
 public:
  /// `spec` must outlive the filter.
  explicit HeadingFilter(const FormationSpec& spec) : spec_(&spec) {}
  /// Before step 0: e = unit(goal - p_ref), or (1, 0) for the zero vector.
  void reset(const Vec2& p_ref, const Vec2& goal);
  /// One step of length h with the reference body's velocity v_ref: if |v_ref| > v_h,
  /// e <- unit(e + lambda (v_ref/|v_ref| - e)), lambda = min(1, h/tau); a zero sum keeps e.
  void update(const Vec2& v_ref, double h);
  /// theta, rad: the fixed angle if the spec has one, else atan2(e_y, e_x).
  double theta() const;
  /// The unit heading e.
  const Vec2& heading() const { return e_; }

 private:
  const FormationSpec* spec_;
  Vec2 e_ = Vec2(1, 0);
};

}  // namespace formation
