#pragma once
// `map:` (docs/rooms.md "Maps"): a ROS map_server map, as its YAML file or the same keys
// inline. Its parse (stage one, the map's own YAML file read with its own line numbers)
// and its compile (stage two: the image read, its cells classified, labelled by
// 8-connected component, each component an obstacle of kind Map).

#include "reader.hpp"

#include <formation/world.hpp>

#include <cstddef>
#include <string>

namespace formation::detail {

/// The caps on a map, checked before its pixels are decoded.
inline constexpr int kMostMapSide = 16384;                 ///< cells per side
inline constexpr std::size_t kMostMapCells = 25000000;     ///< cells in all
inline constexpr std::size_t kMostMapRectangles = 1000000; ///< merged rectangles (Box2D fixtures)
/// 8-connected components of occupied cells: each is an obstacle with its own edges and
/// Box2D body (about 2 KB apiece), so a scan's specks are refused before that work.
inline constexpr std::size_t kMostMapComponents = 50000;
inline constexpr std::size_t kMostMapFileBytes = std::size_t{256} << 20;

/// Reads `map:` at v, a file name (relative to the world file `world_file`) or a mapping.
void parse_map(const Reader& p, const YAML::Node& v, const std::string& world_file, MapBlock& m);

/// Reads the image, and sets w.map and appends one obstacle per component to w.obstacles.
/// Errors name the map's YAML file (or the world file, inline) at the key at fault.
void compile_map(const std::string& world_file, const MapBlock& m, World& w);

}  // namespace formation::detail
