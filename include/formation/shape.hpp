#pragma once
/// @file shape.hpp
/// The desired shape's geometry (docs/strategies.md "The shape" and "Metrics"): a
/// strategy's reference and slots, rotating slots into the world, the heading filter,
/// and the shape error.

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

/// The formation as faults leave it: who is in it, who leads, and each member's slot.
/// Before any fault: every robot, the world's leader, and the world's slots.
struct Team {
  std::vector<char> member;     ///< per robot, 1 while it is in the formation (and controlled)
  std::vector<FailMode> mode;   ///< per robot, how it failed (meaningful where member is 0)
  std::size_t count = 0;        ///< members
  std::size_t leader = 0;       ///< the leading robot's index (unused while virtual_leader)
  bool virtual_leader = false;  ///< a virtual leader leads (leadership.succession: virtual)
  Vec2 virtual_position = Vec2::Zero();  ///< the virtual leader's position, m
  Vec2 virtual_velocity = Vec2::Zero();  ///< and velocity, m/s
  std::vector<Vec2> slots;      ///< d_i per robot in the formation frame, m (0 for non-members)
  bool faulted = false;         ///< some robot has failed
  /// Communication links cut by `link_down` events and not restored, (a, b) with a < b.
  std::vector<std::pair<std::size_t, std::size_t>> cut_links;

  /// Robot i is the formation's (robot) leader.
  bool leads(std::size_t i) const { return !virtual_leader && member[i] && i == leader; }
  /// The members' indices, in world order.
  std::vector<std::size_t> members() const;
  /// A run's team before any fault: all `robots` robots members (mode Stop), robot
  /// `leader` leading, no slots.
  static Team whole(std::size_t robots, std::size_t leader);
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
