// Rooms (docs/rooms.md): the capsule primitive's nearest point and clearance against
// brute force on random scenes, maps against every occupied square, one wall cut into
// many segments, the map's pixels and cells, the rectangle merge, contacts with every
// shape, and the loader's refusals at their line. Each check has a negative control.
#include <formation/controller.hpp>
#include <formation/clearance.hpp>
#include <formation/run.hpp>
#include <formation/world_loader.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "geometry/capsule.hpp"
#include "geometry/neighbor_grid.hpp"
#include "geometry/occupancy.hpp"
#include "geometry/polygon.hpp"
#include "test_files.hpp"

#include <cmath>
#include <fstream>
#include <random>

namespace fs = std::filesystem;
using formation::Capsule;
using formation::Obstacle;
using formation::OccupancyMap;
using formation::ShapeKind;
using formation::State;
using formation::Vec2;
using formation::World;
using formation::test::error_of;
using formation::test::TempDir;
using testing::HasSubstr;

namespace {

// Brute force, written apart from src/geometry/capsule.hpp: the distance from p to each
// capsule's segment by sampling-free projection, minus its radius; inside a polygon by
// the winding number.
double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = ab.squaredNorm() == 0 ? 0.0 : std::max(0.0, std::min(1.0, (p - a).dot(ab) / ab.squaredNorm()));
  return (p - (a + t * ab)).norm();
}

int winding(const std::vector<Vec2>& poly, const Vec2& p) {
  int w = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % poly.size()];
    const double side = (b.x() - a.x()) * (p.y() - a.y()) - (p.x() - a.x()) * (b.y() - a.y());
    if (a.y() <= p.y()) {
      if (b.y() > p.y() && side > 0) ++w;
    } else if (b.y() <= p.y() && side < 0) {
      --w;
    }
  }
  return w;
}

double brute_clearance(const Obstacle& o, const Vec2& p, double r) {
  double m = 1e300;
  for (const Capsule& c : o.capsules)
    m = std::min(m, segment_distance(p, o.position + c.a, o.position + c.b) - c.radius);
  if (o.shape == ShapeKind::Box || o.shape == ShapeKind::Polygon) {
    std::vector<Vec2> world;
    for (const Vec2& v : o.outline) world.push_back(o.position + v);
    if (winding(world, p) != 0) m = -m;
  }
  return m - r;
}

World room_world(const std::string& obstacles, const std::string& extra = "") {
  return formation::load_world_string("time: {dt: 0.01, duration: 10}\ngoal: {position: [90, 90]}\n"
                                      "robot_defaults: {radius: 0.3}\n"
                                      "robots:\n  - {name: a, position: [-50, -50], leader: true}\n"
                                      "obstacles:\n" + obstacles + extra,
                                      "w.yaml");
}

// A random scene of boxes, simple polygons (star-shaped, so never self-intersecting) and walls.
std::string random_scene(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-30, 30), size(0.5, 6), angle(-180, 180), t(0.05, 1.0);
  std::string s;
  for (int k = 0; k < 4; ++k) {
    const Vec2 c(u(rng), u(rng));
    s += "  - {name: box" + std::to_string(k) + ", position: [" + std::to_string(c.x()) + ", " + std::to_string(c.y()) +
         "], box: [" + std::to_string(size(rng)) + ", " + std::to_string(size(rng)) + "], angle: " +
         std::to_string(angle(rng)) + "}\n";
  }
  for (int k = 0; k < 3; ++k) {
    const Vec2 c(u(rng), u(rng));
    const int n = 5 + k * 4;
    s += "  - {name: poly" + std::to_string(k) + ", polygon: [";
    for (int i = 0; i < n; ++i) {
      const double a = 2 * 3.14159265358979 * i / n, r = size(rng);
      s += (i ? ", [" : "[") + std::to_string(c.x() + r * std::cos(a)) + ", " + std::to_string(c.y() + r * std::sin(a)) + "]";
    }
    s += "]}\n";
  }
  for (int k = 0; k < 3; ++k) {
    s += "  - {name: wall" + std::to_string(k) + ", thickness: " + std::to_string(t(rng)) + ", wall: [";
    for (int i = 0; i < 4; ++i) s += (i ? ", [" : "[") + std::to_string(u(rng)) + ", " + std::to_string(u(rng)) + "]";
    s += "]}\n";
  }
  return s;
}

}  // namespace

