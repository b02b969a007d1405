#pragma once
// Uniform grids for the repulsion neighbour searches.

#include <formation/world.hpp>

#include "capsule.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace formation::detail {

// Points bucketed by a counting sort into square cells of side >= min_cell. Every
// pair closer than min_cell lies in the same or adjacent cells. The cell side grows
// when the points spread, so the cell count stays O(N).
class PointGrid {
 public:
  // Every point, or only those whose `present` entry is non-zero (an empty mask: all).
  void build(const std::vector<Vec2>& points, const std::vector<double>& radius, double min_cell,
             const std::vector<char>& present = {}) {
    const bool all = present.empty();
    auto in = [&](std::size_t i) { return all || present[i] != 0; };
    const std::size_t total = points.size();
    std::size_t n = 0;
    double lo_x = 0, lo_y = 0, hi_x = 0, hi_y = 0;
    for (std::size_t i = 0; i < total; ++i) {
      if (!in(i)) continue;
      const Vec2& p = points[i];
      if (n++ == 0) {
        lo_x = hi_x = p.x();
        lo_y = hi_y = p.y();
      }
      lo_x = std::min(lo_x, p.x());
      hi_x = std::max(hi_x, p.x());
      lo_y = std::min(lo_y, p.y());
      hi_y = std::max(hi_y, p.y());
    }
    const double max_cells = std::max<double>(4.0 * static_cast<double>(n), 1024.0);
    cell_ = min_cell;
    auto count = [&](double c) {
      return (std::floor((hi_x - lo_x) / c) + 1) * (std::floor((hi_y - lo_y) / c) + 1);
    };
    while (count(cell_) > max_cells) cell_ *= 2;
    inv_cell_ = 1.0 / cell_;
    ox_ = lo_x;
    oy_ = lo_y;
    nx_ = static_cast<int>(std::floor((hi_x - lo_x) * inv_cell_)) + 1;
    ny_ = static_cast<int>(std::floor((hi_y - lo_y) * inv_cell_)) + 1;

    // A counting sort: each point's cell once, the cells' ends by a running sum, then the
    // points placed from the last to the first so each cell keeps them in index order and
    // its end counts down to its start.
    const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;
    start_.assign(cells + 1, 0);
    cell_of_.resize(total);
    for (std::size_t i = 0; i < total; ++i) {
      if (!in(i)) continue;
      const std::uint32_t c = cell_index(points[i].x(), points[i].y());
      cell_of_[i] = c;
      ++start_[c];
    }
    for (std::size_t c = 1; c < cells; ++c) start_[c] += start_[c - 1];
    start_[cells] = static_cast<std::uint32_t>(n);
    id_.resize(n);
    x_.resize(n);
    y_.resize(n);
    r_.resize(n);
    slot_of_.resize(total);
    for (std::size_t i = total; i-- > 0;) {
      if (!in(i)) {
        slot_of_[i] = UINT32_MAX;
        continue;
      }
      const std::uint32_t slot = --start_[cell_of_[i]];
      id_[slot] = static_cast<std::uint32_t>(i);
      x_[slot] = points[i].x();
      y_[slot] = points[i].y();
      r_[slot] = radius[i];
      slot_of_[i] = slot;
    }
  }

  std::size_t size() const { return id_.size(); }
  // The cell side, m: at least the min_cell given to build().
  double cell() const { return cell_; }
  // The point stored in slot s; slots run cell by cell, so visiting points in slot
  // order keeps their neighbours' data in cache.
  std::size_t id(std::size_t slot) const { return id_[slot]; }
  Vec2 position(std::size_t slot) const { return Vec2(x_[slot], y_[slot]); }
  double x(std::size_t slot) const { return x_[slot]; }
  double y(std::size_t slot) const { return y_[slot]; }
  double radius(std::size_t slot) const { return r_[slot]; }
  // The slot that holds point i (UINT32_MAX for a point left out).
  std::size_t slot_of(std::size_t i) const { return slot_of_[i]; }

  // Calls f(slot_j) for every point other than the one in `slot`, in that point's cell
  // and the `rings` rings of cells around it (every point within rings * cell()), in a
  // fixed order.
  template <class F>
  void for_each_slot_near(std::size_t slot, F&& f, int rings = 1) const {
    const int c = static_cast<int>(cell_index(x_[slot], y_[slot]));
    const int cx = c % nx_, cy = c / nx_;
    const int x0 = std::max(cx - rings, 0), x1 = std::min(cx + rings, nx_ - 1);
    for (int y = std::max(cy - rings, 0); y <= std::min(cy + rings, ny_ - 1); ++y) {
      const std::uint32_t b = start_[y * nx_ + x0], e = start_[y * nx_ + x1 + 1];
      for (std::uint32_t s = b; s < e; ++s)
        if (s != slot) f(static_cast<std::size_t>(s));
    }
  }

