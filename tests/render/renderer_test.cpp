#include <formation/controller.hpp>
#include <formation/clearance.hpp>
#include <formation/render/renderer.hpp>

#include "test_worlds.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>

using formation::Obstacle;
using formation::State;
using formation::Vec2;
using formation::World;
using formation::render::Image;
using formation::render::RenderError;
using formation::render::Renderer;
using formation::render::RenderOptionError;
using formation::render::RenderOptions;
using testing::HasSubstr;

namespace {

RenderOptions plain(int w = 400, int h = 240) {
  RenderOptions o;
  o.width = w;
  o.height = h;
  o.legend = false;
  o.links = false;
  o.trails = false;
  return o;
}

std::array<std::uint8_t, 4> pixel_at(const Image& img, const Renderer& r, const Vec2& world_point) {
  const Vec2 p = r.to_pixel(world_point);
  return img.at(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())));
}

bool near(const std::array<std::uint8_t, 4>& c, int r, int g, int b, int tol = 12) {
  return std::abs(c[0] - r) <= tol && std::abs(c[1] - g) <= tol && std::abs(c[2] - b) <= tol;
}

::testing::AssertionResult has_colour(const std::array<std::uint8_t, 4>& c, int r, int g, int b) {
  if (near(c, r, g, b)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "pixel is (" << int(c[0]) << ", " << int(c[1]) << ", " << int(c[2])
                                       << "), expected about (" << r << ", " << g << ", " << b << ")";
}

}  // namespace

TEST(Renderer, FrameHasTheRequestedSizeAndIsOpaque) {
  const World w = formation::render::test::pixel_world();
  Renderer r(w, plain(333, 211));
  const Image img = r.frame(State::initial(w));
  EXPECT_EQ(img.width, 333);
  EXPECT_EQ(img.height, 211);
  ASSERT_EQ(img.rgba.size(), 333u * 211u * 4u);
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) ASSERT_EQ(img.rgba[i], 255) << "pixel " << i / 4;
}

TEST(Renderer, RobotsAppearAtTheirPixelsInTheirColours) {
  const World w = formation::render::test::pixel_world();
  Renderer r(w);  // default options: legend, links and trails on
  State s = State::initial(w);
  s.position[1] = Vec2(7, 3);  // drawn where the state has it, not where the world starts it
  const Image img = r.frame(s);
  EXPECT_TRUE(has_colour(pixel_at(img, r, {4, 8}), 214, 39, 40)) << "leader";
  EXPECT_TRUE(has_colour(pixel_at(img, r, {7, 3}), 31, 119, 180)) << "follower";
  EXPECT_FALSE(has_colour(pixel_at(img, r, {4, 2}), 31, 119, 180)) << "follower's initial position";
}

TEST(Renderer, YPointsUp) {
  const World w = formation::render::test::pixel_world();
  Renderer r(w, plain());
  // Independently of to_pixel: the red pixels (leader, y = 8 m) lie in the upper half
  // of the picture and the blue ones (follower, y = 2 m) in the lower half.
  const Image img = r.frame(State::initial(w));
  double red_rows = 0, red = 0, blue_rows = 0, blue = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto c = img.at(x, y);
      if (near(c, 214, 39, 40, 8)) red_rows += y, red += 1;
      if (near(c, 31, 119, 180, 8)) blue_rows += y, blue += 1;
    }
  ASSERT_GT(red, 10);
  ASSERT_GT(blue, 10);
  EXPECT_LT(red_rows / red, img.height / 2.0);
  EXPECT_GT(blue_rows / blue, img.height / 2.0);
  EXPECT_LT(r.to_pixel({4, 8}).y(), r.to_pixel({4, 2}).y());
}