TEST(Rooms, NearestPointMatchesBruteForceOnRandomScenes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-36, 36);
  double worst = 0, worst_disc = 0;
  int inside = 0;
  for (int scene = 0; scene < 20; ++scene) {
    const World w = room_world(random_scene(rng));
    formation::detail::ObstacleGrid grid;
    const double reach = 3.0;
    grid.build(w, reach + 0.3);  // reach is of clearance; the grid's, of the robot's centre
    for (int sample = 0; sample < 400; ++sample) {
      const Vec2 p(u(rng), u(rng));
      const double r = 0.3;
      for (std::size_t k = 0; k < w.obstacles.size(); ++k) {
        const Obstacle& o = w.obstacles[k];
        const formation::detail::Near nr = formation::detail::nearest(w, o, o.position, p, r);
        const double want = brute_clearance(o, p, r);
        worst = std::max(worst, std::abs(nr.s - want));
        if (nr.s < 0) ++inside;
        // The nearest point lies where the clearance says, and n points from it to p
        // (out of the shape when p is inside).
        EXPECT_NEAR((p - nr.q).norm(), std::abs(nr.s + r + (o.shape == ShapeKind::Wall ? o.thickness / 2 : 0.0)),
                    1e-9);
        // The negative control: a centre and a radius (the bounding disc) is no nearest point.
        worst_disc = std::max(worst_disc, std::abs(((p - o.position).norm() - o.radius - r) - want));
      }
      // Through the grid: every obstacle within reach, with the same numbers.
      std::vector<double> seen(w.obstacles.size(), 1e300);
      grid.for_each_near(p, r, [&](std::size_t k, const formation::detail::Near& nr) { seen[k] = nr.s; });
      for (std::size_t k = 0; k < w.obstacles.size(); ++k) {
        const double want = brute_clearance(w.obstacles[k], p, r);
        if (want <= reach) {
          EXPECT_NEAR(seen[k], want, 1e-12) << "obstacle " << k << " missed by the grid";
        }
      }
      // The meter's smallest gap is the brute-force minimum.
      State s = State::initial(w);
      s.position[0] = p;
      formation::ClearanceMeter meter(w);
      double least = 1e300;
      for (const Obstacle& o : w.obstacles) least = std::min(least, brute_clearance(o, p, r));
      if (sample % 40 == 0) {
        EXPECT_NEAR(meter.measure(s).robot_obstacle, least, 1e-12);
      }
      EXPECT_NEAR(formation::clearances_naive(w, s).robot_obstacle, least, 1e-12);
    }
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(inside, 50) << "the scenes must put points inside shapes too";
  EXPECT_GT(worst_disc, 1.0) << "the negative control: a bounding disc is far from the nearest point";
}

namespace {

// A world with an inline map over `pgm`, written beside it.
World map_world(const fs::path& dir, const std::string& pgm, int w, int h, const std::string& keys = "",
                const std::string& robot = "[-5, -5]") {
  std::ofstream(dir / "m.pgm", std::ios::binary) << "P5\n" << w << " " << h << "\n255\n" << pgm;
  return formation::load_world_string("time: {dt: 0.01, duration: 10}\ngoal: {position: [-4, -4]}\n"
                                      "robot_defaults: {radius: 0.1}\n"
                                      "robots:\n  - {name: a, position: " + robot + ", leader: true}\n"
                                      "map: {image: " + (dir / "m.pgm").string() +
                                          ", resolution: 0.5, origin: [1, 2, 0]" + keys + "}\n",
                                      (dir / "w.yaml").string());
}

std::string random_cells(std::mt19937& rng, int w, int h, double p) {
  std::bernoulli_distribution occ(p);
  std::string s(static_cast<std::size_t>(w * h), '\xff');
  for (char& c : s) c = occ(rng) ? '\0' : '\xff';
  return s;
}

}  // namespace

TEST(Rooms, MapClearanceMatchesEveryOccupiedSquare) {
  TempDir tmp;
  std::mt19937 rng(11);
  double worst = 0;
  int samples = 0;
  for (int scene = 0; scene < 6; ++scene) {
    const int W = 40, H = 30;
    const World w = map_world(tmp.path(), random_cells(rng, W, H, 0.15 + 0.05 * scene), W, H);
    const OccupancyMap& m = *w.map;
    ASSERT_GT(m.components, 3u);
    std::uniform_real_distribution<double> ux(0, 22), uy(1, 18);
    for (int sample = 0; sample < 300; ++sample) {
      const Vec2 p(ux(rng), uy(rng));
      if (m.label_at(p) != 0) continue;  // outside every occupied cell: the distance to the nearest square
      // Per component: its squares' nearest distance, brute force over every occupied cell.
      std::vector<double> want(m.components, 1e300);
      for (int r = 0; r < H; ++r)
        for (int c = 0; c < W; ++c) {
          const std::uint32_t l = m.label[static_cast<std::size_t>(r) * W + c];
          if (!l) continue;
          Vec2 lo, hi;
          formation::detail::cell_square(m, c, r, lo, hi);
          const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
          const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
          want[l - 1] = std::min(want[l - 1], std::sqrt(dx * dx + dy * dy));
        }
      for (std::size_t k = 0; k < m.components; ++k) {
        const Obstacle& o = w.obstacles[m.first_obstacle + k];
        const double got = formation::detail::nearest(w, o, o.position, p, 0.1).s;
        worst = std::max(worst, std::abs(got - (want[k] - 0.1)));
      }
      ++samples;
    }
    // Inside an occupied cell the clearance is negative.
    for (int r = 0; r < H; ++r)
      for (int c = 0; c < W; ++c) {
        const std::uint32_t l = m.label[static_cast<std::size_t>(r) * W + c];
        if (!l) continue;
        Vec2 lo, hi;
        formation::detail::cell_square(m, c, r, lo, hi);
        const Vec2 centre = (lo + hi) / 2;
        const Obstacle& o = w.obstacles[m.first_obstacle + l - 1];
        EXPECT_LT(formation::detail::nearest(w, o, o.position, centre, 0.0).s, 0);
      }
  }
  EXPECT_GT(samples, 1000);
  EXPECT_LT(worst, 1e-12);
}

