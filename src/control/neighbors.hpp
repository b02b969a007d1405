#pragma once
// The neighbours N_i of consensus and distance control (docs/strategies.md section 4): every
// other robot within comm_range (centre distance), the fixed edges, or every robot.
// Neighbours within comm_range come from the avoidance grid, in its own pass
// (Avoidance::add with `within`); this class lists the other two kinds.

#include <formation/world.hpp>

#include "../geometry/neighbor_grid.hpp"

#include <cmath>
#include <optional>
#include <vector>

namespace formation::detail {

class Neighbors {
 public:
  explicit Neighbors(const World& w) : n_(w.robots.size()), range_(w.controller.strategy.comm_range) {
    const auto& edges = w.controller.strategy.edges;
    if (edges) {
      adjacent_.emplace();
      adjacent_->resize(n_);
      for (const auto& [a, b] : *edges) {
        (*adjacent_)[a].push_back(b);
        (*adjacent_)[b].push_back(a);
      }
    }
  }

  // Every other robot is a neighbour (no comm_range, no edges).
  bool everyone() const { return !adjacent_ && !ranged(); }
  // Neighbours are the robots within comm_range, found through the avoidance grid.
  bool ranged() const { return !adjacent_ && std::isfinite(range_); }
  double range() const { return range_; }

  // Calls f(j) for every neighbour j of robot i by the edges, or every other robot.
  template <class F>
  void for_each(std::size_t i, F&& f) const {
    if (adjacent_) {
      for (std::size_t j : (*adjacent_)[i]) f(j);
      return;
    }
    for (std::size_t j = 0; j < n_; ++j)
      if (j != i) f(j);
  }

 private:
  std::size_t n_;
  double range_;
  std::optional<std::vector<std::vector<std::size_t>>> adjacent_;
};

// Per-robot values in the grid's slot order, so that neighbours found through it read
// memory close together (at 10,000 robots scattered reads cost as much as the sums).
inline void in_slot_order(const PointGrid& grid, const std::vector<Vec2>& by_robot, std::vector<Vec2>& out) {
  out.resize(by_robot.size());
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = by_robot[grid.id(k)];
}

}  // namespace formation::detail
