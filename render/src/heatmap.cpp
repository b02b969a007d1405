// The heat map: the potential U (MODEL.md) a robot would feel, under the scene.
#include "renderer_impl.hpp"

#include <algorithm>
#include <cmath>

namespace formation::render {

// The world point at the centre of heat-map cell (col, row), m.
Vec2 Renderer::Impl::heat_cell(int col, int row) const {
  return {L.world.x0 + (col + 0.5) / heat_w * L.world.w(), L.world.y0 + (row + 0.5) / heat_h * L.world.h()};
}

void Renderer::Impl::update_heat(const State& s) {
  const std::size_t i = *opt.heatmap_robot;
  heat_values.resize(static_cast<std::size_t>(heat_w) * heat_h);
  // Cells are independent, so threads give the same values in any order.
#pragma omp parallel for schedule(static)
  for (int row = 0; row < heat_h; ++row)
    for (int col = 0; col < heat_w; ++col) {
      const Vec2 at = heat_cell(col, row);
      heat_values[static_cast<std::size_t>(row) * heat_w + col] =
          static_cast<float>(std::log1p(std::max(0.0, potential(world, s, i, at))));
    }
  // Fix the colour scale on the first map, so colours mean the same in every frame of a
  // sequence: from its minimum to its maximum away from every repulsion range (where U
  // is the smooth bowl of the attractions); the steep repulsion walls saturate.
  if (!heat_scaled) {
    const ControllerParams& c = world.controller;
    const double r_i = world.robots[i].radius;
    double lo = INFINITY, hi = -INFINITY;
    for (int row = 0; row < heat_h; ++row)
      for (int col = 0; col < heat_w; ++col) {
        const double v = heat_values[static_cast<std::size_t>(row) * heat_w + col];
        lo = std::min(lo, v);
        const Vec2 at = heat_cell(col, row);
        bool repelled = false;
        for (std::size_t k = 0; k < world.obstacles.size() && !repelled; ++k)
          repelled = s.has_obstacle(k) &&
                     (at - s.obstacle_at(world, k)).norm() < world.obstacles[k].radius + c.obstacle_range + r_i;
        for (std::size_t j = 0; j < world.robots.size() && !repelled; ++j)
          repelled = j != i && (at - s.position[j]).norm() < world.robots[j].radius + c.robot_range + r_i;
        if (!repelled) hi = std::max(hi, v);
      }
    heat_lo = lo;
    heat_hi = std::isfinite(hi) && hi > lo ? hi : lo + 1;
    heat_scaled = true;
  }
  for (float& v : heat_values)
    v = static_cast<float>(std::clamp((v - heat_lo) / (heat_hi - heat_lo), 0.0, 1.0));
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, heat_tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, heat_w, heat_h, GL_RED, GL_FLOAT, heat_values.data());
  glUseProgram(heat);
  glUniform4f(heat_rect, static_cast<float>(L.plot.x0), static_cast<float>(L.plot.y0), static_cast<float>(L.plot.x1),
              static_cast<float>(L.plot.y1));
  glUniform2f(heat_viewport, static_cast<float>(opt.width), static_cast<float>(opt.height));
  glUniform1f(heat_levels, 12.0f);
  glBindVertexArray(empty_vao);
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
}

}  // namespace formation::render
