#include <formation/render/renderer.hpp>

#include <formation/controller.hpp>

#include "gl.hpp"
#include "layout.hpp"
#include "shaders.hpp"
#include "text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace formation::render {
namespace {

using detail::Box;
using detail::Layout;

struct Rgba {
  std::uint8_t r, g, b, a = 255;
};

constexpr Rgba kBackground{255, 255, 255};
constexpr Rgba kGrid{236, 236, 236};
constexpr Rgba kAxis{40, 40, 40};
constexpr Rgba kText{25, 25, 25};
constexpr Rgba kObstacleFill{150, 150, 150};
constexpr Rgba kObstacleStroke{70, 70, 70};
constexpr Rgba kRangeFill{120, 120, 120, 24};
constexpr Rgba kRangeStroke{120, 120, 120, 110};
constexpr Rgba kGoal{44, 160, 44};
constexpr Rgba kGoalFill{44, 160, 44, 45};
constexpr Rgba kLeader{214, 39, 40};
constexpr Rgba kLeaderStroke{110, 15, 15};
constexpr Rgba kFollower{31, 119, 180};
constexpr Rgba kFollowerStroke{12, 55, 95};
constexpr Rgba kLeaderTrail{240, 165, 165};
constexpr Rgba kFollowerTrail{160, 198, 228};
constexpr Rgba kLink{90, 90, 90, 140};
constexpr Rgba kSlot{110, 60, 160, 150};
constexpr Rgba kBody{110, 60, 160};
constexpr Rgba kVirtualFill{200, 120, 40, 40};
constexpr Rgba kVirtualStroke{200, 120, 40, 200};
constexpr Rgba kLegendFill{255, 255, 255, 235};
constexpr Rgba kLegendStroke{190, 190, 190};

Rgba faded(Rgba c, double alpha) {
  c.a = static_cast<std::uint8_t>(std::lround(c.a * alpha));
  return c;
}

// Per-instance records, laid out as the shaders' attributes.
struct DiscInstance {
  float x, y, r, stroke_w;
  Rgba fill, stroke;
};
struct SegmentInstance {
  float x0, y0, x1, y1, half_width;
  Rgba color;
};
struct GlyphInstance {
  float x0, y0, x1, y1;
  float u0, v0, u1, v1;
  Rgba color;
};

enum class Align { Left, Center, Right };

// What a legend entry shows.
enum class Mark { Controller, Leader, Follower, Obstacle, Range, Goal, Trail, Link, Slot, Body, Virtual, Heat };

std::string format_time(double t) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", t);
  return b;
}

// One instanced-quad pipeline: program, vertex array, instance buffer.
struct Pipeline {
  GLuint program = 0, vao = 0, instances = 0;
  GLint viewport = -1;
};

}  // namespace

struct Renderer::Impl {
  const World& world;
  RenderOptions opt;
  detail::GlContext gl;
  detail::Font font;
  Layout L;
  std::vector<std::pair<Mark, std::string>> legend_rows;
  double legend_line = 0, legend_pad = 0, legend_symbol = 0;

  GLuint quad = 0, empty_vao = 0;
  Pipeline disc, segment, glyph;
  GLuint composite = 0, heat = 0;
  GLint heat_rect = -1, heat_viewport = -1, heat_levels = -1;
  // The frame is drawn into out_fbo. Without a heat map, the static layer is opaque and
  // trails accumulate in it, so a frame starts as a copy of it; with one, the static
  // layer and the trail layer are transparent and laid over the map.
  GLuint atlas_tex = 0, static_tex = 0, static_fbo = 0, trail_tex = 0, trail_fbo = 0, heat_tex = 0;
  GLuint out_tex = 0, out_fbo = 0;
  std::vector<std::uint8_t> scratch;
  int heat_w = 0, heat_h = 0;
  bool heat_scaled = false;
  double heat_lo = 0, heat_hi = 1;
  std::vector<float> heat_values;

  std::vector<Vec2> trail_last;  // px, GL convention; NaN until the first trace
  std::vector<SegmentInstance> trail_pending, leader_trail_pending;  // the leader's drawn last, on top

