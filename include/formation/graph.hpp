#pragma once
/// @file graph.hpp
/// The communication graph's measures: edge count, connected components and the
/// algebraic connectivity lambda2 (the second-smallest eigenvalue of the Laplacian).

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace formation {

/// An undirected graph on nodes 0..n-1, each edge once (a != b).
using Edges = std::vector<std::pair<std::size_t, std::size_t>>;

/// The communication graph of one state (network.csv).
struct NetworkStats {
  std::int64_t nodes = 0;       ///< robots in the formation
  std::int64_t edges = 0;       ///< links between them
  std::int64_t components = 0;  ///< connected components (0 with no node)
  double lambda2 = 0;           ///< algebraic connectivity, 1 per unit edge weight; 0 when disconnected or n < 2
};

/// Node counts up to which lambda2 comes from a dense symmetric eigen-solver (Eigen);
/// above it, from a sparse shift-invert Lanczos solver (Spectra) near 0.
inline constexpr std::size_t kDenseLambda2 = 300;

/// The number of connected components of the graph (union-find).
std::int64_t count_components(std::size_t n, const Edges& edges);

/// lambda2 of the graph's Laplacian L = D - A: 0 for a disconnected graph or n < 2;
/// otherwise exact to rounding up to kDenseLambda2 nodes and to about 1e-9 relative above.
/// Closed forms to check against: path 2(1 - cos(pi/n)), cycle 2(1 - cos(2 pi/n)), complete n.
double algebraic_connectivity(std::size_t n, const Edges& edges);

/// All three measures at once.
NetworkStats network_stats(std::size_t n, const Edges& edges);

}  // namespace formation
