#include "layout.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace formation::render::detail {

Box world_extent(const World& w) {
  Box b{w.goal.position.x() - w.goal.tolerance, w.goal.position.y() - w.goal.tolerance,
        w.goal.position.x() + w.goal.tolerance, w.goal.position.y() + w.goal.tolerance};
  auto add = [&b](const Vec2& p, double r) {
    b.x0 = std::min(b.x0, p.x() - r);
    b.y0 = std::min(b.y0, p.y() - r);
    b.x1 = std::max(b.x1, p.x() + r);
    b.y1 = std::max(b.y1, p.y() + r);
  };
  if (w.arena) {
    add(w.arena->min, 0);
    add(w.arena->max, 0);
  }
  for (const Robot& r : w.robots) add(r.position, r.radius);
  // A shape by the extent of its capsules, each grown by its radius and the range.
  for (const Obstacle& o : w.obstacles) {
    if (o.disc() || o.capsules.empty()) {
      add(o.position, o.radius + w.controller.obstacle_range);
      continue;
    }
    for (const Capsule& c : o.capsules) {
      add(o.position + c.a, c.radius + w.controller.obstacle_range);
      add(o.position + c.b, c.radius + w.controller.obstacle_range);
    }
  }
  // Never thinner than a metre, then a 4% margin.
  auto widen = [](double& lo, double& hi) {
    if (hi - lo < 1) {
      const double c = (lo + hi) / 2;
      lo = c - 0.5;
      hi = c + 0.5;
    }
    const double pad = 0.04 * (hi - lo);
    lo -= pad;
    hi += pad;
  };
  widen(b.x0, b.x1);
  widen(b.y0, b.y1);
  return b;
}

Box action_extent(const World& w, const Box& paths, const Vec2& goal) {
  Box b = paths;
  auto add = [&b](double x0, double y0, double x1, double y1) {
    b.x0 = std::min(b.x0, x0);
    b.y0 = std::min(b.y0, y0);
    b.x1 = std::max(b.x1, x1);
    b.y1 = std::max(b.y1, y1);
  };
  for (const Vec2& g : {goal, w.goal.position})
    add(g.x() - w.goal.tolerance, g.y() - w.goal.tolerance, g.x() + w.goal.tolerance, g.y() + w.goal.tolerance);
  const double range = w.controller.obstacle_range;
  const Box near{paths.x0 - range, paths.y0 - range, paths.x1 + range, paths.y1 + range};
  const double size = std::max(near.w(), near.h());
  for (const Obstacle& o : w.obstacles) {
    // The obstacle's extent: its capsules, each grown by its radius, or its disc.
    Box e{o.position.x() - o.radius, o.position.y() - o.radius, o.position.x() + o.radius, o.position.y() + o.radius};
    if (!o.disc() && !o.capsules.empty()) {
      e = {INFINITY, INFINITY, -INFINITY, -INFINITY};
      for (const Capsule& c : o.capsules)
        for (const Vec2& p : {c.a, c.b}) {
          e.x0 = std::min(e.x0, o.position.x() + p.x() - c.radius);
          e.y0 = std::min(e.y0, o.position.y() + p.y() - c.radius);
          e.x1 = std::max(e.x1, o.position.x() + p.x() + c.radius);
          e.y1 = std::max(e.y1, o.position.y() + p.y() + c.radius);
        }
    }
    if (!boxes_meet(e, near)) continue;
    if (std::max(e.w(), e.h()) <= size) add(e.x0, e.y0, e.x1, e.y1);
    else add(std::max(e.x0, near.x0), std::max(e.y0, near.y0), std::min(e.x1, near.x1), std::min(e.y1, near.y1));
  }
  auto widen = [](double& lo, double& hi) {
    if (hi - lo < 1) {
      const double c = (lo + hi) / 2;
      lo = c - 0.5;
      hi = c + 0.5;
    }
  };
  widen(b.x0, b.x1);
  widen(b.y0, b.y1);
  const double pad = 0.06 * std::max(b.w(), b.h());
  return {b.x0 - pad, b.y0 - pad, b.x1 + pad, b.y1 + pad};
}

