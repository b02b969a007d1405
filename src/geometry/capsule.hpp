#pragma once
// The capsule primitive every obstacle shape is made of (docs/rooms.md "One primitive"),
// and an obstacle's nearest point to a robot: what every term measures.

#include <formation/world.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace formation::detail {

// A capsule in world coordinates, tagged with the obstacle it belongs to.
struct PlacedCapsule {
  Vec2 a, b;
  double c;            // radius, m
  std::uint32_t id;    // obstacle index
  bool disc = false;   // the obstacle is a disc (a = b, c = R): its term needs nothing more
};

// What a term needs of one obstacle for one robot disc (p, r): the clearance s (m,
// negative when overlapping or inside), the unit direction n away from the obstacle
// (from its nearest point q toward p, or out of it when p is inside), and q.
struct Near {
  double s = std::numeric_limits<double>::infinity();
  Vec2 n = Vec2(1, 0);
  Vec2 q = Vec2::Zero();
  double c = 0;        // the nearest capsule's radius, m
  bool end = true;     // q is an end of its segment (or the segment is a point): false inside one
  bool inside = false; // p lies inside the shape's solid part
};

// The nearest point of segment [a, b] to p: a + t (b - a), t clamped to [0, 1] (t = 0 when a = b).
inline Vec2 segment_nearest(const Vec2& a, const Vec2& b, const Vec2& p) {
  const double ex = b.x() - a.x(), ey = b.y() - a.y();
  const double l2 = ex * ex + ey * ey;
  if (l2 == 0) return a;
  double t = ((p.x() - a.x()) * ex + (p.y() - a.y()) * ey) / l2;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  return Vec2(a.x() + t * ex, a.y() + t * ey);
}

// The distance between segment [a, b] and the box [x0, x1] x [y0, y1] (0 when they meet).
inline double segment_box_distance(const Vec2& a, const Vec2& b, double x0, double y0, double x1, double y1) {
  // Liang-Barsky: does the segment cross the box?
  double t0 = 0, t1 = 1;
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  bool meets = true;
  auto clip = [&](double q, double r) {
    if (q == 0) {
      if (r < 0) meets = false;
      return;
    }
    const double t = r / q;
    if (q < 0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
  };
  clip(-dx, a.x() - x0);
  clip(dx, x1 - a.x());
  clip(-dy, a.y() - y0);
  clip(dy, y1 - a.y());
  if (meets && t0 <= t1) return 0;
  auto to_box = [&](const Vec2& p) {
    const double ex = std::max({x0 - p.x(), 0.0, p.x() - x1}), ey = std::max({y0 - p.y(), 0.0, p.y() - y1});
    return std::sqrt(ex * ex + ey * ey);
  };
  double d = std::min(to_box(a), to_box(b));
  for (const Vec2& corner : {Vec2(x0, y0), Vec2(x1, y0), Vec2(x0, y1), Vec2(x1, y1)})
    d = std::min(d, (corner - segment_nearest(a, b, corner)).norm());
  return d;
}

// Whether p (relative to the outline's frame) is inside a simple polygon (crossing rule).
inline bool inside_outline(const std::vector<Vec2>& poly, const Vec2& p) {
  bool in = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& u = poly[i];
    const Vec2& v = poly[j];
    if ((u.y() > p.y()) != (v.y() > p.y()) &&
        p.x() < (v.x() - u.x()) * (p.y() - u.y()) / (v.y() - u.y()) + u.x())
      in = !in;
  }
  return in;
}

// Whether world point p lies inside obstacle o's solid part when o stands at `at`
// (boxes, polygons, map components; walls and discs need no test: their capsules have
// a radius, so inside shows as a negative distance).
inline bool inside_solid(const OccupancyMap* map, const Obstacle& o, const Vec2& at, const Vec2& p) {
  switch (o.shape) {
    case ShapeKind::Box:
    case ShapeKind::Polygon: return inside_outline(o.outline, p - at);
    case ShapeKind::Map: return map && map->label_at(p - (at - o.position)) == o.component;
    default: return false;
  }
}

