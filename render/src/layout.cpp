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
  for (const Obstacle& o : w.obstacles) add(o.position, o.radius + w.controller.obstacle_range);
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

Layout make_layout(const World& world, int width, int height,
                   const std::function<double(const std::string&, int)>& text_width, double legend_w,
                   double legend_h) {
  Layout L;
  L.width = width;
  L.height = height;
  const int side = std::min(width, height);
  L.tick_px = std::clamp(static_cast<int>(std::lround(side / 48.0)), 8, 64);
  L.title_px = static_cast<int>(std::lround(L.tick_px * 1.25));
  L.small_px = std::max(7, static_cast<int>(std::lround(L.tick_px * 0.8)));
  L.world = world_extent(world);

  const double tick_len = std::max(3.0, L.tick_px * 0.35);
  const double gap = L.tick_px * 0.6;
  // Room for "-123.5" on the left, two text lines below, title and "y (m)" above.
  const double left = text_width("-000.0", L.tick_px) + tick_len + 2 * gap;
  const double bottom = 2.4 * L.tick_px + tick_len + 2 * gap;
  const double top = 1.6 * L.title_px + gap;
  const double right = gap + L.tick_px * 0.5;
  const double avail_w = std::max(1.0, width - left - right);
  const double avail_h = std::max(1.0, height - top - bottom);

  const double outside_w = std::max(1.0, avail_w - legend_w - gap);
  const double s_out = std::min(outside_w / L.world.w(), avail_h / L.world.h());
  const double s_in = std::min(avail_w / L.world.w(), avail_h / L.world.h());
  L.legend_outside = legend_w <= 0 || s_out >= 0.9 * s_in;
  L.scale = L.legend_outside ? s_out : s_in;

  const double pw = L.world.w() * L.scale, ph = L.world.h() * L.scale;
  const double region_w = L.legend_outside && legend_w > 0 ? avail_w - legend_w - gap : avail_w;
  L.plot.x0 = std::floor(left + (region_w - pw) / 2) + 0.5;
  L.plot.y0 = std::floor(bottom + (avail_h - ph) / 2) + 0.5;
  L.plot.x1 = L.plot.x0 + pw;
  L.plot.y1 = L.plot.y0 + ph;
  if (L.legend_outside)
    L.legend = {L.plot.x1 + gap, L.plot.y1 - legend_h, L.plot.x1 + gap + legend_w, L.plot.y1};
  else
    L.legend = {L.plot.x1 - legend_w - gap / 2, L.plot.y1 - legend_h - gap / 2, L.plot.x1 - gap / 2,
                L.plot.y1 - gap / 2};

  L.xticks = ticks(L.world.x0, L.world.x1, std::max(2, static_cast<int>(pw / (L.tick_px * 6))), &L.xstep);
  L.yticks = ticks(L.world.y0, L.world.y1, std::max(2, static_cast<int>(ph / (L.tick_px * 4))), &L.ystep);
  return L;
}

}  // namespace formation::render::detail
