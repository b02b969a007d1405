// `safety: {type: orca}`: optimal reciprocal collision avoidance (van den Berg, Guy, Lin,
// Manocha 2011), each line built as RVO2 2.0's Agent::computeNewVelocity builds it
// (docs/safety.md), in double precision:
//  - polygon obstacles (boxes, polygons, walls as rectangles, map rectangles) as RVO2's
//    obstacle vertices, counter-clockwise, convex or not, nearest first;
//  - discs as velocity obstacles of bodies moving at their own velocity, with full
//    responsibility;
//  - robots, the nearest max_neighbors within neighbor_dist, half the responsibility.
// The new velocity from program2 on |v| <= max_speed, else program3 keeping the
// obstacle lines; u = (v_new - v) / h.
#include "filter.hpp"
#include "lp.hpp"
#include "rows.hpp"

#include "../geometry/neighbor_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace formation::detail::safety {

// Appends one closed counter-clockwise polygon's vertices.
void add_polygon(const std::vector<Vec2>& ccw, std::vector<Vertex>& out) {
  const std::size_t base = out.size(), n = ccw.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2& prev = ccw[(k + n - 1) % n];
    const Vec2& here = ccw[k];
    const Vec2& next = ccw[(k + 1) % n];
    Vertex v;
    v.point = here;
    v.next = base + (k + 1) % n;
    v.previous = base + (k + n - 1) % n;
    v.direction = (next - here).normalized();
    // RVO2's leftOf(previous, here, next) >= 0; a two-vertex obstacle is convex.
    v.convex = n == 2 || det(prev - next, here - prev) >= 0;
    out.push_back(v);
  }
}


// The ORCA line of a body at relative position `rel` (other minus self), relative
// velocity `rel_v` (self minus other), combined radius `r`, horizon `inv_tau` (1/s), and
// the step h: `share` of the change u is this robot's (RVO2: half for two agents).
Line velocity_obstacle_line(const Vec2& v, const Vec2& rel, const Vec2& rel_v, double r, double inv_tau, double h,
                            double share) {
  Line line;
  Vec2 u;
  const double dist2 = rel.squaredNorm(), r2 = r * r;
  if (dist2 > r2) {
    const Vec2 w = rel_v - inv_tau * rel;  // from the cutoff centre to the relative velocity
    const double w2 = w.squaredNorm(), along = w.dot(rel);
    if (along < 0 && along * along > r2 * w2) {
      // Nearest the cutoff circle.
      const double wl = std::sqrt(w2);
      const Vec2 unit = w / wl;
      line.direction = Vec2(unit.y(), -unit.x());
      u = (r * inv_tau - wl) * unit;
    } else {
      // Nearest a leg.
      const double leg = std::sqrt(dist2 - r2);
      if (det(rel, w) > 0) {
        line.direction = Vec2(rel.x() * leg - rel.y() * r, rel.x() * r + rel.y() * leg) / dist2;  // left
      } else {
        line.direction = -Vec2(rel.x() * leg + rel.y() * r, -rel.x() * r + rel.y() * leg) / dist2;  // right
      }
      u = rel_v.dot(line.direction) * line.direction - rel_v;
    }
  } else {
    // Overlapping: the cutoff circle of one step.
    const double inv_h = 1.0 / h;
    const Vec2 w = rel_v - inv_h * rel;
    const double wl = w.norm();
    const Vec2 unit = w / wl;
    line.direction = Vec2(unit.y(), -unit.x());
    u = (r * inv_h - wl) * unit;
  }
  line.point = v + share * u;
  return line;
}

