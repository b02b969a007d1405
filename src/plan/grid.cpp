#include "grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace formation::detail {

int PlanGrid::cell_of(const Vec2& p) const {
  const double fx = std::floor((p.x() - x0) / res), fy = std::floor((p.y() - y0) / res);
  if (!(fx >= 0 && fy >= 0 && fx < nx && fy < ny)) return -1;
  return index(static_cast<int>(fx), static_cast<int>(fy));
}

namespace {

bool static_now(const World& w, const State* s, std::size_t k) {
  const Obstacle& o = w.obstacles[k];
  if (o.velocity.x() != 0 || o.velocity.y() != 0) return false;
  return s ? s->has_obstacle(k) : o.present_at_start;
}

// Marks the cells whose centre lies in [lo, hi] and for which `near(centre)` holds.
template <class Near>
void mark_cells(PlanGrid& g, Vec2 lo, Vec2 hi, Near&& near) {
  const int i0 = std::max(0, static_cast<int>(std::ceil((lo.x() - g.x0) / g.res - 0.5)));
  const int j0 = std::max(0, static_cast<int>(std::ceil((lo.y() - g.y0) / g.res - 0.5)));
  const int i1 = std::min(g.nx - 1, static_cast<int>(std::floor((hi.x() - g.x0) / g.res - 0.5)));
  const int j1 = std::min(g.ny - 1, static_cast<int>(std::floor((hi.y() - g.y0) / g.res - 0.5)));
  for (int j = j0; j <= j1; ++j) {
    const double y = g.y0 + (j + 0.5) * g.res;
    std::uint8_t* row = g.blocked.data() + static_cast<std::size_t>(j) * static_cast<std::size_t>(g.nx);
    for (int i = i0; i <= i1; ++i) {
      if (row[i]) continue;
      if (near(Vec2(g.x0 + (i + 0.5) * g.res, y))) row[i] = 1;
    }
  }
}

double plan_segment_distance2(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 e = b - a;
  const double l2 = e.squaredNorm();
  double t = l2 > 0 ? (p - a).dot(e) / l2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * e - p).squaredNorm();
}

// A convex piece (counter-clockwise, world coordinates): inside, or within c of it.
void mark_piece(PlanGrid& g, const std::vector<Vec2>& v, double c) {
  Vec2 lo = v.front(), hi = v.front();
  for (const Vec2& q : v) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Vec2 grow(c, c);
  // An axis-aligned rectangle (a map's merged cells, an unturned box): the distance by
  // its bounds alone.
  bool aligned = v.size() == 4;
  for (std::size_t k = 0; aligned && k < 4; ++k) {
    const Vec2& a = v[k];
    const Vec2& b = v[(k + 1) % 4];
    aligned = a.x() == b.x() || a.y() == b.y();
  }
  const double c2 = c * c;
  if (aligned) {
    mark_cells(g, lo - grow, hi + grow, [&](const Vec2& p) {
      const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
      const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
      return dx * dx + dy * dy < c2 || (dx == 0 && dy == 0);
    });
    return;
  }
  mark_cells(g, lo - grow, hi + grow, [&](const Vec2& p) {
    bool inside = true;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < v.size(); ++k) {
      const Vec2& a = v[k];
      const Vec2& b = v[(k + 1) % v.size()];
      const Vec2 e = b - a, d = p - a;
      if (e.x() * d.y() - e.y() * d.x() < 0) inside = false;
      best = std::min(best, plan_segment_distance2(a, b, p));
    }
    return inside || best < c2;
  });
}

}  // namespace

PlanGrid plan_grid(const World& w, const Vec2& start, const Vec2& goal, double res) {
  Vec2 lo, hi;
  if (w.arena) {
    lo = w.arena->min;
    hi = w.arena->max;
  } else {
    lo = start.cwiseMin(goal);
    hi = start.cwiseMax(goal);
    // Each static obstacle's own extent: a disc's, or its pieces' and capsules' (a map's
    // or polygon's `radius` is measured from its reference point, far wider).
    for (std::size_t k = 0; k < w.obstacles.size(); ++k) {
      const Obstacle& o = w.obstacles[k];
      if (o.velocity.x() != 0 || o.velocity.y() != 0) continue;
      if (o.shape == ShapeKind::Disc) {
        const Vec2 r(o.radius, o.radius);
        lo = lo.cwiseMin(o.position - r);
        hi = hi.cwiseMax(o.position + r);
        continue;
      }
      for (const std::vector<Vec2>& piece : o.pieces)
        for (const Vec2& q : piece) {
          lo = lo.cwiseMin(o.position + q);
          hi = hi.cwiseMax(o.position + q);
        }
      for (const Capsule& c : o.capsules) {
        const Vec2 r(c.radius, c.radius);
        lo = lo.cwiseMin((o.position + c.a).cwiseMin(o.position + c.b) - r);
        hi = hi.cwiseMax((o.position + c.a).cwiseMax(o.position + c.b) + r);
      }
    }
    lo -= Vec2(5, 5);
    hi += Vec2(5, 5);
  }
  PlanGrid g;
  g.res = res;
  const double cx = std::ceil((hi.x() - lo.x()) / res), cy = std::ceil((hi.y() - lo.y()) / res);
  if (!(cx * cy <= 2e7))
    throw std::length_error("the plan's grid would have " + std::to_string(static_cast<long long>(cx * cy)) +
                            " cells (at most 2e7, 280 MB to search); raise plan.resolution");
  g.nx = std::max(1, static_cast<int>(cx));
  g.ny = std::max(1, static_cast<int>(cy));
  g.x0 = lo.x();
  g.y0 = lo.y();
  g.blocked.assign(static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny), 0);
  return g;
}

void rasterize(const World& w, const State* s, double clearance, PlanGrid& g) {
  const double c = clearance;
  for (std::size_t k = 0; k < w.obstacles.size(); ++k) {
    if (!static_now(w, s, k)) continue;
    const Obstacle& o = w.obstacles[k];
    const Vec2& at = o.position;
    if (o.shape == ShapeKind::Disc) {
      const double r = o.radius + c, r2 = r * r;
      mark_cells(g, at - Vec2(r, r), at + Vec2(r, r), [&](const Vec2& p) { return (p - at).squaredNorm() < r2; });
    } else if (o.shape == ShapeKind::Wall) {
      for (const Capsule& cap : o.capsules) {
        const Vec2 a = at + cap.a, b = at + cap.b;
        const double r = cap.radius + c, r2 = r * r;
        mark_cells(g, a.cwiseMin(b) - Vec2(r, r), a.cwiseMax(b) + Vec2(r, r),
             [&](const Vec2& p) { return plan_segment_distance2(a, b, p) < r2; });
      }
    } else {
      std::vector<Vec2> v;
      for (const std::vector<Vec2>& piece : o.pieces) {
        v.clear();
        for (const Vec2& q : piece) v.push_back(at + q);
        if (!v.empty()) mark_piece(g, v, c);
      }
    }
  }
}

}  // namespace formation::detail