std::vector<std::optional<Box>> place_labels(const std::vector<LabelRequest>& labels, const std::vector<Box>& avoid,
                                             const Box& within) {
  std::vector<std::optional<Box>> out;
  std::vector<Box> placed;
  for (const LabelRequest& q : labels) {
    std::optional<Box> got;
    for (double reach : {1.0, 2.5}) {
      const double x = q.anchor.x(), y = q.anchor.y(), r = q.r * reach, w = q.w, h = q.h;
      const double d = r * 0.7071067811865476;  // the corners at the same distance
      const Box tries[] = {{x - w / 2, y + r, x + w / 2, y + r + h}, {x - w / 2, y - r - h, x + w / 2, y - r},
                           {x + r, y - h / 2, x + r + w, y + h / 2}, {x - r - w, y - h / 2, x - r, y + h / 2},
                           {x + d, y + d, x + d + w, y + d + h},     {x - d - w, y + d, x - d, y + d + h},
                           {x + d, y - d - h, x + d + w, y - d},     {x - d - w, y - d - h, x - d, y - d}};
      for (const Box& b : tries) {
        if (b.x0 < within.x0 || b.y0 < within.y0 || b.x1 > within.x1 || b.y1 > within.y1) continue;
        if (std::any_of(avoid.begin(), avoid.end(), [&b](const Box& a) { return boxes_meet(a, b); })) continue;
        if (std::any_of(placed.begin(), placed.end(), [&b](const Box& a) { return boxes_meet(a, b, 2); })) continue;
        got = b;
        break;
      }
      if (got) break;
    }
    if (got) placed.push_back(*got);
    out.push_back(got);
  }
  return out;
}

std::vector<double> ticks(double lo, double hi, int count, double* step_out) {
  const double raw = (hi - lo) / std::max(1, count);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> out;
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1) out.push_back(k * step);
  if (step_out) *step_out = step;
  return out;
}

