#pragma once
// Assignment of n agents to n targets at least summed cost (the slots after a fault).

#include <cstddef>
#include <vector>

namespace formation::detail {

// cost[a * n + t]: agent a on target t. Returns target[a], a permutation whose summed
// cost is the least (Hungarian method with potentials, O(n^3)). Ties go the same way
// on every machine: the search scans targets in index order and keeps the first best.
std::vector<std::size_t> min_cost_assignment(const std::vector<double>& cost, std::size_t n);

// Each agent in index order takes its cheapest free target (the lower index on a tie):
// O(n^2), not optimal; for counts where the exact method costs too much.
std::vector<std::size_t> greedy_assignment(const std::vector<double>& cost, std::size_t n);

}  // namespace formation::detail