namespace {

// Every polygon of obstacle o standing at `at`, counter-clockwise.
void polygons_of(const Obstacle& o, const Vec2& at, std::vector<std::vector<Vec2>>& out) {
  switch (o.shape) {
    case ShapeKind::Disc: return;
    case ShapeKind::Box:
    case ShapeKind::Polygon: {
      std::vector<Vec2> p;
      for (const Vec2& v : o.outline) p.push_back(at + v);
      out.push_back(p);
      return;
    }
    case ShapeKind::Map:
      for (const auto& r : o.pieces) {
        std::vector<Vec2> p;
        for (const Vec2& v : r) p.push_back(at + v);
        out.push_back(p);
      }
      return;
    case ShapeKind::Wall:
      // Each capsule as the rectangle that holds it: its segment grown by c every way.
      for (const Capsule& c : o.capsules) {
        const Vec2 a = at + c.a, b = at + c.b, e = (b - a).normalized(), n(-e.y(), e.x());
        const double h = c.radius;
        out.push_back({Vec2(a - h * e - h * n), Vec2(b + h * e - h * n), Vec2(b + h * e + h * n), Vec2(a - h * e + h * n)});
      }
      return;
  }
}

// A polygon edge within the obstacle range, a disc within it, a robot within neighbor_dist.
struct EdgeNear {
  double dist2;
  int set;  // 0 static, 1 dynamic
  std::size_t vertex;
};
struct DiscNear {
  double dist;
  std::size_t k;
};
struct Agent {
  double dist2;
  std::size_t j;
};
struct OrcaScratch {
  std::vector<Line> lines;
  std::vector<EdgeNear> near;
  std::vector<DiscNear> discs;
  std::vector<Agent> agents;
};

class Orca final : public Filter {
 public:
  explicit Orca(const World& w) : w_(w) {
    for (const Robot& r : w.robots) {
      radius_.push_back(r.radius);
      rmax_ = std::max(rmax_, r.radius);
    }
    // Static polygons once; the obstacle range as RVO2's: tau_obstacle max_speed + radius.
    obstacle_range_ = w.safety.time_horizon_obstacle * w.controller.max_speed + rmax_ + w.safety.margin;
    std::vector<std::vector<Vec2>> polys;
    for (const Obstacle& o : w.obstacles)
      if (!o.dynamic) polygons_of(o, o.position, polys);
    for (const auto& p : polys) add_polygon(p, static_vertices_);
    discs_.build(w, obstacle_range_, ObstacleGrid::Discs);
    build_edge_grid();
  }

  void prepare(const State& s) override {
    state_ = &s;
    // Cells half neighbor_dist: a robot's nearest max_neighbors are found in the
    // few cells round it, not in all that neighbor_dist reaches.
    const double nd = std::max(w_.safety.neighbor_dist, 1e-3);
    robots_.build(s.position, radius_, nd / 2, s.present);
    dynamic_vertices_.clear();
    std::vector<std::vector<Vec2>> polys;
    for (std::size_t k : w_.dynamic_obstacles)
      if (s.has_obstacle(k)) polygons_of(w_.obstacles[k], s.obstacle_position[k], polys);
    for (const auto& p : polys) add_polygon(p, dynamic_vertices_);
  }