std::string tick_label(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  if (std::fabs(v) < step * 1e-6) v = 0;  // no "-0"
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

int text_px(int width, int height) {
  return std::clamp(static_cast<int>(std::lround(std::min(width, height) / 48.0)), least_text_px(width, height), 64);
}

int least_text_px(int width, int height) {
  // 11 px from a 240 px side on (compare.png's 640x400 panels, every default size); below,
  // a thumbnail, text as small as 8 px rather than a plot crowded out by it.
  return std::min(width, height) >= 240 ? 11 : 8;
}

int flow_rows(const LegendSize& g, double width, std::vector<Vec2>* at, double x0, double y_top) {
  int rows = 1;
  double x = 0;
  for (double w : g.entry_w) {
    if (x > 0 && x + w > width + 0.5) {  // half a pixel of slack for rounding
      ++rows;
      x = 0;
    }
    if (at) at->push_back(Vec2(x0 + g.pad + x, y_top - g.pad - g.line * (rows - 0.5)));
    x += w + g.spacing;
  }
  return rows;
}

TitleLine fit_title_line(std::string title, const std::string& caption, double room, int title_px, int caption_px,
                         int small_px, const std::function<double(const std::string&, int)>& text_width) {
  if (text_width(title, title_px) + text_width(caption, caption_px) > room) caption_px = small_px;
  const double title_room = room - text_width(caption, caption_px);
  if (text_width(title, title_px) > title_room) {
    const std::string dots = "\u2026";
    while (!title.empty() && text_width(title + dots, title_px) > title_room) {
      std::size_t cut = title.size() - 1;  // back to the first byte of the last UTF-8 character
      while (cut > 0 && (static_cast<unsigned char>(title[cut]) & 0xC0) == 0x80) --cut;
      title.erase(cut);
    }
    while (!title.empty() && title.back() == ' ') title.pop_back();
    if (!title.empty()) title += dots;
  }
  return {title, caption_px};
}

Layout make_layout(const World& world, int width, int height,
                   const std::function<double(const std::string&, int)>& text_width, const LegendSize& g,
                   const Box* view) {
  Layout L;
  L.width = width;
  L.height = height;
  L.tick_px = text_px(width, height);
  L.title_px = static_cast<int>(std::lround(L.tick_px * 1.25));
  L.small_px = std::max(least_text_px(width, height) == 11 ? 11 : 7, static_cast<int>(std::lround(L.tick_px * 0.8)));
  L.world = view ? *view : world_extent(world);

  L.tick_len = std::max(3.0, L.tick_px * 0.35);
  L.gap = L.tick_px * 0.6;
  const double tick_len = L.tick_len, gap = L.gap;
  // Room for "-123.5" on the left, two text lines below, title and "y (m)" above.
  const double left = text_width("-000.0", L.tick_px) + tick_len + 2 * gap;
  const double bottom = 2.4 * L.tick_px + tick_len + 2 * gap;
  const double top = 1.6 * L.title_px + gap;
  const double right = gap + L.tick_px * 0.5;
  const double avail_w = std::max(1.0, width - left - right);
  const double avail_h = std::max(1.0, height - top - bottom);
  auto fit = [&L](double w, double h) { return std::max(1e-9, std::min(w / L.world.w(), h / L.world.h())); };

  // Legend sizes in each place.
  double column_w = 0, column_h = 0, rows_h = 0;
  if (!g.entry_w.empty()) {
    column_w = 2 * g.pad + *std::max_element(g.entry_w.begin(), g.entry_w.end());
    column_h = 2 * g.pad + g.line * g.entry_w.size();
    rows_h = 2 * g.pad + g.line * flow_rows(g, avail_w - 2 * g.pad);
  }
  const double s_inside = fit(avail_w, avail_h);
  const double s_right = fit(avail_w - column_w - gap, avail_h);
  const double s_below = fit(avail_w, avail_h - rows_h - gap);
  double region_w = avail_w, region_h = avail_h, region_y = bottom;
  if (g.entry_w.empty()) {
    L.legend_place = LegendPlace::None;
    L.scale = s_inside;
  } else if (std::max(s_right, s_below) < 0.7 * s_inside) {
    L.legend_place = LegendPlace::Inside;
    L.scale = s_inside;
  } else if (s_right >= s_below) {
    L.legend_place = LegendPlace::Right;
    L.scale = s_right;
    region_w = avail_w - column_w - gap;
  } else {
    L.legend_place = LegendPlace::Below;
    L.scale = s_below;
    region_h = avail_h - rows_h - gap;
    region_y = bottom + rows_h + gap;
  }

  const double pw = L.world.w() * L.scale, ph = L.world.h() * L.scale;
  L.plot.x0 = std::floor(left + (region_w - pw) / 2) + 0.5;
  L.plot.y0 = std::floor(region_y + (region_h - ph) / 2) + 0.5;
  L.plot.x1 = L.plot.x0 + pw;
  L.plot.y1 = L.plot.y0 + ph;

  switch (L.legend_place) {
    case LegendPlace::None: break;
    case LegendPlace::Right:
      L.legend = {L.plot.x1 + gap, L.plot.y1 - column_h, L.plot.x1 + gap + column_w, L.plot.y1};
      break;
    case LegendPlace::Inside:
      L.legend = {L.plot.x1 - column_w - gap / 2, L.plot.y1 - column_h - gap / 2, L.plot.x1 - gap / 2,
                  L.plot.y1 - gap / 2};
      break;
    case LegendPlace::Below: {
      // Under the x axis label, as wide as its rows need, centred on the plot.
      const double used = std::min(avail_w, [&] {
        double widest = 0, x = 0;
        for (double w : g.entry_w) {
          if (x > 0 && x + w > avail_w - 2 * g.pad + 0.5) x = 0;
          x += w + g.spacing;
          widest = std::max(widest, x - g.spacing);
        }
        return widest + 2 * g.pad;
      }());
      const double x0 = std::max(left, (L.plot.x0 + L.plot.x1) / 2 - used / 2);
      const double y1 = L.plot.y0 - (bottom - gap / 2);
      L.legend = {x0, y1 - rows_h, x0 + used, y1};
      break;
    }
  }
  if (L.legend_place == LegendPlace::Below)
    flow_rows(g, L.legend.w() - 2 * g.pad, &L.legend_entry, L.legend.x0, L.legend.y1);
  else if (L.legend_place != LegendPlace::None)
    for (std::size_t k = 0; k < g.entry_w.size(); ++k)
      L.legend_entry.push_back(Vec2(L.legend.x0 + g.pad, L.legend.y1 - g.pad - g.line * (k + 0.5)));

  L.xticks = ticks(L.world.x0, L.world.x1, std::max(2, static_cast<int>(pw / (L.tick_px * 6))), &L.xstep);
  L.yticks = ticks(L.world.y0, L.world.y1, std::max(2, static_cast<int>(ph / (L.tick_px * 4))), &L.ystep);
  return L;
}

}  // namespace formation::render::detail
