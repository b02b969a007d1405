#pragma once
// Where things go in a picture: the plot rectangle, the world-to-pixel scale (equal
// on both axes, as in the paper's figures), the ticks. Pure arithmetic, no GL.
#include <formation/world.hpp>

#include <functional>
#include <string>
#include <vector>

namespace formation::render::detail {

// Axis-aligned box, world metres or pixels.
struct Box {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double w() const { return x1 - x0; }
  double h() const { return y1 - y0; }
};

// The part of the plane a picture of `world` shows: the arena (if any), every body,
// the goal and its tolerance, and each obstacle's influence range, padded by 4%.
Box world_extent(const World& world);

// Tick positions: multiples of a 1-2-5 step in [lo, hi], about `count` of them.
std::vector<double> ticks(double lo, double hi, int count, double* step = nullptr);
// A tick value with as many decimals as the step needs ("-2.5", "10").
std::string tick_label(double v, double step);

// The size of tick labels and legend text for a picture, px: 1/48 of its shorter side.
int text_px(int width, int height);

// The legend's entries as the layout needs them: each entry's width (symbol and text),
// the height of a line, the padding inside the box.
struct LegendSize {
  std::vector<double> entry_w;  // px; empty: no legend
  double line = 0, pad = 0, spacing = 0;  // px
};

enum class LegendPlace { None, Right, Below, Inside };

struct Layout {
  int width = 0, height = 0;  // px
  int tick_px = 0, title_px = 0, small_px = 0;  // font sizes
  double tick_len = 0;  // px, outward ticks
  double gap = 0;       // px, between the plot, its labels and the legend
  Box world;          // m, shown
  Box plot;           // px, GL convention: origin at the bottom left, y up
  double scale = 0;   // px per m
  LegendPlace legend_place = LegendPlace::None;
  Box legend;                     // px, the legend's box
  std::vector<Vec2> legend_entry;  // px, left end of each entry's middle line
  std::vector<double> xticks, yticks;
  double xstep = 0, ystep = 0;

  double px_x(double x) const { return plot.x0 + (x - world.x0) * scale; }
  double px_y(double y) const { return plot.y0 + (y - world.y0) * scale; }
};

// `text_width(text, px)` measures a string; `view` (m) replaces world_extent() when given. The legend goes right of the plot or in rows
// below it, whichever leaves the larger plot, and inside the plot's top right corner
// only when both would shrink the plot below 70% of its size.
Layout make_layout(const World& world, int width, int height,
                   const std::function<double(const std::string&, int)>& text_width, const LegendSize& legend,
                   const Box* view = nullptr);

}  // namespace formation::render::detail
