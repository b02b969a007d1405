#include <formation/render/frame_sequence.hpp>
#include <formation/render/record.hpp>
#include <formation/render/renderer.hpp>
#include <formation/world_loader.hpp>

#include "test_worlds.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;
using formation::State;
using formation::Vec2;
using formation::World;
using formation::render::FrameOutput;
using formation::render::Image;
using formation::render::Renderer;
using formation::render::RenderOptions;
using formation::render::test::entries;
using formation::render::test::fresh;
using testing::HasSubstr;

namespace {

// How far two pictures differ: the share of pixels off by more than 32 in a channel,
// and the mean absolute difference over all channels.
struct Diff {
  double share_off = 1, mean = 255;
};
Diff compare(const Image& a, const Image& b) {
  Diff d;
  if (a.width != b.width || a.height != b.height) return d;
  std::size_t off = 0;
  double sum = 0;
  for (std::size_t p = 0; p < a.rgba.size(); p += 4) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int e = std::abs(a.rgba[p + c] - b.rgba[p + c]);
      worst = std::max(worst, e);
      sum += e;
    }
    off += worst > 32;
  }
  d.share_off = static_cast<double>(off) / (a.rgba.size() / 4);
  d.mean = sum / (a.rgba.size() / 4 * 3);
  return d;
}
bool within_tolerance(const Diff& d) { return d.share_off <= 0.002 && d.mean <= 0.5; }

// Synthetic states, no simulation: the golden images change only when drawing does.
std::vector<State> path(const World& w, double shift = 0) {
  std::vector<State> out;
  for (int k = 0; k <= 40; ++k) {
    State s = State::initial(w);
    s.step = k;
    s.time = k * 0.25;
    const double t = k / 40.0;
    s.position[0] = Vec2(4 + 12 * t + shift, 8 - 3 * t * t);
    s.position[1] = Vec2(4 + 10 * t, 2 + 2.5 * std::sin(3 * t));
    out.push_back(s);
  }
  return out;
}

RenderOptions golden_options() {
  RenderOptions o;
  o.width = 320;
  o.height = 200;
  o.names = true;
  return o;
}

Image golden_frame(const World& w, double shift = 0) {
  Renderer r(w, golden_options());
  const auto states = path(w, shift);
  for (const State& s : states) r.trace(s);
  return r.frame(states.back());
}

Image golden_figure(const World& w) {
  Renderer r(w, golden_options());
  const auto states = path(w);
  for (const State& s : states) r.trace(s);
  return r.figure({states[0], states[20], states[40]});
}

// Compares with tests/render/golden/NAME; FORMATION_UPDATE_GOLDEN=1 rewrites it instead.
void expect_matches_golden(const Image& img, const std::string& name) {
  const fs::path golden = fs::path(FORMATION_GOLDEN_DIR) / name;
  if (const char* u = std::getenv("FORMATION_UPDATE_GOLDEN"); u && std::string(u) == "1") {
    formation::render::PngOptions o;
    o.compression = 9;
    formation::render::write_png(golden.string(), img, o);
    std::printf("rewrote %s\n", golden.c_str());
    return;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing; run with FORMATION_UPDATE_GOLDEN=1 to make it";
  const Diff d = compare(img, formation::render::read_png(golden.string()));
  EXPECT_TRUE(within_tolerance(d)) << name << ": " << d.share_off * 100 << "% of pixels off, mean difference "
                                   << d.mean << "; if the change is intended, rerun with FORMATION_UPDATE_GOLDEN=1";
  if (!within_tolerance(d)) {
    const fs::path actual = fs::temp_directory_path() / ("actual_" + name);
    formation::render::write_png(actual.string(), img);
    std::printf("the picture drawn now is %s\n", actual.c_str());
  }
}

}  // namespace

TEST(Golden, FrameMatches) {
  expect_matches_golden(golden_frame(formation::render::test::pixel_world()), "frame.png");
}

TEST(Golden, FigureMatches) {
  expect_matches_golden(golden_figure(formation::render::test::pixel_world()), "figure.png");
}

