#pragma once
/// @file chart.hpp
/// Line charts with interval bars, drawn by the renderer (its axes, text and legend), for
/// sweep results in papers.
#include <formation/render/image.hpp>

#include <string>
#include <vector>

namespace formation::render {

/// One line of a chart: points (x[k], y[k]) joined in order of x, each with an interval
/// bar from low[k] to high[k] (low and high empty: no bars). Non-finite points are left out.
struct ChartSeries {
  std::string label;  ///< legend text; empty: no legend entry
  std::vector<double> x, y, low, high;
  /// With ChartKind::Boxes: each box from q1[k] to q3[k] (y[k] its median line, low[k] and
  /// high[k] its whiskers).
  std::vector<double> q1 = {}, q3 = {};
};

/// How a chart draws its series.
enum class ChartKind {
  Lines,  ///< points joined in order of x, with interval bars
  Bars,   ///< a bar from 0 to y at each x, the series side by side, with interval bars on top
  Boxes,  ///< box plots: q1 to q3, the median, whiskers from low to high; side by side
};

struct ChartOptions {
  int width = 1280, height = 800;  ///< px, 16..16384 a side
  std::string title, x_label, y_label;
  std::string font;  ///< TrueType file; empty: DejaVu Sans
  /// A marker at every point, and lines moved apart by a few pixels so that interval bars
  /// at one x do not hide each other (sweep charts). false: plain lines at their exact x,
  /// for time series of many points (formation plot, compare.png).
  bool markers = true;
  /// The share of the width kept right of the plot for the legend, 0..0.5, whether or
  /// not this chart has one (at least what its legend needs): charts stacked with the
  /// same value share their x axis's place.
  double legend_room = 0;
  ChartKind kind = ChartKind::Lines;
  /// A categorical x axis: x = 0, 1, ... stand for these names, one tick each (and no
  /// numeric ticks). Empty: x is a number.
  std::vector<std::string> x_categories;
};

/// Draws the chart. Throws RenderOptionError for a size out of range or a chart with no
/// finite point, RenderError when OpenGL (OSMesa) cannot work here.
Image draw_chart(const std::vector<ChartSeries>& series, const ChartOptions& options = {});

}  // namespace formation::render
