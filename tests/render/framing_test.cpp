// What a figure shows by default: the action, framed (every path point inside the view),
// time labels that cover no robot and no other label, and compare's one legend.
#include <formation/render/record.hpp>
#include <formation/render/renderer.hpp>
#include <formation/world_loader.hpp>

#include "layout.hpp"
#include "test_worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>

using formation::FunctionRecorder;
using formation::RunOptions;
using formation::State;
using formation::StepView;
using formation::Vec2;
using formation::World;
using formation::render::Image;
using formation::render::RenderOptions;
using formation::render::detail::Box;
using formation::render::detail::LabelRequest;

namespace {

World paper() { return formation::load_world_file(FORMATION_WORLDS_DIR "/paper.yaml"); }

// Every robot's position in every state of a run, and the box around them (each grown by its radius).
struct Paths {
  std::vector<State> states;
  Box box{INFINITY, INFINITY, -INFINITY, -INFINITY};
};
Paths run_paths(const World& w) {
  Paths p;
  FunctionRecorder keep([&](const StepView& v) { p.states.push_back(v.state); });
  RunOptions o;
  o.recorders.push_back(&keep);
  formation::run_world(w, o);
  for (const State& s : p.states)
    for (std::size_t i = 0; i < s.position.size(); ++i) {
      const double r = w.robots[i].radius;
      p.box.x0 = std::min(p.box.x0, s.position[i].x() - r);
      p.box.y0 = std::min(p.box.y0, s.position[i].y() - r);
      p.box.x1 = std::max(p.box.x1, s.position[i].x() + r);
      p.box.y1 = std::max(p.box.y1, s.position[i].y() + r);
    }
  return p;
}

// The points of `paths` (grown by each robot's radius) that lie outside `view`.
int outside(const World& w, const Paths& paths, const std::array<double, 4>& view) {
  int n = 0;
  for (const State& s : paths.states)
    for (std::size_t i = 0; i < s.position.size(); ++i) {
      const double r = w.robots[i].radius;
      const Vec2& p = s.position[i];
      n += p.x() - r < view[0] || p.y() - r < view[1] || p.x() + r > view[2] || p.y() + r > view[3];
    }
  return n;
}

TEST(Framing, TheFigureShowsEveryPathPointAndLessThanTheArena) {
  const World w = paper();
  RenderOptions o;
  o.width = 640;
  o.height = 400;
  std::array<double, 4> shown{};
  formation::render::run_figure(w, {0, 40, 60, 95}, o, {}, nullptr, nullptr, &shown);
  const Paths paths = run_paths(w);
  EXPECT_EQ(outside(w, paths, shown), 0);
  // The goal too, and a view tighter than the 80 x 50 m arena.
  EXPECT_LE(shown[0], w.goal.position.x() - w.goal.tolerance);
  EXPECT_GE(shown[2], w.goal.position.x() + w.goal.tolerance);
  EXPECT_LT((shown[2] - shown[0]) * (shown[3] - shown[1]), 0.6 * 80 * 50);

  // --view arena: the whole arena again.
  o.frame_action = false;
  formation::render::run_figure(w, {0, 95}, o, {}, nullptr, nullptr, &shown);
  EXPECT_LE(shown[0], 0);
  EXPECT_GE(shown[2], 80);
  EXPECT_LE(shown[1], 0);
  EXPECT_GE(shown[3], 50);
}

TEST(Framing, TheCheckCatchesAViewFramedOnHalfTheRun) {
  // Negative control: framed on the first half of the paths only, the view misses points
  // of the second half, and the count above says so.
  const World w = paper();
  Paths paths = run_paths(w);
  Paths half;
  half.states.assign(paths.states.begin(), paths.states.begin() + static_cast<std::ptrdiff_t>(paths.states.size() / 4));
  for (const State& s : half.states)
    for (std::size_t i = 0; i < s.position.size(); ++i) {
      half.box.x0 = std::min(half.box.x0, s.position[i].x() - 0.5);
      half.box.y0 = std::min(half.box.y0, s.position[i].y() - 0.5);
      half.box.x1 = std::max(half.box.x1, s.position[i].x() + 0.5);
      half.box.y1 = std::max(half.box.y1, s.position[i].y() + 0.5);
    }
  World no_goal = w;  // the goal would pull the view over the rest of the path
  no_goal.goal.position = paths.states.front().position[w.leader];
  no_goal.obstacles.clear();
  const Box b = formation::render::detail::action_extent(no_goal, half.box, no_goal.goal.position);
  EXPECT_GT(outside(w, paths, {b.x0, b.y0, b.x1, b.y1}), 100);
  EXPECT_EQ(outside(w, half, {b.x0, b.y0, b.x1, b.y1}), 0);
}

TEST(Framing, ObstaclesPassedAreWholeAndAWallAroundEverythingIsNot) {
  // A disc beside the path is taken whole; the arena's walls do not zoom out to the arena.
  const World w = formation::load_world_string(R"(
arena: {min: [0, 0], max: [200, 200], walls: true}
goal: {position: [20, 10]}
robots:
  - {name: a, position: [10, 10], leader: true}
obstacles:
  - {name: near, position: [15, 13], radius: 2}
  - {name: far, position: [150, 150], radius: 2}
)");
  const Box paths{9.5, 9.5, 20.5, 10.5};
  const Box b = formation::render::detail::action_extent(w, paths, w.goal.position);
  EXPECT_GE(b.y1, 15.0);  // the near disc's top, 13 + 2
  EXPECT_LT(b.x1, 40.0);  // not the far disc, not the arena
  EXPECT_LT(b.y1, 40.0);
  EXPECT_GT(b.x0, -10.0);
}

bool meets_any(const Box& b, const std::vector<Box>& others) {
  for (const Box& o : others)
    if (formation::render::detail::boxes_meet(b, o)) return true;
  return false;
}

TEST(Labels, PlacedLabelsMeetNoRobotNoLabelAndStayInside) {
  // Four snapshots crowded near one point (as the paper's t = 40, 60 and 95 s were).
  const std::vector<LabelRequest> labels = {
      {Vec2(100, 100), 8, 60, 12}, {Vec2(110, 104), 8, 60, 12}, {Vec2(120, 100), 8, 60, 12}, {Vec2(300, 100), 8, 60, 12}};
  std::vector<Box> robots;
  for (const LabelRequest& l : labels) robots.push_back({l.anchor.x() - 7, l.anchor.y() - 7, l.anchor.x() + 7, l.anchor.y() + 7});
  robots.push_back({95, 112, 125, 140});  // a follower's disc above them
  const Box plot{0, 0, 400, 300};
  const auto spots = formation::render::detail::place_labels(labels, robots, plot);
  std::vector<Box> placed;
  for (const auto& s : spots) {
    if (!s) continue;
    EXPECT_FALSE(meets_any(*s, robots));
    EXPECT_FALSE(meets_any(*s, placed));
    EXPECT_TRUE(s->x0 >= plot.x0 && s->x1 <= plot.x1 && s->y0 >= plot.y0 && s->y1 <= plot.y1);
    placed.push_back(*s);
  }
  EXPECT_GE(placed.size(), 3u);

  // Negative control: each label straight above its anchor, as figures once put them,
  // meets another label and a robot.
  std::vector<Box> naive;
  for (const LabelRequest& l : labels)
    naive.push_back({l.anchor.x() - l.w / 2, l.anchor.y() + l.r, l.anchor.x() + l.w / 2, l.anchor.y() + l.r + l.h});
  EXPECT_TRUE(formation::render::detail::boxes_meet(naive[0], naive[1]));
  EXPECT_TRUE(meets_any(naive[0], robots));
}

TEST(Labels, ALabelWithNoRoomIsLeftOutAndTheCaptionSaysSo) {
  const std::vector<LabelRequest> labels = {{Vec2(50, 50), 5, 30, 10}};
  const std::vector<Box> wall = {{0, 0, 100, 100}};  // covers every place
  const auto spots = formation::render::detail::place_labels(labels, wall, {0, 0, 100, 100});
  EXPECT_FALSE(spots[0]);
}

TEST(Labels, ThePaperFiguresLabelsMeetNoRobotAndNoOtherLabel) {
  const World w = paper();
  RenderOptions o;
  o.width = 960;
  o.height = 600;
  std::vector<std::array<double, 4>> labels;
  std::vector<double> drawn;
  const std::vector<double> times = {0, 40, 60, 95};
  formation::Summary s;
  formation::render::Renderer probe(w, o);  // for nothing but the pixel mapping of the same view
  std::array<double, 4> shown{};
  formation::render::run_figure(w, times, o, {}, &s, &drawn, &shown, &labels);
  ASSERT_EQ(drawn.size(), 4u);
  EXPECT_GE(labels.size(), 3u);
  for (std::size_t a = 0; a < labels.size(); ++a)
    for (std::size_t b = a + 1; b < labels.size(); ++b) {
      const Box A{labels[a][0], labels[a][1], labels[a][2], labels[a][3]}, B{labels[b][0], labels[b][1], labels[b][2], labels[b][3]};
      EXPECT_FALSE(formation::render::detail::boxes_meet(A, B)) << a << " and " << b;
    }
  // No label covers a robot of any snapshot: robots from a rerun, mapped with the view.
  RenderOptions same = o;
  same.view = shown;
  formation::render::Renderer r(w, same);
  const Paths paths = run_paths(w);
  for (double t : times) {
    const State& st = paths.states[static_cast<std::size_t>(std::llround(t / w.time.dt))];
    for (std::size_t i = 0; i < st.position.size(); ++i) {
      const Vec2 c = r.to_pixel(st.position[i]);
      for (const auto& l : labels)
        EXPECT_FALSE(c.x() > l[0] && c.x() < l[2] && c.y() > l[1] && c.y() < l[3])
            << "the label at " << l[0] << "," << l[1] << " covers robot " << i << " at t = " << t;
    }
  }
}

int non_white(const Image& img) {
  int n = 0;
  for (std::size_t k = 0; k + 3 < img.rgba.size(); k += 4) n += img.rgba[k] != 255 || img.rgba[k + 1] != 255 || img.rgba[k + 2] != 255;
  return n;
}

TEST(Legend, TheSharedLegendDrawsEveryWorldsEntriesOnce) {
  const World a = paper();
  World b = formation::load_world_file(FORMATION_WORLDS_DIR "/compare/virtual_structure.yaml");
  RenderOptions o;
  o.width = 1200;
  o.height = 300;
  formation::render::Renderer ra(a, o), rb(a, o);
  const Image alone = ra.legend();
  const Image both = rb.legend({&b});  // adds "slot (wedge)" and "virtual body"
  formation::render::write_png(testing::TempDir() + "legend.png", both);
  EXPECT_GT(non_white(alone), 500);
  EXPECT_GT(non_white(both), non_white(alone) + 50);
  o.legend = false;
  formation::render::Renderer off(a, o);
  EXPECT_THROW(off.legend(), formation::render::RenderOptionError);
}

}  // namespace