TEST(Rooms, AWallCutIntoFiftySegmentsGivesTheSameCommands) {
  // One straight wall, and the same wall as 50 collinear segments: one obstacle, one
  // term, so the same commands; two walls side by side (two obstacles) push twice.
  std::string fifty = "[[0, 0]";
  for (int k = 1; k <= 50; ++k) fifty += ", [" + std::to_string(0.4 * k) + ", " + std::to_string(0.1 * k) + "]";
  fifty += "]";
  const std::string head = "time: {dt: 0.01, duration: 10}\ngoal: {position: [10, 8]}\n"
                           "controller: {type: apf, obstacle_range: 3, obstacle_repulsion: 0.5}\n"
                           "robots:\n  - {name: a, position: [5, 2.9], leader: true}\n  - {name: b, position: [12, 4.6]}\n"
                           "  - {name: c, position: [17, 5.8]}\n";
  const World one = formation::load_world_string(head + "obstacles:\n  - {name: w, wall: [[0, 0], [20, 5]], thickness: 0.2}\n", "a.yaml");
  const World cut = formation::load_world_string(head + "obstacles:\n  - {name: w, wall: " + fifty + ", thickness: 0.2}\n", "b.yaml");
  const World two = formation::load_world_string(head + "obstacles:\n  - {name: w, wall: [[0, 0], [10, 2.5]], thickness: 0.2}\n"
                                                 "  - {name: v, wall: [[10, 2.5], [20, 5]], thickness: 0.2}\n", "c.yaml");
  auto commands = [](const World& w) {
    auto c = formation::make_controller(w);
    std::vector<Vec2> u;
    c->compute(State::initial(w), u);
    return u;
  };
  const auto u1 = commands(one), u50 = commands(cut), u2 = commands(two);
  double diff = 0, control = 0;
  for (std::size_t i = 0; i < u1.size(); ++i) {
    diff = std::max(diff, (u1[i] - u50[i]).norm());
    control = std::max(control, (u1[i] - u2[i]).norm());
  }
  EXPECT_LT(diff, 1e-12);
  // The negative control: two obstacles along the same line are two terms (robot b sits
  // near where they meet, within range of both).
  EXPECT_GT(control, 1e-3);
}

TEST(Rooms, PixelsBecomeCellsByTheThresholds) {
  TempDir tmp;
  // 4 x 3, top row first. Occupancy (255 - x) / 255: 0 -> 1 (occupied), 255 -> 0 (free),
  // 100 -> 0.608 (unknown), 50 -> 0.804 (occupied), 220 -> 0.137 (free), 160 -> 0.373 (unknown).
  const std::string px = std::string("\x00\xff\x64\x32", 4) + std::string("\xdc\xa0\x00\xff", 4) +
                         std::string("\xff\x00\xff\x64", 4);
  auto occupied = [&](const World& w) {
    std::string out;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) out += w.map->label[r * 4 + c] ? '#' : '.';
    return out;
  };
  EXPECT_EQ(occupied(map_world(tmp.path(), px, 4, 3)), "#.##" ".##." ".#.#");
  EXPECT_EQ(occupied(map_world(tmp.path(), px, 4, 3, ", unknown: free")), "#..#" "..#." ".#..");
  // negate: occupancy x / 255, so 255 is occupied and 0 free; 100 (0.39) and 160 (0.63) unknown.
  EXPECT_EQ(occupied(map_world(tmp.path(), px, 4, 3, ", negate: 1, unknown: free")), ".#.." "#..#" "#.#.");
  EXPECT_EQ(occupied(map_world(tmp.path(), px, 4, 3, ", occupied_thresh: 0.5, free_thresh: 0.5")), "#.##" "..#." ".#.#");
  // Cell (c, r) is [ox + c res, ox + (c+1) res] x [oy + (H-1-r) res, oy + (H-r) res], origin (1, 2), res 0.5.
  const World w = map_world(tmp.path(), px, 4, 3);
  Vec2 lo, hi;
  formation::detail::cell_square(*w.map, 0, 0, lo, hi);
  EXPECT_EQ(lo, Vec2(1.0, 3.0));
  EXPECT_EQ(hi, Vec2(1.5, 3.5));
  formation::detail::cell_square(*w.map, 3, 2, lo, hi);
  EXPECT_EQ(lo, Vec2(2.5, 2.0));
  EXPECT_EQ(hi, Vec2(3.0, 2.5));
  EXPECT_EQ(w.map->label_at(Vec2(1.25, 3.25)), w.map->label[0]);   // top-left cell
  EXPECT_EQ(w.map->label_at(Vec2(1.25, 2.25)), 0u);               // bottom-left: free
  EXPECT_EQ(w.map->label_at(Vec2(0.9, 2.25)), 0u);                // left of the image
  // 8-connected: cells touching at a corner only are one component. By default all six
  // join; with unknown free, (0, 0) stands alone and (3, 0), (2, 1), (1, 2) join along a diagonal.
  EXPECT_EQ(w.map->components, 1u);
  EXPECT_EQ(map_world(tmp.path(), px, 4, 3, ", unknown: free").map->components, 2u);
}

