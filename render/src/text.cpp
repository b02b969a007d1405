#include "text.hpp"

#include <formation/render/image.hpp>

#include <ft2build.h>
#include FT_FREETYPE_H

#include <cmath>

namespace formation::render::detail {

std::u32string decode_utf8(const std::string& s) {
  std::u32string out;
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    int n = b < 0x80 ? 0 : (b >> 5) == 6 ? 1 : (b >> 4) == 14 ? 2 : (b >> 3) == 30 ? 3 : -1;
    if (n < 0 || i + n >= s.size()) {
      out += U'\uFFFD';
      ++i;
      continue;
    }
    char32_t c = n == 0 ? b : b & (0x3F >> n);
    bool ok = true;
    for (int k = 1; k <= n; ++k) {
      const auto cont = static_cast<unsigned char>(s[i + k]);
      if ((cont >> 6) != 2) ok = false;
      c = (c << 6) | (cont & 0x3F);
    }
    out += ok ? c : U'\uFFFD';
    i += ok ? n + 1 : 1;
  }
  return out;
}

Font::Font(const std::string& path) : atlas_(static_cast<std::size_t>(kAtlasSize) * kAtlasSize, 0) {
  FT_Library lib = nullptr;
  if (FT_Init_FreeType(&lib) != 0) throw RenderError("FreeType cannot start");
  library_ = lib;
  FT_Face face = nullptr;
  if (FT_New_Face(lib, path.c_str(), 0, &face) != 0) {
    FT_Done_FreeType(lib);
    throw RenderError("cannot load the font " + path + " (Debian: apt-get install fonts-dejavu-core)");
  }
  face_ = face;
  atlas_[0] = 255;  // the solid texel rectangles are drawn with
}

Font::~Font() {
  if (face_) FT_Done_Face(static_cast<FT_Face>(face_));
  if (library_) FT_Done_FreeType(static_cast<FT_Library>(library_));
}

void Font::set_size(int px) {
  if (px == size_) return;
  FT_Set_Pixel_Sizes(static_cast<FT_Face>(face_), 0, static_cast<FT_UInt>(px));
  size_ = px;
}

const Glyph& Font::glyph(char32_t c, int px) {
  const std::uint64_t key = (static_cast<std::uint64_t>(px) << 32) | c;
  if (auto it = glyphs_.find(key); it != glyphs_.end()) return it->second;
  set_size(px);
  auto face = static_cast<FT_Face>(face_);
  if (FT_Load_Char(face, c, FT_LOAD_RENDER) != 0 && FT_Load_Char(face, U'?', FT_LOAD_RENDER) != 0)
    throw RenderError("FreeType cannot render a glyph");
  const FT_GlyphSlot slot = face->glyph;
  const FT_Bitmap& bm = slot->bitmap;
  Glyph g;
  g.w = static_cast<int>(bm.width);
  g.h = static_cast<int>(bm.rows);
  g.left = slot->bitmap_left;
  g.top = slot->bitmap_top;
  g.advance = static_cast<float>(slot->advance.x) / 64.0f;
  if (g.w > 0 && g.h > 0) {
    if (shelf_x_ + g.w + 1 > kAtlasSize) {
      shelf_x_ = 1;
      shelf_y_ += shelf_h_ + 1;
      shelf_h_ = 0;
    }
    if (g.w + 2 > kAtlasSize || shelf_y_ + g.h + 1 > kAtlasSize)
      throw RenderError("the glyph atlas is full (text too large for the frame?)");
    g.x = shelf_x_;
    g.y = shelf_y_;
    for (int r = 0; r < g.h; ++r)
      for (int col = 0; col < g.w; ++col)
        atlas_[static_cast<std::size_t>(g.y + r) * kAtlasSize + g.x + col] = bm.buffer[r * bm.pitch + col];
    shelf_x_ += g.w + 1;
    shelf_h_ = std::max(shelf_h_, g.h);
    dirty_ = true;
  }
  return glyphs_.emplace(key, g).first->second;
}

float Font::width(const std::string& utf8, int px) {
  float w = 0;
  for (char32_t c : decode_utf8(utf8)) w += glyph(c, px).advance;
  return w;
}

int Font::cap_height(int px) { return glyph(U'H', px).top; }

bool Font::take_dirty() {
  const bool d = dirty_;
  dirty_ = false;
  return d;
}

}  // namespace formation::render::detail
