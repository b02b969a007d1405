#include "layout.hpp"

#include "test_worlds.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

using namespace formation::render::detail;
using testing::ElementsAre;

TEST(Layout, TicksAreMultiplesOfOneTwoFive) {
  double step = 0;
  EXPECT_THAT(ticks(0, 80, 8, &step), ElementsAre(0, 10, 20, 30, 40, 50, 60, 70, 80));
  EXPECT_EQ(step, 10);
  EXPECT_THAT(ticks(-3.2, 83.2, 5, &step), ElementsAre(0, 20, 40, 60, 80));
  EXPECT_THAT(ticks(0.1, 1.05, 4, &step), ElementsAre(0.5, 1.0));
  EXPECT_DOUBLE_EQ(step, 0.5);
}

TEST(Layout, TickLabelsCarryTheDecimalsTheStepNeeds) {
  EXPECT_EQ(tick_label(10, 10), "10");
  EXPECT_EQ(tick_label(2.5, 0.5), "2.5");
  EXPECT_EQ(tick_label(0.25, 0.05), "0.25");
  EXPECT_EQ(tick_label(-1e-17, 0.5), "0.0");
}

TEST(Layout, ExtentHoldsArenaBodiesGoalAndInfluenceRanges) {
  // The arena sets the left (0), bottom (0) and top (10); the rock's influence range,
  // radius 0.5 + obstacle_range 2 from x = 19.5, reaches x = 22 past the arena's right
  // edge at 20. Then 4% of each side is added.
  const formation::World w = formation::load_world_string(R"(
time: {dt: 0.01, duration: 1}
arena: {min: [0, 0], max: [20, 10]}
controller: {obstacle_range: 2}
goal: {position: [18, 5]}
robots:
  - {name: L, position: [4, 8], leader: true}
obstacles:
  - {name: rock, position: [19.5, 5], radius: 0.5}
)");
  const Box b = world_extent(w);
  EXPECT_DOUBLE_EQ(b.x0, 0 - 0.04 * 22);
  EXPECT_DOUBLE_EQ(b.x1, 22 + 0.04 * 22);
  EXPECT_DOUBLE_EQ(b.y0, 0 - 0.04 * 10);
  EXPECT_DOUBLE_EQ(b.y1, 10 + 0.04 * 10);
  // Without an arena, a robot and the goal set it: the robot's disc on the left, the goal's
  // tolerance disc on the right.
  const formation::World open = formation::load_world_string(R"(
time: {dt: 0.01, duration: 1}
goal: {position: [30, 2], tolerance: 1}
robots:
  - {name: L, position: [-5, 0], radius: 0.5, leader: true}
)");
  const Box o = world_extent(open);
  EXPECT_DOUBLE_EQ(o.x0, -5.5 - 0.04 * 36.5);
  EXPECT_DOUBLE_EQ(o.x1, 31 + 0.04 * 36.5);
  EXPECT_DOUBLE_EQ(o.y0, -0.5 - 0.04 * 3.5);
  EXPECT_DOUBLE_EQ(o.y1, 3 + 0.04 * 3.5);
}

TEST(Layout, ScaleIsEqualOnBothAxesAndThePlotFits) {
  const formation::World w = formation::render::test::pixel_world();
  LegendSize g;
  g.entry_w = {60, 80, 70};
  g.line = 14;
  g.pad = 5;
  g.spacing = 8;
  const Layout L = make_layout(w, 800, 400, [](const std::string& s, int px) { return 0.6 * px * s.size(); }, g);
  EXPECT_NEAR(L.plot.w() / L.world.w(), L.scale, 1e-9);
  EXPECT_NEAR(L.plot.h() / L.world.h(), L.scale, 1e-9);
  EXPECT_GE(L.plot.x0, 0);
  EXPECT_LE(L.plot.x1, 800);
  EXPECT_GE(L.plot.y0, 0);
  EXPECT_LE(L.plot.y1, 400);
  EXPECT_LE(L.legend.x1, 800);
  ASSERT_EQ(L.legend_entry.size(), 3u);
}

TEST(Layout, LegendStaysOffThePlotWhenThereIsRoom) {
  const formation::World w = formation::render::test::pixel_world();  // 20 m x 10 m
  LegendSize g;
  g.entry_w = {60.3, 80.7, 70.1, 50.9, 33.3, 41.7, 90.1};
  g.line = 14;
  g.pad = 5;
  g.spacing = 8;
  auto measure = [](const std::string& s, int px) { return 0.6 * px * s.size(); };
  auto overlaps = [](const Box& a, const Box& b) { return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1; };
  // Tall picture of a wide world: room below. Square-ish: room at the right.
  for (auto [width, height] : {std::pair{400, 400}, std::pair{320, 200}, std::pair{1280, 400}}) {
    const Layout L = make_layout(w, width, height, measure, g);
    EXPECT_NE(L.legend_place, LegendPlace::Inside) << width << "x" << height;
    EXPECT_FALSE(overlaps(L.legend, L.plot)) << width << "x" << height;
    EXPECT_GE(L.legend.x0, 0);
    EXPECT_GE(L.legend.y0, 0);
    EXPECT_LE(L.legend.x1, width);
    ASSERT_EQ(L.legend_entry.size(), g.entry_w.size());
    for (std::size_t k = 0; k < g.entry_w.size(); ++k) {  // every entry inside the box
      EXPECT_GE(L.legend_entry[k].x(), L.legend.x0);
      EXPECT_LE(L.legend_entry[k].x() + g.entry_w[k], L.legend.x1 + 0.5);
      EXPECT_GT(L.legend_entry[k].y(), L.legend.y0);
      EXPECT_LT(L.legend_entry[k].y(), L.legend.y1);
    }
  }
}