TEST(Renderer, ObstacleCoversItsDiscAndBackgroundShowsElsewhere) {
  const World w = formation::render::test::pixel_world();
  Renderer r(w, plain());
  const Image img = r.frame(State::initial(w));
  for (double a = 0; a < 6.28; a += 0.5)
    for (double f : {0.0, 0.4, 0.8})
      EXPECT_TRUE(has_colour(pixel_at(img, r, {12 + 1.5 * f * std::cos(a), 5 + 1.5 * f * std::sin(a)}), 150, 150, 150))
          << "inside the obstacle at angle " << a << ", " << f << " of its radius";
  // Beyond the obstacle's influence range (1.5 + 2 m), away from robots and grid lines.
  EXPECT_TRUE(has_colour(pixel_at(img, r, {7.3, 5.3}), 255, 255, 255));
  EXPECT_TRUE(has_colour(pixel_at(img, r, {16.7, 8.7}), 255, 255, 255));
  // Inside the influence range but outside the obstacle: faintly grey.
  const auto faint = pixel_at(img, r, {12 + 2.6, 5.3});
  EXPECT_LT(faint[0], 250);
  EXPECT_GT(faint[0], 200);
}

TEST(Renderer, GoalMarkerIsGreen) {
  const World w = formation::render::test::pixel_world();
  Renderer r(w, plain());
  const Image img = r.frame(State::initial(w));
  EXPECT_TRUE(has_colour(pixel_at(img, r, {18, 5}), 44, 160, 44));
}

TEST(Renderer, TrailsFollowTheTracedStates) {
  const World w = formation::render::test::pixel_world();
  RenderOptions o = plain();
  o.trails = true;
  Renderer r(w, o);
  State s = State::initial(w);
  for (int k = 0; k <= 100; ++k) {
    s.position[1] = Vec2(4 + 0.1 * k, 2);  // the follower moves 10 m to the right
    r.trace(s);
  }
  const Image img = r.frame(s);
  const auto on_trail = pixel_at(img, r, {9, 2});
  EXPECT_TRUE(has_colour(on_trail, 160, 198, 228)) << "follower trail";
  Renderer untraced(w, o);
  EXPECT_TRUE(has_colour(pixel_at(untraced.frame(s), untraced, {9, 2}), 255, 255, 255)) << "no trail untraced";
}

TEST(Renderer, LeaderTrailLiesOnTopOfFollowerTrails) {
  const World w = formation::render::test::pixel_world();
  RenderOptions o = plain();
  o.trails = true;
  Renderer r(w, o);
  State s = State::initial(w);
  for (int k = 0; k <= 100; ++k) {  // they cross at (6, 5.3)
    s.position[0] = Vec2(2 + 0.08 * k, 5.3);
    s.position[1] = Vec2(6, 1.2 + 0.08 * k);
    r.trace(s);
  }
  s.position[0] = Vec2(2, 8);  // robots out of the way
  s.position[1] = Vec2(2, 2);
  EXPECT_TRUE(has_colour(pixel_at(r.frame(s), r, {6, 5.3}), 240, 165, 165)) << "leader trail colour";
}

TEST(Renderer, SameInputsGiveIdenticalPixels) {
  const World w = formation::render::test::pixel_world();
  RenderOptions o;
  o.width = 320;
  o.height = 200;
  o.names = true;
  const State s = State::initial(w);
  Renderer a(w, o);
  Renderer b(w, o);
  a.trace(s);
  b.trace(s);
  EXPECT_EQ(a.frame(s).rgba, b.frame(s).rgba);
}

TEST(Renderer, TwoRenderersOnOneThreadKeepTheirOwnPictures) {
  const World w = formation::render::test::pixel_world();
  RenderOptions small = plain(200, 120), large = plain(300, 180);
  large.heatmap_robot = 0;
  Renderer a(w, small);
  const Image alone = a.frame(State::initial(w));
  Renderer b(w, large);  // its context is now the current one
  const Image after = a.frame(State::initial(w));
  EXPECT_EQ(after.width, 200);
  EXPECT_EQ(after.rgba, alone.rgba);
  EXPECT_EQ(b.frame(State::initial(w)).width, 300);
}

TEST(Renderer, HeatMapColoursThePlot) {
  const World w = formation::render::test::pixel_world();
  RenderOptions o = plain();
  o.heatmap_robot = 0;
  Renderer r(w, o);
  const Image img = r.frame(State::initial(w));
  // Where the plain frame is white, the map is coloured: not grey, not white.
  const auto c = pixel_at(img, r, {7.3, 5.3});
  EXPECT_FALSE(near(c, 255, 255, 255, 20));
  EXPECT_GT(std::max({c[0], c[1], c[2]}) - std::min({c[0], c[1], c[2]}), 20);
  // Obstacles and robots stay on top of it.
  EXPECT_TRUE(has_colour(pixel_at(img, r, {12, 5}), 150, 150, 150));
  EXPECT_TRUE(has_colour(pixel_at(img, r, {4, 8}), 214, 39, 40));
}