TEST(Golden, ToleranceCatchesAHalfMetreShift) {
  const World w = formation::render::test::pixel_world();
  const Image a = golden_frame(w), b = golden_frame(w, 0.5);
  EXPECT_TRUE(within_tolerance(compare(a, a)));
  EXPECT_FALSE(within_tolerance(compare(a, b))) << "the comparison could never fail";
}

TEST(RunRecorded, FrameCountIsStepsOverKPlusTheLast) {
  const World w = formation::render::test::pixel_world();  // 100 steps
  for (auto [every, expected] : {std::pair{25, 5}, std::pair{30, 5}, std::pair{1, 101}, std::pair{100, 2},
                                 std::pair{1000, 2}}) {
    const fs::path d = fresh("count_" + std::to_string(every));
    FrameOutput out;
    out.frames_dir = d.string();
    out.every = every;
    out.render.width = 64;
    out.render.height = 48;
    const auto rec = formation::render::run_recorded(w, {}, out);
    EXPECT_EQ(rec.frames, expected) << "every " << every;
    auto names = entries(d);
    ASSERT_EQ(names.back(), "frames.csv");
    names.pop_back();
    ASSERT_EQ(static_cast<int>(names.size()), expected) << "every " << every;
    for (int k = 0; k < expected; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%06d.png", k);
      EXPECT_EQ(names[k], name);
      const Image img = formation::render::read_png((d / name).string());
      EXPECT_EQ(img.width, 64);
      EXPECT_EQ(img.height, 48);
    }
  }
}

TEST(RunRecorded, FramesCsvSaysWhichStateEachFrameShows) {
  const World w = formation::render::test::pixel_world();  // 100 steps of 0.01 s
  const fs::path d = fresh("index");
  FrameOutput out;
  out.frames_dir = d.string();
  out.every = 30;
  out.render.width = 32;
  out.render.height = 32;
  formation::render::run_recorded(w, {}, out);
  std::ifstream in(d / "frames.csv");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "frame,step,t\n0,0,0\n1,30,0.3\n2,60,0.6\n3,90,0.9\n4,100,1\n");
}

TEST(RunRecorded, DefaultKIsTheWorldsRecordEvery) {
  World w = formation::render::test::pixel_world();
  w.record_every = 50;
  FrameOutput out;
  out.frames_dir = fresh("default_k").string();
  out.render.width = 32;
  out.render.height = 32;
  EXPECT_EQ(formation::render::run_recorded(w, {}, out).frames, 3);
}

TEST(RunRecorded, InterruptedRunLeavesNoFrames) {
  const World w = formation::render::test::pixel_world();
  const fs::path root = fresh("interrupted");
  FrameOutput out;
  out.frames_dir = (root / "frames").string();
  out.every = 1;
  out.render.width = 32;
  out.render.height = 32;
  formation::RunOptions run;
  int steps = 0;
  run.cancelled = [&steps] { return ++steps == 40; };
  EXPECT_THROW(formation::render::run_recorded(w, run, out), formation::RunCancelled);
  EXPECT_FALSE(fs::exists(root));

  // Frames and a video inside the run's --out folder: all of it goes.
  run.out_dir = (root / "out").string();
  out.frames_dir = (root / "out" / "frames").string();
  if (!formation::render::find_ffmpeg().empty()) out.video_path = (root / "out" / "run.mp4").string();
  steps = 0;
  EXPECT_THROW(formation::render::run_recorded(w, run, out), formation::RunCancelled);
  EXPECT_FALSE(fs::exists(root / "out"));
}

TEST(RunFigure, DrawsTheRequestedTimesAndRejectsOthers) {
  const World w = formation::render::test::pixel_world();
  RenderOptions o;
  o.width = 200;
  o.height = 120;
  formation::Summary s;
  const Image img = formation::render::run_figure(w, {0, 0.5}, o, {}, &s);
  EXPECT_EQ(img.width, 200);
  EXPECT_EQ(s.steps, 100);
  try {
    formation::render::run_figure(w, {0, 5}, o);
    FAIL() << "accepted a time after the end";
  } catch (const formation::render::RenderOptionError& e) {
    EXPECT_THAT(e.what(), HasSubstr("outside the run"));
  }
  EXPECT_THROW(formation::render::run_figure(w, {-1}, o), formation::render::RenderOptionError);
}

