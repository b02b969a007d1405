#include "polygon.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>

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
  const std::size_t n = ccw.size();
  // Ear clipping in O(n^2): the remaining vertices as a ring, a cursor walking it, and
  // each ear tested against the vertices that are not strictly convex alone (a convex
  // vertex inside a candidate ear means a reflex one is inside it too).
  std::vector<std::size_t> next(n), prev(n);
  for (std::size_t i = 0; i < n; ++i) {
    next[i] = (i + 1) % n;
    prev[i] = (i + n - 1) % n;
  }
  auto corner = [&](std::size_t i) { return cross3(ccw[prev[i]], ccw[i], ccw[next[i]]); };
  std::vector<char> alive(n, 1);
  std::vector<std::size_t> reflex;  // vertices with corner <= 0 when last looked at (pruned as they go)
  for (std::size_t i = 0; i < n; ++i)
    if (corner(i) <= 0) reflex.push_back(i);
  auto ear = [&](std::size_t b) {
    const std::size_t a = prev[b], c = next[b];
    if (cross3(ccw[a], ccw[b], ccw[c]) <= 0) return false;
    for (std::size_t r : reflex) {
      if (!alive[r] || r == a || r == b || r == c) continue;
      if (in_triangle(ccw[r], ccw[a], ccw[b], ccw[c])) return false;
    }
    return true;
  };
  std::vector<std::array<std::size_t, 3>> tris;
  tris.reserve(n - 2);
  std::size_t left = n, at = 0, misses = 0;
  while (left > 3 && misses < left) {
    if (!ear(at)) {
      at = next[at];
      ++misses;
      continue;
    }
    const std::size_t a = prev[at], c = next[at];
    tris.push_back({a, at, c});
    alive[at] = 0;
    next[a] = c;
    prev[c] = a;
    --left;
    misses = 0;
    // A neighbour that turned convex leaves the reflex list; dead ones are pruned now and then.
    if (reflex.size() > 2 * left)
      reflex.erase(std::remove_if(reflex.begin(), reflex.end(), [&](std::size_t r) { return !alive[r] || corner(r) > 0; }),
                   reflex.end());
    at = a;
  }
  if (left == 3) tris.push_back({prev[at], at, next[at]});
  // Hertel-Mehlhorn: each diagonal, in the order the clipping made it, removed where the
  // two pieces it separates merge into one convex piece of at most `most` vertices.
  std::vector<std::vector<std::size_t>> pieces;
  pieces.reserve(tris.size());
  std::unordered_map<std::uint64_t, std::size_t> edge;  // directed edge u -> v: the piece holding it
  auto key = [n](std::size_t u, std::size_t v) { return static_cast<std::uint64_t>(u) * n + v; };
  for (const auto& t : tris) {
    for (int k = 0; k < 3; ++k) edge[key(t[k], t[(k + 1) % 3])] = pieces.size();
    pieces.push_back({t[0], t[1], t[2]});
  }
  std::vector<char> gone(pieces.size(), 0);
  std::vector<Vec2> points;
  for (const auto& t : tris) {
    const std::size_t u = t[2], v = t[0];  // the diagonal this triangle's clip made: c -> a
    const auto ia = edge.find(key(u, v)), ib = edge.find(key(v, u));
    if (ia == edge.end() || ib == edge.end()) continue;  // a polygon edge, not a diagonal
    const std::size_t x = ia->second, y = ib->second;
    if (x == y) continue;
    const auto& A = pieces[x];
    const auto& B = pieces[y];
    if (A.size() + B.size() - 2 > most) continue;
    const std::size_t i = static_cast<std::size_t>(std::find(A.begin(), A.end(), u) - A.begin());
    const std::size_t j = static_cast<std::size_t>(std::find(B.begin(), B.end(), v) - B.begin());
    std::vector<std::size_t> U;
    for (std::size_t k = 0; k <= i; ++k) U.push_back(A[k]);                          // ... u
    for (std::size_t k = 2; k < B.size(); ++k) U.push_back(B[(j + k) % B.size()]);  // B after u, before v
    for (std::size_t k = i + 1; k < A.size(); ++k) U.push_back(A[k]);                // v ...
    points.clear();
    for (std::size_t q : U) points.push_back(ccw[q]);
    if (!convex(points)) continue;
    edge.erase(ia);
    edge.erase(ib);
    for (std::size_t k = 0; k < U.size(); ++k) edge[key(U[k], U[(k + 1) % U.size()])] = x;
    pieces[x] = std::move(U);
    pieces[y].clear();
    gone[y] = 1;
  }
  std::vector<std::vector<Vec2>> out;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    if (gone[k]) continue;
    std::vector<Vec2> piece;
    for (std::size_t q : pieces[k]) piece.push_back(ccw[q]);
    out.push_back(std::move(piece));
  }
  return out;
}

}  // namespace formation::detail