TEST(Renderer, FigureFadesEarlySnapshots) {
  const World w = formation::render::test::pixel_world();
  Renderer r(w, plain());
  State early = State::initial(w), late = early;
  early.position[0] = Vec2(3, 8);
  late.position[0] = Vec2(9, 8);
  late.time = 1;
  const Image img = r.figure({early, late});
  const auto faint = pixel_at(img, r, {3, 8}), solid = pixel_at(img, r, {9, 8});
  EXPECT_TRUE(has_colour(solid, 214, 39, 40));
  EXPECT_GT(faint[1], 120) << "the early leader is drawn faint (blended toward white)";
  EXPECT_LT(faint[1], 250);
  EXPECT_GT(faint[0], faint[1]) << "and still reddish";
}

TEST(Renderer, ViewShowsItsPartOfThePlaneAndClipsTheRest) {
  const World w = formation::render::test::pixel_world();
  RenderOptions o = plain();
  o.legend = true;
  o.view = std::array<double, 4>{0, 0, 10, 10};
  Renderer r(w, o);
  State s = State::initial(w);
  s.position[1] = Vec2(10.3, 5);  // just outside the view, its disc reaching into the margin
  const Image img = r.frame(s);
  EXPECT_TRUE(has_colour(pixel_at(img, r, {4, 8}), 214, 39, 40)) << "inside the view";
  EXPECT_FALSE(has_colour(pixel_at(img, r, {10.5, 5}), 31, 119, 180)) << "outside the view, in the margin";
  EXPECT_TRUE(has_colour(pixel_at(img, r, {9.95, 5}), 31, 119, 180)) << "the part inside the view";
  // 10 m across the view: the plot is square, at equal scale on both axes.
  const Vec2 a = r.to_pixel({0, 0}), b = r.to_pixel({10, 10});
  EXPECT_NEAR(b.x() - a.x(), a.y() - b.y(), 1e-9);
  o.view = std::array<double, 4>{0, 0, 0, 10};
  EXPECT_THROW(Renderer(w, o), RenderOptionError);
}

TEST(Renderer, RejectsAbsurdSizes) {
  const World w = formation::render::test::pixel_world();
  for (auto [width, height] : {std::pair{8, 100}, std::pair{100, 0}, std::pair{9000, 100}, std::pair{100, -5}}) {
    try {
      Renderer r(w, plain(width, height));
      ADD_FAILURE() << width << "x" << height << " accepted";
    } catch (const RenderOptionError& e) {
      EXPECT_THAT(e.what(), HasSubstr("out of range")) << e.what();
    }
  }
}

TEST(Renderer, RejectsAHeatMapRobotThatDoesNotExist) {
  const World w = formation::render::test::pixel_world();
  RenderOptions o = plain();
  o.heatmap_robot = 2;
  EXPECT_THROW(Renderer(w, o), RenderOptionError);
}

TEST(Renderer, MissingFontIsAClearError) {
  const World w = formation::render::test::pixel_world();
  RenderOptions o = plain();
  o.font = "/no/such/font.ttf";
  try {
    Renderer r(w, o);
    FAIL() << "accepted a missing font";
  } catch (const RenderError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot load the font /no/such/font.ttf"));
  }
}

TEST(Renderer, StateOfAnotherWorldIsRefused) {
  const World w = formation::render::test::pixel_world();
  Renderer r(w, plain());
  State s = State::initial(w);
  s.position.pop_back();
  EXPECT_THROW(r.frame(s), RenderError);
  EXPECT_THROW(r.trace(s), RenderError);
}

