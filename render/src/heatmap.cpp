// The heat map: the potential U (docs/model.md) a robot would feel, under the scene. Its
// values are computed on the GPU from the controller's own terms (potential_terms.glsl).
#include "renderer_impl.hpp"

#include "potential_glsl.hpp"
#include "shaders.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace formation::render {

Vec2 HeatMap::cell(int col, int row) const {
  return {area[0] + (col + 0.5) / width * (area[2] - area[0]), area[1] + (row + 0.5) / height * (area[3] - area[1])};
}

void Renderer::Impl::make_heat() {
  namespace sh = detail::shaders;
  heat = detail::make_program(sh::kFullScreenVertex, sh::kHeatFragment, "heat map");
  glUseProgram(heat);
  glUniform1i(glGetUniformLocation(heat, "field"), 0);
  const std::string values = std::string(sh::kHeatValuesPrelude) + sh::kPotentialTerms + sh::kHeatValuesFragment;
  heat_values_program = detail::make_program(sh::kFullScreenVertex, values.c_str(), "heat-map values");
  glGenBuffers(1, &heat_bodies);
  glGenBuffers(1, &heat_tile_buffer);

  heat_grid.width = std::max(2, static_cast<int>(std::ceil(L.plot.w() / 4)));
  heat_grid.height = std::max(2, static_cast<int>(std::ceil(L.plot.h() / 4)));
  heat_grid.area = {L.world.x0, L.world.y0, L.world.x1, L.world.y1};
  heat_origin = Vec2(L.world.x0 + 0.5 * L.world.w(), L.world.y0 + 0.5 * L.world.h());
  glGenTextures(1, &heat_tex);
  glBindTexture(GL_TEXTURE_2D, heat_tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, heat_grid.width, heat_grid.height, 0, GL_RGBA, GL_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glGenFramebuffers(1, &heat_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, heat_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, heat_tex, 0);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError("OpenGL cannot render into a float texture, which the heat map needs");
}

void Renderer::Impl::evaluate_heat(const State& s, const Overlay& o, bool scaled) {
  const std::size_t i = *opt.heatmap_robot;
  const ControllerParams& c = world.controller;
  const double r_i = world.robots[i].radius;
  const Team* team = o.team;
  const bool leads = team ? team->leads(i) : i == world.leader;
  const Vec2 goal_now = o.goal ? *o.goal : world.goal.position;
  // The other robots present, the obstacles present, then a stall's escape discs (as
  // potential() takes them), each with the distance from its centre beyond which it adds
  // nothing (its barrier's reach); and the attraction's bodies: the team's other members
  // (all others while none failed) and its virtual leader, taken in closed form below.
  heat_upload.assign(12, 0.0);  // area, cells and spread (set below), then the bodies
  std::vector<double>& reach = heat_reach;
  reach.clear();
  std::vector<Vec2>& pulls = heat_pulls;
  pulls.clear();
  // Each body is a capsule (a disc: a = b) with its group: an obstacle's capsules share
  // one, so that the shader adds one term per obstacle, at its nearest point
  // (docs/rooms.md), as potential() does.
  std::vector<std::pair<Vec2, Vec2>>& ends = heat_ends;
  ends.clear();
  double group = 0;
  auto capsule = [&](const Vec2& a, const Vec2& b, double r, double kind, double range) {
    const Vec2 qa = a - heat_origin, qb = b - heat_origin;
    heat_upload.insert(heat_upload.end(), {qa.x(), qa.y(), qb.x(), qb.y(), r, kind, group, 0.0});
    reach.push_back(r_i + r + range);
    ends.emplace_back(qa, qb);
  };
  auto body = [&](const Vec2& p, double r, double kind, double range) {
    capsule(p, p, r, kind, range);
    group += 1;
  };
  auto shape = [&](const Obstacle& ob, const Vec2& at) {
    if (ob.disc() || ob.capsules.empty()) return body(at, ob.radius, 1.0, c.obstacle_range);
    for (const Capsule& k : ob.capsules) capsule(at + k.a, at + k.b, k.radius, 1.0, c.obstacle_range);
    group += 1;
  };
  for (std::size_t j = 0; j < world.robots.size(); ++j) {
    if (j == i) continue;
    if (s.is_present(j)) body(s.position[j], world.robots[j].radius, 0.0, c.robot_range);
    if (!team || !team->faulted || team->member[j]) pulls.push_back(s.position[j] - heat_origin);
  }
  if (team && team->virtual_leader) pulls.push_back(team->virtual_position - heat_origin);
  for (std::size_t k = 0; k < world.obstacles.size(); ++k) {
    if (!world.obstacles[k].dynamic) shape(world.obstacles[k], world.obstacles[k].position);
    else if (s.has_obstacle(k)) shape(world.obstacles[k], s.obstacle_at(world, k));
  }
  if (o.virtual_obstacles)
    for (const Obstacle& v : *o.virtual_obstacles) body(v.position, v.radius, 2.0, world.stall.obstacle_range);
  Vec2 sum = Vec2::Zero();
  for (const Vec2& q : pulls) sum += q;
  const int others = static_cast<int>(pulls.size());
  const Vec2 mean = others > 0 ? Vec2(sum / others) : Vec2::Zero();
  double spread = 0;
  for (const Vec2& q : pulls) spread += (q - mean).squaredNorm();

  // Bin each body into the tiles its reach touches, in body order (so each cell adds its
  // terms in the same order every time).
  const int tiles_x = tiles_across(heat_grid.width), tiles_y = tiles_across(heat_grid.height);
  const double cw = L.world.w() / heat_grid.width, ch = L.world.h() / heat_grid.height;
  const std::size_t n_tiles = static_cast<std::size_t>(tiles_x) * tiles_y;
  std::vector<std::pair<int, int>> span_x(reach.size()), span_y(reach.size());
  // The tiles holding the cells whose centres may lie in [lo, hi] (m from the area's
  // corner), one cell wider each side; first > second when there are none.
  auto span = [](double lo, double hi, double cell, int cells) {
    const double a = std::floor(lo / cell - 0.5), b = std::ceil(hi / cell - 0.5);
    if (b < 0 || a > cells - 1) return std::pair<int, int>{1, 0};
    return std::pair<int, int>{static_cast<int>(std::max(a, 0.0)) / kHeatTile,
                               static_cast<int>(std::min(b, cells - 1.0)) / kHeatTile};
  };
  heat_tiles.assign(n_tiles + 1, 0);
  for (std::size_t e = 0; e < reach.size(); ++e) {
    const Vec2 o(L.world.x0 - heat_origin.x(), L.world.y0 - heat_origin.y());
    const Vec2 a = ends[e].first - o, b = ends[e].second - o;
    span_x[e] = span(std::min(a.x(), b.x()) - reach[e], std::max(a.x(), b.x()) + reach[e], cw, heat_grid.width);
    span_y[e] = span(std::min(a.y(), b.y()) - reach[e], std::max(a.y(), b.y()) + reach[e], ch, heat_grid.height);
    for (int ty = span_y[e].first; ty <= span_y[e].second; ++ty)
      for (int tx = span_x[e].first; tx <= span_x[e].second; ++tx) ++heat_tiles[static_cast<std::size_t>(ty) * tiles_x + tx + 1];
  }
  for (std::size_t t = 0; t < n_tiles; ++t) heat_tiles[t + 1] += heat_tiles[t];
  std::vector<int> fill(heat_tiles.begin(), heat_tiles.end() - 1);
  heat_tiles.resize(n_tiles + 1 + static_cast<std::size_t>(heat_tiles[n_tiles]));
  for (std::size_t t = 0; t <= n_tiles; ++t) heat_tiles[t] += static_cast<int>(n_tiles + 1);
  for (std::size_t e = 0; e < reach.size(); ++e)
    for (int ty = span_y[e].first; ty <= span_y[e].second; ++ty)
      for (int tx = span_x[e].first; tx <= span_x[e].second; ++tx)
        heat_tiles[n_tiles + 1 + static_cast<std::size_t>(fill[static_cast<std::size_t>(ty) * tiles_x + tx]++)] = static_cast<int>(e);

  const double head[12] = {L.world.x0 - heat_origin.x(), L.world.y0 - heat_origin.y(), L.world.w(), L.world.h(),
                           static_cast<double>(heat_grid.width), static_cast<double>(heat_grid.height), 0, 0,
                           mean.x(), mean.y(), static_cast<double>(others), spread};
  std::copy(std::begin(head), std::end(head), heat_upload.begin());
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, heat_bodies);
  glBufferData(GL_SHADER_STORAGE_BUFFER, static_cast<GLsizeiptr>(heat_upload.size() * sizeof(double)), heat_upload.data(),
               GL_STREAM_DRAW);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, heat_bodies);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, heat_tile_buffer);
  glBufferData(GL_SHADER_STORAGE_BUFFER, static_cast<GLsizeiptr>(heat_tiles.size() * sizeof(int)), heat_tiles.data(),
               GL_STREAM_DRAW);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, heat_tile_buffer);

  const GLuint p = heat_values_program;
  glUseProgram(p);
  auto at = [&](const char* name) { return glGetUniformLocation(p, name); };
  glUniform2i(at("tiles"), tiles_x, tiles_y);
  glUniform1i(at("tile_cells"), kHeatTile);
  glUniform1f(at("r_i"), static_cast<float>(r_i));
  glUniform3f(at("robot_terms"), static_cast<float>(c.robot_attraction), static_cast<float>(c.robot_repulsion),
              static_cast<float>(c.robot_range));
  glUniform4f(at("obstacle_terms"), static_cast<float>(c.obstacle_repulsion), static_cast<float>(c.obstacle_range),
              static_cast<float>(c.sigma), leads ? static_cast<float>(c.goal_gain) : 0.f);
  glUniform2f(at("escape_terms"), static_cast<float>(world.stall.obstacle_repulsion),
              static_cast<float>(world.stall.obstacle_range));
  const Vec2 goal = goal_now - heat_origin;
  glUniform2f(at("goal"), static_cast<float>(goal.x()), static_cast<float>(goal.y()));
  glUniform2f(at("scale"), static_cast<float>(heat_lo), scaled ? static_cast<float>(1.0 / (heat_hi - heat_lo)) : 0.f);

  glBindFramebuffer(GL_FRAMEBUFFER, heat_fbo);
  glViewport(0, 0, heat_grid.width, heat_grid.height);
  glDisable(GL_BLEND);
  glBindVertexArray(empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glEnable(GL_BLEND);
  glViewport(0, 0, opt.width, opt.height);
}

