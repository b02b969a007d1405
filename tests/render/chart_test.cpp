// Charts (render/src/chart.cpp): points, bars and legend where the data puts them, and
// errors for charts that cannot be drawn.
#include <formation/render/chart.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

using formation::render::ChartOptions;
using formation::render::ChartSeries;
using formation::render::draw_chart;
using formation::render::Image;

namespace {

// Pixels within `tol` of an RGB colour.
int count(const Image& img, int r, int g, int b, int tol = 40) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto p = img.at(x, y);
      n += std::abs(p[0] - r) + std::abs(p[1] - g) + std::abs(p[2] - b) <= tol;
    }
  return n;
}

// The lowest row (largest y) holding the colour in column range [x0, x1).
int lowest_row(const Image& img, int x0, int x1, int r, int g, int b) {
  for (int y = img.height - 1; y >= 0; --y)
    for (int x = x0; x < x1; ++x) {
      const auto p = img.at(x, y);
      if (std::abs(p[0] - r) + std::abs(p[1] - g) + std::abs(p[2] - b) <= 40) return y;
    }
  return -1;
}

}  // namespace

TEST(Chart, SeriesInTheirColoursAndALegendForLabelledOnes) {
  ChartSeries a{"a", {0, 1, 2}, {0, 1, 0.5}, {}, {}};
  ChartSeries b{"b", {0, 1, 2}, {1, 0, 0.5}, {-0.2, -0.2, 0.3}, {1.2, 0.2, 0.7}};
  ChartOptions o;
  o.width = 640;
  o.height = 400;
  o.title = "a title";
  const Image img = draw_chart({a, b}, o);
  ASSERT_EQ(img.width, 640);
  // The palette's first two colours (blue, vermillion) are both drawn.
  const int blue = count(img, 0, 114, 178), red = count(img, 213, 94, 0);
  EXPECT_GT(blue, 300);
  EXPECT_GT(red, 300);
  // Only the first series: no vermillion at all (the negative control).
  EXPECT_EQ(count(draw_chart({a}, o), 213, 94, 0), 0);
  // b's bars reach lower than a's lowest point: its colour goes further down the picture.
  EXPECT_GT(lowest_row(img, 0, 640, 213, 94, 0), lowest_row(img, 0, 640, 0, 114, 178));
}

TEST(Chart, UnlabelledSeriesHaveNoLegendAndEmptyChartsAreRefused) {
  ChartOptions o;
  o.width = 400;
  o.height = 300;
  const Image with = draw_chart({ChartSeries{"a long legend label", {0, 1}, {0, 1}, {}, {}}}, o);
  const Image without = draw_chart({ChartSeries{"", {0, 1}, {0, 1}, {}, {}}}, o);
  EXPECT_NE(with.rgba, without.rgba);
  EXPECT_THROW(draw_chart({ChartSeries{"a", {NAN}, {1}, {}, {}}}, o), formation::render::RenderOptionError);
  EXPECT_THROW(draw_chart({}, o), formation::render::RenderOptionError);
  o.width = 30;
  o.height = 30;
  EXPECT_THROW(draw_chart({ChartSeries{"a", {0, 1}, {0, 1}, {}, {}}}, o), formation::render::RenderOptionError);
}

TEST(Chart, TimeSeriesLinesStayAtTheirExactTimes) {
  // Two unlabelled series with the same points: as time series (no markers, no dodge)
  // the second lies exactly over the first, so no pixel of the first's colour is left.
  std::vector<double> t, y;
  for (int k = 0; k <= 200; ++k) t.push_back(0.1 * k), y.push_back(k < 100 ? 0.0 : 1.0);
  const ChartSeries a{"", t, y, {}, {}}, b{"", t, y, {}, {}};
  ChartOptions o;
  o.width = 640;
  o.height = 400;
  o.markers = false;
  const Image lines = draw_chart({a, b}, o);
  EXPECT_GT(count(lines, 213, 94, 0), 300);
  EXPECT_EQ(count(lines, 0, 114, 178, 20), 0);
  // Negative control: with markers, the lines are moved apart and the first shows.
  o.markers = true;
  EXPECT_GT(count(draw_chart({a, b}, o), 0, 114, 178, 20), 100);
}