TEST(Renderer, UnknownGalliumDriverIsRefusedBeforeContextCreation) {
  const World w = formation::render::test::pixel_world();
  const char* old = std::getenv("GALLIUM_DRIVER");
  const std::string saved = old ? old : "";
  ::setenv("GALLIUM_DRIVER", "no_such_driver", 1);
  try {
    Renderer r(w, plain());
    ADD_FAILURE() << "accepted GALLIUM_DRIVER=no_such_driver";
  } catch (const RenderError& e) {
    EXPECT_THAT(e.what(), HasSubstr("GALLIUM_DRIVER='no_such_driver'"));
  }
  ::setenv("GALLIUM_DRIVER", "softpipe", 1);  // OSMesa has it, but without OpenGL 4.5
  try {
    Renderer r(w, plain());
    ADD_FAILURE() << "accepted GALLIUM_DRIVER=softpipe";
  } catch (const RenderError& e) {
    EXPECT_THAT(e.what(), HasSubstr("offers no OpenGL 4.5 core context"));
  }
  ::setenv("GALLIUM_DRIVER", "llvmpipe", 1);  // a driver OSMesa has is accepted
  EXPECT_NO_THROW(Renderer(w, plain()));
  if (old) ::setenv("GALLIUM_DRIVER", saved.c_str(), 1);
  else ::unsetenv("GALLIUM_DRIVER");
}

TEST(Renderer, ReportsItsOpenGlRenderer) {
  const World w = formation::render::test::pixel_world();
  Renderer r(w, plain());
  EXPECT_THAT(r.gl_renderer(), HasSubstr("llvmpipe"));
}

TEST(Renderer, SlotsVirtualBodyAndVirtualObstaclesFromTheOverlay) {
  const World w = formation::render::test::pixel_world();
  Renderer r(w, plain());
  const State s = State::initial(w);
  formation::Reference ref;
  ref.slots = {Vec2(8, 8), Vec2(8, 2)};  // rings of the robots' radius (0.5 m) there
  ref.position = Vec2(16, 8);
  ref.virtual_body = true;
  const std::vector<formation::Obstacle> virtual_discs = {{"v", Vec2(16, 2), 1.0}};
  const Image bare = r.frame(s);
  const Image drawn = r.frame(s, {&ref, &virtual_discs});
  auto purple = [](const std::array<std::uint8_t, 4>& c) { return c[2] > c[1] + 25 && c[0] > c[1] + 10; };
  // On the ring of robot 0's slot, not at its centre (a ring, not a disc).
  EXPECT_TRUE(has_colour(pixel_at(bare, r, {8.45, 8}), 255, 255, 255));
  // The faint ring's stroke lies just inside the slot's radius: some pixel of the last
  // 0.15 m before it is purple, whatever the plot's scale.
  auto ring = [&](const Image& img, const Vec2& centre, const Vec2& dir) {
    for (double d = 0.35; d <= 0.5; d += 0.01)
      if (purple(pixel_at(img, r, Vec2(centre + d * dir)))) return true;
    return false;
  };
  EXPECT_TRUE(ring(drawn, {8, 8}, {1, 0})) << "slot ring";
  EXPECT_TRUE(ring(drawn, {8, 2}, {0, -1})) << "second slot ring";
  EXPECT_FALSE(ring(bare, {8, 8}, {1, 0})) << "no ring without the overlay";
  EXPECT_TRUE(has_colour(pixel_at(drawn, r, {8, 8}), 255, 255, 255)) << "inside the ring";
  // The virtual body's cross, solid.
  EXPECT_TRUE(has_colour(pixel_at(drawn, r, {16, 8}), 110, 60, 160)) << "virtual body";
  EXPECT_TRUE(has_colour(pixel_at(bare, r, {16, 8}), 255, 255, 255));
  // The virtual obstacle: a faint orange disc with an outline.
  const auto inside = pixel_at(drawn, r, {16, 2});
  EXPECT_TRUE(inside[0] > inside[2] + 15) << "virtual obstacle fill";
  EXPECT_TRUE(has_colour(pixel_at(bare, r, {16, 2}), 255, 255, 255));
}

TEST(Renderer, HeatMapIsForApfOnly) {
  const World w = formation::load_world_string(
      "goal: {position: [10, 0]}\nformation: {shape: wedge}\ncontroller: {type: consensus}\n"
      "robots:\n  - {name: L, position: [0, 0], leader: true}\n  - {name: f, position: [-2, 2]}\n");
  RenderOptions o = plain();
  o.heatmap_robot = 0;
  try {
    Renderer r(w, o);
    FAIL() << "no error";
  } catch (const RenderOptionError& e) {
    EXPECT_THAT(e.what(), HasSubstr("controller 'consensus' has no potential to draw"));
  }
}