TEST(Rooms, RectanglesCoverExactlyTheOccupiedCells) {
  TempDir tmp;
  std::mt19937 rng(3);
  for (int scene = 0; scene < 8; ++scene) {
    const int W = 37, H = 23;
    const World w = map_world(tmp.path(), random_cells(rng, W, H, 0.1 * (scene + 1)), W, H);
    const OccupancyMap& m = *w.map;
    const auto rects = formation::detail::merge_rectangles(m);
    std::vector<int> cover(static_cast<std::size_t>(W) * H, 0);
    for (const auto& r : rects)
      for (int y = r.r0; y < r.r1; ++y)
        for (int x = r.c0; x < r.c1; ++x) {
          ++cover[static_cast<std::size_t>(y) * W + x];
          EXPECT_EQ(m.label[static_cast<std::size_t>(y) * W + x], r.label);
        }
    std::size_t occupied = 0;
    for (std::size_t k = 0; k < cover.size(); ++k) {
      EXPECT_EQ(cover[k], m.label[k] ? 1 : 0) << "cell " << k;
      occupied += m.label[k] != 0;
    }
    EXPECT_EQ(occupied, m.occupied);
    EXPECT_EQ(rects.size(), m.rectangles);
    EXPECT_LT(rects.size(), m.occupied) << "merging must make fewer rectangles than cells";
  }
  // A solid block is one rectangle; the negative control, a checkerboard, merges nothing.
  EXPECT_EQ(map_world(tmp.path(), std::string(12, '\0'), 4, 3).map->rectangles, 1u);
  std::string checker;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) checker += (r + c) % 2 ? '\xff' : '\0';
  EXPECT_EQ(map_world(tmp.path(), checker, 4, 3).map->rectangles, 6u);
}