  // How far beyond the reach (in cells) for_each_slot_within looks, against rounding.
  static constexpr double kCellSlack = 1e-9;
  // Calls f(slot_j) for every point other than the one in `slot` that may lie within
  // sqrt(reach2()) of it: rows of cells from the point's own outward (0, -1, +1, -2, ...),
  // each row the run of cells that the disc of that radius crosses, so a row is one run
  // of memory. reach2() is asked again before each row, so a k-nearest search can shrink
  // it as f keeps points. Rows and runs are measured from the point itself, a little wide
  // (kCellSlack cells) against rounding in the binning, so no point within reach is missed.
  template <class R, class F>
  void for_each_slot_within(std::size_t slot, R&& reach2, F&& f) const {
    const double gx = (x_[slot] - ox_) * inv_cell_, gy = (y_[slot] - oy_) * inv_cell_;
    const int c = static_cast<int>(cell_index(x_[slot], y_[slot]));
    const int cy = c / nx_;
    const double fy = std::clamp(gy - cy, 0.0, 1.0), inv_cell2 = inv_cell_ * inv_cell_;
    bool down = true, up = true;  // rows below and above the point still within reach
    for (int k = 0; down || up; ++k) {
      // Row offsets 0, -1, +1, -2, +2, ...
      const int dy = (k & 1) ? -(k + 1) / 2 : k / 2;
      if ((dy < 0 && !down) || (dy > 0 && !up)) continue;
      const int y = cy + dy;
      const double r2 = reach2() * inv_cell2;  // in cells^2
      const double gap = std::max((dy > 0 ? dy - fy : dy < 0 ? fy - dy - 1 : 0.0) - kCellSlack, 0.0);
      if (y < 0 || y >= ny_ || gap * gap > r2) {
        // This row and every one beyond it on this side are out.
        if (dy <= 0) down = false;
        if (dy >= 0) up = false;
        continue;
      }
      const double half = std::sqrt(r2 - gap * gap) + kCellSlack;
      const int x0 = std::clamp(static_cast<int>(std::floor(gx - half)), 0, nx_ - 1);
      const int x1 = std::clamp(static_cast<int>(std::floor(gx + half)), 0, nx_ - 1);
      const std::uint32_t b = start_[y * nx_ + x0], e = start_[y * nx_ + x1 + 1];
      for (std::uint32_t s = b; s < e; ++s)
        if (s != slot) f(static_cast<std::size_t>(s));
    }
  }

  // Calls f(j, xj, yj, rj) for every point j other than the one in `slot`, in that
  // point's cell and the eight around it, in a fixed order.
  template <class F>
  void for_each_near(std::size_t slot, F&& f) const {
    for_each_slot_near(slot, [&](std::size_t s) { f(static_cast<std::size_t>(id_[s]), x_[s], y_[s], r_[s]); });
  }

 private:
  std::uint32_t cell_index(double x, double y) const {
    int cx = static_cast<int>((x - ox_) * inv_cell_);
    int cy = static_cast<int>((y - oy_) * inv_cell_);
    cx = std::clamp(cx, 0, nx_ - 1);
    cy = std::clamp(cy, 0, ny_ - 1);
    return static_cast<std::uint32_t>(cy * nx_ + cx);
  }

  double cell_ = 1, inv_cell_ = 1, ox_ = 0, oy_ = 0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> start_, id_, slot_of_, cell_of_;
  std::vector<double> x_, y_, r_;
};

