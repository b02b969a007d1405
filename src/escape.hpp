#pragma once
// The geometry of the random-walk escape (world key `stall.escape: random_walk`): the
// trap a stall sits in, as the stall's neighbourhood shows it, and a detour out of its
// mouth and around it. Pure functions of the obstacles, tested on their own.

#include <formation/world.hpp>

#include <optional>
#include <vector>

namespace formation::detail {

/// An obstacle piece as the escape sees it, m: a disc, or with `segment` the capsule
/// from `centre` to `end` of that radius (one of a shape's capsules, docs/rooms.md).
struct Disc {
  Vec2 centre;
  double radius = 0;
  bool segment = false;
  Vec2 end = Vec2::Zero();
};

/// The shortest distance between segments a-b and c-d, m (0 when they cross).
double segment_distance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);

/// The obstacles that hold a stall, and the circle that holds them.
struct Trap {
  std::vector<std::size_t> members;  ///< indices into the obstacles given
  Vec2 centre = Vec2::Zero();        ///< of the members' bounding box, m
  double radius = 0;                 ///< from centre to the farthest member's surface, m
};

/// Surface distance from point `p` to disc (or capsule) `d` (negative inside), m.
double clearance(const Vec2& p, const Disc& d);
/// Smallest surface distance from the segment a-b to disc `d` (negative if it cuts it), m.
double clearance(const Vec2& a, const Vec2& b, const Disc& d);

/// The trap holding a stall at `at`: every obstacle whose surface is within `hold` of it,
/// then every obstacle whose surface lies within `pass` of a member's (a gap the
/// formation cannot take) and whose centre is within `reach` of `at`, and so on. Empty
/// when nothing is within `hold`.
Trap find_trap(const std::vector<Disc>& obstacles, const Vec2& at, double hold, double pass, double reach);

/// Waypoints from `from` out of the trap and around it, until the goal can be seen past
/// it: first along the middle of the widest fan of directions in which a straight line
/// leaves the trap's circle grown by `clear` (m; the line keeps `exit_clear` from every
/// member's surface), in legs of at most `leg` m; then along a circle about the trap's
/// centre, `side` (+1 counter-clockwise, -1 clockwise) in steps of 30 degrees, until the
/// segment from the last waypoint to `goal` keeps `clear` from every member. Points are
/// kept inside `arena` shrunk by `margin`. Empty when no straight line leaves the trap.
std::vector<Vec2> plan_detour(const std::vector<Disc>& obstacles, const Trap& trap, const Vec2& from, const Vec2& goal,
                              double clear, double exit_clear, double leg, int side, const std::optional<Arena>& arena,
                              double margin);

/// The way out of `trap` from `from`: the middle of the widest fan of directions in which
/// a straight line reaches the trap's circle grown by `clear` keeping `exit_clear` from
/// every member (straight away from the centre when every direction is open); none when
/// no line gets out.
std::optional<Vec2> exit_direction(const std::vector<Disc>& obstacles, const Trap& trap, const Vec2& from, double clear,
                                   double exit_clear);

/// Whether the segment a-b keeps at least `clear` from the surface of every member of `trap`.
bool segment_clear(const std::vector<Disc>& obstacles, const Trap& trap, const Vec2& a, const Vec2& b, double clear);

}  // namespace formation::detail