  RobotResult robot(const State& s, std::size_t i, const Vec2& u_hat) const override {
    const SafetySpec& k = w_.safety;
    const double h = w_.time.dt, vmax = w_.controller.max_speed;
    const Vec2 p = s.position[i], v = s.velocity[i];
    const double radius = radius_[i] + k.margin;
    const Vec2 preferred = v + h * u_hat;
    // Scratch kept per thread: built afresh each call, without allocating.
    thread_local OrcaScratch scratch;
    std::vector<Line>& lines = scratch.lines;
    lines.clear();

    // Polygon obstacles: the edges within RVO2's range (tau_obstacle max_speed + radius)
    // whose outside faces the robot, nearest first.
    const double range = k.time_horizon_obstacle * vmax + radius, range2 = range * range;
    std::vector<EdgeNear>& near = scratch.near;
    near.clear();
    auto consider = [&](const std::vector<Vertex>& vs, int set, std::size_t e) {
      const Vertex& a = vs[e];
      const Vertex& b = vs[a.next];
      const double left = det(a.point - p, b.point - a.point);  // RVO2's leftOf(a, b, p)
      if (left * left / (b.point - a.point).squaredNorm() >= range2 || left >= 0) return;
      const Vec2 ab = b.point - a.point;
      const double r = (p - a.point).dot(ab) / ab.squaredNorm();
      const double d2 = r < 0 ? (p - a.point).squaredNorm()
                              : r > 1 ? (p - b.point).squaredNorm() : (p - (a.point + r * ab)).squaredNorm();
      if (d2 < range2) near.push_back({d2, set, e});
    };
    for_each_static_edge(p, [&](std::size_t e) { consider(static_vertices_, 0, e); });
    for (std::size_t e = 0; e < dynamic_vertices_.size(); ++e) consider(dynamic_vertices_, 1, e);
    std::sort(near.begin(), near.end(),
              [](const EdgeNear& x, const EdgeNear& y) { return std::tie(x.dist2, x.set, x.vertex) < std::tie(y.dist2, y.set, y.vertex); });
    const double inv_tau_o = 1.0 / k.time_horizon_obstacle;
    for (const EdgeNear& nb : near) {
      const std::vector<Vertex>& vs = nb.set == 0 ? static_vertices_ : dynamic_vertices_;
      obstacle_line(vs, nb.vertex, p, v, radius, inv_tau_o, lines);
    }
    // Discs: velocity obstacles of bodies at their own velocity, all this robot's to avoid.
    std::vector<DiscNear>& discs = scratch.discs;
    discs.clear();
    auto disc = [&](std::size_t kk, const Vec2& c) {
      const double d = (c - p).norm() - w_.obstacles[kk].radius;
      if (d < range) discs.push_back({d, kk});
    };
    discs_.for_each_span(p, [&](std::size_t kk, const PlacedCapsule* first, const PlacedCapsule*) {
      if (first->disc) disc(kk, first->a);
    });
    for (std::size_t kk : w_.dynamic_obstacles)
      if (state_->has_obstacle(kk) && w_.obstacles[kk].disc()) disc(kk, state_->obstacle_position[kk]);
    std::sort(discs.begin(), discs.end(),
              [](const DiscNear& x, const DiscNear& y) { return std::tie(x.dist, x.k) < std::tie(y.dist, y.k); });
    for (const DiscNear& d : discs) {
      const Obstacle& o = w_.obstacles[d.k];
      const Vec2 c = o.dynamic ? state_->obstacle_position[d.k] : o.position;
      lines.push_back(velocity_obstacle_line(v, Vec2(c - p), Vec2(v - o.velocity), radius + o.radius, inv_tau_o, h, 1.0));
    }
    const std::size_t hard = lines.size();

    // Robots: the nearest max_neighbors within neighbor_dist (by squared distance, ties by
    // index), kept in order as RVO2 keeps them: each found one inserted, the range
    // shrinking to the farthest kept once there are max_neighbors, and the rows of cells
    // walked outward only as wide as that range (PointGrid::for_each_slot_within).
    std::vector<Agent>& agents = scratch.agents;
    agents.clear();
    const double nd2 = k.neighbor_dist * k.neighbor_dist;
    const std::size_t most = static_cast<std::size_t>(k.max_neighbors);
    if (most > 0)
      robots_.for_each_slot_within(
          robots_.slot_of(i), [&] { return agents.size() < most ? nd2 : agents.back().dist2; },
          [&](std::size_t sj) {
            const double dx = robots_.x(sj) - p.x(), dy = robots_.y(sj) - p.y(), d2 = dx * dx + dy * dy;
            if (!(d2 < nd2)) return;
            const std::size_t j = robots_.id(sj);
            auto after = [&](const Agent& y) { return d2 < y.dist2 || (d2 == y.dist2 && j < y.j); };
            std::size_t at = agents.size();
            if (at == most) {
              if (!after(agents[at - 1])) return;
              --at;  // the farthest kept makes room
            } else {
              agents.emplace_back();
            }
            for (; at > 0 && after(agents[at - 1]); --at) agents[at] = agents[at - 1];
            agents[at] = {d2, j};
          });
    const double inv_tau = 1.0 / k.time_horizon;
    for (const Agent& a : agents) {
      const std::size_t j = a.j;
      lines.push_back(velocity_obstacle_line(v, Vec2(s.position[j] - p), Vec2(v - s.velocity[j]),
                                             radius_[i] + radius_[j] + k.margin, inv_tau, h, 0.5));
    }

    RobotResult out;
    Vec2 v_new = preferred;
    const std::size_t failed = program2(lines, vmax, preferred, false, v_new);
    if (failed < lines.size()) {
      program3(lines, hard, failed, vmax, v_new);
      out.feasible = false;
    }
    // Untouched when the preferred velocity met every line: keep u_hat's bits.
    out.u = v_new == preferred ? u_hat : Vec2((v_new - v) / h);
    out.over_max_accel = out.u.norm() > w_.controller.max_accel;
    return out;
  }