TEST(Renderer, FaultsShowAsCrossesDashesRingsAndLabels) {
  const World w = formation::render::test::pixel_world();
  const State s = State::initial(w);
  formation::Team team;
  team.member = {1, 1};
  team.count = 2;
  team.leader = 0;
  team.slots.assign(2, Vec2::Zero());
  RenderOptions o = plain(800, 480);
  Renderer r(w, o);
  // The negative control first: with the follower in the formation its centre is blue.
  const Image healthy = r.frame(s, {nullptr, nullptr, &team});
  EXPECT_TRUE(has_colour(pixel_at(healthy, r, {4, 2}), 31, 119, 180));
  // Failed, it is crossed out: the cross's dark grey runs through its centre.
  team.member[1] = 0;
  team.count = 1;
  team.faulted = true;
  const Image failed = r.frame(s, {nullptr, nullptr, &team});
  EXPECT_TRUE(has_colour(pixel_at(failed, r, {4, 2}), 60, 60, 60));
  // A cut link is dashed red between the two robots (at a dash, a quarter of the way).
  team.cut_links = {{0, 1}};
  const Image cut = r.frame(s, {nullptr, nullptr, &team});
  auto reddish = [&](const Image& img) {
    int count = 0;
    for (double y = 2.6; y < 7.4; y += 0.02) {
      const auto c = pixel_at(img, r, {4, y});
      count += c[0] > 150 && c[1] < 130 && c[2] < 130;
    }
    return count;
  };
  EXPECT_GT(reddish(cut), 20);
  EXPECT_EQ(reddish(failed), 0);
  // An event label writes text in the plot's top-left corner, which is blank without it.
  const std::vector<formation::EventRecord> events = {{0, 0.0, "fail", "F", "mode=stop"}};
  const Image labelled = r.frame(s, {nullptr, nullptr, &team, nullptr, &events});
  EXPECT_NE(labelled.rgba, cut.rgba);
  // A goal an event moved is ringed where it is now: the green ring at its tolerance, 0.5 m
  // east of (10, 8), where the frame without the moved goal is blank.
  const Vec2 moved(10, 8);
  const Image ringed = r.frame(s, {nullptr, nullptr, &team, nullptr, nullptr, &moved});
  const double tol = w.goal.tolerance;
  auto greenish = [&](const Image& img) {
    int count = 0;
    for (double dx = tol - 0.1; dx <= tol + 0.1; dx += 0.01) {
      const auto c = pixel_at(img, r, {moved.x() + dx, moved.y()});
      count += c[1] > c[0] + 40 && c[1] > c[2] + 40;
    }
    return count;
  };
  EXPECT_GT(greenish(ringed), 0) << "no ring at the moved goal's tolerance";
  EXPECT_EQ(greenish(cut), 0);
  // And nothing green half-way to the ring: it is a ring, not a filled disc of the stroke's colour.
  const auto inside = pixel_at(ringed, r, {moved.x() + tol / 2, moved.y()});
  EXPECT_FALSE(inside[1] > inside[0] + 40 && inside[1] > inside[2] + 40);
}

TEST(Renderer, SensingRingIsDrawnAtTheRange) {
  World w = formation::render::test::pixel_world();
  w.sensing.assign(2, formation::SensingSpec{});
  w.sensing[0].range = 2.0;  // leader radius 0.5: the ring at 2.5 m from its centre
  RenderOptions o = plain(800, 480);
  const Image without = Renderer(w, o).frame(State::initial(w));
  o.sensing_ring = 0;
  Renderer r(w, o);
  const Image with = r.frame(State::initial(w));
  // On the ring, 45 degrees below the leader's right; the negative control has no ring there.
  const Vec2 on(4 + 2.5 * std::cos(0.7853981633974483), 8 - 2.5 * std::sin(0.7853981633974483));
  const auto a = pixel_at(without, r, on), b = pixel_at(with, r, on);
  EXPECT_TRUE(has_colour(a, 255, 255, 255));
  EXPECT_GT(std::abs(int(a[0]) - int(b[0])) + std::abs(int(a[1]) - int(b[1])), 30);
}