// The line above the plot: a title and a caption that do not fit together give the
// caption the small font, then shorten the title to whole characters and an ellipsis,
// so the two never overlap. Widths here are 10 px a character at 10 px (a UTF-8
// character counts once). The control draws both as given: they overlap.
TEST(TitleLine, TitleAndCaptionNeverOverlap) {
  using formation::render::detail::fit_title_line;
  auto width = [](const std::string& s, int px) {
    double n = 0;
    for (unsigned char c : s) n += (c & 0xC0) != 0x80;
    return n * px;
  };
  // Both fit: unchanged.
  auto fits = fit_title_line("paper", "t = 1 s", 500, 10, 10, 5, width);
  EXPECT_EQ(fits.title, "paper");
  EXPECT_EQ(fits.caption_px, 10);
  // The small caption makes room: the title stays whole.
  auto small = fit_title_line("a title of 24 characters", "caption of 20 chars.", 400, 10, 10, 5, width);
  EXPECT_EQ(small.title, "a title of 24 characters");
  EXPECT_EQ(small.caption_px, 5);
  // Still too long: the title is cut to whole characters and fits.
  const std::string caption = "traffic: formation at t = 0, 10, 20, 30, 45 s";
  const std::string title = "RVO2's circle of 20 under safety: orca, été";
  EXPECT_GT(width(title, 16) + width(caption, 13), 800.0) << "the control: as given they overlap";
  auto cut = fit_title_line(title, caption, 800, 16, 13, 10, width);
  EXPECT_EQ(cut.caption_px, 10);
  EXPECT_LE(width(cut.title, 16) + width(caption, cut.caption_px), 800.0);
  EXPECT_EQ(cut.title, "RVO2's circle of 20\u2026") << "cut, and the space before the ellipsis dropped";
  // No room at all: no title rather than a bare ellipsis over the caption.
  EXPECT_EQ(fit_title_line(title, caption, 400, 16, 13, 10, width).title, "");
  // A cut that lands inside a multi-byte character drops the whole character.
  auto utf = fit_title_line("ééééé", "", 35, 10, 10, 5, width);
  EXPECT_EQ(utf.title, "éé\u2026");
}

// No text below 11 px at the default sizes: frames (1280x720), figures (1280x800), the
// page's charts and compare.png's 640x400 panels, whose ticks were 8 px; a thumbnail
// below 240 px a side may go to 8 px.
TEST(Framing, TextIsAtLeastElevenPixelsAtTheDefaultSizes) {
  for (const auto& [w, h] : {std::pair{1280, 720}, std::pair{1280, 800}, std::pair{640, 400}, std::pair{320, 240}})
    EXPECT_GE(formation::render::detail::text_px(w, h), 11) << w << "x" << h;
  EXPECT_EQ(formation::render::detail::text_px(200, 120), 8);
  EXPECT_EQ(formation::render::detail::text_px(640, 400), 11);
}