 private:
  // The static edges, in a uniform grid by extent: each listed in every cell its segment
  // grown by the obstacle range touches.
  void build_edge_grid() {
    if (static_vertices_.empty()) return;
    double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
    for (const Vertex& v : static_vertices_) {
      lo_x = std::min(lo_x, v.point.x());
      lo_y = std::min(lo_y, v.point.y());
      hi_x = std::max(hi_x, v.point.x());
      hi_y = std::max(hi_y, v.point.y());
    }
    const double r = obstacle_range_;
    ox_ = lo_x - r;
    oy_ = lo_y - r;
    cell_ = std::max(r, 1e-3);
    while (((hi_x - lo_x + 2 * r) / cell_ + 1) * ((hi_y - lo_y + 2 * r) / cell_ + 1) > 16.0 * static_vertices_.size() + 1024)
      cell_ *= 2;
    nx_ = static_cast<int>((hi_x - lo_x + 2 * r) / cell_) + 1;
    ny_ = static_cast<int>((hi_y - lo_y + 2 * r) / cell_) + 1;
    std::vector<std::vector<std::uint32_t>> lists(static_cast<std::size_t>(nx_) * ny_);
    for (std::size_t e = 0; e < static_vertices_.size(); ++e) {
      const Vec2 a = static_vertices_[e].point, b = static_vertices_[static_vertices_[e].next].point;
      const int x0 = cx(std::min(a.x(), b.x()) - r), x1 = cx(std::max(a.x(), b.x()) + r);
      const int y0 = cy(std::min(a.y(), b.y()) - r), y1 = cy(std::max(a.y(), b.y()) + r);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x)
          if (segment_box_distance(a, b, ox_ + x * cell_, oy_ + y * cell_, ox_ + (x + 1) * cell_, oy_ + (y + 1) * cell_) <= r)
            lists[static_cast<std::size_t>(y) * nx_ + x].push_back(static_cast<std::uint32_t>(e));
    }
    start_.assign(lists.size() + 1, 0);
    for (std::size_t c = 0; c < lists.size(); ++c) start_[c + 1] = start_[c] + lists[c].size();
    edges_.clear();
    for (const auto& l : lists) edges_.insert(edges_.end(), l.begin(), l.end());
  }
  int cx(double x) const { return std::clamp(static_cast<int>(std::floor((x - ox_) / cell_)), 0, nx_ - 1); }
  int cy(double y) const { return std::clamp(static_cast<int>(std::floor((y - oy_) / cell_)), 0, ny_ - 1); }
  template <class F>
  void for_each_static_edge(const Vec2& p, F&& f) const {
    if (start_.empty()) return;
    const double fx = (p.x() - ox_) / cell_, fy = (p.y() - oy_) / cell_;
    if (fx < 0 || fy < 0 || fx >= nx_ || fy >= ny_) return;  // beyond every edge's range
    const std::size_t c = static_cast<std::size_t>(static_cast<int>(fy)) * nx_ + static_cast<int>(fx);
    for (std::size_t k = start_[c]; k < start_[c + 1]; ++k) f(edges_[k]);
  }

  const World& w_;
  const State* state_ = nullptr;
  std::vector<double> radius_;
  double rmax_ = 0, obstacle_range_ = 0;
  PointGrid robots_;
  std::vector<Vertex> static_vertices_, dynamic_vertices_;
  ObstacleGrid discs_;  // the static discs, by the obstacle range
  double ox_ = 0, oy_ = 0, cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<std::size_t> start_;
  std::vector<std::uint32_t> edges_;
};

}  // namespace