// Turns the nearest point q of the obstacle's boundary (at distance d from p, over
// capsules of radius c) into a Near for the robot disc (p, r). `edge` is the boundary
// segment q lies on, for a direction when p sits on it.
inline Near make_near(const Vec2& p, double r, const Vec2& q, double d, double c, bool inside, const Vec2& ea,
                      const Vec2& eb) {
  Near out;
  out.q = q;
  out.c = c;
  out.end = q == ea || q == eb;
  out.inside = inside;
  if (d > 0) {
    const Vec2 n((p.x() - q.x()) / d, (p.y() - q.y()) / d);
    out.n = inside ? Vec2(-n) : n;
  } else {
    // On the boundary: the segment's outward normal (edges run with the solid on their left).
    const Vec2 e = eb - ea;
    const double l = e.norm();
    out.n = l > 0 ? Vec2(e.y() / l, -e.x() / l) : Vec2(1, 0);
  }
  out.s = inside ? -d - r - c : d - r - c;
  return out;
}

// The nearest of capsules [first, last) (all of one obstacle, each moved by `shift`) to
// the robot disc (p, r). A disc's single capsule gives what the first model computed,
// to the bit: s = |p - centre| - r - R, n from the centre.
// A disc (centre, R) against the robot disc (p, r), as the first model computed it, to
// the bit: s = |p - centre| - r - R, n from the centre.
inline Near disc_near(const Vec2& centre, double R, const Vec2& p, double r) {
  const double dx = p.x() - centre.x(), dy = p.y() - centre.y();
  const double d = std::sqrt(dx * dx + dy * dy);
  Near out;
  out.q = centre;
  out.n = d > 0 ? Vec2(dx / d, dy / d) : Vec2(1, 0);
  out.s = d - r - R;
  out.c = R;
  return out;
}

// The nearest of capsules [first, last) (all of obstacle o, in world coordinates where
// o stands at `at`) to the robot disc (p, r). Every capsule of one shape has the same
// radius, so the nearest is the one at the least squared distance (the first on a tie).
template <class It, class Place>
Near nearest_of(const OccupancyMap* map, const Obstacle& o, const Vec2& at, It first, It last, Place&& place, const Vec2& p,
                double r) {
  double best = std::numeric_limits<double>::infinity(), c = 0;
  Vec2 q = Vec2::Zero(), ea = q, eb = q;
  for (It it = first; it != last; ++it) {
    Vec2 a, b;
    double ck;
    place(*it, a, b, ck);
    const Vec2 x = segment_nearest(a, b, p);
    const double d2 = (p - x).squaredNorm();
    if (d2 < best) {
      best = d2;
      q = x;
      ea = a;
      eb = b;
      c = ck;
    }
  }
  if (!(best < std::numeric_limits<double>::infinity())) return Near{};
  return make_near(p, r, q, std::sqrt(best), c, inside_solid(map, o, at, p), ea, eb);
}

// The whole obstacle o standing at `at` (its position now) against the robot disc (p, r).
inline Near nearest(const OccupancyMap* map, const Obstacle& o, const Vec2& at, const Vec2& p, double r) {
  if (o.disc()) return disc_near(at, o.radius, p, r);
  return nearest_of(map, o, at, o.capsules.begin(), o.capsules.end(),
                    [&](const Capsule& k, Vec2& a, Vec2& b, double& c) {
                      a = at + k.a;
                      b = at + k.b;
                      c = k.radius;
                    },
                    p, r);
}

inline const OccupancyMap* map_of(const World& w) { return w.map ? &*w.map : nullptr; }
inline Near nearest(const World& w, const Obstacle& o, const Vec2& at, const Vec2& p, double r) {
  return nearest(map_of(w), o, at, p, r);
}

}  // namespace formation::detail