TEST(Rooms, ConvexPiecesTileThePolygon) {
  // An L and a comb: pieces of at most 8 vertices, each convex and counter-clockwise,
  // their areas summing to the polygon's.
  const std::vector<std::vector<Vec2>> shapes = {
      {{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}},
      {{0, 0}, {10, 0}, {10, 3}, {9, 3}, {9, 1}, {8, 1}, {8, 3}, {7, 3}, {7, 1}, {6, 1}, {6, 3}, {5, 3}, {5, 1}, {4, 1},
       {4, 3}, {3, 3}, {3, 1}, {2, 1}, {2, 3}, {0, 3}}};
  for (const auto& shape : shapes) {
    ASSERT_FALSE(formation::detail::check_simple(shape, 0.01));
    const auto ccw = formation::detail::counter_clockwise(shape);
    const auto pieces = formation::detail::convex_pieces(ccw);
    double area = 0;
    for (const auto& piece : pieces) {
      EXPECT_LE(piece.size(), 8u);
      EXPECT_GT(formation::detail::twice_area(piece), 0);
      for (std::size_t i = 0; i < piece.size(); ++i) {
        const Vec2 &a = piece[i], &b = piece[(i + 1) % piece.size()], &c = piece[(i + 2) % piece.size()];
        EXPECT_GE((b - a).x() * (c - b).y() - (b - a).y() * (c - b).x(), 0);
      }
      area += formation::detail::twice_area(piece);
    }
    EXPECT_NEAR(area, formation::detail::twice_area(ccw), 1e-9);
    EXPECT_GT(pieces.size(), 1u);
  }
  // Large ones, as the docs allow (4,096 vertices): a circle of radius 100 and a comb of
  // 1,023 teeth, and random star polygons, each tiled exactly once: random points inside
  // the polygon (by crossing number) lie in exactly one piece, points outside in none. The
  // control is the sampling itself: the points fall both inside and outside.
  std::vector<std::vector<Vec2>> large;
  std::vector<Vec2> circle;
  for (int k = 0; k < 4096; ++k) circle.emplace_back(100 * std::cos(k * 2 * M_PI / 4096), 100 * std::sin(k * 2 * M_PI / 4096));
  large.push_back(circle);
  std::vector<Vec2> comb;
  for (int k = 0; k < 1023; ++k)
    for (const Vec2& d : {Vec2(0, 1), Vec2(0, 5), Vec2(0.5, 5), Vec2(0.5, 1)}) comb.push_back(Vec2(k, 0) + d);
  for (const Vec2& d : {Vec2(1023, 1), Vec2(1023, 0), Vec2(0, 0)}) comb.push_back(d);
  large.push_back(comb);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> radius(2, 10);
  for (int star = 0; star < 20; ++star) {
    std::vector<Vec2> p;
    const int n = 12 + 37 * star;
    for (int k = 0; k < n; ++k) {
      const double r = radius(rng), a = k * 2 * M_PI / n;
      p.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    large.push_back(p);
  }
  for (const auto& shape : large) {
    ASSERT_FALSE(formation::detail::check_simple(shape, 0.001));
    const auto ccw = formation::detail::counter_clockwise(shape);
    const auto pieces = formation::detail::convex_pieces(ccw);
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const Vec2& v : ccw) x0 = std::min(x0, v.x()), y0 = std::min(y0, v.y()), x1 = std::max(x1, v.x()), y1 = std::max(y1, v.y());
    auto inside_polygon = [&](const Vec2& q) {
      bool in = false;
      for (std::size_t i = 0, j = ccw.size() - 1; i < ccw.size(); j = i++)
        if ((ccw[i].y() > q.y()) != (ccw[j].y() > q.y()) &&
            q.x() < (ccw[j].x() - ccw[i].x()) * (q.y() - ccw[i].y()) / (ccw[j].y() - ccw[i].y()) + ccw[i].x())
          in = !in;
      return in;
    };
    auto in_piece = [](const std::vector<Vec2>& piece, const Vec2& q) {
      for (std::size_t i = 0; i < piece.size(); ++i) {
        const Vec2 &a = piece[i], &b = piece[(i + 1) % piece.size()];
        if ((b - a).x() * (q - a).y() - (b - a).y() * (q - a).x() <= 0) return false;
      }
      return true;
    };
    std::uniform_real_distribution<double> ux(x0, x1), uy(y0, y1);
    int in = 0, out = 0;
    for (int k = 0; k < 3000; ++k) {
      const Vec2 q(ux(rng), uy(rng));
      int holding = 0;
      for (const auto& piece : pieces) {
        EXPECT_LE(piece.size(), 8u);
        holding += in_piece(piece, q);
      }
      if (inside_polygon(q)) {
        ++in;
        EXPECT_EQ(holding, 1) << "a point inside the polygon lies in " << holding << " pieces";
      } else {
        ++out;
        EXPECT_EQ(holding, 0);
      }
    }
    EXPECT_GT(in, 100);
    EXPECT_GT(out, 10);
  }
  // A convex octagon stays one piece.
  std::vector<Vec2> octagon;
  for (int i = 0; i < 8; ++i) octagon.emplace_back(std::cos(i * 0.785398), std::sin(i * 0.785398));
  EXPECT_EQ(formation::detail::convex_pieces(octagon).size(), 1u);
}

namespace {

// The leader drives at `at` with no repulsion (obstacle_repulsion 0) toward a goal behind it.
formation::Summary drive_into(const std::string& obstacle, const Vec2& goal, const fs::path& out,
                              const std::string& extra = "") {
  const World w = formation::load_world_string(
      "time: {dt: 0.01, duration: 20}\ngoal: {position: [" + std::to_string(goal.x()) + ", " + std::to_string(goal.y()) +
          "]}\ncontroller: {type: apf, obstacle_repulsion: 0, max_speed: 1}\nrobot_defaults: {radius: 0.2}\n"
          "robots:\n  - {name: a, position: [0, 0], leader: true}\n" + obstacle + extra,
      (out.parent_path() / "w.yaml").string());
  formation::RunOptions o;
  o.out_dir = out.string();
  return formation::run_world(w, o);
}

}  // namespace

