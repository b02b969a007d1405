#include "shape_block.hpp"

#include "../geometry/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace formation::detail {

namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;


// Vertices relative to their bounding box's centre, which becomes the obstacle's position.
Vec2 centre_of(const std::vector<Vec2>& p) {
  Vec2 lo = p.front(), hi = p.front();
  for (const Vec2& v : p) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return (lo + hi) / 2;
}

void edges_of(Obstacle& o) {
  o.capsules.clear();
  const std::size_t n = o.outline.size();
  for (std::size_t i = 0; i < n; ++i) o.capsules.push_back({o.outline[i], o.outline[(i + 1) % n], 0.0});
  o.radius = 0;
  for (const Vec2& v : o.outline) o.radius = std::max(o.radius, v.norm());
}

}  // namespace

void parse_shape_key(const Reader& p, const std::string& k, const YAML::Node& x, const std::string& where,
                     ShapeBlock& s) {
  const std::string key = where + "." + k;
  if (k == "box") {
    p.set(s.box, x, [&](auto& n) { return p.vec2(n, key); });
  } else if (k == "angle") {
    p.set(s.angle, x, [&](auto& n) { return p.degrees(n, key); });
  } else if (k == "thickness") {
    p.set(s.thickness, x, [&](auto& n) { return p.number(n, key); });
  } else {
    (k == "polygon" ? s.polygon : s.wall) = true;
    s.points_at = p.loc(x);
    if (!x.IsSequence()) p.error(x, key + " must be a list of points [[x, y], ...], got " + kind_of(x));
    if (x.size() > kMostVertices)
      p.error(x, key + " has " + std::to_string(x.size()) + " points; at most " + std::to_string(kMostVertices) +
                     " are allowed");
    for (std::size_t i = 0; i < x.size(); ++i) {
      s.points.push_back(p.vec2(x[i], key + "[" + std::to_string(i) + "]"));
      s.point_at.push_back(p.loc(x[i]));
    }
  }
}

void check_shape_keys(const Reader& p, const YAML::Node& e, const std::string& where, const BodySpec& b) {
  const ShapeBlock& s = b.shape;
  const int shapes = (b.radius.set ? 1 : 0) + (s.box.set ? 1 : 0) + (s.polygon ? 1 : 0) + (s.wall ? 1 : 0);
  if (shapes == 0)
    p.error(e, where + " needs a shape: 'radius' (a disc), 'box: [width, height]', 'polygon: [[x, y], ...]' or "
                       "'wall: [[x, y], ...]'");
  if (shapes > 1) p.error(e, where + " has more than one shape; give exactly one of radius, box, polygon, wall");
  if (s.angle.set && !s.box.set) p.error(e, where + ".angle turns a box; it is for 'box' only");
  if (s.thickness.set && !s.wall) p.error(e, where + ".thickness is for 'wall' only");
  if ((s.polygon || s.wall) && b.position.set)
    p.error(e, where + ": a " + std::string(s.polygon ? "polygon" : "wall") +
                   " is given in world coordinates; it takes no 'position'");
  if ((b.radius.set || s.box.set) && !b.position.set) p.error(e, where + " needs 'position: [x, y]'");
}

Obstacle compile_obstacle(const std::string& file, const BodySpec& b, const std::string& name,
                          const std::string& where) {
  const ShapeBlock& s = b.shape;
  Obstacle o{name, b.position.get_or(Vec2::Zero()), b.radius.get_or(0.0)};
  o.velocity = b.velocity.get_or(Vec2::Zero());
  if (s.box.set) {
    const Vec2 size = *s.box;
    if (!(size.x() >= kMinEdge && size.y() >= kMinEdge))
      fail(file, s.box.at, where + ".box [" + shown(size.x()) + ", " + shown(size.y()) + "]: width and height must be at least " +
                               shown(kMinEdge) + " m (Box2D welds shorter edges)");
    o.shape = ShapeKind::Box;
    o.angle = s.angle.get_or(0.0) * kDegree;
    const double c = std::cos(o.angle), sn = std::sin(o.angle), hx = size.x() / 2, hy = size.y() / 2;
    for (const Vec2& corner : {Vec2(-hx, -hy), Vec2(hx, -hy), Vec2(hx, hy), Vec2(-hx, hy)})
      o.outline.emplace_back(c * corner.x() - sn * corner.y(), sn * corner.x() + c * corner.y());
    o.pieces = {o.outline};
    edges_of(o);
  } else if (s.polygon) {
    if (const auto bad = check_simple(s.points, kMinEdge)) {
      const Loc at = s.point_at.empty() ? s.points_at : s.point_at[std::min(bad->vertex, s.point_at.size() - 1)];
      fail(file, at, where + ".polygon: " + bad->what);
    }
    o.shape = ShapeKind::Polygon;
    o.position = centre_of(s.points);
    std::vector<Vec2> rel;
    for (const Vec2& v : counter_clockwise(s.points)) rel.push_back(v - o.position);
    o.outline = rel;
    o.pieces = convex_pieces(rel);
    for (const auto& piece : o.pieces)
      if (std::abs(twice_area(piece)) < kMinEdge * kMinEdge)
        fail(file, s.points_at, where + ".polygon has a sliver too thin for Box2D (a convex piece of area below " +
                                    shown(kMinEdge * kMinEdge / 2) + " m^2); move its nearly collinear vertices apart");
    edges_of(o);
  } else if (s.wall) {
    if (s.points.size() < 2) fail(file, s.points_at, where + ".wall needs at least 2 points, got " + std::to_string(s.points.size()));
    const double t = s.thickness.get_or(0.1);
    if (!(t >= kMinEdge && t <= 1000))
      fail(file, s.thickness.at, where + ".thickness must be from " + shown(kMinEdge) + " to 1000 m, got " + shown(t));
    for (std::size_t i = 1; i < s.points.size(); ++i)
      if ((s.points[i] - s.points[i - 1]).norm() < kMinEdge)
        fail(file, s.point_at[i], where + ".wall: the segment from point " + std::to_string(i - 1) + " to point " +
                                      std::to_string(i) + " is shorter than " + shown(kMinEdge) +
                                      " m (a zero-length segment)");
    o.shape = ShapeKind::Wall;
    o.thickness = t;
    o.position = centre_of(s.points);
    o.radius = 0;
    for (std::size_t i = 1; i < s.points.size(); ++i) {
      o.capsules.push_back({Vec2(s.points[i - 1] - o.position), Vec2(s.points[i] - o.position), t / 2});
      o.radius = std::max({o.radius, (s.points[i - 1] - o.position).norm() + t / 2,
                           (s.points[i] - o.position).norm() + t / 2});
    }
  }
  return o;
}

Obstacle arena_walls(const Arena& a, const std::string& name) {
  const double t = a.wall_thickness, h = t / 2;
  const Vec2 lo = a.min - Vec2(h, h), hi = a.max + Vec2(h, h);
  Obstacle o{name, Vec2((a.min + a.max) / 2), 0.0};
  o.shape = ShapeKind::Wall;
  o.thickness = t;
  const std::vector<Vec2> corners = {lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())};
  for (std::size_t i = 0; i < 4; ++i) {
    o.capsules.push_back({Vec2(corners[i] - o.position), Vec2(corners[(i + 1) % 4] - o.position), h});
    o.radius = std::max(o.radius, (corners[i] - o.position).norm() + h);
  }
  return o;
}

}  // namespace formation::detail
