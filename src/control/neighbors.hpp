#pragma once
// The neighbours N_i of consensus and distance control (STRATEGIES.md section 4): every
// other robot within comm_range (centre distance), the fixed edges, or every robot.

#include <formation/world.hpp>
#include <formation/state.hpp>

#include "../geometry/neighbor_grid.hpp"

#include <cmath>
#include <vector>

namespace formation::detail {

class Neighbors {
 public:
  explicit Neighbors(const World& w) : n_(w.robots.size()), range_(w.controller.strategy.comm_range) {
    const auto& edges = w.controller.strategy.edges;
    if (edges) {
      mode_ = Mode::Edges;
      adjacent_.resize(n_);
      for (const auto& [a, b] : *edges) {
        adjacent_[a].push_back(b);
        adjacent_[b].push_back(a);
      }
    } else if (std::isfinite(range_)) {
      mode_ = Mode::Range;
      radius_.assign(n_, 0.0);
    }
  }

  // Every other robot is a neighbour (no comm_range, no edges).
  bool everyone() const { return mode_ == Mode::All; }

  // Buckets the robots of `s` for the range search; once per step, before for_each.
  void update(const State& s) {
    if (mode_ == Mode::Range) grid_.build(s.position, radius_, range_);
  }

  // Calls f(j) for every neighbour j of robot i, in a fixed order.
  template <class F>
  void for_each(std::size_t i, const State& s, F&& f) const {
    switch (mode_) {
      case Mode::All:
        for (std::size_t j = 0; j < n_; ++j)
          if (j != i) f(j);
        break;
      case Mode::Edges:
        for (std::size_t j : adjacent_[i]) f(j);
        break;
      case Mode::Range: {
        const Vec2& p = s.position[i];
        const double r2 = range_ * range_;
        grid_.for_each_near(grid_.slot_of(i), [&](std::size_t j, double xj, double yj, double) {
          const double dx = p.x() - xj, dy = p.y() - yj;
          if (dx * dx + dy * dy <= r2) f(j);
        });
        break;
      }
    }
  }

 private:
  enum class Mode { All, Edges, Range };
  Mode mode_ = Mode::All;
  std::size_t n_;
  double range_;
  std::vector<std::vector<std::size_t>> adjacent_;
  std::vector<double> radius_;
  PointGrid grid_;
};

}  // namespace formation::detail