// RVO2's obstacle line for the edge starting at vertex e (unless lines already cover it).
void obstacle_line(const std::vector<Vertex>& vs, std::size_t e, const Vec2& p, const Vec2& v, double radius,
                          double inv_tau, std::vector<Line>& lines) {
  const Vertex* o1 = &vs[e];
  const Vertex* o2 = &vs[o1->next];
  const Vec2 rel1 = o1->point - p, rel2 = o2->point - p;
  // Already covered by the lines built so far?
  for (const Line& l : lines)
    if (det(inv_tau * rel1 - l.point, l.direction) - inv_tau * radius >= -kParallel &&
        det(inv_tau * rel2 - l.point, l.direction) - inv_tau * radius >= -kParallel)
      return;
  const double d1 = rel1.squaredNorm(), d2 = rel2.squaredNorm(), r2 = radius * radius;
  const Vec2 edge = o2->point - o1->point;
  const double s = (-rel1).dot(edge) / edge.squaredNorm();
  const double dline = (-rel1 - s * edge).squaredNorm();
  Line line;
  if (s < 0 && d1 <= r2) {
    // Touching the left vertex: only a convex one counts.
    if (o1->convex) lines.push_back(Line{Vec2::Zero(), Vec2(-rel1.y(), rel1.x()).normalized()});
    return;
  }
  if (s > 1 && d2 <= r2) {
    // Touching the right vertex: the next edge takes it unless convex and facing.
    if (o2->convex && det(rel2, o2->direction) >= 0)
      lines.push_back(Line{Vec2::Zero(), Vec2(-rel2.y(), rel2.x()).normalized()});
    return;
  }
  if (s >= 0 && s <= 1 && dline <= r2) {
    // Touching the edge itself.
    lines.push_back(Line{Vec2::Zero(), Vec2(-o1->direction)});
    return;
  }
  // The legs: both from one vertex when the edge is seen end-on.
  auto left_leg = [&](const Vec2& rel, double dist2) {
    const double leg = std::sqrt(dist2 - r2);
    return Vec2(Vec2(rel.x() * leg - rel.y() * radius, rel.x() * radius + rel.y() * leg) / dist2);
  };
  auto right_leg = [&](const Vec2& rel, double dist2) {
    const double leg = std::sqrt(dist2 - r2);
    return Vec2(Vec2(rel.x() * leg + rel.y() * radius, -rel.x() * radius + rel.y() * leg) / dist2);
  };
  Vec2 left, right;
  if (s < 0 && dline <= r2) {
    if (!o1->convex) return;
    o2 = o1;
    left = left_leg(rel1, d1);
    right = right_leg(rel1, d1);
  } else if (s > 1 && dline <= r2) {
    if (!o2->convex) return;
    o1 = o2;
    left = left_leg(rel2, d2);
    right = right_leg(rel2, d2);
  } else {
    left = o1->convex ? left_leg(rel1, d1) : Vec2(-o1->direction);   // a concave vertex extends the cutoff
    right = o2->convex ? right_leg(rel2, d2) : Vec2(o1->direction);
  }
  // A leg pointing into the neighbouring edge is replaced by that edge (a "foreign" leg).
  const Vertex& left_neighbour = vs[o1->previous];
  bool left_foreign = false, right_foreign = false;
  if (o1->convex && det(left, -left_neighbour.direction) >= 0) {
    left = -left_neighbour.direction;
    left_foreign = true;
  }
  if (o2->convex && det(right, o2->direction) <= 0) {
    right = o2->direction;
    right_foreign = true;
  }
  const Vec2 cut_l = inv_tau * (o1->point - p), cut_r = inv_tau * (o2->point - p), cut = cut_r - cut_l;
  const bool same = o1 == o2;
  const double t = same ? 0.5 : (v - cut_l).dot(cut) / cut.squaredNorm();
  const double t_l = (v - cut_l).dot(left), t_r = (v - cut_r).dot(right);
  if ((t < 0 && t_l < 0) || (same && t_l < 0 && t_r < 0)) {
    const Vec2 unit = (v - cut_l).normalized();
    lines.push_back(Line{Vec2(cut_l + radius * inv_tau * unit), Vec2(unit.y(), -unit.x())});
    return;
  }
  if (t > 1 && t_r < 0) {
    const Vec2 unit = (v - cut_r).normalized();
    lines.push_back(Line{Vec2(cut_r + radius * inv_tau * unit), Vec2(unit.y(), -unit.x())});
    return;
  }
  const double inf = std::numeric_limits<double>::infinity();
  const double dc = (t < 0 || t > 1 || same) ? inf : (v - (cut_l + t * cut)).squaredNorm();
  const double dl = t_l < 0 ? inf : (v - (cut_l + t_l * left)).squaredNorm();
  const double dr = t_r < 0 ? inf : (v - (cut_r + t_r * right)).squaredNorm();
  auto with_offset = [&](const Vec2& at, const Vec2& dir) {
    return Line{Vec2(at + radius * inv_tau * Vec2(-dir.y(), dir.x())), dir};
  };
  if (dc <= dl && dc <= dr) {
    lines.push_back(with_offset(cut_l, Vec2(-o1->direction)));
    return;
  }
  if (dl <= dr) {
    if (!left_foreign) lines.push_back(with_offset(cut_l, left));
    return;
  }
  if (!right_foreign) lines.push_back(with_offset(cut_r, Vec2(-right)));
}


std::unique_ptr<Filter> make_orca(const World& w) { return std::make_unique<Orca>(w); }

}  // namespace formation::detail::safety