void Renderer::Impl::read_heat() {
  const std::size_t n = static_cast<std::size_t>(heat_grid.width) * heat_grid.height;
  std::vector<float> rgba(4 * n);
  glBindFramebuffer(GL_FRAMEBUFFER, heat_fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, heat_grid.width, heat_grid.height, GL_RGBA, GL_FLOAT, rgba.data());
  heat_values.resize(n);
  for (std::size_t k = 0; k < n; ++k) heat_values[k] = rgba[4 * k + 3];
}

void Renderer::Impl::update_heat(const State& s, const Overlay& o) {
  // Fix the colour scale on the first map, so colours mean the same in every frame of a
  // sequence: from its minimum to its maximum away from every repulsion range (where U
  // is the smooth bowl of the attractions); the steep repulsion walls saturate.
  if (!heat_scaled) {
    evaluate_heat(s, o, false);
    read_heat();
    // A cell is repelled when a body's reach covers it; the tiles list every body that
    // may reach each of their cells.
    const int tiles_x = tiles_across(heat_grid.width);
    double lo = INFINITY, hi = -INFINITY;
    for (int row = 0; row < heat_grid.height; ++row)
      for (int col = 0; col < heat_grid.width; ++col) {
        const double v = heat_values[static_cast<std::size_t>(row) * heat_grid.width + col];
        lo = std::min(lo, v);
        const Vec2 at = heat_grid.cell(col, row) - heat_origin;
        const std::size_t t = static_cast<std::size_t>(row / kHeatTile) * tiles_x + col / kHeatTile;
        bool repelled = false;
        for (int e = heat_tiles[t]; e < heat_tiles[t + 1] && !repelled; ++e) {
          const std::size_t b = static_cast<std::size_t>(heat_tiles[static_cast<std::size_t>(e)]);
          repelled = (at - Vec2(heat_upload[12 + 4 * b], heat_upload[12 + 4 * b + 1])).norm() < heat_reach[b];
        }
        if (!repelled) hi = std::max(hi, v);
      }
    heat_lo = lo;
    heat_hi = std::isfinite(hi) && hi > lo ? hi : lo + 1;
    heat_scaled = true;
  }
  evaluate_heat(s, o, true);

  glBindFramebuffer(GL_FRAMEBUFFER, out_fbo);
  glUseProgram(heat);
  glUniform4f(glGetUniformLocation(heat, "rect"), static_cast<float>(L.plot.x0), static_cast<float>(L.plot.y0),
              static_cast<float>(L.plot.x1), static_cast<float>(L.plot.y1));
  glUniform3f(glGetUniformLocation(heat, "background"), kBackground.r / 255.f, kBackground.g / 255.f,
              kBackground.b / 255.f);
  glUniform1f(glGetUniformLocation(heat, "levels"), 12.0f);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, heat_tex);
  // Under what the frame holds already: the static layer with the trails, which is
  // transparent only inside the plot's clip rectangle.
  glBlendFunc(GL_ONE_MINUS_DST_ALPHA, GL_ONE);
  clip(true);
  glBindVertexArray(empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  clip(false);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
}

HeatMap Renderer::Impl::heat_map(const State& s, const Overlay& o) {
  if (!opt.heatmap_robot) throw RenderOptionError("heat_map() needs RenderOptions::heatmap_robot");
  gl.make_current();
  check_state(s);
  evaluate_heat(s, o, false);
  read_heat();
  detail::check_gl("computing the heat map");
  HeatMap m = heat_grid;
  m.value = heat_values;
  return m;
}

HeatMap Renderer::heat_map(const State& state, const Overlay& overlay) { return impl_->heat_map(state, overlay); }

}  // namespace formation::render