TEST(Rooms, ContactsWithWallsBoxCornersAndMapCells) {
  TempDir tmp;
  // A wall across the way, a box met at its corner, a map cell.
  auto s = drive_into("obstacles:\n  - {name: w, wall: [[3, -5], [3, 5]], thickness: 0.1}\n", Vec2(6, 0), tmp / "wall");
  EXPECT_GE(s.contacts_robot_obstacle, 1);
  EXPECT_THAT(formation::test::read(tmp / "wall" / "contacts.csv"), HasSubstr(",a,w,robot-obstacle,wall"));
  s = drive_into("obstacles:\n  - {name: b, position: [4, 4], box: [2, 2], angle: 45}\n", Vec2(8, 8), tmp / "box");
  EXPECT_GE(s.contacts_robot_obstacle, 1);
  EXPECT_THAT(formation::test::read(tmp / "box" / "contacts.csv"), HasSubstr(",a,b,robot-obstacle,box"));
  std::string cells(25, '\xff');
  cells[12] = '\0';  // the middle cell of 5 x 5, at [2, 3] x [2, 3] with origin (0.5, 0.5)
  std::ofstream(tmp / "m.pgm", std::ios::binary) << "P5\n5 5\n255\n" << cells;
  s = drive_into("map: {image: m.pgm, resolution: 1, origin: [0.5, 0.5, 0]}\n", Vec2(5, 5), tmp / "map");
  EXPECT_GE(s.contacts_robot_obstacle, 1);
  EXPECT_THAT(formation::test::read(tmp / "map" / "contacts.csv"), HasSubstr(",a,map#1,robot-obstacle,map"));
  // The negative control: the same drives beside the shapes touch nothing.
  EXPECT_EQ(drive_into("obstacles:\n  - {name: w, wall: [[3, 1], [3, 5]], thickness: 0.1}\n", Vec2(6, 0), tmp / "w2")
                .contacts_robot_obstacle,
            0);
  EXPECT_EQ(drive_into("obstacles:\n  - {name: b, position: [4, 6], box: [2, 2], angle: 45}\n", Vec2(8, 8), tmp / "b2")
                .contacts_robot_obstacle,
            0);
  EXPECT_EQ(drive_into("map: {image: m.pgm, resolution: 1, origin: [0.5, 0.5, 0]}\n", Vec2(5, 0), tmp / "m2")
                .contacts_robot_obstacle,
            0);
}

TEST(Rooms, LoaderRefusesBadShapesAtTheirLine) {
  const std::string head = "goal: {position: [50, 50]}\nrobots:\n  - {name: a, position: [-20, -20], leader: true}\nobstacles:\n";
  EXPECT_THAT(error_of(head + "  - {name: p, polygon: [[0, 0], [4, 4], [4, 0], [0, 4]]}\n"),
              HasSubstr("w.yaml:5:41: error: obstacles[0].polygon: the polygon crosses itself"));
  EXPECT_THAT(error_of(head + "  - {name: p, polygon: [[0, 0], [4, 0], [4, 4], [4, 0]]}\n"),
              HasSubstr("w.yaml:5:49: error: obstacles[0].polygon: vertex 3 repeats vertex 1"));
  EXPECT_THAT(error_of(head + "  - {name: w, wall: [[0, 0], [4, 0], [4, 0]]}\n"),
              HasSubstr("w.yaml:5:38: error: obstacles[0].wall: the segment from point 1 to point 2 is shorter"));
  EXPECT_THAT(error_of(head + "  - {name: b, position: [0, 0], box: [0, 1]}\n"),
              HasSubstr("w.yaml:5:38: error: obstacles[0].box [0, 1]"));
  EXPECT_THAT(error_of(head + "  - {name: b, position: [0, 0], radius: 1, box: [1, 1]}\n"),
              HasSubstr("has more than one shape"));
  EXPECT_THAT(error_of(head + "  - {name: p, position: [0, 0], polygon: [[0, 0], [1, 0], [0, 1]]}\n"),
              HasSubstr("is given in world coordinates; it takes no 'position'"));
  // A shape over a robot at the start.
  EXPECT_THAT(error_of(head + "  - {name: w, wall: [[-25, -20], [-15, -20]]}\n"),
              HasSubstr("robot 'a' at (-20, -20) overlaps obstacle 'w' at the start"));
  // The goal inside a box.
  EXPECT_THAT(error_of(head + "  - {name: b, position: [50, 50], box: [3, 3]}\n"), HasSubstr("lies inside obstacle 'b'"));
}