TEST(RunFigure, DefaultTimesSpanTheRunUpToTheGoal) {
  World w = formation::render::test::pixel_world();
  w.goal.position = Vec2(6, 8);  // two metres ahead of the leader: reached early
  w.goal.tolerance = 1.5;
  w.controller.goal_gain = 2;
  RenderOptions o;
  o.width = 200;
  o.height = 120;
  o.legend = false;
  formation::Summary s;
  std::vector<double> drawn;
  formation::render::run_figure(w, {}, o, {}, &s, &drawn);
  ASSERT_TRUE(s.time_to_goal.has_value());
  EXPECT_LT(*s.time_to_goal, 1.0) << "reached well before the end of the run";
  // Five states, from the start to the arrival, a quarter of the way apart.
  ASSERT_EQ(drawn.size(), 5u);
  for (int k = 0; k <= 4; ++k) EXPECT_NEAR(drawn[k], *s.time_to_goal * k / 4, 0.0051) << k;
  EXPECT_EQ(drawn.front(), 0);
  EXPECT_DOUBLE_EQ(drawn.back(), *s.time_to_goal);

  std::vector<double> asked;
  formation::render::run_figure(w, {0, 0.5}, o, {}, nullptr, &asked);
  EXPECT_THAT(asked, testing::ElementsAre(0, 0.5));
}

// A team that arrives stretched: consensus_comm_range's leader reaches the goal at
// t = 53.1 s, and the shape is formed again only at t = 72 s. The default times run on to
// the re-forming, so the last one shows the shape formed at the goal.
TEST(RunFigure, DefaultTimesRunOnToTheReformingAtTheGoal) {
  const World w = formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/strategies/consensus_comm_range.yaml");
  RenderOptions o;
  o.width = 320;
  o.height = 200;
  o.legend = false;
  formation::Summary s;
  std::vector<double> drawn;
  formation::render::run_figure(w, {}, o, {}, &s, &drawn);
  ASSERT_TRUE(s.time_to_goal.has_value());
  EXPECT_NEAR(*s.time_to_goal, 53.11, 0.01);
  ASSERT_EQ(drawn.size(), 5u);
  // The nearest of the states kept (about 200 over the run) to t = 72 s.
  EXPECT_NEAR(drawn.back(), 72.0, w.time.duration / 200 + 1e-9);
  EXPECT_GT(drawn.back(), *s.time_to_goal + 10);
}

TEST(RunFigure, SafetyCorrectionsAreDrawnAsArrows) {
  // Two robots driven head-on (apf, no repulsion) under cbf: at t = 2.5 s the filter
  // brakes both, and --corrections draws the arrows in their orange. Without the option
  // (and without a filter: the negative controls) no pixel is that orange.
  const std::string text =
      "time: {dt: 0.02, duration: 4}\ngoal: {position: [8, 0]}\n"
      "controller: {type: apf, alpha: 0.3, beta: 0, goal_gain: 0.5, max_accel: 2, max_speed: 1.5}\n"
      "robots:\n  - {name: a, position: [0, 0], leader: true}\n  - {name: b, position: [6, 0.05]}\n";
  auto orange = [](const Image& img) {
    int n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const auto p = img.at(x, y);
        n += p[0] > 200 && p[1] > 90 && p[1] < 150 && p[2] < 40;
      }
    return n;
  };
  RenderOptions o;
  o.width = 640;
  o.height = 400;
  o.corrections = true;
  formation::Summary s;
  const World filtered = formation::load_world_string(text + "safety: {type: cbf}\n", "c.yaml");
  const Image with = formation::render::run_figure(filtered, {0, 2.5}, o, {}, &s);
  ASSERT_TRUE(s.safety);
  EXPECT_GT(s.safety->interventions, 0);
  EXPECT_GT(orange(with), 20);
  o.corrections = false;
  EXPECT_EQ(orange(formation::render::run_figure(filtered, {0, 2.5}, o)), 0);
  o.corrections = true;
  EXPECT_EQ(orange(formation::render::run_figure(formation::load_world_string(text, "n.yaml"), {0, 2.5}, o)), 0);
}