namespace heat {

// Six robots, two of them inside each other's repulsion range, and two rocks near the
// goal, so that the map has attraction, robot and obstacle terms and the goal's.
World crowded_world() {
  return formation::load_world_string(R"(
name: crowded
time: {dt: 0.01, duration: 1}
arena: {min: [0, 0], max: [20, 10]}
goal: {position: [17, 5]}
controller: {type: apf, alpha: 0.05, beta: 0.4, rho0: 1.5, sigma: 1.5, goal_gain: 0.2}
robots:
  - {name: L, position: [6, 5], leader: true}
  - {name: F1, position: [4.5, 6.2]}
  - {name: F2, position: [4.8, 3.6]}
  - {name: F3, position: [3, 5]}
  - {name: F4, position: [8.2, 7.9]}
  - {name: F5, position: [9.2, 7.3], radius: 0.4}
obstacles:
  - {name: rock, position: [12, 5], radius: 1.5}
  - {name: pebble, position: [15, 2.5], radius: 0.5}
)",
                                      "crowded.yaml");
}

// The largest difference between the GPU's map (drawn with `overlay`) and log(1 + U),
// U = want(cell centre), at the cell centres, relative to the map's range (the colour
// scale's span).
template <class Want>
double worst_error(const World& w, const State& s, std::size_t robot, const formation::render::Overlay& overlay,
                   Want&& want_at) {
  RenderOptions o = plain(1280, 640);  // 4 px cells: a tile of 16 cells is about 1.3 m
  o.heatmap_robot = robot;
  Renderer r(w, o);
  const formation::render::HeatMap m = r.heat_map(s, overlay);
  EXPECT_EQ(m.value.size(), static_cast<std::size_t>(m.width) * m.height);
  double lo = INFINITY, hi = -INFINITY, worst = 0;
  std::vector<double> want(m.value.size());
  for (int row = 0; row < m.height; ++row)
    for (int col = 0; col < m.width; ++col) {
      const double v = std::log1p(std::max(0.0, want_at(m.cell(col, row))));
      want[static_cast<std::size_t>(row) * m.width + col] = v;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  for (std::size_t k = 0; k < want.size(); ++k) worst = std::max(worst, std::fabs(m.value[k] - want[k]));
  return worst / (hi - lo);
}

// The same against formation::potential for `reference_robot` in `reference_world`.
double worst_error(const World& w, const State& s, std::size_t robot, std::size_t reference_robot,
                   const World& reference_world) {
  return worst_error(w, s, robot, {}, [&](const Vec2& at) {
    return formation::potential(reference_world, s, reference_robot, at);
  });
}

}  // namespace heat

// The shader evaluates potential_terms.glsl, the terms formation::potential uses: in
// single precision it agrees to 1e-4 of the map's range (the colour scale has 1/256
// steps), for the leader (with its goal term) and for a follower.
TEST(Renderer, HeatMapValuesArePotentialAtEachCell) {
  const World w = heat::crowded_world();
  State s = State::initial(w);
  for (std::size_t robot : {std::size_t{0}, std::size_t{4}})
    EXPECT_LT(heat::worst_error(w, s, robot, robot, w), 1e-4) << "robot " << robot;
  // Moved robots: the map follows the state, not the world's start.
  s.position[1] = Vec2(11, 8);
  s.position[5] = Vec2(13.5, 5.2);
  EXPECT_LT(heat::worst_error(w, s, 0, 0, w), 1e-4);
}

