#pragma once
// Where things go in a picture: the plot rectangle, the world-to-pixel scale (equal
// on both axes, as in the paper's figures), the ticks. Pure arithmetic, no GL.
#include <formation/world.hpp>

#include <functional>
#include <optional>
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

// The part of the plane a figure of a run shows by default, the action: `paths` (the
// extent the robots swept, each point grown by its radius), the goal and its tolerance
// (`goal`: where it ended; the world's as well), and the obstacles the paths pass: an
// obstacle whose extent (grown by its influence range) meets the paths' box grown by the
// range is taken whole when it is no larger than that box, else only where it meets it
// (so an arena's walls or a map's outer wall do not zoom the figure out to everything).
// Never thinner than a metre, then a margin of 6% of the larger side.
Box action_extent(const World& world, const Box& paths, const Vec2& goal);

// One label to place beside an anchor (a robot or a point), px: the anchor's centre,
// the radius to keep clear around it, the label's width and height.
struct LabelRequest {
  Vec2 anchor;
  double r = 0, w = 0, h = 0;
};

// Places labels in order: each at the first of sixteen places around its anchor
// (above, below, right, left, then the four corners; at 1 and then 2.5 radii) whose box
// lies inside `within`, meets no box of `avoid`, and meets no label placed before (with
// a 2 px gap). None for a label that fits nowhere; callers list those in a caption.
std::vector<std::optional<Box>> place_labels(const std::vector<LabelRequest>& labels, const std::vector<Box>& avoid,
                                             const Box& within);

// Whether two boxes overlap, with `gap` px kept between them.
inline bool boxes_meet(const Box& a, const Box& b, double gap = 0) {
  return a.x0 < b.x1 + gap && b.x0 < a.x1 + gap && a.y0 < b.y1 + gap && b.y0 < a.y1 + gap;
}

// Tick positions: multiples of a 1-2-5 step in [lo, hi], about `count` of them.
std::vector<double> ticks(double lo, double hi, int count, double* step = nullptr);
// A tick value with as many decimals as the step needs ("-2.5", "10").
std::string tick_label(double v, double step);

// The size of tick labels and legend text for a picture, px: 1/48 of its shorter side.
int text_px(int width, int height);
// The smallest text a picture of this size gets, px: 11 from a 240 px side on, else 8.
int least_text_px(int width, int height);

// The legend's entries as the layout needs them: each entry's width (symbol and text),
// the height of a line, the padding inside the box.
struct LegendSize {
  std::vector<double> entry_w;  // px; empty: no legend
  double line = 0, pad = 0, spacing = 0;  // px
};

enum class LegendPlace { None, Right, Below, Inside };

// The legend's entries flowed into rows no wider than `width` px; returns the rows'
// count. With `at`, each entry's position (left end of its middle line) is appended, for
// a box whose left edge is x0 and top y_top.
int flow_rows(const LegendSize& g, double width, std::vector<Vec2>* at = nullptr, double x0 = 0, double y_top = 0);

// The line above the plot: the title on the left, the caption on the right, within
// `room` px. Where both do not fit, the caption takes the small font; where they still do
// not, the title loses whole characters from its end and gains an ellipsis (or goes,
// when not even that fits), so text never runs over text.
struct TitleLine {
  std::string title;
  int caption_px = 0;
};
TitleLine fit_title_line(std::string title, const std::string& caption, double room, int title_px, int caption_px,
                         int small_px, const std::function<double(const std::string&, int)>& text_width);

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
