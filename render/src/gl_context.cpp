#include "gl.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace formation::render::detail {

void check_size(int width, int height) {
  if (width < kMinSide || height < kMinSide || width > kMaxSide || height > kMaxSide)
    throw RenderOptionError("frame size " + std::to_string(width) + "x" + std::to_string(height) +
                      " is out of range: each side must be " + std::to_string(kMinSide) + " to " +
                      std::to_string(kMaxSide) + " px");
}

void check_gallium_driver() {
  const char* driver = std::getenv("GALLIUM_DRIVER");
  if (!driver || !*driver) return;
  if (std::strcmp(driver, "llvmpipe") == 0) return;
  if (std::strcmp(driver, "softpipe") == 0)
    throw RenderError("GALLIUM_DRIVER='softpipe' offers no OpenGL 4.5 core context, which the renderer needs; "
                      "use llvmpipe, or unset it");
  throw RenderError(std::string("GALLIUM_DRIVER='") + driver +
                    "' is not a driver OSMesa can render with; use llvmpipe, or unset it");
}

GlContext::GlContext(int major, int minor) {
  check_gallium_driver();
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, major, OSMESA_CONTEXT_MINOR_VERSION, minor, 0};
  ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx_)
    throw RenderError("cannot create an OpenGL " + std::to_string(major) + "." + std::to_string(minor) +
                      " core context with OSMesa (Debian: apt-get install libosmesa6)");
  buffer_.resize(static_cast<std::size_t>(kMinSide) * kMinSide * 4);
  make_current();
}

GlContext::~GlContext() {
  if (ctx_) OSMesaDestroyContext(ctx_);
}

void GlContext::make_current() {
  if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, kMinSide, kMinSide))
    throw RenderError("OSMesa cannot make its context current");
}

void read_pixels(int width, int height, std::vector<std::uint8_t>& scratch, Image& out) {
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  scratch.resize(row * height);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, scratch.data());
  check_gl("reading the frame back");
  // GL rows come bottom-up; an Image's go top-down.
  out.width = width;
  out.height = height;
  out.rgba.resize(row * height);
  for (int y = 0; y < height; ++y)
    std::memcpy(&out.rgba[row * y], &scratch[row * (height - 1 - y)], row);
}

std::string GlContext::renderer_name() const {
  const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return name ? name : "";
}

void check_gl(const char* what) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return;
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", e);
  throw RenderError(std::string("OpenGL error ") + code + " while " + what);
}

namespace {

// Throws with the driver's log unless `status` of shader or program `id` is set.
template <class GetIv, class GetLog, class Delete>
void check_built(GLuint id, GLenum status, GetIv get_iv, GetLog get_log, Delete del, const std::string& what) {
  GLint ok = 0;
  get_iv(id, status, &ok);
  if (ok) return;
  char log[2048] = {};
  get_log(id, sizeof log, nullptr, log);
  del(id);
  throw RenderError(what + ": " + log);
}

GLuint compile(GLenum type, const char* source, const char* name) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  check_built(s, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, glDeleteShader,
              std::string("shader '") + name + "' does not compile");
  return s;
}

}  // namespace

GLuint make_program(const char* vertex, const char* fragment, const char* name) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex, name);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment, name);
  const GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  check_built(p, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, glDeleteProgram,
              std::string("shader '") + name + "' does not link");
  return p;
}

}  // namespace formation::render::detail
