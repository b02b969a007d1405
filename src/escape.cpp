#include "escape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace formation::detail {

namespace {
constexpr double kHalfTurn = 3.14159265358979323846;  // pi
constexpr int kRays = 72;               // directions tried for the way out, 5 degrees apart
constexpr double kStep = kHalfTurn / 6;       // 30 degrees a waypoint around the trap
constexpr int kMostAround = 12;         // a whole turn at most
}  // namespace

namespace {

Vec2 nearest_on(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

double cross(const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); }

// Surface gap between two pieces.
double gap(const Disc& m, const Disc& o) {
  if (!m.segment && !o.segment) return (o.centre - m.centre).norm() - o.radius - m.radius;
  return segment_distance(m.centre, m.segment ? m.end : m.centre, o.centre, o.segment ? o.end : o.centre) - o.radius -
         m.radius;
}

}  // namespace

double segment_distance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const Vec2 r = b - a, s = d - c;
  const double den = cross(r, s);
  if (den != 0) {
    const double t = cross(c - a, s) / den, u = cross(c - a, r) / den;
    if (t >= 0 && t <= 1 && u >= 0 && u <= 1) return 0;
  }
  return std::min({(a - nearest_on(c, d, a)).norm(), (b - nearest_on(c, d, b)).norm(),
                   (c - nearest_on(a, b, c)).norm(), (d - nearest_on(a, b, d)).norm()});
}

double clearance(const Vec2& p, const Disc& d) {
  if (d.segment) return (p - nearest_on(d.centre, d.end, p)).norm() - d.radius;
  return (p - d.centre).norm() - d.radius;
}

double clearance(const Vec2& a, const Vec2& b, const Disc& d) {
  if (d.segment) return segment_distance(a, b, d.centre, d.end) - d.radius;
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((d.centre - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - d.centre).norm() - d.radius;
}

Trap find_trap(const std::vector<Disc>& obstacles, const Vec2& at, double hold, double pass, double reach) {
  Trap t;
  std::vector<char> in(obstacles.size(), 0);
  for (std::size_t k = 0; k < obstacles.size(); ++k)
    if (clearance(at, obstacles[k]) <= hold) {
      in[k] = 1;
      t.members.push_back(k);
    }
  // Grow by gaps narrower than `pass`, breadth first, in index order: deterministic.
  for (std::size_t next = 0; next < t.members.size(); ++next) {
    const Disc& m = obstacles[t.members[next]];
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      if (in[k]) continue;
      const Disc& o = obstacles[k];
      if (((o.segment ? nearest_on(o.centre, o.end, at) : o.centre) - at).norm() > reach) continue;
      if (gap(m, o) <= pass) {
        in[k] = 1;
        t.members.push_back(k);
      }
    }
  }
  if (t.members.empty()) return t;
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t k : t.members) {
    const Disc& o = obstacles[k];
    const Vec2 tip = o.segment ? o.end : o.centre;
    lo = lo.cwiseMin(o.centre.cwiseMin(tip) - Vec2::Constant(o.radius));
    hi = hi.cwiseMax(o.centre.cwiseMax(tip) + Vec2::Constant(o.radius));
  }
  t.centre = (lo + hi) / 2;
  for (std::size_t k : t.members)
    t.radius = std::max({t.radius, (obstacles[k].centre - t.centre).norm() + obstacles[k].radius,
                         obstacles[k].segment ? (obstacles[k].end - t.centre).norm() + obstacles[k].radius : 0.0});
  return t;
}

bool segment_clear(const std::vector<Disc>& obstacles, const Trap& trap, const Vec2& a, const Vec2& b, double clear) {
  for (std::size_t k : trap.members)
    if (clearance(a, b, obstacles[k]) < clear) return false;
  return true;
}

namespace {

// Where a ray from `from` along unit u leaves the circle of radius r about c (from may be
// outside it: then `from` itself).
Vec2 exit_along(const Vec2& from, const Vec2& u, const Vec2& c, double r) {
  const Vec2 f = from - c;
  const double b = f.dot(u), q = f.squaredNorm() - r * r;
  const double disc = b * b - q;
  const double t = disc > 0 ? -b + std::sqrt(disc) : 0.0;
  return from + std::max(t, 0.0) * u;
}

}  // namespace

std::optional<Vec2> exit_direction(const std::vector<Disc>& obstacles, const Trap& trap, const Vec2& from, double clear,
                                   double exit_clear) {
  if (trap.members.empty()) return std::nullopt;
  const double r_out = trap.radius + clear;
  std::vector<char> open(kRays, 0);
  bool any = false;
  for (int j = 0; j < kRays; ++j) {
    const double a = 2 * kHalfTurn * j / kRays;
    const Vec2 u(std::cos(a), std::sin(a));
    open[j] = segment_clear(obstacles, trap, from, exit_along(from, u, trap.centre, r_out), exit_clear);
    any = any || open[j];
  }
  if (!any) return std::nullopt;
  if (std::all_of(open.begin(), open.end(), [](char o) { return o != 0; })) {
    const Vec2 away = from - trap.centre;  // open all round: straight away from the centre
    return away.norm() > 0 ? Vec2(away.normalized()) : Vec2(1, 0);
  }
  // The widest run of open rays, around the circle, from just after a closed one.
  int best_start = 0, best_len = 0, start = 0;
  while (open[start]) ++start;
  for (int n = 0, j = start, run = 0, run_start = 0; n < kRays; ++n, j = (j + 1) % kRays) {
    if (!open[j]) {
      run = 0;
      continue;
    }
    if (run == 0) run_start = j;
    if (++run > best_len) {
      best_len = run;
      best_start = run_start;
    }
  }
  const double a = 2 * kHalfTurn * (best_start + (best_len - 1) / 2.0) / kRays;
  return Vec2(std::cos(a), std::sin(a));
}

std::vector<Vec2> plan_detour(const std::vector<Disc>& obstacles, const Trap& trap, const Vec2& from, const Vec2& goal,
                              double clear, double exit_clear, double leg, int side, const std::optional<Arena>& arena,
                              double margin) {
  std::vector<Vec2> out;
  const std::optional<Vec2> way = exit_direction(obstacles, trap, from, clear, exit_clear);
  if (!way) return out;
  const double r_out = trap.radius + clear;
  const Vec2 u = *way;
  const Vec2 exit = exit_along(from, u, trap.centre, r_out);
  const double len = (exit - from).norm();
  const int pieces = std::max(1, static_cast<int>(std::ceil(len / leg)));
  for (int k = 1; k <= pieces; ++k) out.push_back(from + (exit - from) * (static_cast<double>(k) / pieces));
  // 2. Around the trap, on a circle whose chords stay outside r_out, until the goal shows.
  const double r_way = r_out / std::cos(kStep / 2);
  double phi = std::atan2(exit.y() - trap.centre.y(), exit.x() - trap.centre.x());
  for (int k = 0; k < kMostAround && !segment_clear(obstacles, trap, out.back(), goal, clear); ++k) {
    phi += side * kStep;
    out.push_back(trap.centre + r_way * Vec2(std::cos(phi), std::sin(phi)));
  }
  if (arena)
    for (Vec2& p : out) {
      const Vec2 lo = arena->min + Vec2::Constant(margin), hi = arena->max - Vec2::Constant(margin);
      if (lo.x() < hi.x()) p.x() = std::clamp(p.x(), lo.x(), hi.x());
      if (lo.y() < hi.y()) p.y() = std::clamp(p.y(), lo.y(), hi.y());
    }
  return out;
}

}  // namespace formation::detail
