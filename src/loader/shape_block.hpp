#pragma once
// An obstacle's shape (docs/rooms.md "Shapes"): `radius`, `box`, `polygon` or `wall`, in
// an obstacles: entry or an add_obstacle event. Its parse (stage one) and its compile
// into an Obstacle of capsules and convex pieces (stage two), and `arena: {walls: true}`.

#include "reader.hpp"

#include <formation/world.hpp>

#include <string>

namespace formation::detail {

/// The keys an obstacle body may have beside name, position and velocity.
inline constexpr const char* kShapeKeys[] = {"radius", "box", "angle", "polygon", "wall", "thickness"};

/// Reads shape key `k` (one of kShapeKeys but radius) of an obstacle at `where` into s.
void parse_shape_key(const Reader& p, const std::string& k, const YAML::Node& x, const std::string& where,
                     ShapeBlock& s);

/// Checks that an obstacle body names exactly one shape, with position where it needs it.
void check_shape_keys(const Reader& p, const YAML::Node& e, const std::string& where, const BodySpec& b);

/// The obstacle an explicit body describes: its shape resolved (capsules, outline and
/// convex pieces relative to its reference point), errors at the key or vertex at fault.
Obstacle compile_obstacle(const std::string& file, const BodySpec& b, const std::string& name, const std::string& where);

/// `arena: {walls: true}`: one wall obstacle round the arena, its inner faces on the border.
Obstacle arena_walls(const Arena& a, const std::string& name);

/// Box2D's limits on a piece: an edge shorter than this is welded away, m.
inline constexpr double kMinEdge = 0.01;

/// The most vertices a polygon or wall may have.
inline constexpr std::size_t kMostVertices = 4096;

}  // namespace formation::detail