// Rooms (docs/rooms.md): a box, a polygon, a wall and an occupancy map, each one term at
// its nearest point. Cells inside a solid shape are left out (the shape is drawn over
// them, and there the shader measures to the boundary without a sign).
namespace heat {

World room_world(const std::string& extra = "") {
  const std::string dir = ::testing::TempDir();
  std::string cells(6 * 4, '\xff');
  for (int i : {1, 2, 7, 8, 14}) cells[static_cast<std::size_t>(i)] = '\0';
  {
    std::FILE* f = std::fopen((dir + "/heat_map.pgm").c_str(), "wb");
    std::fputs("P5\n6 4\n255\n", f);
    std::fwrite(cells.data(), 1, cells.size(), f);
    std::fclose(f);
  }
  return formation::load_world_string(R"(
name: rooms
time: {dt: 0.01, duration: 1}
arena: {min: [0, 0], max: [20, 10]}
goal: {position: [17, 5]}
controller: {type: apf, alpha: 0.05, beta: 0.4, rho0: 1.5, sigma: 1.5, goal_gain: 0.2, obstacle_range: 1.2}
robots:
  - {name: L, position: [6, 5], leader: true}
  - {name: F1, position: [4.5, 6.2]}
obstacles:
  - {name: crate, position: [12, 5], box: [2, 1], angle: 30}
  - {name: ell, polygon: [[13, 7], [16, 7], [16, 7.6], [13.6, 7.6], [13.6, 9.5], [13, 9.5]]}
  - {name: fence, wall: [[9, 1], [12, 2.5], [15, 1]], thickness: 0.3}
)" + extra + "map: {image: " + dir + "/heat_map.pgm, resolution: 0.5, origin: [2, 1, 0]}\n",
                                      "rooms.yaml");
}

}  // namespace heat

TEST(Renderer, HeatMapAgreesWithPotentialNearEveryShape) {
  const World w = heat::room_world();
  const State s = State::initial(w);
  RenderOptions o = plain(1280, 640);
  o.heatmap_robot = 0;
  Renderer r(w, o);
  const formation::render::HeatMap m = r.heat_map(s, {});
  // Inside a solid shape: left out. Near each shape (within its range): compared.
  auto inside = [&](const Vec2& at) {
    if (w.map->label_at(at) != 0) return true;
    for (const Obstacle& ob : w.obstacles)
      if ((ob.shape == formation::ShapeKind::Box || ob.shape == formation::ShapeKind::Polygon)) {
        // The crossing rule over the outline.
        bool in = false;
        const auto& v = ob.outline;
        for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
          const Vec2 a = ob.position + v[i], b = ob.position + v[j];
          if ((a.y() > at.y()) != (b.y() > at.y()) && at.x() < (b.x() - a.x()) * (at.y() - a.y()) / (b.y() - a.y()) + a.x())
            in = !in;
        }
        if (in) return true;
      }
    return false;
  };
  auto worst = [&](const World& reference) {
    double lo = INFINITY, hi = -INFINITY, err = 0;
    std::size_t compared = 0;
    std::vector<double> want(m.value.size(), NAN);
    for (int row = 0; row < m.height; ++row)
      for (int col = 0; col < m.width; ++col) {
        const Vec2 at = m.cell(col, row);
        if (inside(at)) continue;
        // The barrier's last centimetre is left out too: there single precision holds too
        // few digits of the clearance (as for discs, whose test never lands that close).
        State here = s;
        here.position[0] = at;
        const formation::Clearances gap = formation::clearances_naive(w, here);
        if (gap.robot_obstacle < 0.01 || gap.robot_robot < 0.01) continue;
        ++compared;
        const double v = std::log1p(std::max(0.0, formation::potential(reference, s, 0, at)));
        want[static_cast<std::size_t>(row) * m.width + col] = v;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    std::size_t at = 0;
    for (std::size_t k = 0; k < want.size(); ++k)
      if (!std::isnan(want[k]) && std::fabs(m.value[k] - want[k]) > err) {
        err = std::fabs(m.value[k] - want[k]);
        at = k;
      }
    const Vec2 c = m.cell(static_cast<int>(at % m.width), static_cast<int>(at / m.width));
    std::printf("worst at (%g, %g): map %g, potential %g\n", c.x(), c.y(), m.value[at], want[at]);
    EXPECT_GT(compared, m.value.size() / 2);
    return err / (hi - lo);
  };
  EXPECT_LT(worst(w), 1e-4);
  // The negative control: the fence as two obstacles (two terms where one is meant).
  World split = w;
  Obstacle second = split.obstacles[2];
  split.obstacles[2].capsules.resize(1);
  second.capsules.erase(second.capsules.begin());
  second.name = "fence2";
  split.obstacles.insert(split.obstacles.begin() + 3, second);
  for (std::size_t k = 0; k < split.map->components; ++k) split.obstacles[4 + k].component = k + 1;
  split.map->first_obstacle = 4;
  EXPECT_GT(worst(split), 1e-3);
}

