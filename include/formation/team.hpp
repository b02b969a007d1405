#pragma once
/// @file team.hpp
/// The team a law drives: who is in the formation, who leads, each member's slot, the
/// virtual leader, and the links cut (docs/faults.md).

#include <formation/world.hpp>

#include <cstddef>
#include <utility>
#include <vector>

namespace formation {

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

}  // namespace formation
