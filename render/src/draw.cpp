// The drawing primitives: instanced quads for discs and capsule segments, glyphs from
// one atlas, layers and the scissor; everything the scene is drawn with.
#include "renderer_impl.hpp"

#include "shaders.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace formation::render {

Pipeline Renderer::Impl::make_pipeline(const char* vs, const char* fs, const char* name) {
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

void Renderer::Impl::instance_attribute(GLuint loc, int n, GLenum type, std::size_t stride, std::size_t offset) {
  glEnableVertexAttribArray(loc);
  glVertexAttribPointer(loc, n, type, type == GL_UNSIGNED_BYTE ? GL_TRUE : GL_FALSE, static_cast<GLsizei>(stride),
                        reinterpret_cast<const void*>(offset));
  glVertexAttribDivisor(loc, 1);
}

GLuint Renderer::Impl::make_layer(GLuint* fbo, Rgba clear) {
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

void Renderer::Impl::make_pipelines() {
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

  tri_program = detail::make_program(sh::kTriangleVertex, sh::kTriangleFragment, "triangle");
  tri_viewport = glGetUniformLocation(tri_program, "viewport");
  glGenVertexArrays(1, &tri_vao);
  glBindVertexArray(tri_vao);
  glGenBuffers(1, &tri_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, tri_vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(TriangleVertex), reinterpret_cast<const void*>(offsetof(TriangleVertex, x)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(TriangleVertex),
                        reinterpret_cast<const void*>(offsetof(TriangleVertex, color)));

  glGenVertexArrays(1, &empty_vao);

  glGenTextures(1, &atlas_tex);
  glBindTexture(GL_TEXTURE_2D, atlas_tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, detail::Font::kAtlasSize, detail::Font::kAtlasSize, 0, GL_RED,
               GL_UNSIGNED_BYTE, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);

  static_tex = make_layer(&static_fbo, kBackground);
  if (opt.heatmap_robot) {
    // Transparent where the heat map goes under it (the plot's clip rectangle) and opaque
    // around it, so that the map's full-frame pass need only cover the plot.
    clip(true);
    glClearColor(0, 0, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT);
    clip(false);
  }
  out_tex = make_layer(&out_fbo);

  if (opt.heatmap_robot) make_heat();
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glViewport(0, 0, opt.width, opt.height);
}

void Renderer::Impl::flush_triangles() {
  if (triangles.empty()) return;
  glUseProgram(tri_program);
  glUniform2f(tri_viewport, static_cast<float>(opt.width), static_cast<float>(opt.height));
  glBindVertexArray(tri_vao);
  glBindBuffer(GL_ARRAY_BUFFER, tri_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(triangles.size() * sizeof(TriangleVertex)), triangles.data(),
               GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(triangles.size()));
  triangles.clear();
}

void Renderer::Impl::add_convex(const std::vector<Vec2>& px, Rgba c) {
  for (std::size_t i = 1; i + 1 < px.size(); ++i)
    for (const Vec2* v : {&px[0], &px[i], &px[i + 1]})
      triangles.push_back({static_cast<float>(v->x()), static_cast<float>(v->y()), c});
}

// Triangles, discs, then segments, then text, each in one draw call.
void Renderer::Impl::flush_all() {
  flush_triangles();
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

void Renderer::Impl::add_disc(double x, double y, double r, Rgba fill, Rgba stroke, double stroke_w) {
  discs.push_back({static_cast<float>(x), static_cast<float>(y), static_cast<float>(r),
                   static_cast<float>(stroke_w), fill, stroke});
}

void Renderer::Impl::add_segment(double x0, double y0, double x1, double y1, double half_width, Rgba c,
                 std::vector<SegmentInstance>* to) {
  (to ? *to : segments)
      .push_back({static_cast<float>(x0), static_cast<float>(y0), static_cast<float>(x1), static_cast<float>(y1),
                  static_cast<float>(half_width), c});
}

// A filled rectangle, drawn as a glyph of the atlas' one solid texel.
void Renderer::Impl::add_rect(const Box& b, Rgba c) {
  glyphs.push_back({static_cast<float>(b.x0), static_cast<float>(b.y0), static_cast<float>(b.x1),
                    static_cast<float>(b.y1), 0.5f, 0.5f, 0.5f, 0.5f, c});
}

// Text with its baseline at y, starting at, centred on or ending at x (px, GL convention).
void Renderer::Impl::add_text(const std::string& s, double x, double y, int px, Rgba c, Align align) {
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
void Renderer::Impl::clip(bool on) {
  if (!on) {
    glDisable(GL_SCISSOR_TEST);
    return;
  }
  const int x0 = static_cast<int>(std::floor(L.plot.x0)), y0 = static_cast<int>(std::floor(L.plot.y0));
  glEnable(GL_SCISSOR_TEST);
  glScissor(x0, y0, static_cast<int>(std::ceil(L.plot.x1)) - x0 + 1, static_cast<int>(std::ceil(L.plot.y1)) - y0 + 1);
}

}  // namespace formation::render