// The comparison can fail: another robot's potential, or a 10% change of one gain,
// differs by far more than the tolerance.
TEST(Renderer, HeatMapComparisonSeesAWrongPotential) {
  const World w = heat::crowded_world();
  const State s = State::initial(w);
  EXPECT_GT(heat::worst_error(w, s, 0, 1, w), 1e-2);
  for (double formation::ControllerParams::*gain :
       {&formation::ControllerParams::robot_attraction, &formation::ControllerParams::robot_repulsion,
        &formation::ControllerParams::obstacle_repulsion, &formation::ControllerParams::goal_gain}) {
    World changed = w;
    changed.controller.*gain *= 1.1;
    EXPECT_GT(heat::worst_error(w, s, 0, 0, changed), 1e-3);
  }
}

// After faults and events: robot 2 removed, robot 3 stopped (a body, not a member),
// robot 1 leading, the goal moved. The map follows that team and goal, as apf's commands
// do, and not the world's start; then the same with a virtual leader.
TEST(Renderer, HeatMapFollowsTheTeamAndGoalThatEventsLeave) {
  const World w = heat::crowded_world();
  State s = State::initial(w);
  s.present.assign(w.robots.size(), 1);
  s.present[2] = 0;
  formation::Team team;
  team.member.assign(w.robots.size(), 1);
  team.member[2] = team.member[3] = 0;
  team.mode.assign(w.robots.size(), formation::FailMode::Stop);
  team.count = w.robots.size() - 2;
  team.leader = 1;
  team.faulted = true;
  const Vec2 goal(4, 9);
  formation::render::Overlay o;
  o.team = &team;
  o.goal = &goal;
  for (std::size_t robot : {std::size_t{1}, std::size_t{4}}) {
    EXPECT_LT(heat::worst_error(w, s, robot, o, [&](const Vec2& at) {
      return formation::potential(w, s, team, goal, robot, at);
    }), 1e-4) << "robot " << robot;
    // The world's start (all members, robot 0 leading, the first goal) is another map.
    EXPECT_GT(heat::worst_error(w, s, robot, o, [&](const Vec2& at) { return formation::potential(w, s, robot, at); }),
              1e-3) << "robot " << robot;
  }
  team.virtual_leader = true;
  team.virtual_position = Vec2(6, 2);
  EXPECT_LT(heat::worst_error(w, s, 4, o, [&](const Vec2& at) { return formation::potential(w, s, team, goal, 4, at); }),
            1e-4);
  formation::Team without = team;
  without.virtual_leader = false;
  EXPECT_GT(heat::worst_error(w, s, 4, o, [&](const Vec2& at) { return formation::potential(w, s, without, goal, 4, at); }),
            1e-3);
}

// A stall's escape discs, which the overlay carries, repel as in the controller's
// avoidance: the map adds their barrier, and without them it is another map.
TEST(Renderer, HeatMapHasTheEscapeDiscsOfAStall) {
  const World w = heat::crowded_world();
  const State s = State::initial(w);
  Obstacle a, b;
  a.position = Vec2(7.5, 4.2);
  a.radius = 0.4;
  b.position = Vec2(10, 8);
  b.radius = 0.8;
  const std::vector<Obstacle> escapes{a, b};
  formation::render::Overlay o;
  o.virtual_obstacles = &escapes;
  const formation::Team whole = formation::Team::whole(w.robots.size(), w.leader);
  for (std::size_t robot : {std::size_t{0}, std::size_t{4}}) {
    EXPECT_LT(heat::worst_error(w, s, robot, o, [&](const Vec2& at) {
      return formation::potential(w, s, whole, w.goal.position, robot, at, escapes);
    }), 1e-4) << "robot " << robot;
    EXPECT_GT(heat::worst_error(w, s, robot, o, [&](const Vec2& at) { return formation::potential(w, s, robot, at); }),
              1e-3) << "robot " << robot;
  }
}

TEST(Renderer, HeatMapValuesNeedAHeatMapRobot) {
  const World w = heat::crowded_world();
  Renderer r(w, plain());
  EXPECT_THROW(r.heat_map(State::initial(w)), RenderOptionError);
}
