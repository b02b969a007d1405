// Paths (docs/paths.md): the grid search against Dijkstra, string pulling, the planned
// length against an exact visibility graph, the follower's progress, the loader's errors,
// and whole runs: every law through a door it stalls at without the plan.
#include <formation/controller.hpp>
#include <formation/run.hpp>
#include <formation/world_loader.hpp>

#include <gtest/gtest.h>

#include "plan/astar.hpp"
#include "plan/grid.hpp"
#include "plan/path.hpp"
#include "plan/planner.hpp"
#include "test_files.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <queue>
#include <random>
#include <sstream>
#include <tuple>
#include <string>
#include <vector>

namespace {

using formation::Vec2;
using formation::World;
using formation::detail::PlanGrid;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string shipped_text(const std::string& name) {
  return read_text(std::string(FORMATION_WORLDS_DIR) + "/" + name + ".yaml");
}

// Replaces the first line starting with `key` by `line` (or drops it when `line` is empty).
std::string with_line(const std::string& text, const std::string& key, const std::string& line) {
  std::istringstream in(text);
  std::string out, l;
  bool done = false;
  while (std::getline(in, l)) {
    if (!done && l.rfind(key, 0) == 0) {
      done = true;
      if (!line.empty()) out += line + "\n";
      continue;
    }
    out += l + "\n";
  }
  EXPECT_TRUE(done) << "no line starting with " << key;
  return out;
}

PlanGrid random_grid(std::mt19937& rng, int nx, int ny, double density) {
  PlanGrid g;
  g.nx = nx;
  g.ny = ny;
  g.res = 0.1;
  g.blocked.assign(static_cast<std::size_t>(nx * ny), 0);
  std::uniform_real_distribution<double> u(0, 1);
  for (auto& b : g.blocked) b = u(rng) < density ? 1 : 0;
  return g;
}

// Dijkstra on the same moves A* may take (8 moves; a diagonal only with both sides free),
// written apart from the planner: the length of a shortest path in m, or inf.
double dijkstra(const PlanGrid& g, int start, int goal) {
  std::vector<double> d(g.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  if (!g.free(start) || !g.free(goal)) return d[0];
  d[static_cast<std::size_t>(start)] = 0;
  q.push({0, start});
  while (!q.empty()) {
    const auto [dist, c] = q.top();
    q.pop();
    if (dist > d[static_cast<std::size_t>(c)]) continue;
    if (c == goal) return dist * g.res;
    const int i = c % g.nx, j = c / g.nx;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if (!di && !dj) continue;
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= g.nx || b >= g.ny || !g.free(g.index(a, b))) continue;
        if (di && dj && (!g.free(g.index(a, j)) || !g.free(g.index(i, b)))) continue;
        const double step = di && dj ? std::sqrt(2.0) : 1.0;
        if (dist + step < d[static_cast<std::size_t>(g.index(a, b))]) {
          d[static_cast<std::size_t>(g.index(a, b))] = dist + step;
          q.push({dist + step, g.index(a, b)});
        }
      }
  }
  return std::numeric_limits<double>::infinity();
}

// Whether the segment between two cell centres touches a blocked cell, by samples a
// hundredth of a cell apart (and the four cells round every sample that falls on a side).
bool segment_blocked(const PlanGrid& g, int a, int b) {
  const Vec2 p = g.centre(a), q = g.centre(b);
  const int n = std::max(1, static_cast<int>((q - p).norm() / g.res * 100));
  for (int k = 0; k <= n; ++k) {
    const Vec2 x = p + (q - p) * (static_cast<double>(k) / n);
    const int c = g.cell_of(x);
    if (c < 0 || !g.free(c)) return true;
  }
  return false;
}

double polyline(const std::vector<Vec2>& v) {
  double l = 0;
  for (std::size_t k = 1; k < v.size(); ++k) l += (v[k] - v[k - 1]).norm();
  return l;
}

}  // namespace

// ---- the search ---------------------------------------------------------------------------

TEST(GridAstar, FindsAsShortAPathAsDijkstraOnRandomGrids) {
  std::mt19937 rng(7);
  int compared = 0, none = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int nx = 5 + static_cast<int>(rng() % 40), ny = 5 + static_cast<int>(rng() % 40);
    const PlanGrid g = random_grid(rng, nx, ny, 0.1 + 0.3 * (trial % 4) / 3.0);
    const int a = static_cast<int>(rng() % g.size()), b = static_cast<int>(rng() % g.size());
    const double want = dijkstra(g, a, b);
    const auto got = formation::detail::astar(g, a, b);
    if (!std::isfinite(want)) {
      EXPECT_TRUE(got.cells.empty()) << "trial " << trial;
      ++none;
      continue;
    }
    ASSERT_FALSE(got.cells.empty()) << "trial " << trial;
    EXPECT_NEAR(got.length, want, 1e-9) << "trial " << trial;
    // The cells are a walk of legal moves from a to b whose length is the one reported.
    EXPECT_EQ(got.cells.front(), a);
    EXPECT_EQ(got.cells.back(), b);
    double walked = 0;
    for (std::size_t k = 1; k < got.cells.size(); ++k) {
      const int di = got.cells[k] % nx - got.cells[k - 1] % nx, dj = got.cells[k] / nx - got.cells[k - 1] / nx;
      ASSERT_LE(std::abs(di), 1);
      ASSERT_LE(std::abs(dj), 1);
      ASSERT_TRUE(g.free(got.cells[k]));
      if (di && dj) {
        ASSERT_TRUE(g.free(g.index(got.cells[k - 1] % nx + di, got.cells[k - 1] / nx)));
        ASSERT_TRUE(g.free(g.index(got.cells[k - 1] % nx, got.cells[k - 1] / nx + dj)));
      }
      walked += di && dj ? std::sqrt(2.0) : 1.0;
    }
    EXPECT_NEAR(walked * g.res, got.length, 1e-9);
    ++compared;
  }
  EXPECT_GT(compared, 120);
  EXPECT_GT(none, 10);  // the dense grids: some pairs have no path
}

