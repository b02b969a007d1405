#pragma once
// Text through FreeType: glyphs rasterised on first use into one 8-bit atlas.
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace formation::render::detail {

struct Glyph {
  int x = 0, y = 0, w = 0, h = 0;  // rectangle in the atlas, px (row 0 at the top)
  int left = 0, top = 0;           // bitmap offset from the pen: right, and up from the baseline
  float advance = 0;               // px
};

class Font {
 public:
  static constexpr int kAtlasSize = 1024;

  // Throws RenderError if the file cannot be opened as a font.
  explicit Font(const std::string& path);
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  const Glyph& glyph(char32_t c, int px);
  float width(const std::string& utf8, int px);
  // Distance from the baseline up to the top of capitals, px.
  int cap_height(int px);

  const std::vector<std::uint8_t>& atlas() const { return atlas_; }
  // Whether glyphs were added since the last call.
  bool take_dirty();

 private:
  void set_size(int px);
  void* library_ = nullptr;  // FT_Library
  void* face_ = nullptr;     // FT_Face
  int size_ = 0;
  std::unordered_map<std::uint64_t, Glyph> glyphs_;
  std::vector<std::uint8_t> atlas_;
  int shelf_x_ = 1, shelf_y_ = 1, shelf_h_ = 0;
  bool dirty_ = true;
};

// The code points of a UTF-8 string (invalid bytes become U+FFFD).
std::u32string decode_utf8(const std::string& s);

}  // namespace formation::render::detail