// Static obstacles by their extent: each capsule (a disc is one) is listed in every cell
// its influence region (the capsule grown by `reach`) touches, so a robot needs to look
// in its own cell only, and a long wall is found from every cell it crosses. Each cell
// lists its capsules by obstacle, in obstacle order. Dynamic obstacles (moving, or
// coming and going) are left out: their users scan World::dynamic_obstacles.
class ObstacleGrid {
 public:
  // Which static obstacles a grid holds.
  enum Kinds { All, NotDiscs, Discs };
  void build(const World& w, double reach, Kinds kinds = All) {
    w_ = &w;
    const std::vector<Obstacle>& obstacles = w.obstacles;
    auto left_out = [&](const Obstacle& o) {
      return o.dynamic || (kinds == NotDiscs && o.disc()) || (kinds == Discs && !o.disc());
    };
    empty_ = std::all_of(obstacles.begin(), obstacles.end(), left_out);
    if (empty_) return;
    // Every static capsule in world coordinates, in obstacle order.
    std::vector<PlacedCapsule> all;
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      const Obstacle& o = obstacles[k];
      if (left_out(o)) continue;
      if (o.disc()) {
        all.push_back({o.position, o.position, o.radius, static_cast<std::uint32_t>(k), true});
      } else {
        for (const Capsule& c : o.capsules)
          all.push_back({Vec2(o.position + c.a), Vec2(o.position + c.b), c.radius, static_cast<std::uint32_t>(k), false});
      }
    }
    double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300, biggest = 0;
    for (const PlacedCapsule& c : all) {
      const double r = c.c + reach;
      biggest = std::max(biggest, r);
      lo_x = std::min(lo_x, std::min(c.a.x(), c.b.x()) - r);
      hi_x = std::max(hi_x, std::max(c.a.x(), c.b.x()) + r);
      lo_y = std::min(lo_y, std::min(c.a.y(), c.b.y()) - r);
      hi_y = std::max(hi_y, std::max(c.a.y(), c.b.y()) + r);
    }
    const double max_cells = std::max<double>(16.0 * all.size(), 1024.0);
    cell_ = biggest;
    auto count = [&](double c) { return std::ceil((hi_x - lo_x) / c) * std::ceil((hi_y - lo_y) / c); };
    while (count(cell_) > max_cells) cell_ *= 2;
    ox_ = lo_x;
    oy_ = lo_y;
    hx_ = hi_x;
    hy_ = hi_y;
    nx_ = std::max(1, static_cast<int>(std::ceil((hi_x - lo_x) / cell_)));
    ny_ = std::max(1, static_cast<int>(std::ceil((hi_y - lo_y) / cell_)));
    std::vector<std::vector<std::uint32_t>> lists(static_cast<std::size_t>(nx_) * ny_);
    for (std::size_t e = 0; e < all.size(); ++e) {
      const PlacedCapsule& c = all[e];
      const double r = c.c + reach;
      const int x0 = clampx(std::floor((std::min(c.a.x(), c.b.x()) - r - ox_) / cell_));
      const int x1 = clampx(std::floor((std::max(c.a.x(), c.b.x()) + r - ox_) / cell_));
      const int y0 = clampy(std::floor((std::min(c.a.y(), c.b.y()) - r - oy_) / cell_));
      const int y1 = clampy(std::floor((std::max(c.a.y(), c.b.y()) + r - oy_) / cell_));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x)
          // Keep only cells the grown capsule really reaches.
          if (segment_box_distance(c.a, c.b, ox_ + x * cell_, oy_ + y * cell_, ox_ + (x + 1) * cell_,
                                   oy_ + (y + 1) * cell_) <= r)
            lists[y * nx_ + x].push_back(static_cast<std::uint32_t>(e));
    }
    start_.assign(lists.size() + 1, 0);
    for (std::size_t c = 0; c < lists.size(); ++c) start_[c + 1] = start_[c] + lists[c].size();
    entries_.clear();
    entries_.reserve(start_.back());
    for (const auto& l : lists)
      for (std::uint32_t e : l) entries_.push_back(all[e]);
  }

  // Calls f(k, first, last) for every obstacle k with a capsule whose influence region may
  // contain p: [first, last) are those of k's capsules listed in p's cell, which hold
  // every capsule of k within `reach` of p. Each cell's list holds the capsules
  // themselves, so a robot reads one run of memory.
  template <class F>
  void for_each_span(const Vec2& p, F&& f) const {
    if (empty_ || p.x() < ox_ || p.y() < oy_ || p.x() > hx_ || p.y() > hy_) return;
    const int cx = clampx(std::floor((p.x() - ox_) / cell_));
    const int cy = clampy(std::floor((p.y() - oy_) / cell_));
    const std::size_t c = static_cast<std::size_t>(cy) * nx_ + cx;
    const PlacedCapsule* e = entries_.data();
    for (std::size_t s = start_[c], end = start_[c + 1]; s < end;) {
      std::size_t t = s + 1;
      while (t < end && e[t].id == e[s].id) ++t;
      f(static_cast<std::size_t>(e[s].id), e + s, e + t);
      s = t;
    }
  }

  // Calls f(k, near) for every obstacle k that may lie within `reach` of the robot disc
  // (p, r), with its nearest point (exact whenever the clearance is within reach).
  template <class F>
  void for_each_near(const Vec2& p, double r, F&& f) const {
    for_each_span(p, [&](std::size_t k, const PlacedCapsule* first, const PlacedCapsule* last) {
      f(k, near_span(k, first, last, Vec2::Zero(), p, r));
    });
  }

  // The nearest point of obstacle k, from its capsules [first, last) moved by `shift`, to
  // the robot disc (p, r).
  Near near_span(std::size_t k, const PlacedCapsule* first, const PlacedCapsule* last, const Vec2& shift, const Vec2& p,
                 double r) const {
    // A disc's term reads its cell entry alone, not World::obstacles at a scattered index.
    if (first->disc) return disc_near(first->a + shift, first->c, p, r);
    const Obstacle& o = w_->obstacles[k];
    return nearest_of(map_of(*w_), o, Vec2(o.position + shift), first, last,
                      [&](const PlacedCapsule& c, Vec2& a, Vec2& b, double& radius) {
                        a = c.a + shift;
                        b = c.b + shift;
                        radius = c.c;
                      },
                      p, r);
  }

 private:
  int clampx(double v) const { return std::clamp(static_cast<int>(v), 0, nx_ - 1); }
  int clampy(double v) const { return std::clamp(static_cast<int>(v), 0, ny_ - 1); }

  const World* w_ = nullptr;
  bool empty_ = true;
  double cell_ = 1, ox_ = 0, oy_ = 0, hx_ = 0, hy_ = 0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::size_t> start_;
  std::vector<PlacedCapsule> entries_;
};

}  // namespace formation::detail