TEST(GridAstar, NoPathThroughASealedWall) {
  PlanGrid g;
  g.nx = 30;
  g.ny = 20;
  g.blocked.assign(600, 0);
  for (int j = 0; j < 20; ++j) g.blocked[static_cast<std::size_t>(g.index(15, j))] = 1;
  EXPECT_TRUE(formation::detail::astar(g, g.index(2, 10), g.index(28, 10)).cells.empty());
  // The negative control: one free cell in the wall lets it through.
  g.blocked[static_cast<std::size_t>(g.index(15, 3))] = 0;
  EXPECT_FALSE(formation::detail::astar(g, g.index(2, 10), g.index(28, 10)).cells.empty());
  // A wall with a diagonal gap only (two cells touching at a corner) is sealed: no corner is cut.
  PlanGrid d;
  d.nx = d.ny = 10;
  d.blocked.assign(100, 0);
  for (int k = 0; k < 10; ++k) d.blocked[static_cast<std::size_t>(d.index(k, 9 - k))] = 1;
  EXPECT_TRUE(formation::detail::astar(d, d.index(0, 0), d.index(9, 9)).cells.empty());
}

TEST(GridAstar, TheSameGridGivesTheSamePath) {
  std::mt19937 rng(3);
  const PlanGrid g = random_grid(rng, 60, 60, 0.2);
  const auto one = formation::detail::astar(g, g.index(1, 1), g.index(58, 57));
  const auto two = formation::detail::astar(g, g.index(1, 1), g.index(58, 57));
  ASSERT_FALSE(one.cells.empty());
  EXPECT_EQ(one.cells, two.cells);
}

TEST(StringPulling, ThePulledPathCrossesNoBlockedCellAndIsNeverLonger) {
  std::mt19937 rng(11);
  int pulled = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const PlanGrid g = random_grid(rng, 50, 40, 0.15 + 0.1 * (trial % 3));
    const int a = static_cast<int>(rng() % g.size()), b = static_cast<int>(rng() % g.size());
    const auto found = formation::detail::astar(g, a, b);
    if (found.cells.empty()) continue;
    const std::vector<int> kept = formation::detail::string_pull(g, found.cells);
    ASSERT_EQ(kept.front(), a);
    ASSERT_EQ(kept.back(), b);
    std::vector<Vec2> pts;
    for (int c : kept) pts.push_back(g.centre(c));
    for (std::size_t k = 1; k < kept.size(); ++k)
      ASSERT_FALSE(segment_blocked(g, kept[k - 1], kept[k])) << "trial " << trial << " leg " << k;
    EXPECT_LE(polyline(pts), found.length + 1e-9);
    pulled += kept.size() < found.cells.size();
  }
  EXPECT_GT(pulled, 80);
}

TEST(StringPulling, LineOfSightSeesWhatTheSamplesSee) {
  // The negative control of the check above: a segment the samples see blocked, the
  // traversal refuses too, on random pairs.
  std::mt19937 rng(5);
  const PlanGrid g = random_grid(rng, 40, 40, 0.1);
  int blocked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int a = static_cast<int>(rng() % g.size()), b = static_cast<int>(rng() % g.size());
    if (!g.free(a) || !g.free(b)) continue;
    const bool sampled = segment_blocked(g, a, b);
    // The traversal may refuse a segment through a corner the samples pass; it never sees
    // one the samples find blocked.
    if (sampled) {
      EXPECT_FALSE(formation::detail::line_of_sight(g, a, b)) << a << " " << b;
    }
    blocked += sampled;
  }
  EXPECT_GT(blocked, 500);
}

// ---- the planned length, against an exact shortest path -----------------------------------

namespace {

// A convex polygon grown by c, circumscribed: every corner's arc by 16 tangent segments
// whose vertices lie c / cos(pi / 64) out (so the polygon holds the grown region, and its
// shortest paths are at most 0.2 % longer than round the arcs).
std::vector<Vec2> grown(const std::vector<Vec2>& poly, double c) {
  std::vector<Vec2> out;
  const std::size_t n = poly.size();
  const int arc = 16;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2& prev = poly[(k + n - 1) % n];
    const Vec2& at = poly[k];
    const Vec2& next = poly[(k + 1) % n];
    auto normal = [](const Vec2& a, const Vec2& b) {
      const Vec2 e = (b - a).normalized();
      return Vec2(e.y(), -e.x());  // outward for counter-clockwise polygons
    };
    const double a0 = std::atan2(normal(prev, at).y(), normal(prev, at).x());
    double a1 = std::atan2(normal(at, next).y(), normal(at, next).x());
    while (a1 < a0) a1 += 2 * M_PI;
    const double step = (a1 - a0) / arc;
    const double r = c / std::cos(step / 2);
    for (int s = 0; s <= arc; ++s) {
      const double t = a0 + s * step;
      const double rr = (s == 0 || s == arc) ? c : r;
      out.push_back(at + rr * Vec2(std::cos(t), std::sin(t)));
    }
  }
  return out;
}