TEST(Rooms, LoaderRefusesBadMapsAtTheirLine) {
  TempDir tmp;
  const fs::path dir = tmp.path();
  std::ofstream(dir / "ok.pgm", std::ios::binary) << "P5\n2 2\n255\n" << std::string(4, '\xff');
  // A header that claims 20000 x 20000: refused from the header, before any pixel is read.
  std::ofstream(dir / "huge.pgm", std::ios::binary) << "P5\n20000 20000\n255\n" << std::string(16, '\xff');
  std::ofstream(dir / "map.yaml") << "image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0.5]\n";
  std::ofstream(dir / "nomap.yaml") << "image: missing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n";
  const std::string head = "goal: {position: [50, 50]}\nrobots:\n  - {name: a, position: [-20, -20], leader: true}\n";
  auto err = [&](const std::string& map) {
    std::ofstream(dir / "w.yaml") << head << map;
    try {
      formation::load_world_file((dir / "w.yaml").string());
    } catch (const formation::LoadError& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  EXPECT_THAT(err("map: map.yaml\n"), HasSubstr("map.yaml:3:16: error: map.origin's yaw is 0.5"));
  EXPECT_THAT(err("map: nomap.yaml\n"), HasSubstr("nomap.yaml:1:8: error: map image '" + (dir / "missing.pgm").string() + "' does not exist"));
  EXPECT_THAT(err("map: {image: huge.pgm, resolution: 0.05, origin: [0, 0, 0]}\n"),
              HasSubstr("w.yaml:4:14: error: map image '" + (dir / "huge.pgm").string() + "' is 20000 x 20000 cells"));
  EXPECT_THAT(err("map: {image: ok.pgm, resolution: 0.001, origin: [0, 0, 0]}\n"),
              HasSubstr("w.yaml:4:34: error: map.resolution must be from 0.01"));
  EXPECT_THAT(err("map: {image: ok.pgm, resolution: 0.1, origin: [0, 0, 0], mode: scale}\n"),
              HasSubstr("map.mode 'scale' is not supported"));
  EXPECT_THAT(err("map: absent.yaml\n"), HasSubstr("w.yaml:4:6: error: map: "));
  EXPECT_EQ(err("map: {image: ok.pgm, resolution: 0.1, origin: [0, 0, 0]}\n"), "loaded");
}

TEST(Rooms, OnePassageOfOneObstacleFlipsItsPushOnTheCentreLine) {
  // A passage 3 m wide (faces at y = 23.5 and 26.5) whose sides are one wall, against the
  // same sides as two walls. One obstacle is one term at its nearest point: just above the
  // centre line it pushes down at full strength, just below it pushes up. Two obstacles
  // push both ways at once, and on the centre line they cancel.
  const std::string head = "goal: {position: [70, 25]}\ncontroller: {type: apf, obstacle_range: 1.5}\n"
                           "robots:\n  - {name: a, position: [10, 25], leader: true}\nobstacles:\n";
  const World one = formation::load_world_string(
      head + "  - {name: c, thickness: 0.5, wall: [[55, 26.75], [35, 26.75], [30, 40], [15, 40], [15, 10], [30, 10], "
             "[35, 23.25], [55, 23.25]]}\n", "one.yaml");
  const World two = formation::load_world_string(
      head + "  - {name: n, thickness: 0.5, wall: [[35, 26.75], [55, 26.75]]}\n"
             "  - {name: s, thickness: 0.5, wall: [[35, 23.25], [55, 23.25]]}\n", "two.yaml");
  const formation::ControllerParams& c = one.controller;
  auto push = [&](const World& w, double y) {
    Vec2 a = Vec2::Zero();
    for (const Obstacle& o : w.obstacles) a += formation::apf::obstacle_repulsion(c, Vec2(45, y), 0.5, o, w.goal.position);
    return a;
  };
  const double eps = 1e-3;
  const Vec2 above = push(one, 25 + eps), below = push(one, 25 - eps);
  EXPECT_LT(above.y(), 0);
  EXPECT_GT(below.y(), 0);
  EXPECT_NEAR(above.y(), -below.y(), 1e-3 * std::abs(above.y()));
  // The negative control: two walls nearly cancel there.
  EXPECT_LT(std::abs(push(two, 25 + eps).y()), 0.01 * std::abs(above.y()));
  EXPECT_NEAR(push(two, 25).y(), 0, 1e-12);
}

TEST(Rooms, MovingAndAddedShapesTranslate) {
  // A box sliding at 1 m/s into a robot that stands still, and a wall an event adds
  // across its way: obstacles.csv records each by its reference point, the contact is
  // the box's, and the added wall is there from its event on.
  TempDir tmp;
  const World w = formation::load_world_string(
      "time: {dt: 0.01, duration: 6}\ngoal: {position: [0, 0], tolerance: 0.5}\n"
      "controller: {type: apf, obstacle_repulsion: 0, goal_gain: 1, damping: 2}\n"
      "robots:\n  - {name: a, position: [0, 0], leader: true, radius: 0.3}\n"
      "obstacles:\n  - {name: slider, position: [-4, 0], box: [1, 2], velocity: [1, 0]}\n"
      "events:\n  - {at: 1, add_obstacle: {name: gate, wall: [[5, -3], [5, 3]], thickness: 0.2}}\n",
      (tmp / "w.yaml").string());
  ASSERT_TRUE(w.obstacles[0].dynamic);
  formation::RunOptions o;
  o.out_dir = (tmp / "o").string();
  const formation::Summary s = formation::run_world(w, o);
  EXPECT_GE(s.contacts_robot_obstacle, 1);
  const std::string contacts = formation::test::read(tmp / "o" / "contacts.csv");
  EXPECT_THAT(contacts, HasSubstr(",a,slider,robot-obstacle,box"));
  const std::string obstacles = formation::test::read(tmp / "o" / "obstacles.csv");
  // At t = 2 s the box's centre is at x = -2 (it moves whatever it meets).
  EXPECT_THAT(obstacles, HasSubstr("\n200,2,slider,-2.0000"));  // single precision: -2.0000019
  EXPECT_THAT(obstacles, HasSubstr("0,0,gate,5,0,0"));
  EXPECT_THAT(obstacles, HasSubstr("100,1,gate,5,0,1"));
}

TEST(Rooms, PngMapsReadAsThePgmDoes) {
  // The 4 x 3 image of PixelsBecomeCellsByTheThresholds as an 8-bit grey PNG, and as an
  // RGBA PNG whose channels are equal (luminance = the grey value; alpha ignored).
  TempDir tmp;
  const std::string px = std::string("\x00\xff\x64\x32", 4) + std::string("\xdc\xa0\x00\xff", 4) +
                         std::string("\xff\x00\xff\x64", 4);
  const World pgm = map_world(tmp.path(), px, 4, 3);
  for (const char* png : {"map_4x3_grey.png", "map_4x3_rgba.png"}) {
    const World w = formation::load_world_string(
        "goal: {position: [-4, -4]}\nrobot_defaults: {radius: 0.1}\nrobots:\n  - {name: a, position: [-5, -5], leader: true}\n"
        "map: {image: " + std::string(FORMATION_TEST_DATA_DIR) + "/" + png + ", resolution: 0.5, origin: [1, 2, 0]}\n",
        "w.yaml");
    EXPECT_EQ(w.map->label, pgm.map->label) << png;
    EXPECT_EQ(w.map->width, 4);
    EXPECT_EQ(w.map->height, 3);
  }
  // Neither format: refused at the image line.
  std::ofstream(tmp / "x.pgm") << "P2\n4 3\n255\n0 0 0\n";
  EXPECT_THAT(error_of("goal: {position: [-4, -4]}\nrobots:\n  - {name: a, position: [-5, -5], leader: true}\n"
                       "map: {image: " + (tmp / "x.pgm").string() + ", resolution: 0.5, origin: [1, 2, 0]}\n"),
              HasSubstr("is neither a binary PGM (P5) nor a PNG"));
}

TEST(Rooms, SensingSeesShapesByTheirSurfaces) {
  // A wide sensing range with no error sees every shape as it is: the commands of the
  // ideal path, to 1e-12. A range shorter than the walls' clearance hides them (the
  // negative control), surface to surface: a wall whose centre is far but whose
  // surface is near is still sensed.
  const std::string base =
      "goal: {position: [30, 3]}\ncontroller: {type: apf, obstacle_range: 2, obstacle_repulsion: 0.5}\n"
      "robots:\n  - {name: a, position: [5, 1], leader: true}\n  - {name: b, position: [8, 4.2]}\n"
      "obstacles:\n  - {name: w, wall: [[-50, 0], [50, 0]], thickness: 0.2}\n"
      "  - {name: k, position: [9, 6], box: [2, 1], angle: 30}\n";
  const std::string alone =
      "goal: {position: [30, 3]}\ncontroller: {type: apf, obstacle_range: 2, obstacle_repulsion: 0.5}\n"
      "robots:\n  - {name: a, position: [5, 1], leader: true}\n"
      "obstacles:\n  - {name: w, wall: [[-50, 0], [50, 0]], thickness: 0.2}\n";
  auto commands = [](const World& w) {
    auto c = formation::make_controller(w);
    std::vector<Vec2> u;
    c->compute(State::initial(w), u);
    return u;
  };
  const auto ideal = commands(formation::load_world_string(base, "a.yaml"));
  const auto wide = commands(formation::load_world_string(base + "sensing: {range: 100}\n", "b.yaml"));
  const auto lone = commands(formation::load_world_string(alone, "c.yaml"));
  const auto near = commands(formation::load_world_string(alone + "sensing: {range: 0.45}\n", "d.yaml"));
  const auto blind = commands(formation::load_world_string(alone + "sensing: {range: 0.1}\n", "e.yaml"));
  for (std::size_t i = 0; i < ideal.size(); ++i) EXPECT_LT((ideal[i] - wide[i]).norm(), 1e-12) << i;
  // Robot a's surface is 0.4 m from the wall (whose centre line is 50 m long): sensed at
  // 0.45 m, not at 0.1 m.
  EXPECT_LT((lone[0] - near[0]).norm(), 1e-12);
  EXPECT_GT((lone[0] - blind[0]).norm(), 1e-3);
}