  std::vector<DiscInstance> discs;
  std::vector<SegmentInstance> segments;
  std::vector<GlyphInstance> glyphs;

  Impl(const World& w, const RenderOptions& o)
      : world(w), opt(o), gl(), font(o.font.empty() ? FORMATION_FONT_PATH : o.font) {
    detail::check_size(opt.width, opt.height);
    GLint max_size = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
    if (opt.width > max_size || opt.height > max_size)
      throw RenderOptionError("frame size " + std::to_string(opt.width) + "x" + std::to_string(opt.height) +
                        " exceeds this OpenGL's limit of " + std::to_string(max_size) + " px a side");
    if (opt.heatmap_robot && *opt.heatmap_robot >= world.robots.size())
      throw RenderOptionError("heat map robot index " + std::to_string(*opt.heatmap_robot) + " is out of range");
    if (opt.heatmap_robot && world.controller.type != ControllerType::Apf)
      throw RenderOptionError(std::string("--heatmap draws the apf potential U (MODEL.md); controller '") +
                              controller_type_name(world.controller.type) +
                              "' has no potential to draw, so the heat map is unavailable for it");
    Box view;
    if (opt.view) {
      const auto& v = *opt.view;
      if (!std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x) && std::fabs(x) <= 1e5; }) ||
          !(v[0] < v[2]) || !(v[1] < v[3]))
        throw RenderOptionError("view must be x0,y0,x1,y1 in metres with x0 < x1 and y0 < y1, finite and within 1e5 m");
      view = {v[0], v[1], v[2], v[3]};
    }
    build_legend();
    L = detail::make_layout(
        world, opt.width, opt.height, [this](const std::string& s, int px) { return font.width(s, px); },
        legend_size(), opt.view ? &view : nullptr);
    make_pipelines();
    trail_last.assign(world.robots.size(), Vec2(NAN, NAN));
    draw_static_layer();
    detail::check_gl("setting up the renderer");
  }

  ~Impl() {
    gl.make_current();
    const GLuint textures[] = {atlas_tex, static_tex, trail_tex, heat_tex, out_tex};
    glDeleteTextures(5, textures);
    const GLuint fbos[] = {static_fbo, trail_fbo, out_fbo};
    glDeleteFramebuffers(3, fbos);
    for (Pipeline* p : {&disc, &segment, &glyph}) {
      glDeleteProgram(p->program);
      glDeleteVertexArrays(1, &p->vao);
      glDeleteBuffers(1, &p->instances);
    }
    glDeleteProgram(composite);
    glDeleteProgram(heat);
    glDeleteBuffers(1, &quad);
    glDeleteVertexArrays(1, &empty_vao);
  }

  // ---- setup ---------------------------------------------------------------------------

  void build_legend() {
    const bool followers = world.robots.size() > 1;
    legend_rows.push_back({Mark::Controller, std::string("controller: ") + controller_type_name(world.controller.type)});
    legend_rows.push_back({Mark::Leader, "leader"});
    if (followers) legend_rows.push_back({Mark::Follower, "follower"});
    if (!world.obstacles.empty()) {
      legend_rows.push_back({Mark::Obstacle, "obstacle"});
      legend_rows.push_back({Mark::Range, "influence range"});
    }
    legend_rows.push_back({Mark::Goal, "goal"});
    if (opt.trails) legend_rows.push_back({Mark::Trail, "trail"});
    if (opt.links && followers) legend_rows.push_back({Mark::Link, "leader link"});
    if (world.formation) legend_rows.push_back({Mark::Slot, "slot (" + world.formation->shape + ")"});
    if (world.controller.type == ControllerType::VirtualStructure) legend_rows.push_back({Mark::Body, "virtual body"});
    if (world.stall.escape == Escape::VirtualObstacle) legend_rows.push_back({Mark::Virtual, "virtual obstacle"});
    if (opt.heatmap_robot) legend_rows.push_back({Mark::Heat, "U of " + world.robots[*opt.heatmap_robot].name});
  }
  int legend_px() const { return detail::text_px(opt.width, opt.height); }
  detail::LegendSize legend_size() {
    const int px = legend_px();
    legend_line = px * 1.6;
    legend_pad = px * 0.6;
    legend_symbol = px * 1.8;
    detail::LegendSize g;
    g.line = legend_line;
    g.pad = legend_pad;
    g.spacing = px * 1.2;
    if (opt.legend)
      for (const auto& row : legend_rows) g.entry_w.push_back(std::ceil(legend_symbol + font.width(row.second, px)));
    return g;
  }

  Pipeline make_pipeline(const char* vs, const char* fs, const char* name) {
    Pipeline p;
    p.program = detail::make_program(vs, fs, name);
    p.viewport = glGetUniformLocation(p.program, "viewport");
    glGenVertexArrays(1, &p.vao);
    glBindVertexArray(p.vao);
    glBindBuffer(GL_ARRAY_BUFFER, quad);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    glGenBuffers(1, &p.instances);
    glBindBuffer(GL_ARRAY_BUFFER, p.instances);
    return p;
  }
  static void instance_attribute(GLuint loc, int n, GLenum type, std::size_t stride, std::size_t offset) {
    glEnableVertexAttribArray(loc);
    glVertexAttribPointer(loc, n, type, type == GL_UNSIGNED_BYTE ? GL_TRUE : GL_FALSE, static_cast<GLsizei>(stride),
                          reinterpret_cast<const void*>(offset));
    glVertexAttribDivisor(loc, 1);
  }

  GLuint make_layer(GLuint* fbo, Rgba clear = {0, 0, 0, 0}) {
    GLuint tex = 0;
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, opt.width, opt.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glGenFramebuffers(1, fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, *fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, tex, 0);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw RenderError("OpenGL cannot render into an off-screen layer");
    glClearColor(clear.r / 255.f, clear.g / 255.f, clear.b / 255.f, clear.a / 255.f);
    glClear(GL_COLOR_BUFFER_BIT);
    return tex;
  }

  void make_pipelines() {
    const float corners[] = {-1, -1, 1, -1, -1, 1, 1, 1};
    glGenBuffers(1, &quad);
    glBindBuffer(GL_ARRAY_BUFFER, quad);
    glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);

    namespace sh = detail::shaders;
    disc = make_pipeline(sh::kDiscVertex, sh::kDiscFragment, "disc");
    instance_attribute(1, 4, GL_FLOAT, sizeof(DiscInstance), offsetof(DiscInstance, x));
    instance_attribute(2, 4, GL_UNSIGNED_BYTE, sizeof(DiscInstance), offsetof(DiscInstance, fill));
    instance_attribute(3, 4, GL_UNSIGNED_BYTE, sizeof(DiscInstance), offsetof(DiscInstance, stroke));
    segment = make_pipeline(sh::kSegmentVertex, sh::kSegmentFragment, "segment");
    instance_attribute(1, 4, GL_FLOAT, sizeof(SegmentInstance), offsetof(SegmentInstance, x0));
    instance_attribute(2, 1, GL_FLOAT, sizeof(SegmentInstance), offsetof(SegmentInstance, half_width));
    instance_attribute(3, 4, GL_UNSIGNED_BYTE, sizeof(SegmentInstance), offsetof(SegmentInstance, color));
    glyph = make_pipeline(sh::kGlyphVertex, sh::kGlyphFragment, "glyph");
    instance_attribute(1, 4, GL_FLOAT, sizeof(GlyphInstance), offsetof(GlyphInstance, x0));
    instance_attribute(2, 4, GL_FLOAT, sizeof(GlyphInstance), offsetof(GlyphInstance, u0));
    instance_attribute(3, 4, GL_UNSIGNED_BYTE, sizeof(GlyphInstance), offsetof(GlyphInstance, color));
    glUseProgram(glyph.program);
    glUniform1i(glGetUniformLocation(glyph.program, "atlas"), 0);

    composite = detail::make_program(sh::kCompositeVertex, sh::kCompositeFragment, "composite");
    glUseProgram(composite);
    glUniform1i(glGetUniformLocation(composite, "layer"), 0);
    heat = detail::make_program(sh::kHeatVertex, sh::kHeatFragment, "heat map");
    glUseProgram(heat);
    glUniform1i(glGetUniformLocation(heat, "field"), 0);
    heat_rect = glGetUniformLocation(heat, "rect");
    heat_viewport = glGetUniformLocation(heat, "viewport");
    heat_levels = glGetUniformLocation(heat, "levels");
    glGenVertexArrays(1, &empty_vao);

    glGenTextures(1, &atlas_tex);
    glBindTexture(GL_TEXTURE_2D, atlas_tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, detail::Font::kAtlasSize, detail::Font::kAtlasSize, 0, GL_RED,
                 GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);

    static_tex = make_layer(&static_fbo, opt.heatmap_robot ? Rgba{0, 0, 0, 0} : kBackground);
    if (opt.heatmap_robot) trail_tex = make_layer(&trail_fbo);
    out_tex = make_layer(&out_fbo);

    if (opt.heatmap_robot) {
      heat_w = std::max(2, static_cast<int>(std::ceil(L.plot.w() / 4)));
      heat_h = std::max(2, static_cast<int>(std::ceil(L.plot.h() / 4)));
      glGenTextures(1, &heat_tex);
      glBindTexture(GL_TEXTURE_2D, heat_tex);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, heat_w, heat_h, 0, GL_RED, GL_FLOAT, nullptr);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    }
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glViewport(0, 0, opt.width, opt.height);
  }

  // ---- drawing primitives --------------------------------------------------------------

  template <class T>
  void flush(Pipeline& p, std::vector<T>& items) {
    if (items.empty()) return;
    glUseProgram(p.program);
    glUniform2f(p.viewport, static_cast<float>(opt.width), static_cast<float>(opt.height));
    glBindVertexArray(p.vao);
    glBindBuffer(GL_ARRAY_BUFFER, p.instances);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(items.size() * sizeof(T)), items.data(), GL_STREAM_DRAW);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(items.size()));
    items.clear();
  }
  // Discs, then segments, then text, each in one draw call.
  void flush_all() {
    flush(disc, discs);
    flush(segment, segments);
    if (!glyphs.empty()) {
      glActiveTexture(GL_TEXTURE0);
      glBindTexture(GL_TEXTURE_2D, atlas_tex);
      if (font.take_dirty()) {
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, detail::Font::kAtlasSize, detail::Font::kAtlasSize, GL_RED,
                        GL_UNSIGNED_BYTE, font.atlas().data());
      }
      flush(glyph, glyphs);
    }
  }

  void add_disc(double x, double y, double r, Rgba fill, Rgba stroke, double stroke_w) {
    discs.push_back({static_cast<float>(x), static_cast<float>(y), static_cast<float>(r),
                     static_cast<float>(stroke_w), fill, stroke});
  }
  void add_segment(double x0, double y0, double x1, double y1, double half_width, Rgba c,
                   std::vector<SegmentInstance>* to = nullptr) {
    (to ? *to : segments)
        .push_back({static_cast<float>(x0), static_cast<float>(y0), static_cast<float>(x1), static_cast<float>(y1),
                    static_cast<float>(half_width), c});
  }
  // A filled rectangle, drawn as a glyph of the atlas' one solid texel.
  void add_rect(const Box& b, Rgba c) {
    glyphs.push_back({static_cast<float>(b.x0), static_cast<float>(b.y0), static_cast<float>(b.x1),
                      static_cast<float>(b.y1), 0.5f, 0.5f, 0.5f, 0.5f, c});
  }
  // Text with its baseline at y, starting at, centred on or ending at x (px, GL convention).
  void add_text(const std::string& s, double x, double y, int px, Rgba c, Align align = Align::Left) {
    if (align != Align::Left) x -= font.width(s, px) * (align == Align::Center ? 0.5 : 1.0);
    double pen = std::round(x);
    const double base = std::round(y);
    for (char32_t ch : detail::decode_utf8(s)) {
      const detail::Glyph& g = font.glyph(ch, px);
      if (g.w > 0) {
        const double x0 = std::round(pen) + g.left, y1 = base + g.top;
        glyphs.push_back({static_cast<float>(x0), static_cast<float>(y1 - g.h), static_cast<float>(x0 + g.w),
                          static_cast<float>(y1), static_cast<float>(g.x), static_cast<float>(g.y),
                          static_cast<float>(g.x + g.w), static_cast<float>(g.y + g.h), c});
      }
      pen += g.advance;
    }
  }

  // Confines drawing to the plot, so that bodies outside a view stay off the margins.
  void clip(bool on) {
    if (!on) {
      glDisable(GL_SCISSOR_TEST);
      return;
    }
    const int x0 = static_cast<int>(std::floor(L.plot.x0)), y0 = static_cast<int>(std::floor(L.plot.y0));
    glEnable(GL_SCISSOR_TEST);
    glScissor(x0, y0, static_cast<int>(std::ceil(L.plot.x1)) - x0 + 1, static_cast<int>(std::ceil(L.plot.y1)) - y0 + 1);
  }

  void draw_layer(GLuint tex) {
    glUseProgram(composite);
    glBindVertexArray(empty_vao);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, tex);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }

  // ---- the picture -----------------------------------------------------------------

  double px_x(double x) const { return L.px_x(x); }
  double px_y(double y) const { return L.px_y(y); }
  // Widths, px: half-width of thin lines, of trails, and disc outlines (obstacles bolder).
  double line_w() const { return std::max(0.5, opt.height / 1440.0); }
  double trail_w() const { return std::max(0.75, opt.height / 720.0); }
  double stroke_w() const { return std::max(1.0, 2 * line_w()); }
  double obstacle_stroke_w() const { return std::max(1.0, 3 * line_w()); }
  double robot_px(const Robot& r) const { return std::max(1.5, r.radius * L.scale); }

  void goal_marker(double x, double y, double tolerance_px, double arm) {
    add_disc(x, y, tolerance_px, kGoalFill, kGoal, stroke_w());
    add_segment(x - arm, y - arm, x + arm, y + arm, 1.4 * line_w(), kGoal);
    add_segment(x - arm, y + arm, x + arm, y - arm, 1.4 * line_w(), kGoal);
  }

  // Everything that does not change during a run: grid, obstacles, goal, axes, labels.
  void draw_static_layer() {
    glBindFramebuffer(GL_FRAMEBUFFER, static_fbo);
    const Box& P = L.plot;
    const double lw = line_w();
    clip(true);
    for (double t : L.xticks) add_segment(px_x(t), P.y0, px_x(t), P.y1, lw, kGrid);
    for (double t : L.yticks) add_segment(P.x0, px_y(t), P.x1, px_y(t), lw, kGrid);
    flush_all();
    for (const Obstacle& o : world.obstacles)
      add_disc(px_x(o.position.x()), px_y(o.position.y()), (o.radius + world.controller.obstacle_range) * L.scale,
               kRangeFill, kRangeStroke, stroke_w());
    flush_all();
    for (const Obstacle& o : world.obstacles)
      add_disc(px_x(o.position.x()), px_y(o.position.y()), o.radius * L.scale, kObstacleFill, kObstacleStroke,
               obstacle_stroke_w());
    goal_marker(px_x(world.goal.position.x()), px_y(world.goal.position.y()),
                std::max(2.0, world.goal.tolerance * L.scale), std::max(3.0, L.tick_px * 0.4));
    flush_all();
    clip(false);

    // The axes box, outward ticks, labels.
    const double tick_len = L.tick_len, gap = L.gap;
    add_segment(P.x0, P.y0, P.x1, P.y0, lw, kAxis);
    add_segment(P.x0, P.y1, P.x1, P.y1, lw, kAxis);
    add_segment(P.x0, P.y0, P.x0, P.y1, lw, kAxis);
    add_segment(P.x1, P.y0, P.x1, P.y1, lw, kAxis);
    for (double t : L.xticks) {
      add_segment(px_x(t), P.y0, px_x(t), P.y0 - tick_len, lw, kAxis);
      add_text(detail::tick_label(t, L.xstep), px_x(t), P.y0 - tick_len - gap * 0.5 - font.cap_height(L.tick_px),
               L.tick_px, kText, Align::Center);
    }
    for (double t : L.yticks) {
      add_segment(P.x0, px_y(t), P.x0 - tick_len, px_y(t), lw, kAxis);
      add_text(detail::tick_label(t, L.ystep), P.x0 - tick_len - gap * 0.5, px_y(t) - font.cap_height(L.tick_px) / 2.0,
               L.tick_px, kText, Align::Right);
    }
    add_text("x (m)", (P.x0 + P.x1) / 2, P.y0 - tick_len - gap - 2.2 * L.tick_px, L.tick_px, kText, Align::Center);
    // Above the column of y tick labels, clear of one at the very top.
    add_text("y (m)", P.x0 - tick_len - gap * 0.5, P.y1 + font.cap_height(L.tick_px) / 2.0 + gap * 0.6, L.tick_px,
             kText, Align::Right);
    add_text(opt.title.empty() ? world.name : opt.title, P.x0, P.y1 + gap * 0.6, L.title_px, kText);
    flush_all();
  }

  void draw_legend() {
    const int px = legend_px();
    const Box& B = L.legend;
    const double lw = line_w();
    add_rect(B, kLegendFill);
    flush_all();
    add_segment(B.x0, B.y0, B.x1, B.y0, lw, kLegendStroke);
    add_segment(B.x0, B.y1, B.x1, B.y1, lw, kLegendStroke);
    add_segment(B.x0, B.y0, B.x0, B.y1, lw, kLegendStroke);
    add_segment(B.x1, B.y0, B.x1, B.y1, lw, kLegendStroke);
    const double r = px * 0.42;
    for (std::size_t k = 0; k < legend_rows.size(); ++k) {
      const double y = L.legend_entry[k].y();
      const double sx = L.legend_entry[k].x() + legend_symbol / 2;
      switch (legend_rows[k].first) {
        case Mark::Controller: break;
        case Mark::Slot: add_disc(sx, y, r, {0, 0, 0, 0}, kSlot, stroke_w()); break;
        case Mark::Body: body_marker(sx, y, r); break;
        case Mark::Virtual: add_disc(sx, y, r, kVirtualFill, kVirtualStroke, stroke_w()); break;
        case Mark::Leader: add_disc(sx, y, r, kLeader, kLeaderStroke, stroke_w()); break;
        case Mark::Follower: add_disc(sx, y, r, kFollower, kFollowerStroke, stroke_w()); break;
        case Mark::Obstacle: add_disc(sx, y, r, kObstacleFill, kObstacleStroke, obstacle_stroke_w()); break;
        case Mark::Range: add_disc(sx, y, r, kRangeFill, kRangeStroke, stroke_w()); break;
        case Mark::Goal: goal_marker(sx, y, r, r * 0.8); break;
        case Mark::Trail:
          add_segment(sx - legend_symbol * 0.4, y, sx + legend_symbol * 0.4, y, trail_w(), kFollowerTrail);
          break;
        case Mark::Link: add_segment(sx - legend_symbol * 0.4, y, sx + legend_symbol * 0.4, y, lw, kLink); break;
        case Mark::Heat:
          for (int i = 0; i < 5; ++i) {  // viridis, low to high
            static constexpr Rgba kRamp[5] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
            const double x0 = sx - legend_symbol * 0.4 + i * legend_symbol * 0.16;
            add_rect({x0, y - r, x0 + legend_symbol * 0.16, y + r}, kRamp[i]);
          }
          break;
      }
      const double text_x = L.legend_entry[k].x() + (legend_rows[k].first == Mark::Controller ? 0 : legend_symbol);
      add_text(legend_rows[k].second, text_x, y - font.cap_height(px) / 2.0, px, kText);
    }
  }

  // The world point at the centre of heat-map cell (col, row), m.
  Vec2 heat_cell(int col, int row) const {
    return {L.world.x0 + (col + 0.5) / heat_w * L.world.w(), L.world.y0 + (row + 0.5) / heat_h * L.world.h()};
  }

  void update_heat(const State& s) {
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
          for (const Obstacle& o : world.obstacles)
            repelled = repelled || (at - o.position).norm() < o.radius + c.obstacle_range + r_i;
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

  void trace(const State& s) {
    if (!opt.trails) return;
    const double hw = trail_w();
    for (std::size_t i = 0; i < world.robots.size(); ++i) {
      const Vec2 p(px_x(s.position[i].x()), px_y(s.position[i].y()));
      Vec2& last = trail_last[i];
      if (std::isnan(last.x())) {
        last = p;
      } else if ((p - last).squaredNorm() >= 1.0) {
        if (i == world.leader) add_segment(last.x(), last.y(), p.x(), p.y(), hw, kLeaderTrail, &leader_trail_pending);
        else add_segment(last.x(), last.y(), p.x(), p.y(), hw, kFollowerTrail, &trail_pending);
        last = p;
      }
    }
  }

  // The parts every picture shares: background, heat map, static layer, trails.
  void begin(const State& heat_state) {
    glBindFramebuffer(GL_FRAMEBUFFER, opt.heatmap_robot ? trail_fbo : static_fbo);
    clip(true);
    flush(segment, trail_pending);
    flush(segment, leader_trail_pending);
    clip(false);
    glBindFramebuffer(GL_FRAMEBUFFER, out_fbo);
    if (!opt.heatmap_robot) {
      glCopyImageSubData(static_tex, GL_TEXTURE_2D, 0, 0, 0, 0, out_tex, GL_TEXTURE_2D, 0, 0, 0, 0, opt.width,
                         opt.height, 1);
    } else {
      glClearColor(kBackground.r / 255.f, kBackground.g / 255.f, kBackground.b / 255.f, 1);
      glClear(GL_COLOR_BUFFER_BIT);
      update_heat(heat_state);
      draw_layer(static_tex);
      if (opt.trails) draw_layer(trail_tex);
    }
    clip(true);  // the formation; finish() lifts it for the text around the plot
  }

  // The virtual body: a cross of four short arms and a small ring.
  void body_marker(double x, double y, double r) {
    add_disc(x, y, r * 0.6, {0, 0, 0, 0}, kBody, stroke_w());
    add_segment(x - r, y, x + r, y, line_w() * 1.4, kBody);
    add_segment(x, y - r, x, y + r, line_w() * 1.4, kBody);
  }

  // The controller's slots r_i, its virtual body and escape discs.
  void overlay(const Overlay& o) {
    if (o.virtual_obstacles)
      for (const Obstacle& v : *o.virtual_obstacles)
        add_disc(px_x(v.position.x()), px_y(v.position.y()), std::max(1.5, v.radius * L.scale), kVirtualFill,
                 kVirtualStroke, stroke_w());
    if (!o.reference) return;
    const Reference& ref = *o.reference;
    for (std::size_t i = 0; i < ref.slots.size() && i < world.robots.size(); ++i)
      add_disc(px_x(ref.slots[i].x()), px_y(ref.slots[i].y()), robot_px(world.robots[i]), {0, 0, 0, 0}, kSlot,
               stroke_w());
    if (ref.virtual_body)
      body_marker(px_x(ref.position.x()), px_y(ref.position.y()), std::max(4.0, robot_px(world.robots[world.leader])));
    flush_all();
  }

  // Links and robots of one state, at an opacity.
  void formation(const State& s, double alpha) {
    const double lw = line_w();
    const std::size_t n = world.robots.size();
    const double lx = px_x(s.position[world.leader].x()), ly = px_y(s.position[world.leader].y());
    if (opt.links)
      for (std::size_t i = 0; i < n; ++i)
        if (i != world.leader)
          add_segment(lx, ly, px_x(s.position[i].x()), px_y(s.position[i].y()), lw, faded(kLink, alpha));
    flush_all();
    for (std::size_t i = 0; i < n; ++i) {
      if (i == world.leader) continue;
      add_disc(px_x(s.position[i].x()), px_y(s.position[i].y()), robot_px(world.robots[i]), faded(kFollower, alpha),
               faded(kFollowerStroke, alpha), stroke_w());
    }
    // The leader last, on top.
    add_disc(lx, ly, robot_px(world.robots[world.leader]), faded(kLeader, alpha), faded(kLeaderStroke, alpha),
             stroke_w());
    flush_all();
    if (opt.names)
      for (std::size_t i = 0; i < n; ++i) {
        const double r = robot_px(world.robots[i]);
        add_text(world.robots[i].name, px_x(s.position[i].x()) + r + 2, px_y(s.position[i].y()) + r * 0.3, L.small_px,
                 faded(kText, alpha));
      }
  }

  // Draws what is queued for the plot, then the time or title line queued in `caption`,
  // the legend, and reads the picture back.
  void finish(const std::string& caption, Image& out) {
    flush_all();
    clip(false);
    add_text(caption, L.plot.x1, L.plot.y1 + L.gap * 0.6, L.tick_px, kText, Align::Right);
    if (L.legend_place != detail::LegendPlace::None) draw_legend();
    flush_all();
    detail::read_pixels(opt.width, opt.height, scratch, out);
  }

  Image frame(const State& s, const Overlay& o) {
    check_state(s);
    gl.make_current();  // another Renderer on this thread may have made its context current
    begin(s);
    overlay(o);
    formation(s, 1.0);
    char stamp[64];
    std::snprintf(stamp, sizeof stamp, "t = %.2f s", s.time);
    Image out;
    finish(stamp, out);
    return out;
  }

  Image figure(const std::vector<State>& snapshots, const Overlay& o) {
    if (snapshots.empty()) throw RenderError("a figure needs at least one state");
    gl.make_current();
    for (const State& s : snapshots) check_state(s);
    begin(snapshots.back());
    overlay(o);
    const std::size_t n = snapshots.size();
    std::string times;
    std::vector<Box> placed;
    for (std::size_t k = 0; k < n; ++k) {
      const double alpha = n == 1 ? 1.0 : 0.25 + 0.75 * static_cast<double>(k) / static_cast<double>(n - 1);
      formation(snapshots[k], alpha);
      times += (k ? ", " : "") + format_time(snapshots[k].time);
      // Each snapshot's time beside its leader: above, below, right or left, wherever it
      // does not cover an earlier label; left out where all four would.
      const std::string label = "t = " + format_time(snapshots[k].time) + " s";
      const Vec2& p = snapshots[k].position[world.leader];
      const double x = px_x(p.x()), y = px_y(p.y()), r = robot_px(world.robots[world.leader]) + 3;
      const double w = font.width(label, L.small_px), h = font.cap_height(L.small_px);
      const Box tries[] = {{x - w / 2, y + r, x + w / 2, y + r + h},
                           {x - w / 2, y - r - h, x + w / 2, y - r},
                           {x + r, y - h / 2, x + r + w, y + h / 2},
                           {x - r - w, y - h / 2, x - r, y + h / 2}};
      for (const Box& b : tries) {
        const bool clear = std::none_of(placed.begin(), placed.end(), [&b](const Box& o) {
          return b.x0 < o.x1 + 2 && o.x0 < b.x1 + 2 && b.y0 < o.y1 + 2 && o.y0 < b.y1 + 2;
        });
        if (!clear) continue;
        add_text(label, b.x0, b.y0, L.small_px, faded(kText, std::max(alpha, 0.6)));
        placed.push_back(b);
        break;
      }
    }
    Image out;
    finish(std::string(controller_type_name(world.controller.type)) + ": formation at t = " + times + " s", out);
    return out;
  }

  void check_state(const State& s) const {
    if (s.position.size() != world.robots.size())
      throw RenderError("a state of " + std::to_string(s.position.size()) + " robots for a world of " +
                        std::to_string(world.robots.size()));
  }
};

Renderer::Renderer(const World& world, const RenderOptions& options)
    : impl_(std::make_unique<Impl>(world, options)) {}
Renderer::~Renderer() = default;

void Renderer::trace(const State& state) {
  impl_->check_state(state);
  impl_->trace(state);
}
Image Renderer::frame(const State& state, const Overlay& overlay) { return impl_->frame(state, overlay); }
Image Renderer::figure(const std::vector<State>& snapshots, const Overlay& overlay) {
  return impl_->figure(snapshots, overlay);
}

Vec2 Renderer::to_pixel(const Vec2& p) const {
  return {impl_->px_x(p.x()), impl_->opt.height - impl_->px_y(p.y())};
}

std::string Renderer::gl_renderer() const { return impl_->gl.renderer_name(); }

}  // namespace formation::render
