#include "polygon.hpp"

#include <algorithm>
#include <cmath>

namespace formation::detail {

namespace {

double cross3(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Whether segments a-b and c-d share any point (touching counts).
bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross3(c, d, a), d2 = cross3(c, d, b), d3 = cross3(a, b, c), d4 = cross3(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  auto on = [](const Vec2& p, const Vec2& q, const Vec2& r, double c) {
    return c == 0 && std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) &&
           std::min(p.y(), q.y()) <= r.y() && r.y() <= std::max(p.y(), q.y());
  };
  return on(c, d, a, d1) || on(c, d, b, d2) || on(a, b, c, d3) || on(a, b, d, d4);
}

// Whether p lies inside or on triangle abc (counter-clockwise).
bool in_triangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  return cross3(a, b, p) >= 0 && cross3(b, c, p) >= 0 && cross3(c, a, p) >= 0;
}

bool convex(const std::vector<Vec2>& p) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i)
    if (cross3(p[i], p[(i + 1) % n], p[(i + 2) % n]) < 0) return false;
  return true;
}

}  // namespace

double twice_area(const std::vector<Vec2>& p) {
  double a = 0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const Vec2& u = p[i];
    const Vec2& v = p[(i + 1) % n];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return a;
}

std::optional<PolygonProblem> check_simple(const std::vector<Vec2>& p, double min_edge) {
  const std::size_t n = p.size();
  if (n < 3) return PolygonProblem{"a polygon needs at least 3 vertices, got " + std::to_string(n), 0};
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (p[i] == p[j])
        return PolygonProblem{"vertex " + std::to_string(j) + " repeats vertex " + std::to_string(i), j};
  for (std::size_t i = 0; i < n; ++i)
    if ((p[(i + 1) % n] - p[i]).norm() < min_edge)
      return PolygonProblem{"the edge from vertex " + std::to_string(i) + " to vertex " + std::to_string((i + 1) % n) +
                                " is shorter than " + std::to_string(min_edge) + " m",
                            (i + 1) % n};
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = p[i];
    const Vec2& b = p[(i + 1) % n];
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec2& c = p[j];
      const Vec2& d = p[(j + 1) % n];
      const bool next = j == i + 1, wrap = (j + 1) % n == i;
      if (next || wrap) {
        // Neighbours share one vertex; they must not fold back along each other.
        const Vec2& shared = next ? b : a;
        const Vec2& u = next ? a : b;
        const Vec2& v = next ? d : c;
        if (cross3(shared, u, v) == 0 && (u - shared).dot(v - shared) > 0)
          return PolygonProblem{"edges " + std::to_string(i) + " and " + std::to_string(j) + " fold back on each other",
                                next ? j : i};
        continue;
      }
      if (segments_meet(a, b, c, d))
        return PolygonProblem{"the polygon crosses itself: edge " + std::to_string(i) + " meets edge " +
                                  std::to_string(j),
                              j};
    }
  }
  if (twice_area(p) == 0) return PolygonProblem{"the polygon has no area", 0};
  return std::nullopt;
}

std::vector<Vec2> counter_clockwise(std::vector<Vec2> p) {
  if (twice_area(p) < 0) std::reverse(p.begin(), p.end());
  bool dropped = true;
  while (dropped && p.size() > 3) {
    dropped = false;
    for (std::size_t i = 0; i < p.size() && p.size() > 3; ++i) {
      const std::size_t n = p.size();
      if (cross3(p[(i + n - 1) % n], p[i], p[(i + 1) % n]) == 0) {
        p.erase(p.begin() + static_cast<std::ptrdiff_t>(i));
        dropped = true;
        break;
      }
    }
  }
  return p;
}

std::vector<std::vector<Vec2>> convex_pieces(const std::vector<Vec2>& ccw, std::size_t most) {
  if (ccw.size() <= most && convex(ccw)) return {ccw};
  // Ear clipping: the first ear in vertex order each time, so the split is deterministic.
  std::vector<std::size_t> left(ccw.size());
  for (std::size_t i = 0; i < left.size(); ++i) left[i] = i;
  std::vector<std::vector<std::size_t>> tris;
  while (left.size() > 3) {
    const std::size_t n = left.size();
    bool clipped = false;
    for (std::size_t k = 0; k < n && !clipped; ++k) {
      const std::size_t ia = left[(k + n - 1) % n], ib = left[k], ic = left[(k + 1) % n];
      const Vec2 &a = ccw[ia], &b = ccw[ib], &c = ccw[ic];
      if (cross3(a, b, c) <= 0) continue;  // reflex: not an ear
      bool empty = true;
      for (std::size_t m = 0; m < n && empty; ++m) {
        const std::size_t iv = left[m];
        if (iv == ia || iv == ib || iv == ic) continue;
        if (in_triangle(ccw[iv], a, b, c)) empty = false;
      }
      if (!empty) continue;
      tris.push_back({ia, ib, ic});
      left.erase(left.begin() + static_cast<std::ptrdiff_t>(k));
      clipped = true;
    }
    if (!clipped) break;  // cannot happen for a simple polygon; keep what was found
  }
  if (left.size() == 3) tris.push_back(left);
  // Merge neighbours across a shared diagonal while convex and at most `most` vertices.
  std::vector<std::vector<std::size_t>> pieces = tris;
  auto as_points = [&](const std::vector<std::size_t>& idx) {
    std::vector<Vec2> out;
    for (std::size_t i : idx) out.push_back(ccw[i]);
    return out;
  };
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t x = 0; x < pieces.size() && !merged; ++x)
      for (std::size_t y = x + 1; y < pieces.size() && !merged; ++y) {
        const auto& A = pieces[x];
        const auto& B = pieces[y];
        // A has the edge u->v, B the edge v->u.
        for (std::size_t i = 0; i < A.size() && !merged; ++i) {
          const std::size_t u = A[i], v = A[(i + 1) % A.size()];
          for (std::size_t j = 0; j < B.size() && !merged; ++j) {
            if (B[j] != v || B[(j + 1) % B.size()] != u) continue;
            if (A.size() + B.size() - 2 > most) continue;
            std::vector<std::size_t> U;
            for (std::size_t k = 0; k <= i; ++k) U.push_back(A[k]);  // ... u
            for (std::size_t k = 2; k < B.size(); ++k) U.push_back(B[(j + k) % B.size()]);  // B after u, before v
            for (std::size_t k = i + 1; k < A.size(); ++k) U.push_back(A[k]);  // v ...
            if (!convex(as_points(U))) continue;
            pieces[x] = U;
            pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(y));
            merged = true;
          }
        }
      }
  }
  std::vector<std::vector<Vec2>> out;
  for (const auto& piece : pieces) out.push_back(as_points(piece));
  return out;
}

}  // namespace formation::detail
