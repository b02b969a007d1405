#pragma once
// OpenGL through OSMesa only: libOSMesa exports the GL entry points itself, so the
// renderer never links libGL (with -lGL before -lOSMesa every frame comes out blank).
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/glext.h>

#include <formation/render/image.hpp>
#include <formation/render/renderer.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace formation::render::detail {

// Throws RenderOptionError unless 16 <= width, height <= 8192.
void check_size(int width, int height);
// Every check of RenderOptions that needs no GL context (the Renderer makes them too),
// so a figure can refuse its options before it runs the world. Throws RenderOptionError.
void check_options(const World& world, const RenderOptions& options);

// Throws RenderError when GALLIUM_DRIVER names a driver OSMesa cannot use. An unknown
// value can crash inside context creation, so this runs before it.
void check_gallium_driver();

// An off-screen GL core context, current on the thread that made it. Pictures are
// drawn into framebuffer objects and read back with glReadPixels; the context's own
// buffer is a token one.
class GlContext {
 public:
  explicit GlContext(int major = 4, int minor = 5);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  void make_current();
  std::string renderer_name() const;

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<std::uint8_t> buffer_;
};

// Reads the bound framebuffer's width x height pixels into `out`, top row first.
void read_pixels(int width, int height, std::vector<std::uint8_t>& scratch, Image& out);

// Compiles and links a program from vertex and fragment source; throws RenderError
// with the driver's log.
GLuint make_program(const char* vertex, const char* fragment, const char* name);

// Throws RenderError naming `what` if GL reported an error.
void check_gl(const char* what);

}  // namespace formation::render::detail
