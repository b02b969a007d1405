// Line charts on the renderer's canvas: its GL context, primitives, font and ticks,
// with axes of their own scale each (a world picture keeps one scale for both).
#include <formation/render/chart.hpp>
#include <formation/world_loader.hpp>

#include "renderer_impl.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace formation::render {
namespace {

// A series' colour: a colour-blind-safe qualitative palette (Okabe-Ito), in order.
Rgba series_colour(std::size_t k) {
  static const Rgba palette[] = {{0, 114, 178}, {213, 94, 0}, {0, 158, 115}, {204, 121, 167},
                                 {230, 159, 0},  {86, 180, 233}, {240, 228, 66}, {0, 0, 0}};
  return palette[k % (sizeof palette / sizeof palette[0])];
}

// The canvas needs a world to set up; a chart draws none of it.
const World& no_world() {
  static const World w = load_world_string("goal: {position: [1, 0]}\nrobots:\n  - {name: a, position: [0, 0], leader: true}\n",
                                           "<chart>");
  return w;
}

}  // namespace

Image draw_chart(const std::vector<ChartSeries>& series, const ChartOptions& co) {
  RenderOptions ro;
  ro.width = co.width;
  ro.height = co.height;
  ro.font = co.font;
  ro.legend = false;
  Renderer::Impl c(no_world(), ro);
  c.gl.make_current();

  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const ChartSeries& s : series)
    for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      x0 = std::min(x0, s.x[k]);
      x1 = std::max(x1, s.x[k]);
      const bool bar = k < s.low.size() && k < s.high.size() && std::isfinite(s.low[k]) && std::isfinite(s.high[k]);
      y0 = std::min(y0, bar ? std::min(s.low[k], s.y[k]) : s.y[k]);
      y1 = std::max(y1, bar ? std::max(s.high[k], s.y[k]) : s.y[k]);
    }
  if (!(x0 <= x1)) throw RenderOptionError("the chart has no point to draw");
  const bool categorical = !co.x_categories.empty();
  if (categorical) {
    x0 = -0.5;
    x1 = static_cast<double>(co.x_categories.size()) - 0.5;
  }
  if (co.kind == ChartKind::Bars) {  // bars stand on 0
    y0 = std::min(y0, 0.0);
    y1 = std::max(y1, 0.0);
  }
  auto pad = [](double& lo, double& hi) {
    const double span = hi - lo > 0 ? hi - lo : std::max(1.0, std::fabs(lo));
    lo -= 0.05 * span;
    hi += 0.05 * span;
  };
  if (!categorical) pad(x0, x1);
  pad(y0, y1);
  if (co.kind == ChartKind::Bars && y0 < 0 && y1 > 0 && y0 > -0.05 * (y1 - y0) * 1.2) y0 = 0;  // bars of >= 0 on the axis

  // Margins from the text they hold.
  const int tick_px = detail::text_px(co.width, co.height), title_px = static_cast<int>(tick_px * 1.3);
  const double gap = tick_px * 0.6, tick_len = std::max(3.0, tick_px * 0.35);
  double ystep = 0, xstep = 0;
  std::vector<double> yt = detail::ticks(y0, y1, std::max(2, co.height / (tick_px * 5)), &ystep);
  double label_w = 0;
  for (double t : yt) label_w = std::max(label_w, static_cast<double>(c.font.width(detail::tick_label(t, ystep), tick_px)));
  std::vector<std::size_t> shown;
  double legend_w = 0;
  for (std::size_t k = 0; k < series.size(); ++k)
    if (!series[k].label.empty()) {
      shown.push_back(k);
      legend_w = std::max(legend_w, static_cast<double>(c.font.width(series[k].label, tick_px)));
    }
  const double symbol = tick_px * 2.2;
  const double legend_box = std::max(shown.empty() ? 0 : legend_w + symbol + 3 * gap,
                                     std::clamp(co.legend_room, 0.0, 0.5) * co.width - gap);
  Box P;
  P.x0 = label_w + tick_len + 2 * gap;
  P.x1 = co.width - gap - (legend_box > 0 ? legend_box + gap : tick_px);
  // The y tick labels' column too, when charts are stacked: the widest of a few digits.
  if (co.legend_room > 0) P.x0 = std::max(P.x0, 4.5 * tick_px + tick_len + 2 * gap);
  P.y0 = 2.6 * tick_px + tick_len + 2 * gap;
  P.y1 = co.height - (co.title.empty() ? 0 : 1.6 * title_px) - (co.y_label.empty() ? gap : 1.6 * tick_px) - gap;
  if (P.w() < 40 || P.h() < 40) throw RenderOptionError("the chart does not fit in " + std::to_string(co.width) + "x" +
                                                        std::to_string(co.height) + " px with its labels");
  std::vector<double> xt;
  if (categorical)
    for (std::size_t k = 0; k < co.x_categories.size(); ++k) xt.push_back(static_cast<double>(k));
  else
    xt = detail::ticks(x0, x1, std::max(2, static_cast<int>(P.w() / (tick_px * 6))), &xstep);
  auto px = [&](double x) { return P.x0 + (x - x0) / (x1 - x0) * P.w(); };
  auto py = [&](double y) { return P.y0 + (y - y0) / (y1 - y0) * P.h(); };

  glBindFramebuffer(GL_FRAMEBUFFER, c.out_fbo);
  glViewport(0, 0, co.width, co.height);
  glClearColor(1, 1, 1, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  const double lw = c.line_w();
  if (!categorical)
    for (double t : xt) c.add_segment(px(t), P.y0, px(t), P.y1, lw, kGrid);
  for (double t : yt) c.add_segment(P.x0, py(t), P.x1, py(t), lw, kGrid);
  const double aw = 1.5 * lw;
  c.add_segment(P.x0, P.y0, P.x1, P.y0, aw, kAxis);
  c.add_segment(P.x0, P.y1, P.x1, P.y1, aw, kAxis);
  c.add_segment(P.x0, P.y0, P.x0, P.y1, aw, kAxis);
  c.add_segment(P.x1, P.y0, P.x1, P.y1, aw, kAxis);
  for (double t : xt) {
    c.add_segment(px(t), P.y0, px(t), P.y0 - tick_len, aw, kAxis);
    const std::string label = categorical ? co.x_categories[static_cast<std::size_t>(t)] : detail::tick_label(t, xstep);
    c.add_text(label, px(t), P.y0 - tick_len - gap - tick_px * 0.8, tick_px, kText, Align::Center);
  }
  for (double t : yt) {
    c.add_segment(P.x0, py(t), P.x0 - tick_len, py(t), aw, kAxis);
    c.add_text(detail::tick_label(t, ystep), P.x0 - tick_len - gap, py(t) - tick_px * 0.35, tick_px, kText, Align::Right);
  }
  if (!co.x_label.empty()) c.add_text(co.x_label, (P.x0 + P.x1) / 2, gap, tick_px, kText, Align::Center);
  if (!co.y_label.empty()) c.add_text(co.y_label, P.x0, P.y1 + gap, tick_px, kText, Align::Left);
  if (!co.title.empty())
    c.add_text(co.title, co.width / 2.0, co.height - 1.2 * title_px, title_px, kText, Align::Center);

  // The lines, their bars (with caps) and markers; then the legend.
  const double line = std::max(1.0, co.height / 500.0), bar = std::max(1.0, 0.6 * line);
  const double cap = tick_px * 0.35, mark = std::max(2.5, tick_px * 0.3);
  // Bars and boxes: the series side by side within 70 % of a category's width.
  const double slot = (px(1.0) - px(0.0)) * 0.7 / static_cast<double>(std::max<std::size_t>(1, series.size()));
  for (std::size_t k = 0; k < series.size() && co.kind != ChartKind::Lines; ++k) {
    const ChartSeries& s = series[k];
    const Rgba col = series_colour(k);
    const Rgba light{static_cast<std::uint8_t>((col.r + 2 * 255) / 3), static_cast<std::uint8_t>((col.g + 2 * 255) / 3),
                     static_cast<std::uint8_t>((col.b + 2 * 255) / 3)};
    const double off = (static_cast<double>(k) - (series.size() - 1) / 2.0) * slot, half = slot * 0.42;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double x = px(s.x[i]) + off;
      const bool whiskers = i < s.low.size() && i < s.high.size() && std::isfinite(s.low[i]) && std::isfinite(s.high[i]);
      if (co.kind == ChartKind::Bars) {
        c.add_rect(Box{x - half, std::min(py(0), py(s.y[i])), x + half, std::max(py(0), py(s.y[i]))}, col);
      } else if (i < s.q1.size() && i < s.q3.size() && std::isfinite(s.q1[i]) && std::isfinite(s.q3[i])) {
        c.add_rect(Box{x - half, py(s.q1[i]), x + half, py(s.q3[i])}, light);
        c.flush_all();
        for (const auto& [a, b] : {std::pair{py(s.q1[i]), py(s.q1[i])}, std::pair{py(s.q3[i]), py(s.q3[i])}})
          c.add_segment(x - half, a, x + half, b, bar, col);
        c.add_segment(x - half, py(s.q1[i]), x - half, py(s.q3[i]), bar, col);
        c.add_segment(x + half, py(s.q1[i]), x + half, py(s.q3[i]), bar, col);
        c.add_segment(x - half, py(s.y[i]), x + half, py(s.y[i]), 2 * bar, col);  // the median
      }
      if (whiskers) {
        const double lo = co.kind == ChartKind::Boxes && i < s.q1.size() ? s.q1[i] : s.low[i];
        const double hi = co.kind == ChartKind::Boxes && i < s.q3.size() ? s.q3[i] : s.high[i];
        c.flush_all();
        const Rgba ink = co.kind == ChartKind::Bars ? Rgba{40, 40, 40} : col;
        if (co.kind == ChartKind::Boxes) {
          c.add_segment(x, py(s.low[i]), x, py(lo), bar, ink);
          c.add_segment(x, py(hi), x, py(s.high[i]), bar, ink);
        } else {
          c.add_segment(x, py(s.low[i]), x, py(s.high[i]), bar, ink);
        }
        c.add_segment(x - cap, py(s.low[i]), x + cap, py(s.low[i]), bar, ink);
        c.add_segment(x - cap, py(s.high[i]), x + cap, py(s.high[i]), bar, ink);
      }
    }
  }
  for (std::size_t k = 0; k < series.size() && co.kind == ChartKind::Lines; ++k) {
    const ChartSeries& s = series[k];
    const Rgba col = series_colour(k);
    // Lines side by side by a few pixels, so that bars at the same x do not hide each other.
    const double dodge = series.size() > 1 && co.markers
                             ? (static_cast<double>(k) - (series.size() - 1) / 2.0) * tick_px * 0.45
                             : 0.0;
    auto px = [&](double x) { return P.x0 + (x - x0) / (x1 - x0) * P.w() + dodge; };
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) order.push_back(i);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.x[a] < s.x[b]; });
    for (std::size_t n = 1; n < order.size(); ++n)
      c.add_segment(px(s.x[order[n - 1]]), py(s.y[order[n - 1]]), px(s.x[order[n]]), py(s.y[order[n]]), line, col);
    for (std::size_t i : order) {
      if (i < s.low.size() && i < s.high.size() && std::isfinite(s.low[i]) && std::isfinite(s.high[i])) {
        const double x = px(s.x[i]);
        c.add_segment(x, py(s.low[i]), x, py(s.high[i]), bar, col);
        c.add_segment(x - cap, py(s.low[i]), x + cap, py(s.low[i]), bar, col);
        c.add_segment(x - cap, py(s.high[i]), x + cap, py(s.high[i]), bar, col);
      }
      if (co.markers) c.add_disc(px(s.x[i]), py(s.y[i]), mark, col, Rgba{255, 255, 255}, 1.0);
    }
  }
  c.flush_all();
  if (!shown.empty()) {
    const double row = tick_px * 1.5;
    Box B{P.x1 + gap, P.y1 - row * static_cast<double>(shown.size()) - gap, P.x1 + gap + legend_box, P.y1};
    c.add_rect(B, kLegendFill);
    c.flush_all();
    c.add_segment(B.x0, B.y0, B.x1, B.y0, lw, kLegendStroke);
    c.add_segment(B.x0, B.y1, B.x1, B.y1, lw, kLegendStroke);
    c.add_segment(B.x0, B.y0, B.x0, B.y1, lw, kLegendStroke);
    c.add_segment(B.x1, B.y0, B.x1, B.y1, lw, kLegendStroke);
    for (std::size_t r = 0; r < shown.size(); ++r) {
      const double y = B.y1 - gap / 2 - row * (static_cast<double>(r) + 0.5);
      const Rgba col = series_colour(shown[r]);
      c.add_segment(B.x0 + gap, y, B.x0 + gap + symbol, y, line, col);
      c.add_disc(B.x0 + gap + symbol / 2, y, mark, col, Rgba{255, 255, 255}, 1.0);
      c.add_text(series[shown[r]].label, B.x0 + 2 * gap + symbol, y - tick_px * 0.35, tick_px, kText);
    }
  }
  c.flush_all();
  Image out;
  detail::read_pixels(co.width, co.height, c.scratch, out);
  detail::check_gl("drawing a chart");
  return out;
}

}  // namespace formation::render