// Whether the open segment pq passes through the interior of convex polygon v (ccw).
bool crosses(const std::vector<Vec2>& v, const Vec2& p, const Vec2& q) {
  // Cyrus-Beck: the part of pq inside every edge's half-plane.
  double t0 = 0, t1 = 1;
  const Vec2 d = q - p;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const Vec2& a = v[k];
    const Vec2& b = v[(k + 1) % v.size()];
    const Vec2 e = b - a;
    const Vec2 inward(-e.y(), e.x());
    const double num = inward.dot(p - a), den = inward.dot(d);
    if (std::abs(den) < 1e-15) {
      if (num <= 1e-9) return false;
      continue;
    }
    const double t = -num / den;
    if (den > 0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 >= t1) return false;
  }
  // Inside for a stretch longer than a rounding: it passes through.
  return (t1 - t0) * d.norm() > 1e-7;
}

double visibility_shortest(const std::vector<std::vector<Vec2>>& obstacles, const Vec2& s, const Vec2& g) {
  std::vector<Vec2> nodes = {s, g};
  for (const auto& o : obstacles) nodes.insert(nodes.end(), o.begin(), o.end());
  const std::size_t n = nodes.size();
  auto visible = [&](std::size_t a, std::size_t b) {
    for (const auto& o : obstacles)
      if (crosses(o, nodes[a], nodes[b])) return false;
    return true;
  };
  std::vector<double> d(n, std::numeric_limits<double>::infinity());
  std::vector<char> done(n, 0);
  d[0] = 0;
  for (;;) {
    std::size_t u = n;
    for (std::size_t k = 0; k < n; ++k)
      if (!done[k] && std::isfinite(d[k]) && (u == n || d[k] < d[u])) u = k;
    if (u == n || u == 1) break;
    done[u] = 1;
    for (std::size_t k = 0; k < n; ++k)
      if (!done[k] && d[u] + (nodes[k] - nodes[u]).norm() < d[k] && visible(u, k))
        d[k] = d[u] + (nodes[k] - nodes[u]).norm();
  }
  return d[1];
}

struct PolygonWorld {
  std::string yaml;
  std::vector<std::vector<Vec2>> polygons;  // world coordinates, ccw
  Vec2 start, goal;
};

PolygonWorld polygon_world(std::mt19937& rng) {
  PolygonWorld w;
  w.start = Vec2(1, 10);
  w.goal = Vec2(29, 10);
  std::uniform_real_distribution<double> x(6, 24), y(3, 17), r(1.0, 2.5), turn(0, 2 * M_PI);
  std::ostringstream o;
  o << "time: {dt: 0.01, duration: 1}\narena: {min: [0, 0], max: [30, 20]}\ngoal: {position: [29, 10]}\n"
    << "robots:\n  - {name: L, position: [1, 10], leader: true, radius: 0.3}\nobstacles:\n";
  int made = 0;
  for (int tries = 0; made < 6 && tries < 200; ++tries) {
    const Vec2 c(x(rng), y(rng));
    const double rad = r(rng), a = turn(rng);
    const int sides = 3 + static_cast<int>(rng() % 4);
    std::vector<Vec2> poly;
    for (int k = 0; k < sides; ++k) {
      const double t = a + 2 * M_PI * k / sides;
      poly.push_back(c + rad * Vec2(std::cos(t), std::sin(t)));
    }
    // Apart from the others, the start and the goal (so the world loads, with room to pass).
    bool apart = (c - w.start).norm() > rad + 2 && (c - w.goal).norm() > rad + 2;
    for (const auto& q : w.polygons) {
      Vec2 qc = Vec2::Zero();
      for (const Vec2& p : q) qc += p;
      qc /= static_cast<double>(q.size());
      apart = apart && (qc - c).norm() > rad + 3.5;
    }
    if (!apart) continue;
    o << "  - {name: p" << made << ", polygon: [";
    for (int k = 0; k < sides; ++k) o << (k ? ", " : "") << "[" << poly[static_cast<std::size_t>(k)].x() << ", "
                                      << poly[static_cast<std::size_t>(k)].y() << "]";
    o << "]}\n";
    w.polygons.push_back(poly);
    ++made;
  }
  w.yaml = o.str();
  return w;
}

}  // namespace

TEST(GridAstar, PlannedLengthIsWithinFivePercentOfTheExactShortestPath) {
  std::mt19937 rng(2026);
  const double clearance = 0.5;
  int worlds = 0;
  double worst = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const PolygonWorld pw = polygon_world(rng);
    const World w = formation::load_world_string(pw.yaml);
    formation::PathPlan plan;
    plan.resolution = 0.05;
    plan.clearance = clearance;
    const auto found = formation::detail::plan_path(w, plan, nullptr, pw.start, pw.goal);
    ASSERT_TRUE(found.found) << found.why;
    std::vector<std::vector<Vec2>> obstacles;
    for (const auto& p : pw.polygons) obstacles.push_back(grown(p, clearance));
    const double exact = visibility_shortest(obstacles, pw.start, pw.goal);
    ASSERT_TRUE(std::isfinite(exact));
    const double ratio = found.result.length / exact;
    worst = std::max(worst, std::abs(ratio - 1));
    EXPECT_NEAR(ratio, 1.0, 0.05) << "trial " << trial << ": planned " << found.result.length << " m, exact "
                                  << exact << " m\n" << pw.yaml;
    ++worlds;
  }
  EXPECT_EQ(worlds, 12);
  std::cout << "[ measured ] worst planned/exact length: " << 1 + worst << "\n";
}

