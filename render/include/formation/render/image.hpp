#pragma once
/// @file image.hpp
/// An RGBA image in memory, and PNG files through libpng.
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace formation::render {

/// The renderer cannot work here: no OpenGL context, an unusable GALLIUM_DRIVER, a
/// missing font, an OpenGL failure, a PNG that cannot be encoded or read.
class RenderError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// An option the renderer cannot honour: a size out of range, a robot that does not
/// exist, a time outside the run.
class RenderOptionError : public std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// 8-bit RGBA pixels, rows from the top of the picture down, 4 bytes per pixel.
struct Image {
  int width = 0;   ///< px
  int height = 0;  ///< px
  std::vector<std::uint8_t> rgba;  ///< width * height * 4 bytes

  /// The pixel in column x (0 at the left) and row y (0 at the top).
  std::array<std::uint8_t, 4> at(int x, int y) const {
    const std::uint8_t* p = &rgba[(static_cast<std::size_t>(y) * width + x) * 4];
    return {p[0], p[1], p[2], p[3]};
  }
};

/// PNG encoding settings. The defaults favour speed: filter SUB and zlib level 1
/// give files smaller than libpng's adaptive default at about half the time.
struct PngOptions {
  int compression = 1;      ///< zlib level, 0..9
  bool alpha = false;       ///< keep the alpha channel (RGBA); otherwise RGB
  double dpi = 0;           ///< written as a pHYs chunk when > 0, for papers
};

/// The PNG file's bytes for `image`. Throws RenderError.
std::vector<std::uint8_t> encode_png(const Image& image, const PngOptions& options = {});
/// Writes `image` to `path` whole or not at all (written aside, then renamed). Throws
/// formation::OutputError if the file cannot be written.
void write_png(const std::string& path, const Image& image, const PngOptions& options = {});
/// Reads any 8-bit PNG into RGBA (for tests and tools). Throws RenderError.
Image read_png(const std::string& path);

}  // namespace formation::render
