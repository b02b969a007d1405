// The renderer's set-up and its public API (renderer.hpp).
#include "renderer_impl.hpp"

#include <algorithm>
#include <cmath>

namespace formation::render {

namespace detail {

void check_options(const World& world, const RenderOptions& opt) {
  check_size(opt.width, opt.height);
  if (opt.heatmap_robot && *opt.heatmap_robot >= world.robots.size())
    throw RenderOptionError("heat map robot index " + std::to_string(*opt.heatmap_robot) + " is out of range");
  if (opt.heatmap_robot && world.controller.type != ControllerType::Apf)
    throw RenderOptionError(std::string("--heatmap draws the apf potential U (docs/model.md); controller '") +
                            controller_name(world.controller) +
                            "' has no potential to draw, so the heat map is unavailable for it");
  if (opt.view) {
    const auto& v = *opt.view;
    if (!std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x) && std::fabs(x) <= 1e5; }) ||
        !(v[0] < v[2]) || !(v[1] < v[3]))
      throw RenderOptionError("view must be x0,y0,x1,y1 in metres with x0 < x1 and y0 < y1, finite and within 1e5 m");
  }
}

}  // namespace detail

Renderer::Impl::Impl(const World& w, const RenderOptions& o)
    : world(w), opt(o), gl(), font(o.font.empty() ? FORMATION_FONT_PATH : o.font) {
  detail::check_options(world, opt);
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  if (opt.width > max_size || opt.height > max_size)
    throw RenderOptionError("frame size " + std::to_string(opt.width) + "x" + std::to_string(opt.height) +
                      " exceeds this OpenGL's limit of " + std::to_string(max_size) + " px a side");
  Box view;
  if (opt.view) view = {(*opt.view)[0], (*opt.view)[1], (*opt.view)[2], (*opt.view)[3]};
  build_legend();
  L = detail::make_layout(
      world, opt.width, opt.height, [this](const std::string& s, int px) { return font.width(s, px); },
      legend_size(), opt.view ? &view : nullptr);
  make_pipelines();
  trail_last.assign(world.robots.size(), Vec2(NAN, NAN));
  draw_static_layer();
  detail::check_gl("setting up the renderer");
}

Renderer::Impl::~Impl() {
  gl.make_current();
  const GLuint textures[] = {atlas_tex, static_tex, heat_tex, out_tex};
  glDeleteTextures(4, textures);
  const GLuint fbos[] = {static_fbo, out_fbo, heat_fbo};
  glDeleteFramebuffers(3, fbos);
  glDeleteBuffers(1, &heat_bodies);
  glDeleteBuffers(1, &heat_tile_buffer);
  glDeleteProgram(heat_values_program);
  for (Pipeline* p : {&disc, &segment, &glyph}) {
    glDeleteProgram(p->program);
    glDeleteVertexArrays(1, &p->vao);
    glDeleteBuffers(1, &p->instances);
  }
  glDeleteProgram(heat);
  glDeleteProgram(tri_program);
  glDeleteVertexArrays(1, &tri_vao);
  glDeleteBuffers(1, &tri_vbo);
  glDeleteBuffers(1, &quad);
  glDeleteVertexArrays(1, &empty_vao);
}

Renderer::Renderer(const World& world, const RenderOptions& options)
    : impl_(std::make_unique<Impl>(world, options)) {}
Renderer::~Renderer() = default;

void Renderer::trace(const State& state) {
  impl_->check_state(state);
  impl_->trace(state);
}
void Renderer::trace(std::size_t robot, const Vec2& position) {
  if (robot >= impl_->world.robots.size())
    throw RenderError("trail of robot " + std::to_string(robot) + " in a world of " +
                      std::to_string(impl_->world.robots.size()));
  impl_->trace(robot, position);
}
Image Renderer::frame(const State& state, const Overlay& overlay) { return impl_->frame(state, overlay); }
Image Renderer::legend(const std::vector<const World*>& others) { return impl_->legend_strip(others); }
Image Renderer::figure(const std::vector<State>& snapshots, const Overlay& overlay) {
  return impl_->figure(snapshots, overlay);
}

Vec2 Renderer::to_pixel(const Vec2& p) const {
  return {impl_->px_x(p.x()), impl_->opt.height - impl_->px_y(p.y())};
}

std::array<double, 4> Renderer::shown() const {
  const detail::Box& b = impl_->L.world;
  return {b.x0, b.y0, b.x1, b.y1};
}

std::vector<std::array<double, 4>> Renderer::figure_labels() const {
  std::vector<std::array<double, 4>> out;
  const double h = impl_->opt.height;
  for (const detail::Box& b : impl_->label_boxes) out.push_back({b.x0, h - b.y1, b.x1, h - b.y0});
  return out;
}

std::string Renderer::gl_renderer() const { return impl_->gl.renderer_name(); }

}  // namespace formation::render