TEST(GridAstar, TheExactShortestPathSeesTheObstacles) {
  // The negative control of the comparison: with the obstacles in the way, the exact path
  // is longer than the straight line, and a planner that ignored them would fail it.
  std::mt19937 rng(2026);
  const PolygonWorld pw = polygon_world(rng);
  std::vector<std::vector<Vec2>> obstacles;
  for (const auto& p : pw.polygons) obstacles.push_back(grown(p, 0.5));
  bool in_the_way = false;
  for (const auto& o : obstacles) in_the_way = in_the_way || crosses(o, pw.start, pw.goal);
  if (!in_the_way) obstacles.push_back(grown({Vec2(14, 8), Vec2(16, 8), Vec2(16, 12), Vec2(14, 12)}, 0.5));
  EXPECT_GT(visibility_shortest(obstacles, pw.start, pw.goal), (pw.goal - pw.start).norm() * 1.001);
}

// ---- the grid -----------------------------------------------------------------------------

TEST(PlanGrid, ACellIsBlockedWithinTheClearanceOfEveryShape) {
  const World w = formation::load_world_string(
      "goal: {position: [18, 0]}\nrobots:\n  - {name: L, position: [-8, 0], leader: true}\n"
      "obstacles:\n  - {name: d, position: [0, 0], radius: 1}\n  - {name: b, position: [6, 0], box: [2, 1], angle: 30}\n"
      "  - {name: p, polygon: [[10, -1], [12, -1], [11, 1]]}\n  - {name: w, thickness: 0.2, wall: [[14, -2], [14, 2]]}\n");
  const double c = 0.4;
  PlanGrid g = formation::detail::plan_grid(w, Vec2(-8, 0), Vec2(18, 0), 0.05);
  formation::detail::rasterize(w, nullptr, c, g);
  // Against the exact clearance of each obstacle, by the project's own nearest point.
  int checked = 0;
  for (int k = 0; k < static_cast<int>(g.size()); k += 7) {
    const Vec2 p = g.centre(k);
    double gap = std::numeric_limits<double>::infinity();
    for (const auto& o : w.obstacles) {
      // A hand-made distance per shape: disc, turned box, triangle, wall.
      double s;
      if (o.name == "d") s = p.norm() - 1;
      else if (o.name == "w") s = std::hypot(p.x() - 14, std::max(0.0, std::abs(p.y()) - 2)) - 0.1;
      else {
        std::vector<Vec2> v;
        if (o.name == "b") {
          const double a = 30 * M_PI / 180;
          for (const Vec2& q : {Vec2(-1, -0.5), Vec2(1, -0.5), Vec2(1, 0.5), Vec2(-1, 0.5)})
            v.push_back(Vec2(6, 0) + Vec2(std::cos(a) * q.x() - std::sin(a) * q.y(), std::sin(a) * q.x() + std::cos(a) * q.y()));
        } else {
          v = {Vec2(10, -1), Vec2(12, -1), Vec2(11, 1)};
        }
        bool inside = true;
        double best = 1e9;
        for (std::size_t e = 0; e < v.size(); ++e) {
          const Vec2 a = v[e], b = v[(e + 1) % v.size()];
          if ((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x() < 0) inside = false;
          const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
          best = std::min(best, (a + t * (b - a) - p).norm());
        }
        s = inside ? -best : best;
      }
      gap = std::min(gap, s);
    }
    if (std::abs(gap - c) < 1e-6) continue;  // on the line: either way
    EXPECT_EQ(!g.free(k), gap < c) << "at (" << p.x() << ", " << p.y() << ") gap " << gap;
    ++checked;
  }
  EXPECT_GT(checked, 10000);
}

TEST(PlanGrid, AMapsCellsAreObstaclesToo) {
  const World w = formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/paths/warehouse.yaml");
  PlanGrid g = formation::detail::plan_grid(w, w.robots[w.leader].position, w.goal.position, 0.1);
  formation::detail::rasterize(w, nullptr, 0, g);
  // Every occupied map cell's centre lies in a blocked planning cell.
  const formation::OccupancyMap& m = *w.map;
  int occupied = 0;
  for (int r = 0; r < m.height; ++r)
    for (int col = 0; col < m.width; ++col) {
      if (!m.label[static_cast<std::size_t>(r * m.width + col)]) continue;
      const Vec2 p = m.origin + m.resolution * Vec2(col + 0.5, m.height - r - 0.5);
      const int c = g.cell_of(p);
      if (c < 0) continue;
      // The planning cell's centre is within half a planning cell of the map cell: blocked
      // when the map cell covers it, which holds at clearance 0 only if it lies inside.
      const Vec2 q = g.centre(c);
      if (std::abs(q.x() - p.x()) <= m.resolution / 2 && std::abs(q.y() - p.y()) <= m.resolution / 2) {
        EXPECT_FALSE(g.free(c)) << p.x() << ", " << p.y();
        ++occupied;
      }
    }
  EXPECT_GT(occupied, 100);
}

// ---- following ----------------------------------------------------------------------------

TEST(PathFollower, ProgressNeverGoesBackAndNeverJumpsToALaterLegNearby) {
  // A hairpin: out along y = 0, back along y = 0.5. A leader on the outward leg is 0.5 m
  // from the return leg too; its progress stays on the outward leg.
  formation::detail::PathFollower f;
  f.reset(Vec2(0, 0), {Vec2(10, 0), Vec2(10, 0.5)}, Vec2(0, 0.5));
  const double reach = 1.02;
  for (double x = 0; x <= 5; x += 0.1) f.advance(Vec2(x, 0.26), reach);  // nearer the return leg
  EXPECT_NEAR(f.progress(), 5, 1e-9);
  // Backwards: the progress holds.
  f.advance(Vec2(2, 0), reach);
  EXPECT_NEAR(f.progress(), 5, 1e-9);
  // The carrot is the path's point ahead.
  EXPECT_NEAR((f.at(f.progress() + 1) - Vec2(6, 0)).norm(), 0, 1e-12);
  EXPECT_EQ(f.at(1e9), Vec2(0, 0.5));  // clamped to the goal
  // After an escape the whole path ahead counts.
  f.resume(Vec2(4, 0.5));
  EXPECT_GT(f.progress(), 10.5);
  EXPECT_EQ(f.ahead().size(), 0u);
}

TEST(PathFollower, TheGoalTermKeepsItsMagnitudeAndPointsAtTheCarrot) {
  // One apf robot on a path: its command is alpha_g R unit(c - p) - damping v, R the path
  // length left, until the last lookahead; there it is alpha_g (g - p).
  const World w = formation::load_world_string(
      "time: {dt: 0.01, duration: 1}\ngoal: {position: [10, 10], waypoints: [[10, 0]], lookahead: 2}\n"
      "controller: {type: apf, goal_gain: 0.05, damping: 0, max_accel: 100}\n"
      "robots:\n  - {name: L, position: [0, 0], leader: true}\n");
  auto c = formation::make_controller(w);
  formation::State s = formation::State::initial(w);
  std::vector<Vec2> u;
  c->compute(s, u);
  ASSERT_TRUE(c->carrot());
  EXPECT_EQ(*c->carrot(), Vec2(2, 0));
  EXPECT_NEAR(u[0].x(), 0.05 * 20, 1e-12);  // R = 20 m, unit(c - p) = (1, 0)
  EXPECT_NEAR(u[0].y(), 0, 1e-12);
  // On the last lookahead: the plain term. The robot walks the path there (the progress
  // moves at most lookahead + max_speed dt a step).
  for (double t = 0.5; t <= 18.5; t += 0.5) {
    s.position[0] = t <= 10 ? Vec2(t, 0) : Vec2(10, t - 10);
    c->compute(s, u);
  }
  EXPECT_FALSE(c->carrot());
  EXPECT_NEAR(u[0].y(), 0.05 * 1.5, 1e-12);
  // An escape's aim wins over the path.
  formation::State t = formation::State::initial(w);
  auto e = formation::make_controller(w);
  e->set_goal(Vec2(0, -5));
  e->compute(t, u);
  EXPECT_FALSE(e->carrot());
  EXPECT_NEAR(u[0].y(), 0.05 * -5, 1e-12);
  e->set_goal(e->target());
  e->compute(t, u);
  EXPECT_TRUE(e->carrot());
}

TEST(PathFollower, AGoalEventKeepsTheWaypointsNotYetPassed) {
  const World w = formation::load_world_string(
      "time: {dt: 0.01, duration: 1}\ngoal: {position: [30, 0], waypoints: [[10, 0], [20, 0]]}\n"
      "robots:\n  - {name: L, position: [0, 0], leader: true}\n");
  auto c = formation::make_controller(w);
  formation::State s = formation::State::initial(w);
  std::vector<Vec2> u;
  for (double x = 0; x <= 12; x += 0.5) {
    s.position[0] = Vec2(x, 0);
    c->compute(s, u);
  }
  c->move_goal(Vec2(20, 10));
  c->compute(s, u);
  const std::vector<Vec2> want = {Vec2(12, 0), Vec2(20, 0), Vec2(20, 10)};
  EXPECT_EQ(c->path(), want);
}

// ---- the loader ---------------------------------------------------------------------------

TEST(PlanLoader, NoPathIsAnErrorAtThePlansLine) {
  const std::string yaml =
      "goal: {position: [10, 0]}\n"
      "robots:\n  - {name: L, position: [-5, 0], leader: true}\n"
      "obstacles:\n  - {name: wall, thickness: 0.4, wall: [[0, -30], [0, 30]]}\n"
      "arena: {min: [-20, -20], max: [20, 20]}\n"
      "plan: {type: grid_astar, resolution: 0.2}\n";
  try {
    formation::load_world_string(yaml);
    FAIL() << "loaded";
  } catch (const formation::LoadError& e) {
    EXPECT_EQ(e.line(), 7);
    EXPECT_EQ(e.column(), 7);
    EXPECT_NE(std::string(e.what()).find("error: plan: no path from (-5, 0) to (10, 0) with clearance 0.7 m"),
              std::string::npos)
        << e.what();
  }
  // The negative control: a door in the wall, and it loads.
  std::string door = yaml;
  door.replace(door.find("  - {name: wall"), std::string("  - {name: wall, thickness: 0.4, wall: [[0, -30], [0, 30]]}").size(),
               "  - {name: s, thickness: 0.4, wall: [[0, -30], [0, -2]]}\n  - {name: n, thickness: 0.4, wall: [[0, 2], [0, 30]]}");
  EXPECT_NO_THROW(formation::load_world_string(door));
}

TEST(PlanLoader, RefusesWaypointsWithAPlanAndWaypointsInsideObstacles) {
  const std::string base = "robots:\n  - {name: L, position: [0, 0], leader: true}\n"
                           "obstacles:\n  - {name: d, position: [5, 5], radius: 1}\n";
  auto error = [&](const std::string& yaml) {
    try {
      formation::load_world_string(yaml + base);
    } catch (const formation::LoadError& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  EXPECT_NE(error("goal: {position: [10, 0], waypoints: [[5, 0]]}\nplan: {}\n").find("2:7: error: plan and goal.waypoints do not combine"),
            std::string::npos);
  EXPECT_NE(error("goal: {position: [10, 0], waypoints: [[1, 1], [5, 5.5]]}\n").find("1:47: error: goal.waypoints[1] (5, 5.5) lies inside obstacle 'd'"),
            std::string::npos);
  EXPECT_NE(error("goal: {position: [10, 0], lookahead: 2}\n").find("goal.lookahead is for a path"), std::string::npos);
  EXPECT_NE(error("goal: {position: [10, 0]}\nplan: {type: rrt}\n").find("plan.type must be grid_astar, got 'rrt'"),
            std::string::npos);
  EXPECT_NE(error("goal: {position: [10, 0]}\nplan: {resolution: 0}\n").find("plan.resolution must be from 0.001"),
            std::string::npos);
  EXPECT_NE(error("goal: {position: [10, 0]}\nplan: {clearance: -1}\n").find("plan.clearance must be auto or from 0"),
            std::string::npos);
  EXPECT_NE(error("goal: {position: [10, 0]}\nplan: {resolution: 0.001}\n").find("raise plan.resolution"),
            std::string::npos);
  EXPECT_EQ(error("goal: {position: [10, 0], waypoints: [[1, 1], [5, 7]]}\n"), "loaded");
}

TEST(PlanLoader, AFormationTooWideForTheDoorNarrowsAndSaysSo) {
  // The door's wedge, through a 3 m door: none at the formation's radius, one at the
  // leader's radius plus a cell, with a warning.
  std::string yaml = shipped_text("paths/door");
  // Walled in by an arena, so that no way round the wall's ends is left.
  yaml = with_line(yaml, "name:", "name: narrow\narena: {min: [-20, -20], max: [20, 20]}");
  yaml = with_line(yaml, "  - {name: south", "  - {name: south, thickness: 0.4, wall: [[0, -20], [0, 7.5]]}");
  yaml = with_line(yaml, "  - {name: north", "  - {name: north, thickness: 0.4, wall: [[0, 10.5], [0, 20]]}");
  yaml = with_line(yaml, "goal:", "goal: {position: [12, 9], tolerance: 1.0}");
  const World w = formation::load_world_string(yaml);
  EXPECT_TRUE(w.planned.narrowed);
  EXPECT_NEAR(w.planned.clearance, 0.6, 1e-12);
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_NE(w.warnings[0].find("warning: plan: no path with clearance auto"), std::string::npos) << w.warnings[0];
  EXPECT_FALSE(formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/paths/door.yaml").planned.narrowed);
}

// ---- whole runs ---------------------------------------------------------------------------

namespace {

// The door world under each law, its gains for an open field of this size.
const std::vector<std::pair<std::string, std::string>>& laws() {
  static const std::vector<std::pair<std::string, std::string>> l = {
      {"apf", "controller: {type: apf, alpha: 0.1, goal_gain: 0.1, damping: 0.5}"},
      {"leader_follower", "controller: {type: leader_follower, goal_gain: 0.03, damping: 0.6, robot_range: 0.5}"},
      {"virtual_structure", "controller: {type: virtual_structure, goal_gain: 0.03, damping: 0.6, robot_range: 0.5}"},
      {"consensus", "controller: {type: consensus, goal_gain: 0.03, damping: 0.6, robot_range: 0.5}"},
      {"distance", "controller: {type: distance, goal_gain: 0.03, damping: 0.6, robot_range: 0.5}"},
      {"behavior", "controller: {type: behavior}"}};
  return l;
}

}  // namespace

// The door in a long wall and the U trap with its goal behind: each law stalls without the
// plan (the expect block fails), and with it reaches the goal, collision-free. The trap's
// world is apf's; the other laws get a column, which trails along the path round the cup
// (a wedge's outer follower is drawn into the cup by its slot; the leader still gets
// there). On the trap the other laws are held to reaching the goal, not to the world's
// expect block (written for apf: behavior's leader reaches the goal and drifts 1.9 m off).
TEST(PathRuns, EveryLawPassesWithThePlanAndStallsWithoutIt) {
  for (const char* name : {"paths/door", "paths/u_trap"}) {
    const std::string text = shipped_text(name);
    for (const auto& [type, line] : laws()) {
      std::string with = with_line(text, "controller:", line);
      if (text.find("\nformation:") == std::string::npos && type != "apf")
        with = with_line(with, "plan:", "formation: {shape: column, spacing: 1.5}\n" +
                                             text.substr(text.find("\nplan:") + 1, text.find('\n', text.find("\nplan:") + 1) -
                                                                                     text.find("\nplan:") - 1));
      const formation::Summary planned = formation::run_world(formation::load_world_string(with));
      if (std::string(name) == "paths/door" || type == "apf") {
        EXPECT_TRUE(planned.expect_passed) << name << " " << type << ": "
                                           << (planned.expect_failures.empty() ? "" : planned.expect_failures[0]);
      }
      EXPECT_TRUE(planned.reached_goal) << name << " " << type;
      EXPECT_EQ(planned.contacts_robot_robot + planned.contacts_robot_obstacle, 0) << name << " " << type;
      ASSERT_TRUE(planned.plan) << name << " " << type;
      EXPECT_EQ(planned.plan->type, "grid_astar");
      // Without the plan: the expect block fails, and the team is still short of the goal.
      const formation::Summary bare = formation::run_world(formation::load_world_string(with_line(with, "plan:", "")));
      EXPECT_FALSE(bare.expect_passed) << name << " " << type;
      EXPECT_FALSE(bare.reached_goal) << name << " " << type;
      EXPECT_GT(bare.final_goal_distance, 5) << name << " " << type;
      EXPECT_FALSE(bare.plan);
    }
  }
}

TEST(PathRuns, ShippedPathWorldsPassAndFailWithoutTheirPath) {
  for (const char* name : {"paths/door", "paths/u_trap", "paths/warehouse", "paths/waypoints"}) {
    const std::string path = std::string(FORMATION_WORLDS_DIR) + "/" + name + ".yaml";
    const World w = formation::load_world_file(path);
    const formation::Summary s = formation::run_world(w);
    EXPECT_TRUE(s.expect_passed) << name;
    // The same world without its path: the text with plan (or goal.waypoints) removed,
    // loaded from the same folder (the warehouse's map is relative to it).
    std::string text = read_text(path);
    if (text.find("\nplan:") != std::string::npos) text = with_line(text, "plan:", "");
    else text = with_line(text, "goal:", "goal: {position: [20, 0], tolerance: 0.5}");
    const std::string map = "map: ../maps/";
    if (const auto at = text.find(map); at != std::string::npos)
      text.replace(at, map.size(), "map: " + std::string(FORMATION_WORLDS_DIR) + "/maps/");
    const formation::Summary bare = formation::run_world(formation::load_world_string(text));
    EXPECT_FALSE(bare.expect_passed) << name;
  }
}

TEST(PathRuns, TheLookaheadNeverCutsACornerIntoABlockedCell) {
  // The leader's centre, at every step of the shipped path worlds, lies in a cell the
  // planner left free at the leader's own radius (the grid at the clearance the leader's
  // body needs): the carrot never draws it across a corner into an obstacle's margin.
  for (const char* name : {"paths/door", "paths/u_trap", "paths/warehouse", "paths/waypoints"}) {
    const World w = formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/" + name + ".yaml");
    const double res = w.plan ? w.plan->resolution : 0.1;
    PlanGrid g = formation::detail::plan_grid(w, w.robots[w.leader].position, w.goal.position, res);
    formation::detail::rasterize(w, nullptr, w.robots[w.leader].radius, g);
    std::size_t outside = 0, steps = 0;
    formation::FunctionRecorder watch([&](const formation::StepView& v) {
      const int c = g.cell_of(v.state.position[w.leader]);
      ++steps;
      if (c >= 0 && !g.free(c)) ++outside;
    });
    formation::RunOptions o;
    o.recorders.push_back(&watch);
    formation::run_world(w, o);
    EXPECT_EQ(outside, 0u) << name << ": " << outside << " of " << steps << " steps in a blocked cell";
  }
}

TEST(PathRuns, AReplanGoesRoundAnObstacleAddedOnThePath) {
  // Two doors; the nearer is shut at t = 10 s. With replan every 2 s the path moves to
  // the other door and the team gets through; without replanning it stalls at the shut one.
  const std::string yaml =
      "time: {dt: 0.02, duration: 200}\ngoal: {position: [12, 0], tolerance: 1.0}\n"
      "robots:\n  - {name: leader, position: [-10, 0], leader: true}\n  - {name: f1, position: [-12, 2]}\n"
      "controller: {type: apf, alpha: 0.1, goal_gain: 0.1, damping: 0.5}\n"
      "obstacles:\n  - {name: mid, thickness: 0.4, wall: [[0, -10], [0, 10]]}\n"
      "  - {name: north, thickness: 0.4, wall: [[0, 15], [0, 30]]}\n  - {name: south, thickness: 0.4, wall: [[0, -30], [0, -15]]}\n"
      "events:\n  - {at: 10, add_obstacle: {name: shut, thickness: 0.4, wall: [[0, 9.8], [0, 15.2]]}}\n"
      "plan: {resolution: 0.1, replan: REPLAN}\nrecord: {every: 10}\n";
  auto run_with = [&](const std::string& replan) {
    std::string text = yaml;
    text.replace(text.find("REPLAN"), 6, replan);
    const World w = formation::load_world_string(text);
    // The first path takes the nearer door, the north one (the start is nearer it by a tie
    // broken the same way every time, or by the door's place).
    const formation::test::TempDir tmp;
    formation::RunOptions o;
    o.out_dir = (tmp.path() / "o").string();
    const formation::Summary s = formation::run_world(w, o);
    return std::make_pair(s, read_text(o.out_dir + "/path.csv") + "\n--\n" + read_text(o.out_dir + "/events.csv"));
  };
  const auto [moving, files] = run_with("2");
  EXPECT_TRUE(moving.reached_goal) << files;
  ASSERT_TRUE(moving.plan);
  EXPECT_EQ(moving.plan->replans, 99);  // at 2, 4, ..., 198 s
  EXPECT_EQ(files.rfind("plan,i,x,y\n", 0), 0u) << files;
  EXPECT_NE(files.find("\n1,0,"), std::string::npos) << files;  // a second path
  EXPECT_NE(files.find(",plan,,after=replan length="), std::string::npos) << files;
  const auto [fixed, fixed_files] = run_with("0");
  EXPECT_FALSE(fixed.reached_goal) << fixed_files;
  EXPECT_EQ(fixed.plan->replans, 0);
  EXPECT_EQ(fixed_files.rfind("i,x,y\n", 0), 0u);
}

TEST(PathRuns, AReplanWithNoPathKeepsThePathAndWarns) {
  // The one door is shut at 5 s: every replan after finds none, keeps the path, and says so.
  const World w = formation::load_world_string(
      "time: {dt: 0.02, duration: 20}\ngoal: {position: [12, 0], tolerance: 1.0}\n"
      "robots:\n  - {name: leader, position: [-10, 0], leader: true}\n"
      "obstacles:\n  - {name: s, thickness: 0.4, wall: [[0, -30], [0, 4]]}\n  - {name: n, thickness: 0.4, wall: [[0, 8], [0, 30]]}\n"
      "arena: {min: [-20, -30], max: [20, 30]}\n"
      "events:\n  - {at: 5, add_obstacle: {name: shut, thickness: 0.4, wall: [[0, 3.8], [0, 8.2]]}}\n"
      "plan: {resolution: 0.2, replan: 4}\n");
  std::vector<formation::EventRecord> events;
  formation::FunctionRecorder keep([&](const formation::StepView& v) {
    if (v.last) events = v.events;
  });
  formation::RunOptions o;
  o.recorders.push_back(&keep);
  const formation::Summary s = formation::run_world(w, o);
  ASSERT_TRUE(s.plan);
  EXPECT_EQ(s.plan->replans, 4);         // 4, 8, 12, 16 s
  EXPECT_EQ(s.plan->replans_failed, 3);  // after the door shut
  int warned = 0;
  for (const auto& e : events) warned += e.event == "plan" && e.detail.find("warning=no_path kept=previous") != std::string::npos;
  EXPECT_EQ(warned, 3);
}

TEST(PathRuns, AGoalEventWithAPlanPlansAgainFromTheLeader) {
  const World w = formation::load_world_string(
      "time: {dt: 0.02, duration: 120}\ngoal: {position: [12, 0], tolerance: 1.0}\n"
      "robots:\n  - {name: leader, position: [-10, 0], leader: true}\n"
      "controller: {type: apf, goal_gain: 0.1, damping: 0.5}\n"
      "obstacles:\n  - {name: s, thickness: 0.4, wall: [[0, -30], [0, 4]]}\n  - {name: n, thickness: 0.4, wall: [[0, 8], [0, 30]]}\n"
      "events:\n  - {at: 2, goal: [-10, 20]}\n"
      "plan: {resolution: 0.1}\nexpect: {reach_goal_within: 120}\n");
  const formation::Summary s = formation::run_world(w);
  ASSERT_TRUE(s.plan);
  EXPECT_EQ(s.plan->replans, 1);
  EXPECT_TRUE(s.expect_passed) << s.expect_failures[0];
}

TEST(PathRuns, AnEscapeSteersAndTheCarrotResumesAfter) {
  // A hand-written path straight through the block: the team stalls at its face. The
  // random walk's aim takes the goal term while it lasts (no carrot then), and once it is
  // over the carrot resumes ahead on the path, and the team gets to the goal. Without the
  // escape it stays stalled.
  std::string text = shipped_text("paths/waypoints");
  text = with_line(text, "goal:", "goal: {position: [20, 0], tolerance: 0.5, waypoints: [[14, 0.5]], lookahead: 1.5}");
  text = with_line(text, "time:", "time: {dt: 0.01, duration: 300}");
  text = with_line(text, "expect:", "");
  auto run_with = [&](const std::string& escape) {
    const World w = formation::load_world_string(text + "stall: {escape: " + escape + "}\n");
    std::size_t without = 0, with = 0;
    bool steered_then_resumed = false, was_steered = false;
    formation::FunctionRecorder watch([&](const formation::StepView& v) {
      if (v.carrot) {
        ++with;
        if (was_steered) steered_then_resumed = true;
      } else if (v.state.time > 1 && v.state.time < 100) {
        ++without;
        was_steered = true;
      }
    });
    formation::RunOptions o;
    o.recorders.push_back(&watch);
    const formation::Summary s = formation::run_world(w, o);
    return std::make_tuple(s, steered_then_resumed, with);
  };
  const auto [escaped, resumed, carrots] = run_with("random_walk");
  EXPECT_TRUE(escaped.reached_goal);
  ASSERT_TRUE(escaped.stall);
  EXPECT_GE(escaped.stall->escapes, 1);
  EXPECT_TRUE(resumed);
  EXPECT_GT(carrots, 0u);
  const auto [held, unused, unused_carrots] = run_with("none");
  EXPECT_FALSE(held.reached_goal);
  (void)unused;
  (void)unused_carrots;
}

TEST(PathRuns, AClearLineIsAPathOfTwoVertices) {
  // Nothing in the way: the plan keeps no waypoint, and the path is start -> goal, still
  // followed (a carrot on the line) and written.
  const World w = formation::load_world_string(
      "time: {dt: 0.01, duration: 2}\ngoal: {position: [20, 0]}\nrobots:\n  - {name: L, position: [0, 0], leader: true}\n"
      "obstacles:\n  - {name: off, position: [10, 8], radius: 1}\nplan: {resolution: 0.1}\n");
  EXPECT_TRUE(w.goal.waypoints.empty());
  const formation::test::TempDir tmp;
  formation::RunOptions o;
  o.out_dir = (tmp.path() / "o").string();
  bool carrot = false;
  formation::FunctionRecorder watch([&](const formation::StepView& v) { carrot = carrot || v.carrot.has_value(); });
  o.recorders.push_back(&watch);
  const formation::Summary s = formation::run_world(w, o);
  EXPECT_EQ(read_text(o.out_dir + "/path.csv"), "i,x,y\n0,0,0\n1,20,0\n");
  EXPECT_TRUE(carrot);
  ASSERT_TRUE(s.plan);
  EXPECT_EQ(s.plan->waypoints, 0);
  EXPECT_DOUBLE_EQ(s.plan->length, 20);
}
